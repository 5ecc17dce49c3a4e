#include "asv/planning/cost.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "test_worlds.h"

namespace asv::planning {
namespace {

using testing::Box;
using testing::BoxWorld;
using V = Eigen::Vector3d;

CostOptions Opts(double required = 0.5) {
  CostOptions o;
  o.weights = {1.0, 0.2, 0.1, 1.0, 2.0};
  o.obstacle_influence_m = 1.0;
  o.unknown_influence_m = 0.5;
  o.required_clearance_m = required;
  return o;
}

// Values are exact up to round-off: the worlds are analytic and every integrand
// below is piecewise linear with kinks on the 0.1 m sample grid, where the
// midpoint rule is exact; 1e-9 leaves room for floating point only.
constexpr double kTol = 1e-9;

TEST(CostModel, LengthAngularAndWaypointTermsOfAnLShapedPath) {
  BoxWorld world(Box(-10, -10, -10, 10, 10, 10));  // no obstacles: c_obs = c_unk = 0
  CostModel cost(&world, Opts());
  const CostTerms t = cost.Evaluate(std::vector<V>{V(0, 0, 0), V(3, 0, 0), V(3, 4, 0)});
  EXPECT_NEAR(t.length, 7.0, kTol);
  EXPECT_NEAR(t.angular, std::numbers::pi / 2, kTol);  // one 90 degree turn, no pitch
  EXPECT_NEAR(t.waypoints, 2.0, kTol);
  EXPECT_NEAR(t.obstacle, 0.0, kTol);
  EXPECT_NEAR(t.unknown, 0.0, kTol);
  EXPECT_NEAR(t.total, 7.0 + 0.2 * std::numbers::pi / 2 + 0.1 * 2, kTol);
}

TEST(CostModel, PitchChangeCountsInTheAngularTerm) {
  BoxWorld world(Box(-10, -10, -10, 10, 10, 10));
  CostModel cost(&world, Opts());
  // Level then climbing at 45 degrees along the same heading: yaw change 0.
  const CostTerms t = cost.Evaluate(std::vector<V>{V(0, 0, 0), V(1, 0, 0), V(2, 0, 1)});
  EXPECT_NEAR(t.length, 1.0 + std::sqrt(2.0), kTol);
  EXPECT_NEAR(t.angular, std::numbers::pi / 4, kTol);
  // A straight path has no angular cost.
  EXPECT_NEAR(cost.Evaluate(std::vector<V>{V(0, 0, 0), V(1, 1, 1), V(2, 2, 2)}).angular, 0.0, kTol);
}

TEST(CostModel, ObstacleTermIntegratesTheProximityRamp) {
  BoxWorld world(Box(-20, -20, -20, 20, 20, 20));
  world.AddBox(V(-20, -20, -20), V(20, 0, 20));  // a solid half-space y <= 0
  CostModel cost(&world, Opts(0.5));
  // 10 m parallel to the wall at 1.0 m: 0.5 m beyond the 0.5 m clearance with a
  // 1 m influence -> 0.5 per metre -> 5.
  const CostTerms t = cost.Evaluate(std::vector<V>{V(0, 1.0, 0), V(10, 1.0, 0)});
  EXPECT_NEAR(t.obstacle, 5.0, kTol);
  // Beyond clearance + influence (1.5 m) nothing.
  EXPECT_NEAR(cost.Evaluate(std::vector<V>{V(0, 1.6, 0), V(10, 1.6, 0)}).obstacle, 0.0, kTol);
  // Moving away from 0.5 m to 1.5 m: the ramp 1 -> 0 over 1 m of path = 0.5.
  EXPECT_NEAR(cost.Evaluate(std::vector<V>{V(0, 0.5, 0), V(0, 1.5, 0)}).obstacle, 0.5, kTol);
}

TEST(CostModel, UnknownTermCountsMetresThroughAndNearUnexploredSpace) {
  BoxWorld world(Box(-20, -20, -20, 20, 20, 20));
  world.SetUnknown(V(4, -1, -1), V(6, 1, 1));
  CostModel cost(&world, Opts());
  // 2 m inside (weight 1 per metre) plus a 0.5 m linear ramp on each side
  // (0.25 each): 2.5.
  const CostTerms t = cost.Evaluate(std::vector<V>{V(0, 0, 0), V(10, 0, 0)});
  EXPECT_NEAR(t.unknown, 2.5, kTol);
  EXPECT_NEAR(t.total, 10.0 + 0.1 + 2.0 * 2.5, kTol);
}

TEST(CostModel, SegmentAndJunctionCostsAddUpToTheTotal) {
  BoxWorld world(Box(-20, -20, -20, 20, 20, 20));
  world.AddBox(V(2, 2, -1), V(3, 3, 1));
  CostModel cost(&world, Opts());
  const std::vector<V> p = {V(0, 0, 0), V(4, 1, 0), V(5, 5, 1), V(1, 6, 0)};
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) sum += cost.SegmentCost(p[i], p[i + 1]);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) sum += cost.JunctionCost(p[i - 1], p[i], p[i + 1]);
  EXPECT_NEAR(sum, cost.Evaluate(p).total, 1e-9);
}

TEST(MakePath, YawPointsToTheNextWaypointAndTheGoalKeepsItsOwn) {
  const Path path = MakePath({V(0, 0, 0), V(1, 1, 0), V(1, 1, 2), V(1, 3, 2)}, 0.0, 0.7);
  ASSERT_EQ(path.size(), 4u);
  EXPECT_NEAR(path[0].yaw_rad, std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(path[1].yaw_rad, std::numbers::pi / 4, 1e-12);  // straight up: keeps the previous yaw
  EXPECT_NEAR(path[2].yaw_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(path[3].yaw_rad, 0.7, 1e-12);
}

}  // namespace
}  // namespace asv::planning
