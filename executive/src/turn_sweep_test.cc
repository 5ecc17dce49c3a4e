#include "turn_sweep.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace asv::executive {
namespace {

// A grid that keeps unknown space, observed free in [0, 2]^3 but for the cube
// holding `unknown`.
mapping::VoxelGrid FreeRoomWithUnknownCube(const Eigen::Vector3d& unknown) {
  mapping::VoxelGridOptions o;
  o.initial_state = mapping::CellState::kUnknown;
  o.max_distance_m = 1.0;
  mapping::VoxelGrid g(o);
  std::vector<Eigen::Vector3d> pts;
  for (double x = 0.05; x < 2.0; x += 0.1)
    for (double y = 0.05; y < 2.0; y += 0.1)
      for (double z = 0.05; z < 2.0; z += 0.1) pts.emplace_back(x, y, z);
  g.SetStates(pts, mapping::CellState::kFree);
  g.SetState(unknown, mapping::CellState::kUnknown);
  return g;
}

const Eigen::Vector3d kCentre(1.0, 1.0, 1.0);

// A point at `radius` from the centre in direction `angle` (rad), at the centre's height.
Eigen::Vector3d At(double radius, double angle) {
  return kCentre + Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0.0);
}

// The 0.5 x 0.5 m box's corners reach 0.354 m. A cube 0.32 m away at 60
// degrees (outside the box facing 0, whose edge there is 0.29 m away) is
// swept by the corner at 45 degrees turning left by 30 degrees, not turning
// right by 30 (the corners then pass 15 and 105 degrees, the sides stay nearer).
TEST(TurnSweep, FindsTheUnknownCubeACornerSweepsOnlyInThatDirection) {
  const Eigen::Vector3d u = At(0.32, M_PI / 3);
  const auto g = FreeRoomWithUnknownCube(u);
  const auto hit = TurnSweepUnknown(g, kCentre, 0.0, M_PI / 6);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(g.StateAt(*hit), mapping::CellState::kUnknown);
  EXPECT_LT((*hit - u).cwiseAbs().maxCoeff(), 0.1 + 1e-9);  // in the unknown cube
  EXPECT_FALSE(TurnSweepUnknown(g, kCentre, 0.0, -M_PI / 6).has_value());
}

// The shorter way round: from 170 to -170 degrees is a 20-degree turn left
// through 180. A cube its corner passes (at 225 degrees) is found; one at 90
// degrees, which only the long way round (340 degrees right) would sweep, is not.
TEST(TurnSweep, TurnsTheShorterWayRound) {
  const double from = 170.0 * M_PI / 180, to = -170.0 * M_PI / 180;
  EXPECT_TRUE(TurnSweepUnknown(FreeRoomWithUnknownCube(At(0.32, 225.0 * M_PI / 180)), kCentre, from, to));
  EXPECT_FALSE(TurnSweepUnknown(FreeRoomWithUnknownCube(At(0.32, M_PI / 2)), kCentre, from, to));
}

// Unknown space inside the box before the turn (the body fills it), beyond
// the corners' reach or above the body's height is not in the way; nor is a
// turn too small to reach the cube.
TEST(TurnSweep, IgnoresCubesTheBodyFillsOrCannotReach) {
  for (const Eigen::Vector3d& u : {At(0.15, 0.3), At(0.45, M_PI / 3), Eigen::Vector3d(At(0.32, M_PI / 3) +
                                                                                        Eigen::Vector3d(0, 0, 0.2))}) {
    const auto g = FreeRoomWithUnknownCube(u);
    EXPECT_FALSE(TurnSweepUnknown(g, kCentre, 0.0, M_PI).has_value()) << u.transpose();
  }
  // The cube [1.3, 1.4] x [1.1, 1.2], 0.05 m beyond the box's side: a turn of
  // 30 degrees right sweeps it, one of 2 degrees does not; no turn, no sweep.
  const auto g = FreeRoomWithUnknownCube({1.35, 1.15, 1.0});
  EXPECT_TRUE(TurnSweepUnknown(g, kCentre, 0.0, -30.0 * M_PI / 180).has_value());
  EXPECT_FALSE(TurnSweepUnknown(g, kCentre, 0.0, -2.0 * M_PI / 180).has_value());
  EXPECT_FALSE(TurnSweepUnknown(g, kCentre, 0.0, 0.0).has_value());
}

// The margin: the cube [1.4, 1.5] x [1.0, 1.1], 0.15 m beyond the box's side
// facing 0 and 0.4 m from the centre, is beyond the corners' reach (0.354 m):
// a 45-degree turn right does not enter it, but it brings the corner within
// 0.06 m of it, so with a margin of 0.04 m or more (the clearance the turn
// must keep) the cube is in the way. A cube 0.05 m beside the side, already
// within a 0.1 m margin before a 5-degree turn that does not reach it, is not
// made nearer; a non-finite margin counts as none.
TEST(TurnSweep, KeepsTheMarginFromUnknownSpaceTheTurnApproaches) {
  const auto g = FreeRoomWithUnknownCube({1.45, 1.05, 1.05});
  const double right45 = -M_PI / 4;
  EXPECT_FALSE(TurnSweepUnknown(g, kCentre, 0.0, right45, 0.0).has_value());
  EXPECT_FALSE(TurnSweepUnknown(g, kCentre, 0.0, right45, 0.03).has_value());
  for (const double m : {0.04, 0.06, 0.1, 0.5}) {
    const auto hit = TurnSweepUnknown(g, kCentre, 0.0, right45, m);
    ASSERT_TRUE(hit.has_value()) << m;
    EXPECT_EQ(g.StateAt(*hit), mapping::CellState::kUnknown);
  }
  EXPECT_FALSE(TurnSweepUnknown(g, kCentre, 0.0, right45, std::nan("")).has_value());
  const auto near = FreeRoomWithUnknownCube({1.35, 1.05, 1.05});
  EXPECT_FALSE(TurnSweepUnknown(near, kCentre, 0.0, -5.0 * M_PI / 180, 0.1).has_value());
  EXPECT_TRUE(TurnSweepUnknown(near, kCentre, 0.0, right45, 0.0).has_value());  // the corner enters it
}

// A straight move without turning: the box at (1, 1, 1) facing +x spans x in
// [0.75, 1.25]. A cube [1.3, 1.4) ahead is entered by a move of 0.1 m forward
// (the front face reaches 1.35), not by one of 0.02 m (within the tolerance)
// nor by a move sideways or back; a cube the box already fills is not in the
// way of a move out of it; a turned box (90 degrees) spans x in [0.75, 1.25] too.
TEST(TranslationSweep, FindsTheUnknownCubeTheMovingBoxEnters) {
  const auto ahead = FreeRoomWithUnknownCube({1.35, 1.05, 1.05});
  const auto hit = TranslationSweepUnknown(ahead, kCentre, kCentre + Eigen::Vector3d(0.1, 0, 0), 0.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(ahead.StateAt(*hit), mapping::CellState::kUnknown);
  EXPECT_FALSE(TranslationSweepUnknown(ahead, kCentre, kCentre + Eigen::Vector3d(0.02, 0, 0), 0.0));
  EXPECT_FALSE(TranslationSweepUnknown(ahead, kCentre, kCentre + Eigen::Vector3d(0, -0.3, 0), 0.0));
  EXPECT_FALSE(TranslationSweepUnknown(ahead, kCentre, kCentre + Eigen::Vector3d(-0.3, 0, 0), 0.0));
  EXPECT_TRUE(TranslationSweepUnknown(ahead, kCentre, kCentre + Eigen::Vector3d(0.1, 0, 0), M_PI / 2));
  const auto inside = FreeRoomWithUnknownCube({1.15, 1.05, 1.05});
  EXPECT_FALSE(TranslationSweepUnknown(inside, kCentre, kCentre + Eigen::Vector3d(-0.3, 0, 0), 0.0));
  // Above the body's height: not in the way of a level move.
  const auto above = FreeRoomWithUnknownCube({1.35, 1.05, 1.25});
  EXPECT_FALSE(TranslationSweepUnknown(above, kCentre, kCentre + Eigen::Vector3d(0.2, 0, 0), 0.0));
}

}  // namespace
}  // namespace asv::executive
