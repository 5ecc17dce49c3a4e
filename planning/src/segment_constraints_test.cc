#include "asv/planning/segment_constraints.h"

#include <gtest/gtest.h>

#include "asv/planning/cost.h"
#include "test_worlds.h"

namespace asv::planning {
namespace {

using testing::Box;
using testing::BoxWorld;
using V = Eigen::Vector3d;

ConstraintOptions Opts() {
  ConstraintOptions o;
  o.speed_min_mps = 0.1;
  o.speed_max_mps = 0.3;
  o.speed_per_metre = 0.5;
  o.error_per_speed_s = 0.4;
  o.min_margin_m = 0.01;
  return o;
}

TEST(SegmentConstraints, SpeedIsProportionalToDistanceAndClampedToTheRange) {
  // mo = 0.4: ms = 0.5 * 0.4 = 0.2, et = 0.4 * 0.2 = 0.08, md = 0.32.
  SegmentConstraint c = ConstraintFromDistance(0.4, Opts());
  EXPECT_NEAR(c.max_speed_mps, 0.2, 1e-12);
  EXPECT_NEAR(c.tracking_error_m, 0.08, 1e-12);
  EXPECT_NEAR(c.min_distance_m, 0.32, 1e-12);
  EXPECT_FALSE(c.lowered);
  // mo = 2: 1.0 clamps to 0.3; et = 0.12; md = 1.88.
  c = ConstraintFromDistance(2.0, Opts());
  EXPECT_NEAR(c.max_speed_mps, 0.3, 1e-12);
  EXPECT_NEAR(c.min_distance_m, 1.88, 1e-12);
  // mo = 0.1: 0.05 clamps up to 0.1; et = 0.04; md = 0.06.
  c = ConstraintFromDistance(0.1, Opts());
  EXPECT_NEAR(c.max_speed_mps, 0.1, 1e-12);
  EXPECT_NEAR(c.min_distance_m, 0.06, 1e-12);
}

TEST(SegmentConstraints, SpeedIsLoweredUntilTheMinimumDistanceIsPositive) {
  // mo = 0.03: the range floor 0.1 gives et = 0.04 > mo; lowered to
  // (0.03 - 0.01) / 0.4 = 0.05 m/s, et = 0.02, md = 0.01 > 0.
  const SegmentConstraint c = ConstraintFromDistance(0.03, Opts());
  EXPECT_TRUE(c.lowered);
  EXPECT_NEAR(c.max_speed_mps, 0.05, 1e-12);
  EXPECT_NEAR(c.tracking_error_m, 0.02, 1e-12);
  EXPECT_NEAR(c.min_distance_m, 0.01, 1e-12);
  EXPECT_GT(c.min_distance_m, 0.0);
}

TEST(SegmentConstraints, PerSegmentFromTheMapWithOperatorOverride) {
  BoxWorld world(Box(0, 0, 0, 20, 20, 6));
  world.AddBox(V(0, 0, 0), V(20, 1, 6));  // a wall along y = 1
  ValidityOptions vo;
  ClearanceValidityChecker checker(&world, world.Bounds(), vo);
  // Segment 0 runs 1.8 m from the wall; segment 1 moves away from it to 5 m.
  const Path path = MakePath({V(2, 2.8, 3), V(10, 2.8, 3), V(10, 6, 3)}, 0, 0);
  const auto cs = ComputeSegmentConstraints(path, checker, Opts());
  ASSERT_EQ(cs.size(), 2u);
  // mo = 1.8 - 0.269 = 1.531 -> ms clamps to 0.3.
  EXPECT_NEAR(cs[0].min_obstacle_m, 1.8 - 0.269, 1e-9);
  EXPECT_NEAR(cs[0].max_speed_mps, 0.3, 1e-12);
  EXPECT_NEAR(cs[1].min_obstacle_m, 1.8 - 0.269, 1e-9);  // its start is as close
  SegmentConstraint op;
  op.max_speed_mps = 0.15;
  op.min_distance_m = 0.5;
  op.tracking_error_m = 0.05;
  const auto over = ComputeSegmentConstraints(path, checker, Opts(), {{1, op}});
  EXPECT_FALSE(over[0].overridden);
  EXPECT_TRUE(over[1].overridden);
  EXPECT_DOUBLE_EQ(over[1].max_speed_mps, 0.15);
  EXPECT_DOUBLE_EQ(over[1].min_distance_m, 0.5);
}

}  // namespace
}  // namespace asv::planning
