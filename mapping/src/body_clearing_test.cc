#include "asv/mapping/body_clearing.h"

#include <cmath>

#include <gtest/gtest.h>

#include "unknown_grid_test_util.h"

namespace asv::mapping {
namespace {

using testing::UnknownGrid;

Transform Pose(const Eigen::Vector3d& p, double yaw) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

TEST(BodyClearing, TheBoxFreesTheUnknownCubesWhollyInsideIt) {
  VoxelGrid g = UnknownGrid();
  // A 0.5 x 0.5 x 0.2 m body at (1.0, 1.0, 0.55): x, y in [0.75, 1.25], z in
  // [0.45, 0.65]; with a 1 cm inset the cubes [0.8, 1.2) (4 per axis) and
  // z [0.5, 0.6) lie wholly inside, z [0.4, 0.5) and [0.6, 0.7) reach out of it.
  const std::size_t n = ClearUnknownInBox(&g, Pose({1.0, 1.0, 0.55}, 0.0), {0.5, 0.5, 0.2}, 0.01);
  EXPECT_EQ(n, 4u * 4u);
  EXPECT_EQ(g.StateAt({0.75, 1.05, 0.55}), CellState::kUnknown);  // reaches 5 cm out of the body
  EXPECT_EQ(g.StateAt({0.85, 1.05, 0.45}), CellState::kUnknown);  // reaches below it
  EXPECT_EQ(g.StateAt({0.85, 1.15, 0.55}), CellState::kFree);
  EXPECT_EQ(g.StateAt({1.15, 0.85, 0.55}), CellState::kFree);
  // Just outside: the next cube beside, above and below.
  EXPECT_EQ(g.StateAt({1.25, 1.05, 0.45}), CellState::kUnknown);
  EXPECT_EQ(g.StateAt({1.05, 1.05, 0.65}), CellState::kUnknown);
  // Again: nothing left to change.
  EXPECT_EQ(ClearUnknownInBox(&g, Pose({1.0, 1.0, 0.55}, 0.0), {0.5, 0.5, 0.2}, 0.01), 0u);
}

TEST(BodyClearing, ATurnedBoxFreesItsOwnShape) {
  VoxelGrid g = UnknownGrid();
  ClearUnknownInBox(&g, Pose({1.0, 1.0, 0.55}, M_PI / 4), {0.5, 0.5, 0.2}, 0.0);
  // Turned by 45 degrees the box reaches 0.354 m along the world axes: the
  // cube [1.1, 1.2) x [1.0, 1.1) lies inside it; the cube [0.8, 0.9)^2,
  // inside the unturned box, pokes out of its side.
  EXPECT_EQ(g.StateAt({1.15, 1.05, 0.55}), CellState::kFree);
  EXPECT_EQ(g.StateAt({0.85, 0.85, 0.55}), CellState::kUnknown);
  EXPECT_EQ(g.StateAt({1.05, 1.05, 0.55}), CellState::kFree);
  EXPECT_EQ(g.StateAt({1.05, 1.05, 0.45}), CellState::kUnknown);
}

TEST(BodyClearing, ObservedCubesKeepTheirState) {
  VoxelGrid g = UnknownGrid();
  g.SetState({1.05, 1.05, 0.55}, CellState::kObstacle);
  g.SetState({0.95, 1.05, 0.55}, CellState::kOccupied);
  g.SetState({1.15, 1.05, 0.55}, CellState::kTarget);
  ClearUnknownInBox(&g, Pose({1.0, 1.0, 0.5}, 0.0), {0.5, 0.5, 0.2}, 0.0);
  EXPECT_EQ(g.StateAt({1.05, 1.05, 0.55}), CellState::kObstacle);
  EXPECT_EQ(g.StateAt({0.95, 1.05, 0.55}), CellState::kOccupied);
  EXPECT_EQ(g.StateAt({1.15, 1.05, 0.55}), CellState::kTarget);
  EXPECT_EQ(g.DistanceToObstacle({1.05, 1.05, 0.55}), 0.0);
}

TEST(BodyClearing, TheCylinderFreesTheTurningVolume) {
  VoxelGrid g = UnknownGrid();
  const Eigen::Vector3d c(0.4, 0.4, 0.5);
  const std::size_t n = ClearUnknownInCylinder(&g, c, 0.43, 0.15);
  EXPECT_GT(n, 0u);
  // Centres within 0.43 m horizontally and 0.15 m vertically.
  g.ForEachCube([&](const CubeInfo& cube) {
    if (cube.state != CellState::kFree) return;
    const Eigen::Vector3d d = cube.center - c;
    EXPECT_LE(d.head<2>().norm(), 0.43 + 1e-9);
    EXPECT_LE(std::abs(d.z()), 0.15 + 1e-9);
  });
  // Where the body's corner goes in a turn (0.354 m out, at the body's bottom layer): free.
  EXPECT_EQ(g.StateAt(c + Eigen::Vector3d(-0.25, -0.25, -0.099)), CellState::kFree);
  EXPECT_EQ(g.StateAt(c + Eigen::Vector3d(0.0, 0.0, 0.2)), CellState::kUnknown);
  EXPECT_EQ(g.StateAt(c + Eigen::Vector3d(0.5, 0.0, 0.0)), CellState::kUnknown);
}

TEST(BodyClearing, BadArgumentsChangeNothing) {
  VoxelGrid g = UnknownGrid();
  Transform nan_pose = Pose({1, 1, 1}, 0.0);
  nan_pose.translation().x() = std::nan("");
  EXPECT_EQ(ClearUnknownInBox(&g, nan_pose, {0.5, 0.5, 0.2}, 0.0), 0u);
  EXPECT_EQ(ClearUnknownInBox(&g, Pose({1, 1, 1}, 0.0), {0.5, 0.5, 0.2}, 0.2), 0u);  // inset leaves nothing
  EXPECT_EQ(ClearUnknownInBox(&g, Pose({1, 1, 1}, 0.0), {-0.5, 0.5, 0.2}, 0.0), 0u);
  EXPECT_EQ(ClearUnknownInCylinder(&g, {1, 1, 1}, std::nan(""), 0.1), 0u);
  EXPECT_EQ(ClearUnknownInCylinder(&g, {1, 1, 1}, 0.4, 0.0), 0u);
  EXPECT_EQ(ClearUnknownInBox(nullptr, Pose({1, 1, 1}, 0.0), {0.5, 0.5, 0.2}, 0.0), 0u);
  EXPECT_EQ(g.NumMapCubes(), 0u);
}

}  // namespace
}  // namespace asv::mapping
