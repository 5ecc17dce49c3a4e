// The grid adapter's kept-out cubes: unknown cubes held as obstacles while
// the grid keeps them unknown.
#include "asv/planning/voxel_grid_map.h"

#include <cmath>

#include <gtest/gtest.h>

namespace asv::planning {
namespace {

mapping::VoxelGridOptions UnknownGrid() {
  mapping::VoxelGridOptions o;
  o.initial_state = mapping::CellState::kUnknown;
  o.max_distance_m = 2.0;
  return o;
}

const Aabb kBounds{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 4, 3)};

TEST(VoxelGridMapKeepOut, AKeptOutCubeIsAnObstacleToTheQueries) {
  mapping::VoxelGrid grid(UnknownGrid());
  VoxelGridMap map(&grid, kBounds, 0.5, ObstacleDistance::kCubeSurfaces);
  const Eigen::Vector3d c(2.05, 2.05, 1.05);
  EXPECT_EQ(map.CellAt(c), MapCell::kUnknown);
  EXPECT_DOUBLE_EQ(map.DistanceToObstacle({2.55, 2.05, 1.05}), 2.0);  // saturated: no obstacle
  ASSERT_TRUE(map.KeepOut(c + Eigen::Vector3d(0.02, -0.03, 0.01)));  // any point of the cube
  EXPECT_FALSE(map.KeepOut(c));                                      // once
  EXPECT_EQ(map.NumKeptOut(), 1u);
  EXPECT_TRUE(map.IsKeptOut(c));
  EXPECT_EQ(map.CellAt(c), MapCell::kObstacle);
  // To the cube's box: 0.5 - 0.05 m along x; 0 inside it.
  EXPECT_NEAR(map.DistanceToObstacle({2.55, 2.05, 1.05}), 0.45, 1e-9);
  EXPECT_DOUBLE_EQ(map.DistanceToObstacle(c), 0.0);
  EXPECT_FALSE(map.SegmentClear({1.0, 2.05, 1.05}, {3.0, 2.05, 1.05}, 0.3));
  EXPECT_TRUE(map.SegmentClear({1.0, 3.05, 1.05}, {3.0, 3.05, 1.05}, 0.3));
  // With centre distances: from the query's cube centre to the cube's centre.
  VoxelGridMap centres(&grid, kBounds, 0.5, ObstacleDistance::kCubeCentres);
  ASSERT_TRUE(centres.KeepOut(c));
  EXPECT_NEAR(centres.DistanceToObstacle({2.53, 2.05, 1.05}), 0.5, 1e-9);
  EXPECT_FALSE(centres.SegmentClear({1.0, 2.05, 1.05}, {3.0, 2.05, 1.05}, 0.3));
}

TEST(VoxelGridMapKeepOut, OnlyUnknownCubesAreKeptOutAndObservedOnesDropOut) {
  mapping::VoxelGrid grid(UnknownGrid());
  VoxelGridMap map(&grid, kBounds, 0.5, ObstacleDistance::kCubeSurfaces);
  const Eigen::Vector3d free_cube(1.05, 1.05, 1.05), c(2.05, 2.05, 1.05);
  grid.SetState(free_cube, mapping::CellState::kFree);
  EXPECT_FALSE(map.KeepOut(free_cube));
  EXPECT_FALSE(map.KeepOut(Eigen::Vector3d(std::nan(""), 1, 1)));
  ASSERT_TRUE(map.KeepOut(c));
  map.Refresh();
  EXPECT_TRUE(map.IsKeptOut(c));  // still unknown
  grid.SetState(c, mapping::CellState::kFree);  // the camera saw it free
  map.Refresh();
  EXPECT_FALSE(map.IsKeptOut(c));
  EXPECT_EQ(map.NumKeptOut(), 0u);
  EXPECT_EQ(map.CellAt(c), MapCell::kFree);
  EXPECT_DOUBLE_EQ(map.DistanceToObstacle({2.55, 2.05, 1.05}), 2.0);
}

TEST(VoxelGridMapKeepOut, AKeepOutTriedIsTakenBackToWhatWasKeptBefore) {
  mapping::VoxelGrid grid(UnknownGrid());
  VoxelGridMap map(&grid, kBounds, 0.5, ObstacleDistance::kCubeSurfaces);
  const Eigen::Vector3d a(1.05, 1.05, 1.05), b(2.05, 2.05, 1.05), c(3.05, 2.05, 1.05);
  ASSERT_TRUE(map.KeepOut(a));
  const std::size_t before = map.NumKeptOut();
  ASSERT_TRUE(map.KeepOut(b));
  ASSERT_TRUE(map.KeepOut(c));
  map.DropKeptOutFrom(before);
  EXPECT_EQ(map.NumKeptOut(), 1u);
  EXPECT_TRUE(map.IsKeptOut(a));
  EXPECT_FALSE(map.IsKeptOut(b));
  EXPECT_EQ(map.CellAt(c), MapCell::kUnknown);
  map.DropKeptOutFrom(5);  // beyond the end: nothing changes
  EXPECT_EQ(map.NumKeptOut(), 1u);
}

}  // namespace
}  // namespace asv::planning
