#include "asv/mapping/lone_cubes.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "unknown_grid_test_util.h"

namespace asv::mapping {
namespace {

using testing::UnknownGrid;

// The 3 x 3 x 3 block of cubes centred on c observed free, c itself an obstacle.
void LoneObstacleAt(VoxelGrid* g, const Eigen::Vector3d& c) {
  std::vector<Eigen::Vector3d> block;
  for (int k = -1; k <= 1; ++k)
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i) block.push_back(c + 0.1 * Eigen::Vector3d(i, j, k));
  g->SetStates(block, CellState::kFree);
  g->SetState(c, CellState::kObstacle);
}

TEST(LoneCubes, AnObstacleCubeInObservedFreeSpaceIsDiscardedNearThePoint) {
  VoxelGrid g = UnknownGrid();
  const Eigen::Vector3d c(2.05, 1.05, 1.05);
  LoneObstacleAt(&g, c);
  ASSERT_EQ(g.DistanceToObstacle(c), 0.0);
  EXPECT_EQ(DiscardLoneObstacles(&g, c + Eigen::Vector3d(0.3, 0.0, 0.0), 0.46), 1u);
  EXPECT_EQ(g.StateAt(c), CellState::kUnknown);  // the initial state: to be observed again
  EXPECT_EQ(g.InliersAt(c), 0);
  EXPECT_GE(g.DistanceToObstacle(c), g.options().max_distance_m);
  // The free cubes around it keep their state.
  EXPECT_EQ(g.StateAt(c + Eigen::Vector3d(0.1, 0.1, 0.1)), CellState::kFree);
}

TEST(LoneCubes, FarFromThePointNothingChanges) {
  VoxelGrid g = UnknownGrid();
  const Eigen::Vector3d c(2.05, 1.05, 1.05);
  LoneObstacleAt(&g, c);
  // Centre 0.50 m away, radius 0.46 m.
  EXPECT_EQ(DiscardLoneObstacles(&g, c + Eigen::Vector3d(0.5, 0.0, 0.0), 0.46), 0u);
  EXPECT_EQ(g.StateAt(c), CellState::kObstacle);
}

TEST(LoneCubes, UnobservedNeighboursDoNotKeepIt) {
  // The shadow a mismatch casts once it stops the rays stays unobserved.
  VoxelGrid g = UnknownGrid();
  const Eigen::Vector3d c(2.05, 1.05, 1.05);
  LoneObstacleAt(&g, c);
  g.SetStates({c + Eigen::Vector3d(0.1, 0, 0), c + Eigen::Vector3d(0.1, 0.1, -0.1)}, CellState::kUnknown);
  EXPECT_EQ(DiscardLoneObstacles(&g, c, 0.46), 1u);
  EXPECT_EQ(g.StateAt(c), CellState::kUnknown);
}

TEST(LoneCubes, APairIsDiscardedWholeAndThreeInARowAreKept) {
  // Face, edge and corner neighbours, occupied or an obstacle: a pair goes.
  const std::vector<Eigen::Vector3d> offsets = {{0.1, 0, 0}, {0, -0.1, 0.1}, {-0.1, -0.1, -0.1}};
  for (const Eigen::Vector3d& off : offsets) {
    for (CellState s : {CellState::kOccupied, CellState::kObstacle}) {
      VoxelGrid g = UnknownGrid();
      const Eigen::Vector3d c(2.05, 1.05, 1.05);
      LoneObstacleAt(&g, c);
      g.SetState(c + off, s);
      EXPECT_EQ(DiscardLoneObstacles(&g, c, 0.46), 2u) << CellStateName(s) << " at " << off.transpose();
      EXPECT_EQ(g.StateAt(c), CellState::kUnknown);
      EXPECT_EQ(g.StateAt(c + off), CellState::kUnknown);
    }
  }
  // A third cube of surface evidence on either side: a surface's run, kept.
  for (const Eigen::Vector3d& third : {Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(-0.1, 0.1, 0)}) {
    VoxelGrid g = UnknownGrid();
    const Eigen::Vector3d c(2.05, 1.05, 1.05);
    LoneObstacleAt(&g, c);
    g.SetState(c + Eigen::Vector3d(0.1, 0, 0), CellState::kObstacle);
    g.SetState(c + third, CellState::kOccupied);
    EXPECT_EQ(DiscardLoneObstacles(&g, c, 0.46), 0u) << third.transpose();
    EXPECT_EQ(g.StateAt(c), CellState::kObstacle);
  }
}

TEST(LoneCubes, OccupiedCubesBelowTheThresholdAreKept) {
  VoxelGrid g = UnknownGrid();
  const Eigen::Vector3d c(2.05, 1.05, 1.05);
  LoneObstacleAt(&g, c);
  g.SetState(c, CellState::kOccupied);
  EXPECT_EQ(DiscardLoneObstacles(&g, c, 0.46), 0u);
  EXPECT_EQ(g.StateAt(c), CellState::kOccupied);
}

// Stereo evidence as the closed loop inserts it: a textured wall 3 m ahead seen
// from camera positions 10 cm apart, a mismatch repeated from the first three in
// the middle of the room, and a real box's face. The mismatch stands alone in
// the space the wall's rays have cleared; the box's face does not (the rays stop
// at it, the cubes behind it stay unobserved).
TEST(LoneCubes, AStereoMismatchIsDiscardedAndARealFaceIsKept) {
  VoxelGrid g = UnknownGrid();
  const Eigen::Vector3d phantom(1.55, 0.05, 1.05);
  for (int cam = 0; cam < 6; ++cam) {
    const Eigen::Vector3d o(0.0, -0.25 + 0.1 * cam, 1.0);
    std::vector<Eigen::Vector3d> pts;
    for (double y = -1.0; y <= 1.0; y += 0.02)
      for (double z = 0.6; z <= 1.5; z += 0.02) pts.emplace_back(3.0, y, z);
    // The box: its face at x = 1.5, y in [0.6, 0.9], z in [0.9, 1.2].
    for (double y = 0.605; y < 0.9; y += 0.02)
      for (double z = 0.905; z < 1.2; z += 0.02) pts.emplace_back(1.5, y, z);
    if (cam < 3) pts.push_back(phantom);  // three positions in a row: an obstacle, which rays no longer clear
    g.InsertPoints(pts, o, cam, 0.0);
  }
  ASSERT_EQ(g.StateAt(phantom), CellState::kObstacle);
  const Eigen::Vector3d face(1.55, 0.75, 1.05);
  ASSERT_EQ(g.StateAt(face), CellState::kObstacle);
  EXPECT_EQ(DiscardLoneObstacles(&g, Eigen::Vector3d(1.5, 0.4, 1.05), 0.6), 1u);
  EXPECT_NE(g.StateAt(phantom), CellState::kObstacle);
  EXPECT_EQ(g.StateAt(face), CellState::kObstacle);
}

TEST(LoneCubes, BadArgumentsChangeNothing) {
  VoxelGrid g = UnknownGrid();
  const Eigen::Vector3d c(2.05, 1.05, 1.05);
  LoneObstacleAt(&g, c);
  EXPECT_EQ(DiscardLoneObstacles(nullptr, c, 0.46), 0u);
  EXPECT_EQ(DiscardLoneObstacles(&g, Eigen::Vector3d(std::nan(""), 1, 1), 0.46), 0u);
  EXPECT_EQ(DiscardLoneObstacles(&g, c, -1.0), 0u);
  EXPECT_EQ(DiscardLoneObstacles(&g, c, std::numeric_limits<double>::infinity()), 0u);
  EXPECT_EQ(g.StateAt(c), CellState::kObstacle);
}

}  // namespace
}  // namespace asv::mapping
