// Issue 6 low-level supervision across modules: path monitor events on a real
// VoxelGrid (acceptance 5a), teleoperation towards a wall stopping at md
// (acceptance 5b), and the primitive supervisor driving the sim (path
// following, brake, refusals, timeouts).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/core/scenario_catalog.h"
#include "asv/executive/control_manager.h"
#include "asv/executive/path_monitor.h"
#include "asv/executive/primitive_supervisor.h"
#include "asv/executive/teleop.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/sim/sim_vehicle.h"

namespace asv {
namespace {

using executive::MicroAction;
using executive::PrimitiveState;

// Acceptance 5a: an obstacle put on the remaining path by a map update yields
// the event with the right q_obs, d_obs and t_ttc = d_obs / v_mean.
TEST(LowlevelPathMonitor, ObstacleOnRemainingPathGivesQobsAndTtc) {
  mapping::VoxelGrid grid{mapping::VoxelGridOptions{}};
  executive::PathMonitorOptions opt;
  opt.clearance_m = 0.35;
  executive::PathMonitor pm(opt);
  pm.SetPath({{5, 0, 1}, {5, 5, 1}}, 0.25);
  const Eigen::Vector3d p(1.0, 0.0, 1.0);
  EXPECT_FALSE(pm.CheckObstacles(grid, p).has_value());
  // An obstacle beside the path (0.9 m away) does not raise the event.
  grid.SetState({4.1, 2.55, 1.05}, mapping::CellState::kObstacle);
  EXPECT_FALSE(pm.CheckObstacles(grid, p).has_value());
  // The map update: one obstacle cube [5.0, 5.1) x [2.5, 2.6) x [1.0, 1.1) on
  // the second segment (centre (5.05, 2.55, 1.05)).
  grid.SetState({5.05, 2.55, 1.05}, mapping::CellState::kObstacle);
  const auto ev = pm.CheckObstacles(grid, p);
  ASSERT_TRUE(ev.has_value());
  EXPECT_EQ(ev->kind, executive::PathEventKind::kObstacleOnPath);
  // Distances are cube-centre to cube-centre: the first path cube closer than
  // 0.35 m is y in [2.2, 2.3) (centre 2.25, 0.30 m away; the one before is
  // 0.40 m away), and the path is sampled every half cube at most, so q_obs
  // lies in [2.2, 2.25] on x = 5, z = 1.
  EXPECT_NEAR(ev->q_obs.x(), 5.0, 1e-9);
  EXPECT_NEAR(ev->q_obs.z(), 1.0, 1e-9);
  EXPECT_GE(ev->q_obs.y(), 2.2 - 1e-9);
  EXPECT_LE(ev->q_obs.y(), 2.25 + 1e-9);
  EXPECT_NEAR(ev->d_obs_m, 4.0 + ev->q_obs.y(), 1e-9);  // 4 m to the corner, then up y
  EXPECT_NEAR(ev->t_ttc_s, ev->d_obs_m / 0.25, 1e-9);
  EXPECT_EQ(ev->waypoint_index, 1u);
  // Once past that part of the path (the vehicle beyond the obstacle, on the
  // last segment), the obstacle behind raises nothing.
  pm.SetNextWaypoint(1);
  EXPECT_FALSE(pm.CheckObstacles(grid, {5, 3.0, 1}).has_value());
}

TEST(LowlevelPathMonitor, DeviationBeyondModeTolerance) {
  executive::PathMonitor pm;
  const executive::ControlManager cm;
  VehicleState s;
  s.mode = ControlMode::kFreeFlight;
  s.T_W_B = PoseFromYaw({1.0, 0.1, 1.0}, 0.0);
  Reference r;
  r.p_W = {1.0, 0.0, 1.0};
  EXPECT_FALSE(pm.CheckDeviation(s, r, cm.Spec(ControlMode::kFreeFlight)).has_value());  // 0.10 < 0.15
  s.T_W_B = PoseFromYaw({1.0, 0.2, 1.0}, 0.0);
  const auto ev = pm.CheckDeviation(s, r, cm.Spec(ControlMode::kFreeFlight));
  ASSERT_TRUE(ev.has_value());
  EXPECT_NEAR(ev->deviation_m, 0.2, 1e-12);
  // The same 0.10 m is a deviation for the slide (0.02 m).
  s.T_W_B = PoseFromYaw({1.0, 0.1, 1.0}, 0.0);
  EXPECT_TRUE(pm.CheckDeviation(s, r, cm.Spec(ControlMode::kSlide)).has_value());
}

// Acceptance 5b: teleoperation towards a wall stops at md from it. The map is
// the wall-pi scenario rasterised into the VoxelGrid; the sim vehicle tracks
// the Teleman reference in teleop mode.
TEST(LowlevelTeleop, TowardsAWallStopsAtMd) {
  auto sc = ResolveScenario("wall-pi");
  ASSERT_TRUE(sc.ok());
  mapping::VoxelGrid grid{mapping::VoxelGridOptions{}};
  ASSERT_TRUE(mapping::RasterizeScenario(*sc, {}, &grid).ok());
  sim::SimVehicle sim(&*sc, sim::SimOptions(), PoseFromYaw({2.5, 3.0, 1.2}, 0.0), false);
  executive::ControlManager cm({}, ControlMode::kHover);
  ASSERT_TRUE(cm.Switch(ControlMode::kTeleop, {}).ok());
  ASSERT_TRUE(sim.SetMode(ControlMode::kTeleop).ok());
  executive::TelemanOptions topt;
  topt.md_m = cm.Spec(ControlMode::kTeleop).tracking_tolerance_m;  // md = 0.20 m
  executive::Teleman tm(&grid, topt);
  tm.Reset(sim.State());
  const SimTimeNs dt = 10'000'000;
  for (int i = 0; i < 1500; ++i) {  // 15 s of "full ahead" at 0.3 m/s: 4.5 m, the wall is 1.25 m away
    sim.SendReference(tm.Step({0.3, 0.0, 0.0, 0.0}, 0.01));
    sim.StepTo(sim.time() + dt);
  }
  EXPECT_TRUE(tm.blocked());
  sim.StepTo(sim.time() + SecondsToNs(2.0));
  const double front = sim.TrueState().T_W_B.translation().x() + 0.25;
  const double gap = 4.0 - front;  // wall face at x = 4.0
  std::printf("teleop towards the wall: stopped %.4f m from it (md %.2f m)\n", gap, topt.md_m);
  // Never closer than md, and at most one cube (0.10 m) farther: the map's
  // distances are cube-centre to cube-centre and the surface may lie anywhere in
  // its obstacle cube (on a face, both cubes are obstacles), so the stop is
  // quantised to the grid. 0.01 m for the 3 mm reference steps and tracking.
  EXPECT_GE(gap, topt.md_m - 0.01);
  EXPECT_LE(gap, topt.md_m + 0.10 + 0.01);
  EXPECT_LT(sim.TrueState().v_W.norm(), 0.01);
  EXPECT_TRUE(sim.Collisions().empty());
  // Sideways along the wall is still allowed while blocked ahead.
  const double y0 = tm.reference().p_W.y();
  for (int i = 0; i < 100; ++i) tm.Step({0.0, 0.2, 0.0, 0.0}, 0.01);
  EXPECT_NEAR(tm.reference().p_W.y() - y0, 0.2, 1e-9);
  // And backing away.
  const double x0 = tm.reference().p_W.x();
  tm.Step({-0.2, 0.0, 0.0, 0.0}, 0.1);
  EXPECT_NEAR(tm.reference().p_W.x() - x0, -0.02, 1e-9);
}

struct Runner {
  explicit Runner(const Scenario* sc, const Eigen::Vector3d& p0, ControlMode m0 = ControlMode::kHover)
      : sim(sc, sim::SimOptions(), PoseFromYaw(p0, 0.0), m0 == ControlMode::kLanded), cm({}, m0), ps(&sim, &cm) {}
  executive::PrimitiveStatus Run(const MicroAction& a, double* max_dev = nullptr) {
    const Status st = ps.Start(a, now);
    if (!st.ok()) return {PrimitiveState::kFailed, st.message()};
    executive::PrimitiveStatus s;
    do {
      s = ps.Step(now);
      sim.StepTo(now + ps.ControlPeriodNs());
      now += ps.ControlPeriodNs();
      if (max_dev)
        *max_dev = std::max(*max_dev, (sim.TrueState().T_W_B.translation() - ps.last_reference().p_W).norm());
    } while (s.state == PrimitiveState::kRunning);
    return s;
  }
  sim::SimVehicle sim;
  executive::ControlManager cm;
  executive::PrimitiveSupervisor ps;
  SimTimeNs now = 0;
};

TEST(LowlevelPrimitiveSupervisor, TakeOffFollowPathBrakeLand) {
  auto sc = ResolveScenario("wall-pi");
  ASSERT_TRUE(sc.ok());
  Runner r(&*sc, {1.0, 1.0, 0.10}, ControlMode::kLanded);
  auto s = r.Run(MicroAction::TakeOff(1.0));
  ASSERT_EQ(s.state, PrimitiveState::kSucceeded) << s.reason;
  EXPECT_EQ(r.cm.mode(), ControlMode::kHover);
  double dev = 0;
  s = r.Run(MicroAction::FollowPath({{2.0, 1.0, 1.1}, {2.5, 2.5, 1.5}, {1.5, 4.0, 1.1}}, {}, {0.5, 0.5, 0.3}), &dev);
  ASSERT_EQ(s.state, PrimitiveState::kSucceeded) << s.reason;
  EXPECT_LT(dev, r.cm.Spec(ControlMode::kFreeFlight).tracking_tolerance_m);
  EXPECT_LT((r.sim.TrueState().T_W_B.translation() - Eigen::Vector3d(1.5, 4.0, 1.1)).norm(), 0.15);
  EXPECT_EQ(r.cm.mode(), ControlMode::kHover);
  // Brake in the middle of a path: a new path, then brake after 6 s.
  ASSERT_TRUE(r.ps.Start(MicroAction::FollowPath({{1.5, 0.5, 1.1}}), r.now).ok());
  for (int i = 0; i < 600; ++i) {
    r.ps.Step(r.now);
    r.sim.StepTo(r.now + r.ps.ControlPeriodNs());
    r.now += r.ps.ControlPeriodNs();
  }
  EXPECT_GT(r.sim.TrueState().v_W.norm(), 0.1);
  s = r.Run(MicroAction::Brake());
  ASSERT_EQ(s.state, PrimitiveState::kSucceeded) << s.reason;
  EXPECT_EQ(r.cm.mode(), ControlMode::kHover);
  s = r.Run(MicroAction::Land());
  ASSERT_EQ(s.state, PrimitiveState::kSucceeded) << s.reason;
  EXPECT_EQ(r.cm.mode(), ControlMode::kLanded);
  EXPECT_EQ(r.sim.TrueState().mode, ControlMode::kLanded);
  EXPECT_TRUE(r.sim.Collisions().empty()) << "landing on the floor is not a collision";
}

TEST(LowlevelPrimitiveSupervisor, RefusalsAndTimeouts) {
  auto sc = ResolveScenario("wall-pi");
  ASSERT_TRUE(sc.ok());
  Runner r(&*sc, {3.2, 3.0, 1.2});
  // Docking straight from hover is refused by the control manager's guard.
  auto s = r.Run(MicroAction::Dock({4, 3, 1.2}, {-1, 0, 0}, 5.0));
  EXPECT_EQ(s.state, PrimitiveState::kFailed);
  EXPECT_NE(s.reason.find("hover -> docked is not a transition"), std::string::npos) << s.reason;
  EXPECT_EQ(r.cm.mode(), ControlMode::kHover);
  // Sliding without docking: refused.
  s = r.Run(MicroAction::Slide({4, 3, 1.2}, {-1, 0, 0}, {4, 4, 1.2}, 0.05, 5.0));
  EXPECT_EQ(s.state, PrimitiveState::kFailed);
  // Docking from approach too far from the surface: refused with the distance.
  ASSERT_EQ(r.Run(MicroAction::GoToApproach({2.5, 3.0, 1.2}, 0.0)).state, PrimitiveState::kSucceeded);
  s = r.Run(MicroAction::Dock({4, 3, 1.2}, {-1, 0, 0}, 5.0));
  EXPECT_EQ(s.state, PrimitiveState::kFailed);
  EXPECT_NE(s.reason.find("surface at 1.2"), std::string::npos) << s.reason;
  // A path that cannot be flown in the time given times out.
  MicroAction far = MicroAction::FollowPath({{0.5, 3.0, 1.2}});
  far.timeout_s = 1.0;
  s = r.Run(far);
  EXPECT_EQ(s.state, PrimitiveState::kTimedOut) << s.reason;
}

}  // namespace
}  // namespace asv
