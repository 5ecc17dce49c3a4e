// The plan supervisor's reactions on an ideal vehicle (it is where its last
// reference put it, at the reference's velocity): the pose-health hysteresis,
// the speed bound in a map that keeps unknown space, escapes only into
// observed-free space and the clearance reaction. No simulator: the vehicle
// and the map are set up by the test.
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/core/vehicle_body.h"
#include "asv/executive/plan_supervisor.h"
#include "asv/mapping/voxel_grid.h"
#include "reaction_controller.h"
#include "reactions_test_fixture.h"

namespace asv::executive {
namespace {

using reaction_tests::Fill;
using reaction_tests::FillHemmedInBesideAWall;
using reaction_tests::Flight;
using reaction_tests::GridOptions;
using reaction_tests::kHemmedInGoal;
using reaction_tests::kHemmedInStart;
using reaction_tests::kTick;

// ---- Hysteresis -----------------------------------------------------------

// A pose that drops out for one frame in two (a single degraded frame
// between good ones) never lasts the 0.15 s dwell: no reaction at all.
TEST(PoseHysteresis, SingleFrameDropOutsDoNotBrake) {
  Flight f(false, {1, 2, 1}, {5, 2, 1});
  f.Start();
  int frame = 0;
  f.Run(SecondsToNs(60), [&](SimTimeNs t) { f.ps->SetPoseDegraded(t, t > SecondsToNs(2) && (frame++ % 2) == 0); });
  EXPECT_EQ(f.Count("pose_degraded"), 0);
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
}

// Drop-outs of 3 frames with one good frame between them for 3 s: one brake
// (the first run of 3 lasts the dwell), one recovery 1 s after the last drop-out,
// where the per-change policy reacted at every drop-out.
TEST(PoseHysteresis, FlickeringPoseGetsOneReaction) {
  for (const bool hysteresis : {true, false}) {
    PlanSupervisorOptions o;
    if (!hysteresis) o.pose_degrade_dwell_s = o.pose_recover_dwell_s = 0.0;
    Flight f(false, {1, 2, 1}, {5, 2, 1}, o);
    f.Start();
    int frame = 0;
    const SimTimeNs t_on = SecondsToNs(3), t_off = SecondsToNs(6);
    SimTimeNs t_recovered = -1;
    f.Run(SecondsToNs(60), [&](SimTimeNs t) {
      const bool flicker = t >= t_on && t < t_off;
      f.ps->SetPoseDegraded(t, flicker && (frame++ % 4) != 3);
      if (t_recovered < 0 && f.Count("pose_recovered") > 0) t_recovered = t;
    });
    ASSERT_TRUE(f.result.has_value());
    EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
    if (hysteresis) {
      EXPECT_EQ(f.Count("pose_degraded"), 1);
      EXPECT_EQ(f.Count("pose_recovered"), 1);
      // The recovery waited for 1 s of good frames after the flicker.
      EXPECT_GE(NsToSeconds(t_recovered - t_off), 1.0 - 1e-6);
    } else {
      EXPECT_GE(f.Count("pose_degraded"), 10);
    }
  }
}

// ---- Nothing flies into space it has not seen ---------------------------

// The map keeps unknown space; only x <= 3 m is observed free. The flight to
// x = 6 stops with the hull's sphere short of the unknown (reference at most
// 3 - radius + half a cube), waits there while the map stays as it is, and
// flies on once the rest is observed free.
TEST(UnknownSpace, SpeedBoundStopsTheVehicleBeforeUnobservedSpace) {
  Flight f(true, {1, 2, 1}, {6, 2, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {3.0, 3.95, 2.95}, mapping::CellState::kFree);
  f.Start();
  double max_x = 0.0;
  // At 0.3 m/s the edge is reached after about 13 s; 2 s later (held, or
  // looking at the unknown space: no let-go before a look) it must still be there.
  f.Run(SecondsToNs(15), [&](SimTimeNs) { max_x = std::max(max_x, f.p().x()); });
  const double radius = PlanSupervisorOptions{}.vehicle_radius_m;
  EXPECT_LE(max_x, 3.0 + 0.05 - radius + 0.05);
  EXPECT_GT(max_x, 2.0);  // it flew up to the edge
  EXPECT_FALSE(f.result.has_value());
  EXPECT_LT(f.vehicle.State().v_W.norm(), 1e-6);  // held still
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  f.Run(SecondsToNs(80));
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_EQ(f.Count("unknown_stall"), 0);
  EXPECT_LT((f.p() - f.action.args.pose.p).norm(), 0.15);
}

// The room is observed free but for a strip of unknown cubes beside the path
// (0.2 to 0.3 m to its left at flight height, x in [3, 3.5]): the path's
// centre line is free, the hull's section is not. The vehicle stops with the
// hull's sphere short of the strip, turns to face it (unknown_ahead, reaction
// look, yaw to the left) and flies on once the look has mapped it. A strip
// the look leaves unknown (a surface the camera cannot map) is not let go:
// seen and still unknown, it is kept out and flown around (unknown_keep_out).
TEST(UnknownSpace, UnknownBesideThePathStopsTheHullAndIsLookedAt) {
  for (const bool mapped_by_look : {true, false}) {
    Flight f(true, {1, 2, 1}, {6, 2, 1});
    Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
    Fill(&f.grid, {3.05, 2.25, 0.95}, {3.45, 2.25, 1.05}, mapping::CellState::kUnknown);
    f.Start();
    double max_x_before_look = 0.0;
    f.Run(SecondsToNs(90), [&](SimTimeNs) {
      if (f.Count("unknown_ahead") == 0) max_x_before_look = std::max(max_x_before_look, f.p().x());
      if (mapped_by_look && f.Count("unknown_ahead") > 0)
        Fill(&f.grid, {3.05, 2.25, 0.95}, {3.45, 2.25, 1.05}, mapping::CellState::kFree);
    });
    const double radius = PlanSupervisorOptions{}.vehicle_radius_m;
    EXPECT_LE(max_x_before_look, 3.0 - radius + 0.1);
    EXPECT_GT(max_x_before_look, 2.0);
    if (mapped_by_look) {
      EXPECT_EQ(f.Count("unknown_ahead"), 1);
    } else {
      EXPECT_GE(f.Count("unknown_ahead"), 1);
    }
    double yaw_deg = 0.0;
    for (const auto& e : f.log.events())
      if (e.type == "unknown_ahead") yaw_deg = std::get<double>(*e.Find("yaw_deg"));
    EXPECT_GT(yaw_deg, 10.0);  // to the left of the path (+y)
    EXPECT_LT(yaw_deg, 90.0);
    ASSERT_TRUE(f.result.has_value());
    EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
    EXPECT_EQ(f.Count("unknown_stall"), 0);
    EXPECT_EQ(f.Count("unknown_keep_out") > 0, !mapped_by_look);
  }
}

// The flight around a block: up from (1, 0.8), then east to (6, 3.2) past
// the block x in [2, 8], y in [0, 2.2] (the room observed free), started and
// planned. Its first path's corner is the knot with the largest turn of
// heading: `turn` (signed, radians) and the heading into it.
struct AroundTheBlock {
  AroundTheBlock() : f(true, {1, 0.8, 1}, {6, 3.2, 1}) {
    Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
    Fill(&f.grid, {2.05, 0.05, 0.05}, {7.95, 2.15, 2.95}, mapping::CellState::kObstacle);
    f.Start();
    f.Run(SecondsToNs(0.2));
    if (f.ps->stats().planned_paths.empty()) return;
    path = f.ps->stats().planned_paths.front();
    for (size_t i = 1; i + 1 < path.size(); ++i) {
      const Eigen::Vector3d a = path[i].p - path[i - 1].p, b = path[i + 1].p - path[i].p;
      const double h1 = std::atan2(a.y(), a.x()), d = WrapAngle(std::atan2(b.y(), b.x()) - h1);
      if (std::abs(d) > std::abs(turn)) {
        turn = d;
        knot = i;
        heading_in = h1;
      }
    }
  }
  Flight f;
  Path path;
  size_t knot = 0;  // 0: no path
  double turn = 0.0, heading_in = 0.0;
};

// A flight around a block (the room observed free): up from (1, 0.8), then
// east to (6, 3.2), turning on the spot at the plan's corner knot. When the
// vehicle stops at that knot, a cube that the body's trailing corner would
// sweep beside it becomes unknown: a surface nobody has seen may stand there.
// The turn is held (knot_turn_held) and the corner stays out of the cube
// until the bound lets go (unknown_stall). Mapped free again once the hold
// began, the turn goes on without a let-go and the flight arrives.
TEST(UnknownSpace, ATurnAtAKnotIsHeldWhileItsSweepMeetsUnknownSpace) {
  for (const bool mapped : {false, true}) {
    AroundTheBlock flight;
    Flight& f = flight.f;
    ASSERT_GE(flight.knot, 1u);
    const double turn = flight.turn, heading_in = flight.heading_in;
    ASSERT_GT(std::abs(turn), DegToRad(30.0)) << "the plan turns the corner at one knot";
    const Eigen::Vector3d k = flight.path[flight.knot].p;
    // The trailing corner (at -135 degrees from the heading, turning left;
    // mirrored turning right) sweeps from there on by the turn: halfway along
    // its arc, 0.345 m out, lies a point outside the box before and after the
    // turn that the corner passes through.
    const double sgn = turn > 0 ? 1.0 : -1.0;
    const double side = heading_in + sgn * (DegToRad(-135.0) + 0.5 * std::abs(turn));
    const Eigen::Vector3d q = k + 0.345 * Eigen::Vector3d(std::cos(side), std::sin(side), 0.0);
    bool made_unknown = false, mapped_again = false, entered_before_let_go = false;
    f.Run(SecondsToNs(120), [&](SimTimeNs) {
      const VehicleState s = f.vehicle.State();
      if (!made_unknown && (s.T_W_B.translation() - k).norm() < 0.03 && s.v_W.norm() < 0.02) {
        f.grid.SetState(q, mapping::CellState::kUnknown);
        made_unknown = true;
      }
      if (mapped && made_unknown && !mapped_again && f.Count("knot_turn_held") > 0) {
        f.grid.SetState(q, mapping::CellState::kFree);
        mapped_again = true;
      }
      // Is q inside the level body box at the true pose?
      const Eigen::Vector3d b = s.T_W_B.linear().transpose() * (q - s.T_W_B.translation());
      const Eigen::Vector3d half = 0.5 * VehicleBodySize();
      const bool inside = std::abs(b.x()) < half.x() && std::abs(b.y()) < half.y();
      if (made_unknown && !mapped_again && inside && f.Count("unknown_stall") == 0) entered_before_let_go = true;
    });
    ASSERT_TRUE(made_unknown) << "the vehicle stopped at the corner knot";
    EXPECT_GE(f.Count("knot_turn_held"), 1) << mapped;
    EXPECT_FALSE(entered_before_let_go) << mapped;
    ASSERT_TRUE(f.result.has_value());
    EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
    if (mapped) {
      EXPECT_EQ(f.Count("unknown_stall"), 0);
    }
  }
}

// Runs the flight for `until` and returns the largest x of the vehicle from
// its first planned path on (after any back-off).
double MaxXFromFirstPlan(Flight& f, SimTimeNs until) {
  double max_x = 0.0;
  f.Run(until, [&](SimTimeNs) {
    if (f.Count("path_planned") > 0) max_x = std::max(max_x, f.p().x());
  });
  return max_x;
}

// A start the planner refuses, between two walls 0.80 m apart (cube
// centres): 0.30 m from one, 0.50 m from the other, where the planner needs
// 0.367 m. A step along the distance field's gradient by the missing
// clearance would land 0.33 m from the other wall, still refused; the back-off
// goes to the nearest accepted start (the 6.6 cm band in the middle) and the
// flight along the corridor succeeds.
TEST(BackOff, RefusedStartBacksOffToTheNearestAcceptedOne) {
  const Eigen::Vector3d start(1.05, 1.0, 1.0), goal(0.95, 3.0, 1.0);
  Flight f(false, start, goal);
  Fill(&f.grid, {1.35, 0.55, 0.05}, {1.35, 1.45, 2.95}, mapping::CellState::kObstacle);
  Fill(&f.grid, {0.55, 0.55, 0.05}, {0.55, 1.45, 2.95}, mapping::CellState::kObstacle);
  f.Start();
  const double max_x_after_back_off = MaxXFromFirstPlan(f, SecondsToNs(60));
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_EQ(f.Count("back_off"), 1);
  // Planned from inside the accepted band, 0.367 m or more from the east wall.
  EXPECT_LE(max_x_after_back_off, 1.35 - PlanSupervisorOptions{}.vehicle_radius_m + 1e-6);
  EXPECT_LT((f.p() - goal).norm(), 0.15);
}

// In a map that keeps unknown space, a refused start 0.30 m from a wall with
// unknown cubes 0.30 m behind it: the only accepted starts nearby lie towards
// the unknown cubes, which may hold a surface the camera has not seen. The
// back-off does not go there (the hull's sphere would come closer to them than
// it is); the vehicle stays where it is.
TEST(BackOff, DoesNotBackTowardsUnknownSpace) {
  const Eigen::Vector3d start(1.0, 1.0, 1.0), goal(1.0, 3.0, 1.0);
  Flight f(true, start, goal);
  Fill(&f.grid, {0.75, 0.05, 0.05}, {1.25, 3.95, 2.95}, mapping::CellState::kFree);
  Fill(&f.grid, {1.35, 0.05, 0.05}, {1.35, 3.95, 2.95}, mapping::CellState::kObstacle);
  f.Start();
  double min_x = start.x();
  f.Run(SecondsToNs(20), [&](SimTimeNs) { min_x = std::min(min_x, f.p().x()); });
  EXPECT_EQ(f.Count("back_off"), 0);
  EXPECT_GT(min_x, start.x() - 0.01);
}

// A refused start 0.30 m from a wall whose hull's sphere is hemmed in by
// unknown space: the cubes the body fills are unknown (a body that has not
// mapped its own space), so every way out starts in an unknown cube and the
// sphere's rule finds no back-off. The box's own sweep does: straight away
// from the wall, without entering an unknown cube outside the body, and the
// flight along the wall succeeds (the unknown cubes are then seen from a step
// back and kept out, which backs off from them once more: see
// UnknownInView.ATurnsSweepNoLookCanShowIsSeenFromAStepBack).
TEST(BackOff, AStartHemmedInByUnknownSpaceBacksOffWithoutEnteringIt) {
  Flight f(true, kHemmedInStart, kHemmedInGoal);
  FillHemmedInBesideAWall(&f.grid);
  f.Start();
  const double max_x_after_back_off = MaxXFromFirstPlan(f, SecondsToNs(60));
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_GE(f.Count("back_off"), 1);
  EXPECT_LE(max_x_after_back_off, 1.3 - PlanSupervisorOptions{}.vehicle_radius_m + 1e-6);
}

// A start a few millimetres inside the planner's clearance of a column (a
// brake that ended just inside the bound), in a map where nothing but the
// column has been observed: every lattice back-off moves the sphere into
// unknown cubes or the box 5 cm into them, so neither rule finds one, and
// without more the plan from there fails. The nudge moves at most 3 cm
// straight out (about the sweeps' tolerance), the plan from there is accepted
// and the macro-action does not fail. A start 5 cm inside is not nudged.
TEST(BackOff, AStartJustInsideTheClearanceAmidUnknownSpaceIsNudgedOut) {
  const double radius = PlanSupervisorOptions{}.vehicle_radius_m;
  const Eigen::Vector3d col_lo(1.35, 1.35, 0.05), col_hi(1.35, 1.35, 2.95);
  mapping::VoxelGrid probe(GridOptions(true));
  Fill(&probe, col_lo, col_hi, mapping::CellState::kObstacle);
  // Starts whose (per-cube) distance falls short of the clearance by 2 to 15
  // mm, and one 5 cm or more short.
  std::optional<Eigen::Vector3d> near, deep;
  for (double x = 0.9; x < 1.2 && !(near && deep); x += 0.005)
    for (double y = 0.9; y < 1.2 && !(near && deep); y += 0.005) {
      const Eigen::Vector3d p(x, y, 1.0);
      const double deficit = radius - probe.DistanceToObstacle(p);
      if (!near && deficit > 0.002 && deficit < 0.015) near = p;
      if (!deep && deficit > 0.05 && deficit < 0.1) deep = p;
    }
  ASSERT_TRUE(near && deep);
  for (const bool small : {true, false}) {
    const Eigen::Vector3d start = small ? *near : *deep;
    Flight f(true, start, start + Eigen::Vector3d(-1.0, -0.5, 0.0));
    Fill(&f.grid, col_lo, col_hi, mapping::CellState::kObstacle);
    f.Start();
    double moved_at_first_plan = -1.0;
    f.Run(SecondsToNs(5), [&](SimTimeNs) {
      if (moved_at_first_plan < 0 && f.Count("path_planned") > 0) moved_at_first_plan = (f.p() - start).norm();
    });
    if (small) {
      EXPECT_EQ(f.Count("back_off"), 1);
      EXPECT_FALSE(f.result.has_value() && f.result->status != MacroStatus::kSucceeded) << f.result->message;
      ASSERT_GE(moved_at_first_plan, 0.0);
      EXPECT_LT(moved_at_first_plan, SupervisorContext::kNudgeMaxMoveM + 0.005);
    } else {
      EXPECT_EQ(f.Count("back_off"), 0);
      EXPECT_LT((f.p() - start).norm(), 0.01);
    }
  }
}

// A goal the map holds 0.05 m inside the planner's clearance of a wall (map
// noise beside an inspection target) is moved to the nearest valid point
// within the goal tolerance, and the flight arrives there; a goal deeper
// inside than the tolerance still fails.
TEST(GoalRelaxation, GoalJustInsideTheClearanceIsMovedWithinTheTolerance) {
  for (const double inside : {0.05, 0.30}) {
    const double radius = PlanSupervisorOptions{}.vehicle_radius_m;
    const Eigen::Vector3d goal(5.0, 2.0, 1.0);
    Flight f(false, {1, 2, 1}, goal);
    // A wall whose cubes lie about `inside` nearer to the goal than the
    // planner's clearance (centre distances: an exact map).
    const double x = goal.x() + radius - inside + 0.05;
    Fill(&f.grid, {x, 0.05, 0.05}, {x, 3.95, 2.95}, mapping::CellState::kObstacle);
    f.Start();
    f.Run(SecondsToNs(60));
    ASSERT_TRUE(f.result.has_value());
    if (inside < PlanSupervisorOptions{}.goal_tolerance_m) {
      EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
      EXPECT_EQ(f.Count("goal_relaxed"), 1 + f.Count("replan"));
      EXPECT_LT((f.p() - goal).norm(), PlanSupervisorOptions{}.goal_tolerance_m + 0.02);
    } else {
      EXPECT_EQ(f.result->status, MacroStatus::kFailed);
      EXPECT_NE(f.result->message.find("invalid_goal"), std::string::npos) << f.result->message;
    }
  }
}

// An obstacle appears on the path in the escape band (T_b < t_ttc <= T_e).
// Observed-free space is only the 0.6 m wide corridor the vehicle flies in:
// no escape target keeps the clearance from unknown cubes, so the vehicle
// brakes and hovers instead of escaping. With the whole room observed free
// the same obstacle is escaped from.
TEST(UnknownSpace, NoEscapeIntoUnobservedSpace) {
  for (const bool corridor_only : {true, false}) {
    Flight f(true, {1, 2, 1}, {6, 2, 1});
    if (corridor_only) {
      Fill(&f.grid, {0.05, 1.25, 0.75}, {7.95, 2.75, 1.25}, mapping::CellState::kFree);
    } else {
      Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
    }
    f.Start();
    bool placed = false;
    f.Run(SecondsToNs(40), [&](SimTimeNs) {
      // Once near full speed past x = 2.5 (about 0.27 m/s): a wall across the
      // path 0.6 m ahead, t_ttc about 2.2 s.
      if (!placed && f.p().x() > 2.5) {
        placed = true;
        const double x = f.p().x() + 0.6 + PlanSupervisorOptions{}.monitor_clearance_m;
        Fill(&f.grid, {x, 1.0, 0.3}, {x + 0.2, 3.0, 2.0}, mapping::CellState::kObstacle);
      }
    });
    ASSERT_TRUE(placed);
    if (corridor_only) {
      EXPECT_EQ(f.Count("escape"), 0);
      EXPECT_GE(f.Count("escape_failed"), 1);
      EXPECT_GE(f.Count("brake"), 1);
    } else {
      EXPECT_GE(f.Count("escape"), 1);
    }
  }
}

// ---- Clearance reaction ----------------------------------------------------

// An obstacle mapped beside the path (off it by more than the monitor's
// clearance, so not "on the path"): the hull's clearance falls below the
// segment's md and the flight slows down to the speed the clearance allows.
TEST(ClearanceReaction, SlowsDownWhenTheHullClearanceFallsBelowMd) {
  Flight f(true, {1, 2, 1}, {6, 2, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  f.Start();
  bool placed = false;
  double v_max_after = 0.0;
  SimTimeNs t_placed = 0;
  f.Run(SecondsToNs(60), [&](SimTimeNs t) {
    if (!placed && f.p().x() > 2.0) {
      placed = true;
      t_placed = t;
      // A wall along the path 0.55 m to its side (centre to cube centre).
      Fill(&f.grid, {2.0, 2.55, 0.3}, {5.0, 2.65, 2.0}, mapping::CellState::kObstacle);
    }
    if (placed && t > t_placed + SecondsToNs(0.5) && f.p().x() < 4.5) v_max_after = std::max(v_max_after, f.vehicle.State().v_W.norm());
  });
  ASSERT_TRUE(placed);
  EXPECT_GE(f.Count("clearance_low"), 1);
  // Beside the wall: ms of the clearance 0.55 - 0.367 = 0.18 m is
  // max(0.1, 0.5 x 0.18) = 0.1 m/s.
  // The clock's rate is set from the speed at the start of the tick: within
  // max_acc x one tick (0.3 m/s^2 x 10 ms = 3 mm/s).
  EXPECT_LE(v_max_after, 0.1 + 0.003);
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_EQ(f.Count("obstacle_on_path"), 0);
}

// A corridor of walls whose cubes' faces stand 0.40 m either side of the
// straight way (x from 2 to 5): the plan's sphere (0.367 m) keeps 0.033 m.
// The vehicle flies 4 cm to the left of its reference (a tracking error):
// its sphere is 7 mm inside the planner's clearance. The reference keeps the
// segment's md, so the vehicle slows down and flies on; it does not brake and
// back off (which would stop it inside the deficit and plan the same way
// again). With the wall moved 5 cm in once the flight has begun (the map
// changed under the plan), the reference no longer keeps md: it brakes.
TEST(ClearanceReaction, ATrackingErrorInsideThePlannersClearanceSlowsDownWithoutBraking) {
  for (const bool wall_moves : {false, true}) {
    Flight f(true, {1, 2, 1}, {6, 2, 1});
    Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
    Fill(&f.grid, {2.0, 1.45, 0.3}, {5.0, 1.55, 2.0}, mapping::CellState::kObstacle);
    Fill(&f.grid, {2.0, 2.45, 0.3}, {5.0, 2.55, 2.0}, mapping::CellState::kObstacle);
    f.vehicle.offset = Eigen::Vector3d(0.0, 0.04, 0.0);
    f.Start();
    bool moved = false;
    f.Run(SecondsToNs(80), [&](SimTimeNs) {
      if (wall_moves && !moved && f.p().x() > 2.5) {
        moved = true;
        Fill(&f.grid, {2.0, 2.35, 0.3}, {5.0, 2.35, 2.0}, mapping::CellState::kObstacle);
      }
    });
    int brakes = 0;
    for (const auto& e : f.log.events())
      if (e.type == "clearance_low" && std::get<std::string>(*e.Find("reaction")) == "brake_back_off") ++brakes;
    if (!wall_moves) {
      EXPECT_GE(f.Count("clearance_low"), 1);  // the slow-down
      EXPECT_EQ(brakes, 0);
      ASSERT_TRUE(f.result.has_value());
      EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
    } else {
      EXPECT_GE(brakes, 1);
    }
  }
}

// Whether any of a cube's points (a 5^3 grid inside it) lies in the body's box at the vehicle's pose.
bool HullMeetsCube(const VehicleState& s, const Eigen::Vector3d& lo, double edge) {
  const Eigen::Vector3d half = 0.5 * VehicleBodySize();
  for (int i = 0; i < 125; ++i) {
    const Eigen::Vector3d q = lo + edge * Eigen::Vector3d(0.1 + 0.2 * (i % 5), 0.1 + 0.2 * (i / 5 % 5), 0.1 + 0.2 * (i / 25));
    const Eigen::Vector3d b = s.T_W_B.inverse() * q;
    if ((b.cwiseAbs() - half).maxCoeff() < 0) return true;
  }
  return false;
}

// The flight north turns 90 degrees left on the spot first. One cube behind
// its right side, beyond the box but within its corners' reach, was never
// observed: the vehicle moves out of the turn's sweep (event turn_room) before
// turning, and its hull never enters that cube. With the cube observed the
// same flight turns where it stands.
TEST(TurnRoom, TurnsOnlyWhereTheSweepIsObserved) {
  for (const bool unknown_cube : {true, false}) {
    const Eigen::Vector3d start(1.05, 2.05, 1.05), cube_lo(1.3, 1.8, 1.0);
    Flight f(true, start, {1.05, 3.5, 1.05});
    Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
    if (unknown_cube) f.grid.SetState(cube_lo + Eigen::Vector3d::Constant(0.05), mapping::CellState::kUnknown);
    f.Start();
    bool entered = false;
    for (; f.t < SecondsToNs(60) && !f.result; f.t += kTick) {
      f.result = f.ps->Step(f.t);
      entered = entered || HullMeetsCube(f.vehicle.State(), cube_lo, 0.1);
    }
    ASSERT_TRUE(f.result.has_value());
    EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
    if (unknown_cube) {
      EXPECT_GE(f.Count("turn_room"), 1);
      EXPECT_FALSE(entered);
    } else {
      EXPECT_EQ(f.Count("turn_room"), 0);
      EXPECT_TRUE(entered);  // the turn on the spot sweeps it
    }
  }
}

// The pose stays lost while the vehicle hovers (the odometry cannot track
// what the camera faces): after lost_retreat_after_s of hover it backs away
// against its heading by lost_retreat_m, without turning, once. Where the
// space behind it was never observed it stays where it is.
TEST(PoseLoss, BacksAwayWithoutTurningWhenThePoseStaysLost) {
  for (const bool behind_observed : {true, false}) {
    Flight f(true, {1.5, 2, 1}, {6, 2, 1});
    if (behind_observed) {
      Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
    } else {
      Fill(&f.grid, {1.25, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
    }
    f.Start();
    std::optional<Eigen::Vector3d> held;
    double yaw_min = 1e9, yaw_max = -1e9;
    f.Run(SecondsToNs(20), [&](SimTimeNs t) {
      const bool lost = t > SecondsToNs(4);
      f.ps->SetPoseDegraded(t, lost);
      if (lost && !held && f.Count("pose_degraded") > 0 && f.vehicle.State().v_W.norm() < 1e-6) held = f.p();
      if (held) {
        yaw_min = std::min(yaw_min, YawOf(f.vehicle.State().T_W_B));
        yaw_max = std::max(yaw_max, YawOf(f.vehicle.State().T_W_B));
      }
    });
    ASSERT_TRUE(held.has_value());
    EXPECT_EQ(f.Count("pose_lost_retreat"), 1);
    EXPECT_LT(yaw_max - yaw_min, 1e-9);
    const double moved_x = f.p().x() - held->x();
    if (behind_observed) {
      EXPECT_NEAR(moved_x, -ReactionControllerOptions{}.lost_retreat_m, 0.02);
    } else {
      EXPECT_NEAR(moved_x, 0.0, 1e-6);
    }
    EXPECT_NEAR(f.p().y(), held->y(), 1e-6);
  }
}

// Two cubes on a level flight's line that no look can map (the map is never
// updated): the camera faces them on the way, so they are not let go (a
// face too plain to match): each is kept out and flown around, and the
// hull never meets either.
TEST(UnknownSpace, CubesSeenOnALevelLineAreKeptOutNotLetGo) {
  Flight f(true, {1, 2, 1}, {7, 2, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  for (const double x : {3.05, 5.05}) f.grid.SetState({x, 2.05, 1.05}, mapping::CellState::kUnknown);
  f.Start();
  bool met = false;
  f.Run(SecondsToNs(150), [&](SimTimeNs) {
    for (const double x : {3.0, 5.0}) met = met || HullMeetsCube(f.vehicle.State(), {x, 2.0, 1.0}, 0.1);
  });
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_EQ(f.Count("unknown_stall"), 0);
  EXPECT_GE(f.Count("unknown_keep_out"), 1);
  EXPECT_FALSE(met);
}

// Not flown into on a flight with a corner either:
// around a block (up, then east at its corner knot), one cube on each leg's
// line that no look maps. Each is met held still and looked at (seen and
// still unknown, kept out where the plan from the look meets it again): the
// flight passes beside them instead of flying into them, and the bound never
// lets go.
TEST(UnknownSpace, UnknownCubesOnBothLegsAreNotFlownInto) {
  AroundTheBlock flight;
  Flight& f = flight.f;
  const Path& path = flight.path;
  const size_t knot = flight.knot;
  ASSERT_GE(knot, 1u);
  ASSERT_GT(std::abs(flight.turn), DegToRad(30.0)) << "the plan turns the corner at one knot";
  const Eigen::Vector3d first = path[knot - 1].p + 0.6 * (path[knot].p - path[knot - 1].p);
  // 1.5 m along the path past the corner.
  Eigen::Vector3d second = path.back().p;
  double left = 1.5;
  for (size_t i = knot; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1].p - path[i].p).norm();
    if (len >= left) {
      second = path[i].p + (left / len) * (path[i + 1].p - path[i].p);
      break;
    }
    left -= len;
  }
  ASSERT_GT((first - path[0].p).norm(), 0.6);
  ASSERT_GT((second - path[knot].p).norm(), 1.0);
  f.grid.SetState(first, mapping::CellState::kUnknown);
  f.grid.SetState(second, mapping::CellState::kUnknown);
  bool entered_second_unheld = false;
  f.Run(SecondsToNs(200), [&](SimTimeNs) {
    // The second point inside the body's box before the bound held there?
    const Eigen::Vector3d b = f.vehicle.State().T_W_B.inverse() * second;
    if ((b.cwiseAbs() - 0.5 * VehicleBodySize()).maxCoeff() < 0 && f.Count("unknown_ahead") < 2)
      entered_second_unheld = true;
  });
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_EQ(f.Count("unknown_stall"), 0);
  EXPECT_GE(f.Count("unknown_ahead"), 1);
  EXPECT_FALSE(entered_second_unheld);
}

// The pose is lost halfway through the first turn on the spot (the camera
// turned to a view the odometry cannot track): after lost_retreat_after_s of
// hover the vehicle turns back to the heading of the good frames' view (the
// oldest of the last kGoodViewsS of good frames: the last good ones were
// turning away already).
TEST(PoseLoss, TurnsBackToTheLastTrackedView) {
  Flight f(true, {1.5, 2, 1}, {1.5, 3.5, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  f.Start();
  bool lost = false;
  std::vector<std::pair<double, double>> good;  // (t, yaw) of good frames
  f.Run(SecondsToNs(20), [&](SimTimeNs t) {
    const double yaw = YawOf(f.vehicle.State().T_W_B);
    lost = lost || yaw > 40.0 * M_PI / 180.0;
    if (!lost) good.emplace_back(NsToSeconds(t), yaw);
    f.ps->SetPoseDegraded(t, lost);
  });
  ASSERT_TRUE(lost);
  ASSERT_FALSE(good.empty());
  double view_yaw = good.back().second;
  for (const auto& [t, yaw] : good) {
    if (good.back().first - t <= ReactionController::kGoodViewsS + 1e-9) {
      view_yaw = yaw;
      break;
    }
  }
  EXPECT_EQ(f.Count("pose_lost_retreat"), 1);
  EXPECT_NEAR(YawOf(f.vehicle.State().T_W_B), view_yaw, 1e-6);
  EXPECT_LT(view_yaw, good.back().second - 5.0 * M_PI / 180.0);  // turned back, not only stopped
}

}  // namespace
}  // namespace asv::executive
