#include "macro_expansion.h"

#include <cmath>

#include <gtest/gtest.h>

#include "asv/core/vehicle_body.h"

namespace asv::executive {
namespace {

const Aabb kBounds{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, 5, 3)};

MacroAction Action(MacroKind kind, GoalKind goal = GoalKind::kGoTo) {
  MacroAction a;
  a.id = 1;
  a.kind = kind;
  a.goal = goal;
  return a;
}

std::vector<std::string> Names(const std::vector<MicroSpec>& ms) {
  std::vector<std::string> n;
  for (const auto& m : ms) n.push_back(m.name);
  return n;
}

TEST(MacroExpansion, TakeOffClimbsByItsHeightButStaysUnderTheBoundsTop) {
  ExpansionOptions o;
  o.take_off_height_m = 1.0;
  auto ms = ExpandMacro(Action(MacroKind::kTakeOff), Waypoint{{1, 1, 0.1}, 0.3}, kBounds, o);
  ASSERT_EQ(Names(ms), (std::vector<std::string>{"climb", "hover"}));
  EXPECT_EQ(ms[0].kind, MicroKind::kTrajectory);
  EXPECT_EQ(ms[0].mode, ControlMode::kTakeOff);
  EXPECT_NEAR(ms[0].points[0].z(), 1.1, 1e-12);
  EXPECT_DOUBLE_EQ(ms[0].yaws[0], 0.3);
  // From 2.5 m the climb stops 0.2 m under the 3 m top.
  ms = ExpandMacro(Action(MacroKind::kTakeOff), Waypoint{{1, 1, 2.5}, 0.0}, kBounds, o);
  EXPECT_NEAR(ms[0].points[0].z(), 2.8, 1e-12);
}

TEST(MacroExpansion, MoveToPlansThenSettles) {
  MacroAction a = Action(MacroKind::kMoveTo);
  a.args.pose = Waypoint{{3, 2, 1}, 1.0};
  a.mode = StepMode::kCautious;
  const auto ms = ExpandMacro(a, Waypoint{{1, 1, 1}, 0.0}, kBounds, {});
  ASSERT_EQ(Names(ms), (std::vector<std::string>{"plan_path", "settle"}));
  EXPECT_EQ(ms[0].kind, MicroKind::kPlanTo);
  EXPECT_TRUE(ms[0].cautious);
  EXPECT_TRUE(ms[0].has_goal);
  EXPECT_EQ(ms[0].goal.p, a.args.pose.p);
  EXPECT_EQ(ms[1].kind, MicroKind::kHold);
}

TEST(MacroExpansion, PhysicalApproachPutsTheHullFrontAtTheStandoff) {
  MacroAction a = Action(MacroKind::kApproach, GoalKind::kPhysicalInspect);
  a.args.line_start = Eigen::Vector3d(4, 1, 1);
  a.args.line_end = Eigen::Vector3d(4, 3, 1);
  a.args.standoff_m = 0.5;
  const auto ms = ExpandMacro(a, Waypoint{{1, 2, 1}, 0.0}, kBounds, {});
  ASSERT_EQ(Names(ms), (std::vector<std::string>{"plan_path", "approach"}));
  // The line runs along y at x = 4, the vehicle is on its -x side: normal -x,
  // the centre half the body depth behind the standoff, the pre-point 0.5 m out.
  const double half_depth = 0.5 * VehicleBodySize().x();
  EXPECT_NEAR(ms[0].goal.p.x(), 4 - 0.5 - half_depth - 0.5, 1e-12);
  EXPECT_NEAR(ms[0].goal.yaw_rad, 0.0, 1e-12);  // facing +x, the surface
  EXPECT_EQ(ms[1].kind, MicroKind::kPrimitive);
}

TEST(MacroExpansion, ScanFliesTheRasterFacingTheSurface) {
  MacroAction a = Action(MacroKind::kScan, GoalKind::kVisualInspect);
  a.args.surface_center = Eigen::Vector3d(2, 4, 1.5);
  a.args.surface_normal = Eigen::Vector3d(0, -1, 0);
  a.args.surface_width_m = 1.0;
  a.args.surface_height_m = 1.0;
  a.args.standoff_m = 0.5;
  a.args.scan_step_m = 0.5;
  const auto ms = ExpandMacro(a, Waypoint{{2, 3, 1.5}, 0.0}, kBounds, {});
  ASSERT_EQ(Names(ms), (std::vector<std::string>{"scan", "hover_at_standoff"}));
  ASSERT_EQ(ms[0].points.size(), 9u);  // 3 rows of 3
  for (size_t i = 0; i < ms[0].points.size(); ++i) {
    EXPECT_NEAR(ms[0].points[i].y(), 3.5, 1e-12);
    EXPECT_NEAR(ms[0].yaws[i], M_PI / 2, 1e-12);  // facing +y
  }
  // Top row first, the second row reversed (boustrophedon).
  EXPECT_NEAR(ms[0].points[0].z(), 2.0, 1e-12);
  EXPECT_NEAR(ms[0].points[3].x(), ms[0].points[2].x(), 1e-12);
}

TEST(MacroExpansion, ContactWorkRunsAsPrimitives) {
  MacroAction a = Action(MacroKind::kDock, GoalKind::kPhysicalInspect);
  a.args.line_start = Eigen::Vector3d(4, 1, 1);
  a.args.line_end = Eigen::Vector3d(4, 3, 1);
  for (MacroKind k : {MacroKind::kDock, MacroKind::kSlide, MacroKind::kUndock}) {
    a.kind = k;
    const auto ms = ExpandMacro(a, Waypoint{{3, 2, 1}, 0.0}, kBounds, {});
    ASSERT_FALSE(ms.empty());
    EXPECT_EQ(ms[0].kind, MicroKind::kPrimitive) << ms[0].name;
  }
}

TEST(MacroExpansion, LineNormalPointsToTheSideOfTheVehicle) {
  GoalArgs g;
  g.line_start = Eigen::Vector3d(0, 0, 1);
  g.line_end = Eigen::Vector3d(0, 2, 1);
  EXPECT_NEAR(LineNormal(g, {-1, 1, 1}).x(), -1.0, 1e-12);
  EXPECT_NEAR(LineNormal(g, {1, 1, 1}).x(), 1.0, 1e-12);
}

TEST(MacroExpansion, OptionsValidate) {
  ExpansionOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.speed_max_mps = 0.05;
  EXPECT_FALSE(o.Validate().ok());
}

TEST(MicroAction, FollowPathTurnsOnTheSpotThenFliesFacingForward) {
  Path p = {Waypoint{{0, 0, 1}, 0.0}, Waypoint{{0, 1, 1}, 0.0}, Waypoint{{1, 1, 1}, 0.5}};
  const MicroSpec m = FollowPathMicro(p, p.back(), false, 0.3);
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_NEAR(m.yaws[0], M_PI / 2, 1e-12);  // turn at the start to face +y
  EXPECT_NEAR(m.yaws[1], M_PI / 2, 1e-12);
  EXPECT_NEAR(m.yaws[2], 0.0, 1e-12);  // turn at the corner to face +x
  EXPECT_NEAR(m.yaws[4], 0.5, 1e-12);  // the goal's yaw at the end
  EXPECT_TRUE(m.monitored);
}

}  // namespace
}  // namespace asv::executive
