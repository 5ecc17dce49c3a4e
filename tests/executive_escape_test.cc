// The plan supervisor's escape (issue 7, acceptance 3; paper section 1.2) when
// the escape path itself meets an obstacle: the escape target was drawn in space
// the map had not seen (vision runs), so it may lie beside or inside the object
// that now appears, on the escape path or beside its end. The escape is dropped: the vehicle brakes and plans to the
// macro-action's goal from where it stops, and reaches it. The simulated
// vehicle of indoor-test1 and an initially free grid whose obstacles the test
// sets (SetStates), as the map would receive them.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "asv/core/pose.h"
#include "asv/core/scenario_catalog.h"
#include "asv/executive/events.h"
#include "asv/executive/plan_supervisor.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/sim/sim_vehicle.h"
#include "plan_supervisor_rig.h"

namespace asv {
namespace {

// Centres of the 0.1 m cubes of the box [lo, hi] (metres).
std::vector<Eigen::Vector3d> BoxCubes(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Eigen::Vector3d> out;
  for (double x = lo.x() + 0.05; x < hi.x(); x += 0.1)
    for (double y = lo.y() + 0.05; y < hi.y(); y += 0.1)
      for (double z = lo.z() + 0.05; z < hi.z(); z += 0.1) out.emplace_back(x, y, z);
  return out;
}

const executive::Event* Last(const executive::EventLog& log, const std::string& type) {
  const executive::Event* e = nullptr;
  for (const auto& ev : log.events())
    if (ev.type == type) e = &ev;
  return e;
}

// Where the test puts an obstacle once the escape flies.
enum class Blocker {
  kOnThePath,          // half-way to the target: the path monitor's hit
  kBesideTheTarget,    // a cube 0.31 to 0.36 m beyond the target: off the path
                       // (monitor: 0.30 m), inside the planner's 0.369 m
};

struct EscapeRun {
  bool escaped = false;
  std::string dropped;  // the brake event's escape_dropped reason ("" if none)
  std::optional<executive::MacroResult> result;
  double end_error_m = 0.0;
};

EscapeRun RunEscape(Blocker where) {
  EscapeRun out;
  // 3 m east along y = 2.
  testing::PlanSupervisorRig rig(Eigen::Vector3d(0.4, 2.0, 1.2), Eigen::Vector3d(3.4, 2.0, 1.2));
  sim::SimVehicle& vehicle = rig.vehicle;
  mapping::VoxelGrid& grid = rig.grid;
  executive::PlanSupervisor& ps = *rig.ps;
  const executive::EventLog& log = rig.log;
  const executive::MacroAction& a = rig.action;

  constexpr SimTimeNs kStep = 10'000'000;  // 100 Hz
  bool wall_set = false, blocker_set = false;
  for (SimTimeNs t = 0; t < SecondsToNs(120.0) && !out.result; t += kStep) {
    const Eigen::Vector3d p = vehicle.TrueState().T_W_B.translation();
    // A wall across the path 0.8 m ahead once the vehicle is under way: with
    // the monitor's 0.30 m the hit lies about 0.5 m ahead, 1.7 s at 0.3 m/s,
    // between T_b = 1 s and T_e = 4 s: an escape.
    if (!wall_set && p.x() > 1.0) {
      grid.SetStates(BoxCubes(Eigen::Vector3d(p.x() + 0.8, 1.2, 0.0), Eigen::Vector3d(p.x() + 0.9, 2.8, 2.0)),
                     mapping::CellState::kObstacle);
      wall_set = true;
    }
    const executive::Event* esc = Last(log, "escape");
    const executive::Event* start = Last(log, "micro_start");
    if (wall_set && !blocker_set && esc && start && std::get<std::string>(*start->Find("micro")) == "escape") {
      const std::string target = std::get<std::string>(*esc->Find("target"));
      Eigen::Vector3d q;
      EXPECT_EQ(std::sscanf(target.c_str(), "%lf,%lf,%lf", &q.x(), &q.y(), &q.z()), 3) << target;
      Eigen::Vector3d c = 0.5 * (p + q);
      if (where == Blocker::kBesideTheTarget) {
        // The first cube beyond the target whose centre lies 0.31 to 0.36 m
        // from the target's cube centre (the distance field's measure):
        // outside the monitor's 0.30 m, inside the planner's 0.369 m.
        const Eigen::Vector3d qc = grid.CubeCenter(grid.CubeIndex(q));
        for (double off = 0.25; off < 0.45; off += 0.005) {
          c = grid.CubeCenter(grid.CubeIndex(q + off * (q - p).normalized()));
          const double d = (c - qc).norm();
          if (d > 0.31 && d < 0.36) break;
        }
      }
      grid.SetStates(where == Blocker::kOnThePath
                         ? BoxCubes(c - Eigen::Vector3d::Constant(0.1), c + Eigen::Vector3d::Constant(0.1))
                         : std::vector<Eigen::Vector3d>{c},
                     mapping::CellState::kObstacle);
      blocker_set = true;
    }
    out.result = ps.Step(t);
    // The path monitor runs on map updates, at the camera rate in the loop.
    if (!out.result && (t / kStep) % 7 == 0) ps.OnMapUpdated(t);
    vehicle.StepTo(t + kStep);
  }
  out.escaped = blocker_set;
  for (const auto& e : log.events()) {
    if (e.type != "brake") continue;
    if (const auto* why = e.Find("escape_dropped")) out.dropped = std::get<std::string>(*why);
  }
  out.end_error_m = (vehicle.TrueState().T_W_B.translation() - a.args.pose.p).norm();
  return out;
}

// The escape was flown, dropped for `why`, and the goal reached within the
// supervisor's goal tolerance (0.15 m).
void ExpectDroppedAndReached(const EscapeRun& r, const std::string& why) {
  ASSERT_TRUE(r.escaped) << "the wall should have been met with an escape";
  EXPECT_EQ(r.dropped, why);
  ASSERT_TRUE(r.result.has_value());
  EXPECT_EQ(r.result->status, executive::MacroStatus::kSucceeded) << r.result->message;
  EXPECT_LT(r.end_error_m, 0.15);
}

TEST(PlanSupervisorEscape, AnObstacleOnTheEscapePathDropsTheEscapeAndTheGoalIsReached) {
  ExpectDroppedAndReached(RunEscape(Blocker::kOnThePath), "obstacle_on_path");
}

TEST(PlanSupervisorEscape, AnObstacleBesideTheEscapeTargetDropsTheEscapeAndTheGoalIsReached) {
  ExpectDroppedAndReached(RunEscape(Blocker::kBesideTheTarget), "target_too_close");
}

}  // namespace
}  // namespace asv
