// Acceptance 4 (issue 6): wall-pi driven by the primitive supervisor in sim:
// approach at 0.50 m, dock, slide 2.25 m in contact, undock. The contact force
// stays within the configured band during the whole slide and the line is
// covered to within 2 cm.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/core/scenario_catalog.h"
#include "asv/executive/control_manager.h"
#include "asv/executive/primitive_supervisor.h"
#include "asv/sim/sim_vehicle.h"

namespace asv {
namespace {

using executive::MicroAction;
using executive::PrimitiveState;

struct Trace {
  double f_min = 1e9, f_max = -1e9;
  double lateral_max = 0.0;       // contact point's distance from the line, m
  double s_first = 0.0, s_last = 0.0, s_min = 1e9, s_max = -1e9;
  int samples = 0;
};

TEST(LowlevelWallPi, ApproachDockSlideUndockInSim) {
  auto sc_r = ResolveScenario("wall-pi");
  ASSERT_TRUE(sc_r.ok()) << sc_r.status().ToString();
  const Scenario& sc = sc_r.value();
  const MissionSpec& m = sc.mission;
  ASSERT_EQ(m.task, TaskKind::kPhysicalInspect);
  const Eigen::Vector3d n = m.surface_normal;  // outward wall normal
  const Eigen::Vector3d a = m.line_start, b = m.line_end;
  const double L = (b - a).norm();
  ASSERT_NEAR(L, 2.25, 1e-9);
  const Eigen::Vector3d u = (b - a) / L;

  sim::SimVehicle sim(&sc, sim::SimOptions(), PoseFromYaw(m.start.p, m.start.yaw_rad), false);
  executive::ControlManager cm({}, ControlMode::kHover);
  executive::PrimitiveSupervisor ps(&sim, &cm);
  const SimTimeNs dt = ps.ControlPeriodNs();

  const double force = 5.0, band = 2.0;  // the configured band: 3 to 7 N
  const double half_x = 0.25;
  const double yaw = std::atan2(-n.y(), -n.x());  // body x towards the wall
  const Eigen::Vector3d approach = a + n * (m.standoff_m + half_x);
  std::vector<MicroAction> actions = {
      MicroAction::GoToApproach(approach, yaw),
      MicroAction::Dock(a, n, force),
      MicroAction::Slide(a, n, b, m.speed_max_mps, force),
      MicroAction::Undock(a, n, m.standoff_m),
  };
  actions[1].force_band_N = band;
  actions[2].force_band_N = band;
  Trace tr;
  SimTimeNs now = 0;
  for (size_t i = 0; i < actions.size(); ++i) {
    const Status st = ps.Start(actions[i], now);
    ASSERT_TRUE(st.ok()) << st.message();
    executive::PrimitiveStatus ps_st;
    bool first = true;
    do {
      ps_st = ps.Step(now);
      sim.StepTo(now + dt);
      now += dt;
      if (actions[i].kind == executive::MicroActionKind::kSlide && ps_st.state == PrimitiveState::kRunning) {
        const VehicleState s = sim.TrueState();
        const double Fn = s.contact_force_W.dot(n);
        tr.f_min = std::min(tr.f_min, Fn);
        tr.f_max = std::max(tr.f_max, Fn);
        // The contact point: the centre of the hull's front face, on the wall.
        const Eigen::Vector3d c = s.T_W_B.translation() - n * half_x;
        const Eigen::Vector3d on_wall = c - n * n.dot(c - a);
        const double s_along = u.dot(on_wall - a);
        tr.lateral_max = std::max(tr.lateral_max, ((on_wall - a) - u * s_along).norm());
        if (first) tr.s_first = s_along;
        first = false;
        tr.s_last = s_along;
        tr.s_min = std::min(tr.s_min, s_along);
        tr.s_max = std::max(tr.s_max, s_along);
        ++tr.samples;
      }
    } while (ps_st.state == PrimitiveState::kRunning);
    ASSERT_EQ(ps_st.state, PrimitiveState::kSucceeded) << ps_st.reason;
    std::printf("t=%7.2f s  %s\n", NsToSeconds(now), ps_st.reason.c_str());
    if (i == 0) {  // approach at 0.50 m from the wall, within the approach tolerance
      const double standoff = n.dot(sim.TrueState().T_W_B.translation() - a) - half_x;
      EXPECT_NEAR(standoff, 0.50, cm.Spec(ControlMode::kApproach).tracking_tolerance_m);
    }
  }
  EXPECT_EQ(cm.mode(), ControlMode::kApproach);
  std::printf("slide: force %.3f..%.3f N (band %.1f..%.1f), lateral max %.4f m, covered %.4f..%.4f of %.3f m\n",
              tr.f_min, tr.f_max, force - band, force + band, tr.lateral_max, tr.s_min, tr.s_max, L);
  ASSERT_GT(tr.samples, 100);
  EXPECT_GE(tr.f_min, force - band);
  EXPECT_LE(tr.f_max, force + band);
  // Covered to within 2 cm: starts within 2 cm of the line start, ends within
  // 2 cm of its end, never more than 2 cm off the line.
  EXPECT_LT(std::abs(tr.s_first), 0.02);
  EXPECT_LT(std::abs(tr.s_last - L), 0.02);
  EXPECT_LT(tr.lateral_max, 0.02);
  EXPECT_TRUE(sim.Collisions().empty());
  EXPECT_FALSE(sim.TrueState().in_contact);
}

}  // namespace
}  // namespace asv
