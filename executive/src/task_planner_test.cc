#include "asv/executive/task_planner.h"

#include <gtest/gtest.h>

#include "asv/executive/user_module.h"

namespace asv::executive {
namespace {

constexpr SimTimeNs kS = kNsPerSecond;

Goal InspectGoal() {
  Goal g;
  g.kind = GoalKind::kInspect;
  g.args.pose.p = Eigen::Vector3d(3.8, 3.5, 0.5);
  g.args.pose.yaw_rad = M_PI / 2;
  g.origin = "mission";
  return g;
}

Beliefs Airborne() {
  Beliefs b;
  b.landed = false;
  b.pose.p = Eigen::Vector3d(0.4, 0.4, 0.5);
  return b;
}

class TaskPlannerTest : public ::testing::Test {
 protected:
  EventLog log;
  TaskPlanner tp{&MethodLibrary::Default(), &log};
};

TEST_F(TaskPlannerTest, InspectFromHoverExpandsToMoveToThenObserve) {
  tp.PostGoal(0, InspectGoal(), false);
  Decision d = tp.Cycle(0, Airborne());
  ASSERT_TRUE(d.start.has_value());
  EXPECT_EQ(d.start->kind, MacroKind::kMoveTo);
  EXPECT_EQ(d.start->goal, GoalKind::kGoTo);
  EXPECT_DOUBLE_EQ(d.start->args.pose.p.x(), 3.8);
  EXPECT_EQ(tp.PreviewPlan(Airborne()), (std::vector<std::string>{"move_to", "observe"}));
  // Nothing new while the macro-action runs.
  EXPECT_FALSE(tp.Cycle(kS, Airborne()).start.has_value());
  tp.ReportResult(2 * kS, d.start->id, true, "");
  Decision d2 = tp.Cycle(2 * kS, Airborne());
  ASSERT_TRUE(d2.start.has_value());
  EXPECT_EQ(d2.start->kind, MacroKind::kObserve);
  tp.ReportResult(3 * kS, d2.start->id, true, "");
  tp.Cycle(3 * kS, Airborne());
  EXPECT_TRUE(tp.Idle());
  ASSERT_EQ(tp.outcomes().size(), 1u);
  EXPECT_EQ(tp.outcomes()[0].kind, GoalOutcomeKind::kAchieved);
}

TEST_F(TaskPlannerTest, InspectFromGroundTakesOffFirst) {
  Beliefs b = Airborne();
  b.landed = true;
  tp.PostGoal(0, InspectGoal(), false);
  EXPECT_EQ(tp.PreviewPlan(b).size(), 0u);  // not committed before a cycle
  Decision d = tp.Cycle(0, b);
  ASSERT_TRUE(d.start.has_value());
  EXPECT_EQ(d.start->kind, MacroKind::kTakeOff);
  EXPECT_EQ(tp.PreviewPlan(b), (std::vector<std::string>{"take_off", "move_to", "observe"}));
}

TEST_F(TaskPlannerTest, FailedMoveSelectsTheAlternativeMethodFromTheCurrentState) {
  tp.PostGoal(0, InspectGoal(), false);
  Decision d = tp.Cycle(0, Airborne());
  ASSERT_EQ(d.start->method, "fly_to");
  tp.ReportResult(kS, d.start->id, false, "no path");
  Decision d2 = tp.Cycle(kS, Airborne());
  ASSERT_TRUE(d2.start.has_value());
  EXPECT_EQ(d2.start->method, "fly_to_cautiously");
  EXPECT_EQ(d2.start->kind, MacroKind::kHover);
  tp.ReportResult(2 * kS, d2.start->id, true, "");
  Decision d3 = tp.Cycle(2 * kS, Airborne());
  ASSERT_TRUE(d3.start.has_value());
  EXPECT_EQ(d3.start->kind, MacroKind::kMoveTo);
  EXPECT_EQ(d3.start->mode, StepMode::kCautious);
  EXPECT_EQ(log.Count("method_failed"), 1);
}

TEST_F(TaskPlannerTest, GoalFailsWhenEveryMethodFailed) {
  tp.PostGoal(0, InspectGoal(), false);
  for (int i = 0; i < 10 && !tp.Idle(); ++i) {
    Decision d = tp.Cycle(i * kS, Airborne());
    if (d.start) tp.ReportResult(i * kS, d.start->id, d.start->kind == MacroKind::kHover, "blocked");
  }
  tp.Cycle(20 * kS, Airborne());
  EXPECT_TRUE(tp.Idle());
  ASSERT_EQ(tp.outcomes().size(), 1u);
  EXPECT_EQ(tp.outcomes()[0].kind, GoalOutcomeKind::kFailed);
  EXPECT_EQ(log.Count("method_failed"), 3);  // fly_to, fly_to_cautiously, inspect_point
}

TEST_F(TaskPlannerTest, UserGoalPreemptsTheCurrentIntention) {
  tp.PostGoal(0, InspectGoal(), false);
  Decision d = tp.Cycle(0, Airborne());
  ASSERT_TRUE(d.start.has_value());
  Goal land;
  land.kind = GoalKind::kLand;
  tp.PostGoal(kS, land, true);
  Decision d2 = tp.Cycle(kS, Airborne());
  EXPECT_TRUE(d2.cancel_current);
  ASSERT_TRUE(d2.start.has_value());
  EXPECT_EQ(d2.start->kind, MacroKind::kLand);
  // The result of the cancelled action arrives late and is ignored.
  tp.ReportResult(kS, d.start->id, false, "cancelled");
  EXPECT_FALSE(tp.Cycle(kS, Airborne()).start.has_value());
  ASSERT_EQ(tp.outcomes().size(), 1u);
  EXPECT_EQ(tp.outcomes()[0].kind, GoalOutcomeKind::kPreempted);
}

TEST_F(TaskPlannerTest, SuspendHoldsAndResumeReplansTheInterruptedGoal) {
  tp.PostGoal(0, InspectGoal(), false);
  Decision d = tp.Cycle(0, Airborne());
  tp.Suspend(5 * kS);
  Decision ds = tp.Cycle(5 * kS, Airborne());
  EXPECT_TRUE(ds.cancel_current);
  EXPECT_FALSE(ds.start.has_value());
  EXPECT_FALSE(tp.Cycle(6 * kS, Airborne()).start.has_value());
  tp.Resume(8 * kS);
  Beliefs moved = Airborne();
  moved.pose.p = Eigen::Vector3d(1.0, 0.8, 0.5);
  Decision dr = tp.Cycle(8 * kS, moved);
  ASSERT_TRUE(dr.start.has_value());
  EXPECT_EQ(dr.start->kind, MacroKind::kMoveTo);
  EXPECT_NE(dr.start->id, d.start->id);
  EXPECT_EQ(log.Count("task_replan"), 1);
  EXPECT_EQ(log.Count("method_failed"), 0);  // an interruption is not a failure
}

TEST_F(TaskPlannerTest, TeleoperationThenAutonomyRestoredRecoversTheTask) {
  EventLog ulog;
  UserModule us({}, &ulog);
  tp.PostGoal(0, InspectGoal(), false);
  tp.Cycle(0, Airborne());
  UserEffects fx;
  std::string why;
  // Velocity commands before teleop on are rejected and change nothing.
  EXPECT_FALSE(us.Apply(kS, *ParseCommand("teleop vel 0.1 0 0 0"), &tp, &fx, &why));
  EXPECT_FALSE(fx.teleop_velocity.has_value());
  ASSERT_TRUE(us.Apply(12 * kS, *ParseCommand("teleop on"), &tp, &fx, &why));
  EXPECT_TRUE(tp.Cycle(12 * kS, Airborne()).cancel_current);
  ASSERT_TRUE(us.Apply(13 * kS, *ParseCommand("teleop vel 0.1 0 0 10"), &tp, &fx, &why));
  EXPECT_NEAR((*fx.teleop_velocity)[3], 10 * M_PI / 180, 1e-12);
  EXPECT_FALSE(tp.Cycle(14 * kS, Airborne()).start.has_value());
  // A goal while the user holds manual control is refused.
  EXPECT_FALSE(us.Apply(14 * kS, *ParseCommand("land"), &tp, &fx, &why));
  ASSERT_TRUE(us.Apply(16 * kS, *ParseCommand("teleop off"), &tp, &fx, &why));
  Decision d = tp.Cycle(16 * kS, Airborne());
  ASSERT_TRUE(d.start.has_value());
  EXPECT_EQ(d.start->kind, MacroKind::kMoveTo);
  EXPECT_EQ(d.start->goal, GoalKind::kGoTo);
}

TEST_F(TaskPlannerTest, AbortDropsEverything) {
  tp.PostGoal(0, InspectGoal(), false);
  tp.Cycle(0, Airborne());
  tp.PostGoal(0, InspectGoal(), false);  // queued behind
  tp.Abort(kS);
  Decision d = tp.Cycle(kS, Airborne());
  EXPECT_TRUE(d.cancel_current);
  EXPECT_FALSE(d.start.has_value());
  EXPECT_TRUE(tp.Idle());
  EXPECT_EQ(tp.outcomes().back().kind, GoalOutcomeKind::kAborted);
}

TEST_F(TaskPlannerTest, ReturnHomeFliesToTheFirstPoseSeen) {
  tp.Cycle(0, Airborne());  // first cycle records home
  Goal g;
  g.kind = GoalKind::kReturnHome;
  tp.PostGoal(kS, g, true);
  Beliefs away = Airborne();
  away.pose.p = Eigen::Vector3d(3, 3, 1);
  Decision d = tp.Cycle(kS, away);
  ASSERT_TRUE(d.start.has_value());
  EXPECT_EQ(d.start->kind, MacroKind::kMoveTo);
  EXPECT_DOUBLE_EQ(d.start->args.pose.p.x(), 0.4);
}

TEST_F(TaskPlannerTest, PhysicalInspectFromHoverPlansApproachDockSlideUndock) {
  Goal g;
  g.kind = GoalKind::kPhysicalInspect;
  tp.PostGoal(0, g, false);
  Beliefs b = Airborne();
  Decision d = tp.Cycle(0, b);
  ASSERT_TRUE(d.start.has_value());
  EXPECT_EQ(tp.PreviewPlan(b), (std::vector<std::string>{"approach", "dock", "slide", "undock"}));
}

}  // namespace
}  // namespace asv::executive
