// The plan supervisor's reaction to a degraded pose (issue 7, acceptance 1 with
// vision): on the change to degraded the vehicle brakes and hovers where it
// stopped, the flight is suspended (nothing is flown on a pose that is not
// measured); on the change back the flight to the goal is planned again from
// where the vehicle is and completed. Both changes are in the event log.
// The simulated vehicle of indoor-test1 and an empty (initially free) grid,
// no perception: the flight from the start runs along the room's south side,
// clear of every object.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "asv/core/pose.h"
#include "asv/core/scenario_catalog.h"
#include "asv/executive/events.h"
#include "asv/executive/plan_supervisor.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/sim/sim_vehicle.h"
#include "plan_supervisor_rig.h"

namespace asv {
namespace {

int CountEvents(const executive::EventLog& log, const std::string& type, const std::string& reaction) {
  int n = 0;
  for (const auto& e : log.events()) {
    if (e.type != type) continue;
    const auto* r = e.Find("reaction");
    if (r && std::get<std::string>(*r) == reaction) ++n;
  }
  return n;
}

TEST(PlanSupervisorPoseDegraded, BrakesAndHoversWhileDegradedThenReplansAndReachesTheGoal) {
  // 2 m east along y = 0.4.
  testing::PlanSupervisorRig rig(Eigen::Vector3d(0.4, 0.4, 0.5), Eigen::Vector3d(2.4, 0.4, 0.5));
  sim::SimVehicle& vehicle = rig.vehicle;
  executive::PlanSupervisor& ps = *rig.ps;
  const executive::EventLog& log = rig.log;
  const executive::MacroAction& a = rig.action;

  constexpr SimTimeNs kStep = 10'000'000;  // 100 Hz
  const SimTimeNs t_degrade = SecondsToNs(4.0), t_recover = SecondsToNs(9.0);
  double speed_at_degrade = 0.0;
  Eigen::Vector3d p_stopped = Eigen::Vector3d::Zero();
  double max_drift_while_hovering = 0.0;
  std::optional<executive::MacroResult> result;
  for (SimTimeNs t = 0; t < SecondsToNs(40.0) && !result; t += kStep) {
    const VehicleState s = vehicle.TrueState();
    if (t == t_degrade) {
      speed_at_degrade = s.v_W.norm();
      ps.SetPoseDegraded(t, true);
    }
    if (t == t_recover) ps.SetPoseDegraded(t, false);
    // The brake controller stops within v / 1.5 m/s^2 (0.2 s at 0.3 m/s); from
    // 1.5 s after the loss the vehicle must stay put until the pose has been
    // lost for 3 s of hover (then it goes back to the view it last tracked:
    // ReactionControllerOptions::lost_retreat_after_s), 3.5 s after the loss.
    if (t == t_degrade + SecondsToNs(1.5)) p_stopped = s.T_W_B.translation();
    if (t > t_degrade + SecondsToNs(1.5) && t < t_degrade + SecondsToNs(3.5)) {
      max_drift_while_hovering = std::max(max_drift_while_hovering, (s.T_W_B.translation() - p_stopped).norm());
    }
    result = ps.Step(t);
    vehicle.StepTo(t + kStep);
  }
  // The loss came in flight (the quintic's speed 4 s into the 2 m flight is
  // about half its 0.3 m/s limit), so there was something to brake.
  EXPECT_GT(speed_at_degrade, 0.1);
  // Hovering: the position controller holds within a centimetre or two of
  // the stop point against the simulator's disturbances (seeded); 3 cm bounds it.
  EXPECT_LT(max_drift_while_hovering, 0.03);
  // It did not fly on: it stopped well before the goal (2 m away).
  EXPECT_LT(p_stopped.x(), 1.6);
  EXPECT_EQ(CountEvents(log, "pose_degraded", "brake_and_hover"), 1);
  EXPECT_EQ(log.Count("pose_lost_retreat"), 1);
  EXPECT_EQ(CountEvents(log, "pose_recovered", "replan"), 1);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status, executive::MacroStatus::kSucceeded) << result->message;
  // Reached the goal within the supervisor's goal tolerance (0.15 m).
  EXPECT_LT((vehicle.TrueState().T_W_B.translation() - a.args.pose.p).norm(), 0.15);
  EXPECT_GE(ps.stats().n_brake, 1);
}

}  // namespace
}  // namespace asv
