// The plan supervisor (PS, paper section 1 and Fig. 3): executes each
// macro-action of the task planner's plan as a sequence of micro-actions whose
// geometry comes from the path planner (Refine_RRT on the current voxel map)
// and whose motion comes from the trajectory supervisor (quintic polynomials),
// streamed as references to the vehicle at the control rate in the controller
// mode each micro-action needs. On a micro-action failure it first asks the
// path planner for another path (a second query with a fresh seed and a larger
// budget) and then reports the failure to the task planner, which selects
// another method. While a path is flown it monitors the path against the map
// after every map update (obstacle on the path: q_obs, d_obs, t_ttc) and
// applies the Brake / Escape / Replan policy of section 1.2 (Fig. 4, Algorithm
// 2). In teleoperation it forwards the user's velocities after checking them
// against the map. Results go back to the task planner.
//
// Determinism: planning budgets are wall-clock timeouts, but every query is
// also bounded by a number of solves, and the timeouts are set so that the
// solve bound ends the query first on this machine; with a seed the plans are
// then repeatable. Frames: world W, metres, seconds, radians.
// Single-threaded: call from the closed-loop thread.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/geometry.h"
#include "asv/core/status.h"
#include "asv/core/time.h"
#include "asv/core/vehicle_body.h"
#include "asv/core/vehicle_interface.h"
#include "asv/core/waypoint.h"
#include "asv/executive/events.h"
#include "asv/executive/task_planner.h"

namespace asv::mapping {
class VoxelGrid;
}

namespace asv::executive {

struct PlanSupervisorOptions {
  double speed_min_mps = 0.1;  // the mission's speed range (cautious flights use the minimum)
  double speed_max_mps = 0.3;
  double max_acc_mps2 = 0.3;
  double max_yaw_rate = 0.5;   // rad/s
  // Path planning budget per query (wall clock) and bound on solves (determinism).
  double plan_timeout_s = 2.0;
  int plan_max_solves = 3;
  // Bounding-sphere radius of the body box; it already keeps 0.117 m more than
  // the 0.25 m half-width horizontally.
  double vehicle_radius_m = kVehicleRadiusM;
  // Free-flight clearance beyond the radius. 0: the paper's indoor target
  // (3.80, 3.50, 0.50) lies 0.50 m from the east wall and the floor, and the
  // map's cube-centre distance there is 0.40 m, so any margin would make the
  // paper's own task infeasible.
  double min_distance_m = 0.0;
  double approach_min_distance_m = 0.05;
  // Path monitor: an obstacle closer than this to the remaining path is "on the
  // path": the horizontal half-diagonal of the body (0.354 m) less half a cube
  // of sampling slack, below the planner's clearance so a path planned on the
  // same map is not flagged by sampling differences.
  double monitor_clearance_m = 0.30;
  // Algorithm 2's t_rp (estimatedRepTime), simulated seconds; fixed so that
  // runs repeat (the simulated vehicle does not move while the planner runs).
  double replan_time_s = 0.5;
  // The vehicle's brake controller: constant deceleration (m/s^2) until at
  // rest; a brake is given v / brake_decel_mps2 + 0.5 s.
  double brake_decel_mps2 = 1.5;
  double brake_time_s = 1.0;   // T_b
  double escape_time_s = 4.0;  // T_e
  double goal_tolerance_m = 0.15;
  double yaw_tolerance_rad = 0.15;
  double settle_timeout_s = 5.0;  // after a trajectory ends, time allowed to reach its end
  double hover_s = 2.0;
  double observe_s = 3.0;
  double take_off_height_m = 1.0;
  // Normal push while docked and sliding (the primitive supervisor's default:
  // docking succeeds once the force stays within 2 N of it for 1 s).
  double contact_force_N = 5.0;
  // Hysteresis of the pose's health (SetPoseDegraded): the pose counts as
  // degraded once the source has reported it degraded for degrade_dwell_s
  // without a break, and as recovered once it has reported it good for
  // recover_dwell_s without a break. At 15 Hz, 0.15 s is a third degraded
  // frame in a row (one or two dropped frames do not brake; the held estimate
  // lags the vehicle by at most 0.2 s x 0.3 m/s = 6 cm, inside the free-flight
  // tracking tolerance); 1.0 s is 15 good frames in a row, the time the
  // odometry needs to settle on a new keyframe, so a pose that drops in and out
  // is one reaction, not one per drop-out. 0 and 0: every change counts.
  double pose_degrade_dwell_s = 0.15;
  // In a map that keeps unknown space: escapes only into observed-free space,
  // the speed bound v <= sqrt(2 a d_free) and the clearance reaction.
  bool keep_out_of_unknown = true;
  // In a map that keeps unknown space (a sensed map, whose surfaces are known
  // to within a cube): clearances are measured from the body's centre to the
  // obstacle cubes' boxes (planning::ObstacleDistance::kCubeSurfaces), a lower
  // bound on the distance to the surfaces they hold, so the bounding sphere
  // keeps the hull off them; false: to their centres, as on an exact map.
  bool surface_distances = true;
  // In a map that keeps unknown space: the steepest a planned segment may
  // climb or descend where it passes through unknown cubes
  // (planning::ValidityOptions::max_pitch_unknown_rad; pi/2: no limit). The
  // default rig's forward camera sees 16.6 degrees above and below its axis,
  // so a limit of about 10 degrees keeps a climb's way inside the view. Off by
  // default: flights kept low go around objects instead of over them, past
  // weakly textured faces the sensed map holds less well (bench/RESULTS.md).
  double unknown_max_pitch_rad = 1.5707963267948966;
  // In a map that keeps unknown space: the steepest a planned segment may
  // descend where the lower half of the vehicle's body meets unknown cubes
  // (planning::ValidityOptions::max_descent_unknown_rad). 10 degrees
  // keeps such a descent inside the forward camera's view; a descent onto
  // space it has not seen (an object's top seen only from the side) is never
  // planned. pi/2: no limit.
  double unknown_max_descent_rad = 0.17453292519943295;
  // Half the forward camera's vertical field of view, radians (the default
  // rig's 16.6 degrees): the speed bound is not let go on a descent steeper
  // than this (the camera does not see where the body goes).
  double camera_half_vfov_rad = 0.28972;
  // The rest of the stereo rig's view (the default rig's): half the
  // horizontal field of view, radians, the baseline and the nearest range
  // its matching reaches and the farthest its mapping cloud places, metres.
  // Unknown space that stays unknown after frames that had it in that view
  // is a surface the matcher cannot match (a plain face): the speed bound is
  // not let go for it; the flight is planned around it.
  double camera_half_hfov_rad = 0.4363323129985824;
  double stereo_baseline_m = 0.11;
  double stereo_min_range_m = 0.31;
  double stereo_max_range_m = 3.0;
  double pose_recover_dwell_s = 1.0;
  std::uint64_t seed = 1;
  Status Validate() const;
};

enum class MacroStatus {
  kSucceeded,  // every micro-action ended well
  kFailed,     // a micro-action failed after its retry (message: which and why)
};
const char* MacroStatusName(MacroStatus s);

// The result of one macro-action.
struct MacroResult {
  int action_id = 0;
  MacroStatus status = MacroStatus::kFailed;
  std::string message;  // "done", or which micro-action failed and why
};

// Figures of one run (names as in the paper and report.json).
struct SupervisorStats {
  double tp_s = 0.0;    // planning before the first motion (wall clock)
  double tr_s = 0.0;    // replanning in flight (wall clock)
  double tpp_s = 0.0;   // all path planning (wall clock)
  double tm_s = 0.0;    // all trajectory generation (wall clock)
  int nr = 0;           // replanning episodes
  int n_brake = 0;
  int n_escape = 0;
  int plans = 0;
  bool moved = false;
  std::vector<Path> planned_paths;                 // every path handed to the trajectory supervisor
  std::vector<Eigen::Vector3d> replan_points;      // where reactions were decided
};

class PlanSupervisor {
 public:
  // `grid`, `vehicle` and `log` must outlive the supervisor; `bounds` is the
  // scenario's search space.
  PlanSupervisor(const mapping::VoxelGrid* grid, const Aabb& bounds, VehicleInterface* vehicle, EventLog* log,
                 const PlanSupervisorOptions& options);
  ~PlanSupervisor();

  void Start(SimTimeNs t, const MacroAction& action);
  // Stops the running macro-action: brake to a hover where the vehicle is.
  void Cancel(SimTimeNs t, const std::string& why);
  void SetTeleop(SimTimeNs t, bool on);
  // Teleoperation command: v_W (m/s) and yaw rate (rad/s).
  void SetTeleopVelocity(const Eigen::Vector4d& v);
  void SetSpeedLimits(double vmin, double vmax);
  // Path monitor: call after every map update.
  void OnMapUpdated(SimTimeNs t);
  // The pose estimate's health, at every perception frame (degraded: the
  // pose may not drive the controller: VO lost or re-initialised and no
  // inertial propagation good enough carries it, so the pose is a hold, not
  // a measurement). On the change to degraded the vehicle brakes (its brake
  // controller) and then hovers where it stopped, on the last good estimate,
  // and the running micro-action is suspended (paper sec. 1.2-1.3: the map and
  // the plan are only as good as the pose they are built on; nothing is flown
  // on a pose that is neither measured nor carried by the IMU within its
  // bound). On the change back the micro-action resumes from where the
  // vehicle is: a monitored flight to a goal is planned again on the current
  // map (a replanning episode), another trajectory flies its remaining
  // waypoints. Contact primitives and teleoperation are left running. Events:
  // pose_degraded, pose_recovered (with the reaction). The changes pass the
  // options' hysteresis (dwell times) first.
  void SetPoseDegraded(SimTimeNs t, bool degraded);
  // Whether the last camera frame measured the pose (false: the odometry lost
  // it or the camera was blacked out, whether or not an inertial propagation
  // still carries the pose). While false, a flight held before unknown space
  // neither looks nor lets go: the map takes in nothing, so the hold waits
  // for the camera. Default true (the oracle, or no camera).
  void SetVisionMeasuring(bool measuring);
  bool pose_degraded() const;
  // One control tick: sends the reference; returns the result of the running
  // macro-action when it ends.
  std::optional<MacroResult> Step(SimTimeNs t);

  bool busy() const;
  // The minimum distance md (from the segment constraints cst, section 1.2)
  // the hull must keep from obstacles now, metres: that of the trajectory
  // segment being flown in free-flight or approach mode, and of the last such
  // segment while holding (hover, brake) after it; negative when none applies
  // (take-off, landing, landed, contact primitives, docked, sliding, teleoperation).
  double required_clearance_m() const;
  const SupervisorStats& stats() const;
  // The path being flown (for drawing), empty when none.
  Path current_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asv::executive
