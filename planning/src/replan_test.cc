#include "asv/planning/replan.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "test_worlds.h"

namespace asv::planning {
namespace {

using testing::Box;
using testing::BoxWorld;
using V = Eigen::Vector3d;

// ---- Brake / Escape / Replan: each branch and each boundary (T_b = 1, T_e = 4).
ReactionOptions Thresholds() {
  ReactionOptions o;
  o.brake_time_s = 1.0;
  o.escape_time_s = 4.0;
  return o;
}

TEST(DecideReaction, BrakesWhenTheTimeToCollisionIsAtMostTb) {
  EXPECT_EQ(DecideReaction(0.1, 0.5, Thresholds()).reaction, Reaction::kBrake);  // 0.2 s
  const ReactionDecision at = DecideReaction(0.5, 0.5, Thresholds());            // exactly T_b
  EXPECT_DOUBLE_EQ(at.ttc_s, 1.0);
  EXPECT_EQ(at.reaction, Reaction::kBrake);
  EXPECT_EQ(DecideReaction(0.0, 0.3, Thresholds()).reaction, Reaction::kBrake);
}

TEST(DecideReaction, EscapesBetweenTbAndTe) {
  EXPECT_EQ(DecideReaction(0.5 + 1e-9, 0.5, Thresholds()).reaction, Reaction::kEscape);  // just above T_b
  EXPECT_EQ(DecideReaction(1.0, 0.5, Thresholds()).reaction, Reaction::kEscape);         // 2 s
  EXPECT_EQ(DecideReaction(2.0, 0.5, Thresholds()).reaction, Reaction::kEscape);         // exactly T_e
}

TEST(DecideReaction, ReplansAboveTe) {
  EXPECT_EQ(DecideReaction(2.0 + 1e-9, 0.5, Thresholds()).reaction, Reaction::kReplan);  // just above T_e
  EXPECT_EQ(DecideReaction(10.0, 0.5, Thresholds()).reaction, Reaction::kReplan);
  // Hovering (v_mean = 0): no collision ahead in time.
  const ReactionDecision d = DecideReaction(1.0, 0.0, Thresholds());
  EXPECT_TRUE(std::isinf(d.ttc_s));
  EXPECT_EQ(d.reaction, Reaction::kReplan);
  ReactionOptions bad;
  bad.brake_time_s = 2.0;
  bad.escape_time_s = 2.0;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(RepTimeEstimator, UsesTheWorstRecentTimeWithASafetyFactor) {
  RepTimeEstimator::Options o;
  o.window = 3;
  o.safety_factor = 2.0;
  o.min_s = 0.001;
  o.max_s = 1.0;
  o.initial_s = 0.05;
  RepTimeEstimator e(o);
  EXPECT_DOUBLE_EQ(e.Estimate(), 0.05);
  e.Record(0.010);
  e.Record(0.030);
  e.Record(0.020);
  EXPECT_DOUBLE_EQ(e.Estimate(), 0.060);
  e.Record(0.005);  // 0.010 leaves the window; 0.030 is still the worst
  e.Record(0.004);  // now 0.030 leaves: worst of {0.020, 0.005, 0.004}
  EXPECT_DOUBLE_EQ(e.Estimate(), 0.040);
  e.Record(5.0);
  EXPECT_DOUBLE_EQ(e.Estimate(), 1.0);  // clamped
}

// ---- selectDeviationWP on constructed paths (hand-computed positions).
Path Line(std::initializer_list<V> pts) { return MakePath(std::vector<V>(pts), 0.0, 0.0); }

TEST(SelectDeviationWaypoint, PicksTheFirstWaypointAfterQrpThatKeepsMaxRange) {
  const Path old = Line({V(0, 0, 1), V(2, 0, 1), V(4, 0, 1), V(6, 0, 1), V(10, 0, 1)});
  DeviationOptions o;
  o.max_range_m = 1.0;
  // q_c at x = 0.5, 1 s at 1 m/s: q_rp at x = 1.5; the obstacle at x = 8 (limit x = 7).
  auto d = SelectDeviationWaypoint(V(0.5, 0.1, 1), V(8, 0, 1), old, 1.0, 1.0, o);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->kind, DeviationKind::kWaypoint);
  EXPECT_EQ(d->old_index, 1u);
  EXPECT_TRUE(d->waypoint.p.isApprox(V(2, 0, 1)));
  EXPECT_TRUE(d->q_rp.isApprox(V(1.5, 0, 1)));
  // q_rp at x = 4.5: the next waypoint x = 6 precedes the limit x = 7 and lies
  // 2 m >= maxRange from q_obs, so it is taken.
  d = SelectDeviationWaypoint(V(0.5, 0, 1), V(8, 0, 1), old, 4.0, 1.0, o);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->old_index, 3u);
}

TEST(SelectDeviationWaypoint, TakesTheMidpointOfQrpAndQobsPrimeOnTheObstacleSegment) {
  const Path old = Line({V(0, 0, 1), V(2, 0, 1), V(10, 0, 1)});
  DeviationOptions o;
  o.max_range_m = 1.5;
  // q_rp at x = 3 (1 s at 1 m/s from x = 2); q_obs at x = 8; q'_obs at x = 6.5;
  // no waypoint in (3, 6.5]: the midpoint x = 4.75.
  auto d = SelectDeviationWaypoint(V(2, 0, 1), V(8, 0, 1), old, 1.0, 1.0, o);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->kind, DeviationKind::kMidpoint);
  EXPECT_TRUE(d->waypoint.p.isApprox(V(4.75, 0, 1)));
  EXPECT_EQ(d->old_index, 1u);
  EXPECT_NEAR(d->waypoint.yaw_rad, 0.0, 1e-12);
}

TEST(SelectDeviationWaypoint, WaypointTooCloseToTheObstacleInStraightLineIsSkipped) {
  // The waypoint (7, 0.5) lies before the limit along the path but only 1.1 m from
  // q_obs in straight line: with maxRange 1.2 the midpoint is used instead.
  const Path old = Line({V(0, 0, 1), V(7, 0.5, 1), V(7, 4, 1)});
  DeviationOptions o;
  o.max_range_m = 1.2;
  auto d = SelectDeviationWaypoint(V(0, 0, 1), V(7, 1.6, 1), old, 1.0, 1.0, o);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->kind, DeviationKind::kMidpoint);
}

TEST(SelectDeviationWaypoint, FailsWhenQrpIsAlreadyWithinMaxRangeOfTheObstacle) {
  const Path old = Line({V(0, 0, 1), V(10, 0, 1)});
  DeviationOptions o;
  o.max_range_m = 1.0;
  auto d = SelectDeviationWaypoint(V(0, 0, 1), V(8, 0, 1), old, 7.5, 1.0, o);
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kFailed);
}

TEST(SetThreshold, GrowsWithUrgency) {
  CostOptions co;
  co.weights = CostWeights::LengthOnly();
  CostModel cost(nullptr, co);
  ThresholdOptions o;
  o.base_slack = 0.1;
  o.urgency_slack = 0.5;
  // Lower bound 10 m; t_rp / t_ttc = 0.5 -> 10 * (1 + 0.1 + 0.25).
  EXPECT_NEAR(SetThreshold(cost, V(0, 0, 0), V(10, 0, 0), 1.0, 2.0, o), 13.5, 1e-12);
  EXPECT_NEAR(SetThreshold(cost, V(0, 0, 0), V(10, 0, 0), 0.1, 100.0, o), 11.005, 1e-12);
}

// ---- Replan (Algorithm 2) and Escape in a world with an obstacle on the path.
struct BlockedCorridor {
  BlockedCorridor() : world(Box(0, 0, 0, 30, 10, 5)) {
    world.AddBox(V(14, 3, 0), V(16, 7, 5));  // appeared on the old path y = 5
    checker = std::make_unique<ClearanceValidityChecker>(&world, world.Bounds(), ValidityOptions{});
    CostOptions co;
    co.required_clearance_m = checker->required_clearance();
    cost = std::make_unique<CostModel>(&world, co);
    solver = MakeRrtConnectSolver(checker.get());
  }
  BoxWorld world;
  std::unique_ptr<ClearanceValidityChecker> checker;
  std::unique_ptr<CostModel> cost;
  std::unique_ptr<RrtSolver> solver;
};

TEST(Replan, NewPathStartsAtTheDeviationPointAndJoinsTheOldPath) {
  BlockedCorridor w;
  const Path old = Line({V(1, 5, 2), V(6, 5, 2), V(20, 5, 2), V(28, 5, 2)});
  RepTimeEstimator est;
  est.Record(0.02);  // measured earlier: t_rp = 1.5 * 0.02 = 0.03 s
  ReplanOptions o;
  o.deviation.max_range_m = 2.0;
  const V q_c(2, 5, 2), q_obs(13.5, 5, 2);
  const double v = 0.5;
  auto r = Replan(*w.solver, *w.checker, *w.cost, est, q_c, Waypoint{V(28, 5, 2), 0.0}, old, q_obs,
                  (q_obs - q_c).norm() / v, v, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_NEAR(r->t_rp_s, 0.03, 1e-12);
  // q_rp = 2 + 0.5 * 0.03 m along; the first waypoint after it keeping 2 m: (6, 5, 2).
  EXPECT_EQ(r->deviation.kind, DeviationKind::kWaypoint);
  EXPECT_TRUE(r->deviation.waypoint.p.isApprox(V(6, 5, 2)));
  EXPECT_TRUE(r->new_path.front().p.isApprox(V(6, 5, 2)));
  EXPECT_TRUE(r->new_path.back().p.isApprox(V(28, 5, 2)));
  EXPECT_TRUE(r->joined.front().p.isApprox(q_c));
  EXPECT_EQ(r->summary.status, SolveStatus::kExact);
  for (std::size_t i = 0; i + 1 < r->joined.size(); ++i) {
    EXPECT_TRUE(w.checker->MotionValid(r->joined[i].p, r->joined[i + 1].p)) << i;
  }
  EXPECT_EQ(est.samples(), 2u);  // the replan's own time was recorded
}

TEST(Escape, ReachesACloseSafeTargetAwayFromTheObstacle) {
  BlockedCorridor w;
  const V q_c(12.5, 5, 2), q_obs(13.5, 5, 2);
  EscapeOptions o;
  auto e = Escape(*w.solver, *w.checker, *w.cost, q_c, 0.0, q_obs, o);
  ASSERT_TRUE(e.ok()) << e.status().message();
  EXPECT_GE((e->target.p - q_obs).norm(), o.min_obstacle_distance_m);
  EXPECT_LE((e->target.p - q_c).norm(), o.max_radius_m + 1e-9);
  EXPECT_GE(w.checker->Clearance(e->target.p), o.target_margin_m);
  ASSERT_GE(e->path.size(), 2u);
  EXPECT_TRUE(e->path.front().p.isApprox(q_c));
  for (std::size_t i = 0; i + 1 < e->path.size(); ++i) {
    EXPECT_TRUE(w.checker->MotionValid(e->path[i].p, e->path[i + 1].p));
  }
}

// The preference puts accepted targets first whatever their score. The plain
// choice (seed 7) retreats behind and to the left (x < 12.5, y = 7.0); with
// only targets more than 1 m to the right (y < 4) preferred, the escape goes
// there. With a preference nothing satisfies, the
// choice is the plain one.
TEST(Escape, PreferredTargetsComeFirst) {
  BlockedCorridor w;
  const V q_c(12.5, 5, 2), q_obs(13.5, 5, 2);
  EscapeOptions plain;
  auto e0 = Escape(*w.solver, *w.checker, *w.cost, q_c, 0.0, q_obs, plain);
  ASSERT_TRUE(e0.ok()) << e0.status().message();
  EXPECT_LT(e0->target.p.x(), q_c.x());
  EXPECT_GE(e0->target.p.y(), 4.0);
  EscapeOptions right = plain;
  right.preferred = [](const V& p) { return p.y() < 4.0; };
  auto e1 = Escape(*w.solver, *w.checker, *w.cost, q_c, 0.0, q_obs, right);
  ASSERT_TRUE(e1.ok()) << e1.status().message();
  EXPECT_LT(e1->target.p.y(), 4.0);
  EXPECT_GE(w.checker->Clearance(e1->target.p), plain.target_margin_m);
  EXPECT_GE((e1->target.p - q_obs).norm(), plain.min_obstacle_distance_m);
  EscapeOptions none = plain;
  none.preferred = [](const V&) { return false; };
  auto e2 = Escape(*w.solver, *w.checker, *w.cost, q_c, 0.0, q_obs, none);
  ASSERT_TRUE(e2.ok());
  EXPECT_TRUE(e2->target.p.isApprox(e0->target.p));
}

// A vehicle in a closed room whose one doorway opens on a passage behind a
// baffle: no straight escape is valid (the room and the passage are too
// narrow for a target's margin, the ceiling too low to rise 1 m), so the
// escape is planned. One seeded solve ends when it
// finds a path: the budget does not change the path, as a machine's speed or
// load would when the refinement restarts until its timeout.
TEST(Escape, APlannedEscapeDoesNotDependOnTheTimeBudget) {
  BoxWorld world(Box(0, 0, 0, 10, 10, 3));
  world.AddBox(V(4.0, 4.0, 0), V(4.2, 6.0, 3));  // west wall
  world.AddBox(V(5.8, 4.0, 0), V(6.0, 6.0, 3));  // east wall
  world.AddBox(V(4.0, 4.0, 0), V(6.0, 4.2, 3));  // south wall
  world.AddBox(V(5.1, 5.8, 0), V(6.0, 6.0, 3));  // north wall, doorway x 4.2-5.1
  world.AddBox(V(3.4, 6.9, 0), V(5.8, 7.1, 3));  // the baffle beyond it
  ClearanceValidityChecker checker(&world, world.Bounds(), ValidityOptions{});
  CostOptions co;
  co.required_clearance_m = checker.required_clearance();
  CostModel cost(&world, co);
  auto solver = MakeRrtConnectSolver(&checker);
  const V q_c(5.0, 5.0, 1.5), q_obs(5.5, 5.0, 1.5);
  EscapeOptions fast;
  fast.plan_timeout_s = 0.5;
  EscapeOptions slow = fast;
  slow.plan_timeout_s = 3.0;
  auto a = Escape(*solver, checker, cost, q_c, 0.0, q_obs, fast);
  auto b = Escape(*solver, checker, cost, q_c, 0.0, q_obs, slow);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_FALSE(a->straight);
  ASSERT_EQ(a->path.size(), b->path.size());
  for (std::size_t i = 0; i < a->path.size(); ++i) EXPECT_TRUE(a->path[i].p.isApprox(b->path[i].p)) << i;
  for (std::size_t i = 0; i + 1 < a->path.size(); ++i) EXPECT_TRUE(checker.MotionValid(a->path[i].p, a->path[i + 1].p));
}

// Admissibility is a hard filter: with only targets right of y = 4 admissible
// every escape goes there; with a path predicate that refuses every path, or
// no admissible target, the escape fails (the caller brakes) instead of
// falling back on the plain choice.
TEST(Escape, AdmissibleTargetsAndPathsOnly) {
  BlockedCorridor w;
  const V q_c(12.5, 5, 2), q_obs(13.5, 5, 2);
  EscapeOptions right;
  right.admissible = [](const V& p) { return p.y() < 4.0; };
  auto e1 = Escape(*w.solver, *w.checker, *w.cost, q_c, 0.0, q_obs, right);
  ASSERT_TRUE(e1.ok()) << e1.status().message();
  EXPECT_LT(e1->target.p.y(), 4.0);
  EscapeOptions nowhere;
  nowhere.admissible = [](const V&) { return false; };
  EXPECT_FALSE(Escape(*w.solver, *w.checker, *w.cost, q_c, 0.0, q_obs, nowhere).ok());
  EscapeOptions no_path;
  no_path.path_admissible = [](const Path&) { return false; };
  EXPECT_FALSE(Escape(*w.solver, *w.checker, *w.cost, q_c, 0.0, q_obs, no_path).ok());
}

TEST(ReplanOptions, EveryOptionsStructValidates) {
  EXPECT_TRUE(ReplanOptions{}.Validate().ok());
  EXPECT_TRUE(EscapeOptions{}.Validate().ok());
  EXPECT_TRUE(RepTimeEstimator::Options{}.Validate().ok());
  EscapeOptions e;
  e.max_radius_m = 0.5;  // below the minimum radius
  EXPECT_FALSE(e.Validate().ok());
  ReplanOptions r;
  r.deviation.max_range_m = 0.0;
  EXPECT_FALSE(r.Validate().ok());
  RepTimeEstimator::Options t;
  t.initial_s = 10.0;  // above max_s
  EXPECT_FALSE(t.Validate().ok());
}

}  // namespace
}  // namespace asv::planning
