#include "asv/planning/scenario_map.h"

#include <cmath>

#include <gtest/gtest.h>

#include "asv/planning/geometry_map.h"
#include "asv/planning/voxel_grid_map.h"

namespace asv::planning {
namespace {

using V = Eigen::Vector3d;

Scenario OneBox() {
  Scenario sc;
  sc.name = "one-box";
  sc.bounds.min = V(0, 0, 0);
  sc.bounds.max = V(10, 10, 5);
  SceneObject box;
  box.name = "box";
  box.shape.type = ShapeType::kBox;
  box.shape.center = V(5, 5, 2.5);
  box.shape.size = V(2, 2, 5);
  sc.objects.push_back(box);
  return sc;
}

TEST(GeometryMap, DistancesAreExactToTheShapesAndSaturate) {
  const GeometryMap map(OneBox(), 0.1, 3.0);
  EXPECT_NEAR(map.DistanceToObstacle(V(2, 5, 2)), 2.0, 1e-12);  // 2 m from the face x = 4
  EXPECT_NEAR(map.DistanceToObstacle(V(3, 3, 2)), std::sqrt(2.0), 1e-12);  // from the edge
  EXPECT_DOUBLE_EQ(map.DistanceToObstacle(V(5, 5, 2)), 0.0);  // inside
  EXPECT_DOUBLE_EQ(map.DistanceToObstacle(V(0.5, 0.5, 2)), 3.0);  // saturated
  EXPECT_EQ(map.CellAt(V(5, 5, 2)), MapCell::kObstacle);
  EXPECT_EQ(map.CellAt(V(2, 5, 2)), MapCell::kFree);
  EXPECT_EQ(map.CellAt(V(-1, 5, 2)), MapCell::kOutside);
}

TEST(VoxelGridMap, FoldsCubeStatesAndUsesTheGridDistances) {
  mapping::VoxelGridOptions go;
  go.resolution_m = 0.1;
  go.max_distance_m = 2.0;
  mapping::VoxelGrid grid(go);
  grid.SetState(V(1.05, 1.05, 1.05), mapping::CellState::kObstacle);
  grid.SetState(V(1.55, 1.05, 1.05), mapping::CellState::kOccupied);  // below the threshold
  grid.SetState(V(0.55, 1.05, 1.05), mapping::CellState::kUnknown);
  Aabb b;
  b.max = V(3, 3, 3);
  const VoxelGridMap map(&grid, b, 0.5);
  EXPECT_EQ(map.CellAt(V(1.05, 1.05, 1.05)), MapCell::kObstacle);
  EXPECT_EQ(map.CellAt(V(1.55, 1.05, 1.05)), MapCell::kFree);  // only obstacle cubes block
  EXPECT_EQ(map.CellAt(V(0.55, 1.05, 1.05)), MapCell::kUnknown);
  EXPECT_EQ(map.CellAt(V(4, 1, 1)), MapCell::kOutside);
  // Cube centre to cube centre: 5 cubes along x.
  EXPECT_NEAR(map.DistanceToObstacle(V(1.55, 1.05, 1.05)), 0.5, 1e-9);
  EXPECT_NEAR(map.DistanceToUnknown(V(0.85, 1.05, 1.05)), 0.3, 1e-9);
  EXPECT_DOUBLE_EQ(map.DistanceToUnknown(V(2.55, 1.05, 1.05)), map.MaxDistance());  // beyond the look-around
}

// kCubeSurfaces measures from the query point to the obstacle cube's box:
// half a cube less than the centres face-on, and segment checks follow it.
TEST(VoxelGridMap, SurfaceDistancesMeasureToTheObstacleCubesBoxes) {
  mapping::VoxelGridOptions go;
  go.resolution_m = 0.1;
  go.max_distance_m = 2.0;
  mapping::VoxelGrid grid(go);
  grid.SetState(V(1.05, 1.05, 1.05), mapping::CellState::kObstacle);
  Aabb b;
  b.max = V(3, 3, 3);
  const VoxelGridMap centres(&grid, b, 0.5, ObstacleDistance::kCubeCentres);
  const VoxelGridMap surfaces(&grid, b, 0.5, ObstacleDistance::kCubeSurfaces);
  EXPECT_NEAR(centres.DistanceToObstacle(V(1.55, 1.05, 1.05)), 0.5, 1e-9);
  EXPECT_NEAR(surfaces.DistanceToObstacle(V(1.55, 1.05, 1.05)), 0.45, 1e-9);
  EXPECT_NEAR(surfaces.DistanceToObstacle(V(1.52, 1.05, 1.05)), 0.42, 1e-9);  // from the point, not its cube
  // A segment passing 0.42 m from the box: clear of 0.40, not of 0.44 (the
  // centres would call it clear of 0.44 as well).
  EXPECT_TRUE(surfaces.SegmentClear(V(1.52, 0.2, 1.05), V(1.52, 2.0, 1.05), 0.40));
  EXPECT_FALSE(surfaces.SegmentClear(V(1.52, 0.2, 1.05), V(1.52, 2.0, 1.05), 0.44));
  EXPECT_TRUE(centres.SegmentClear(V(1.52, 0.2, 1.05), V(1.52, 2.0, 1.05), 0.44));
}

TEST(BuildScenarioMap, ChoosesTheGridForSmallScenesAndGeometryForLargeOnes) {
  Scenario sc = OneBox();
  ScenarioMapOptions wide;
  wide.max_distance_m = 3.0;
  auto small = BuildScenarioMap(sc, wide);
  ASSERT_TRUE(small.ok()) << small.status().message();
  EXPECT_EQ(small->kind, ScenarioMapKind::kVoxelGrid);  // 5e4 cubes
  EXPECT_NE(small->grid, nullptr);
  // The box face x = 4 rasterised into cubes: centre-to-centre distance within a cube
  // of the exact 2 m.
  EXPECT_NEAR(small->map->DistanceToObstacle(V(2.05, 5.05, 2.05)), 2.0, 0.1 + 1e-9);
  sc.bounds.max = V(1000, 1000, 50);  // 5e9 cubes at 0.1 m: over kAuto's 2e9
  ScenarioMapOptions o;
  auto large = BuildScenarioMap(sc, o);
  ASSERT_TRUE(large.ok());
  EXPECT_EQ(large->kind, ScenarioMapKind::kGeometry);
  EXPECT_EQ(large->grid, nullptr);
}

}  // namespace
}  // namespace asv::planning
