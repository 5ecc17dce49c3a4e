// The speed bound's holds and let-gos at turns on the spot and along legs
// (micro_executors.cc): a turn at a knot held while its sweep meets unknown
// space, and a let-go that covers only the space that held it. Ideal vehicle
// and a grid set up by the test (reactions_test_fixture.h).
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/core/vehicle_body.h"
#include "reactions_test_fixture.h"

namespace asv::executive {
namespace {

using reaction_tests::Fill;
using reaction_tests::Flight;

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

// A let-go turn on the spot covers that turn only. Around the block, when
// the vehicle stops at the corner knot, two cubes that no look maps become
// unknown: one on the next leg's line 0.45 m past the knot, which the turn's
// sweep also meets, and one that the body's trailing corner sweeps. The
// turn is held, looked at and planned again; the new path's first turn,
// with no room to move to first (turn_room "none"), is held and then let go
// (unknown_stall). The bound holds again on the leg after that turn
// (unknown_bound_rearmed), though the turn moved the reference nowhere: the
// leg is held before the cube until its own let-go, not flown into it.
TEST(UnknownSpace, ALetGoTurnAtAKnotCoversThatTurnOnly) {
  AroundTheBlock flight;
  Flight& f = flight.f;
  ASSERT_GE(flight.knot, 1u);
  ASSERT_GT(std::abs(flight.turn), DegToRad(30.0)) << "the plan turns the corner at one knot";
  const Path& path = flight.path;
  const Eigen::Vector3d k = path[flight.knot].p;
  const Eigen::Vector3d out = path[flight.knot + 1].p - k;
  ASSERT_GT(out.norm(), 1.0);
  const Eigen::Vector3d cube = k + 0.45 * out.normalized();
  // A point the body's trailing corner sweeps turning there (as in the test
  // above): with it unknown too, no room nearby turns clear.
  const double sgn = flight.turn > 0 ? 1.0 : -1.0;
  const double side = flight.heading_in + sgn * (DegToRad(-135.0) + 0.5 * std::abs(flight.turn));
  const Eigen::Vector3d corner = k + 0.345 * Eigen::Vector3d(std::cos(side), std::sin(side), 0.0);
  bool made_unknown = false, entered_before_held = false;
  f.Run(SecondsToNs(200), [&](SimTimeNs) {
    const VehicleState s = f.vehicle.State();
    if (!made_unknown && (s.T_W_B.translation() - k).norm() < 0.03 && s.v_W.norm() < 0.02) {
      f.grid.SetState(cube, mapping::CellState::kUnknown);
      f.grid.SetState(corner, mapping::CellState::kUnknown);
      made_unknown = true;
    }
    // The cube's point inside the body's box, flying the leg away from the
    // knot (not turning there), before the leg's own let-go?
    const Eigen::Vector3d b = s.T_W_B.inverse() * cube;
    if (made_unknown && (b.cwiseAbs() - 0.5 * VehicleBodySize()).maxCoeff() < 0 &&
        (s.T_W_B.translation() - k).norm() > 0.05 && f.Count("unknown_stall") < 2)
      entered_before_held = true;
  });
  ASSERT_TRUE(made_unknown) << "the vehicle stopped at the corner knot";
  EXPECT_GE(f.Count("knot_turn_held"), 1);
  EXPECT_GE(f.Count("unknown_bound_rearmed"), 1);
  EXPECT_FALSE(entered_before_held);
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
}

// A let-go leg ends at the turn on the spot that follows it: around the
// block, a cube on the first leg's line that no look maps is let go; at the
// corner knot a cube that the turn's trailing corner sweeps (made unknown as
// the vehicle reaches the knot) holds the turn again (knot_turn_held after
// unknown_bound_rearmed). That turn is let go once (the clock held on the
// turn's own segment, not set back into the leg's), and the flight goes on
// to the goal instead of holding and letting go of the same turn tick after tick.
TEST(UnknownSpace, ATurnAfterALetGoLegIsHeldAndLetGoOnce) {
  AroundTheBlock flight;
  Flight& f = flight.f;
  ASSERT_GE(flight.knot, 1u);
  const Path& first = flight.path;
  f.grid.SetState(first[flight.knot - 1].p + 0.85 * (first[flight.knot].p - first[flight.knot - 1].p),
                  mapping::CellState::kUnknown);
  std::optional<Eigen::Vector3d> k, corner;
  bool made_unknown = false;
  f.Run(SecondsToNs(200), [&](SimTimeNs) {
    if (!k && f.Count("unknown_stall") > 0) {
      // The corner knot of the path flown when the leg was let go.
      const Path& path = f.ps->stats().planned_paths.back();
      double best = 0.0;
      for (size_t i = 1; i + 1 < path.size(); ++i) {
        const Eigen::Vector3d a = path[i].p - path[i - 1].p, b = path[i + 1].p - path[i].p;
        const double h1 = std::atan2(a.y(), a.x()), d = WrapAngle(std::atan2(b.y(), b.x()) - h1);
        if (std::abs(d) <= std::abs(best)) continue;
        best = d;
        k = path[i].p;
        const double side = h1 + (d > 0 ? 1.0 : -1.0) * (DegToRad(-135.0) + 0.5 * std::abs(d));
        corner = path[i].p + 0.345 * Eigen::Vector3d(std::cos(side), std::sin(side), 0.0);
      }
      ASSERT_GT(std::abs(best), DegToRad(30.0)) << "the path flown turns a corner at one knot";
    }
    const VehicleState s = f.vehicle.State();
    if (k && !made_unknown && (s.T_W_B.translation() - *k).norm() < 0.03 && s.v_W.norm() < 0.02) {
      f.grid.SetState(*corner, mapping::CellState::kUnknown);
      made_unknown = true;
    }
  });
  ASSERT_TRUE(made_unknown) << "the vehicle stopped at the corner knot";
  ASSERT_TRUE(f.result.has_value()) << "still turning at 200 s";
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_GE(f.Count("knot_turn_held"), 1);
  EXPECT_LE(f.Count("knot_turn_held"), 3);
  EXPECT_LE(f.Count("unknown_stall"), 4);
}

// Two cubes on a level flight's line that no look can map (the map is never
// updated): held still before the first, after its looks the bound lets go,
// for the rest of the level flight's one segment (the camera faces where it
// goes), so it is not held again before the second; within a segment a
// let-go bound resumes only on a descent steeper than the camera sees.
TEST(UnknownSpace, ALevelLetGoStaysLetGo) {
  Flight f(true, {1, 2, 1}, {7, 2, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  for (const double x : {3.05, 5.05}) f.grid.SetState({x, 2.05, 1.05}, mapping::CellState::kUnknown);
  f.Start();
  f.Run(SecondsToNs(150));
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_EQ(f.Count("unknown_bound_resumed"), 0);
  EXPECT_EQ(f.Count("unknown_stall"), 1);
}

// A let-go is for the space that held it, not for the rest of the flight:
// around a block (up, then east at its corner knot), one cube on each leg's
// line that no look maps. Held before the first, the bound lets go; past
// that cube and the corner it holds again (unknown_bound_rearmed), so the
// second is met held still as well: it is looked at (and the plan from
// there passes beside it) instead of being flown into.
TEST(UnknownSpace, ALetGoEndsAtTheNextKnotPastTheSpaceThatHeldIt) {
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
  EXPECT_EQ(f.Count("unknown_stall"), 1);  // at the first
  EXPECT_EQ(f.Count("unknown_bound_rearmed"), 1);
  EXPECT_EQ(f.Count("unknown_ahead"), 2);  // a look at each
  EXPECT_FALSE(entered_second_unheld);
}

}  // namespace
}  // namespace asv::executive
