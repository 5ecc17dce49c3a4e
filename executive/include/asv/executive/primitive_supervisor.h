// Primitive supervisor (paper, section 1.4: the PS decomposes each macro-action
// into micro-actions "endowed with detailed information about the geometrical
// paths"; the PR selects the controller through the Control Manager and passes
// the control trajectory to the Trajectory Supervisor to obtain references at a
// suitable frequency). One micro-action at a time: Start() switches the mode
// through the control manager (guards) and the vehicle, builds the quintic
// trajectory; Step(now), called by the owner on the simulated clock at the
// control rate (no threads), sends the reference to the VehicleInterface and
// reports running / succeeded / failed / timed out with a reason.
// World frame, metres, seconds; the vehicle body is 0.50 x 0.50 x 0.20 m and
// faces a surface with its body x axis during contact work.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/core/vehicle_body.h"
#include "asv/core/vehicle_interface.h"
#include "asv/executive/control_manager.h"
#include "asv/planning/quintic_trajectory.h"

namespace asv::executive {

enum class MicroActionKind { kTakeOff, kHover, kFollowPath, kGoToApproach, kDock, kSlide, kUndock, kBrake, kLand };
const char* MicroActionName(MicroActionKind k);

struct MicroAction {
  MicroActionKind kind = MicroActionKind::kHover;
  // kFollowPath: waypoints after the current position; kGoToApproach: one pose.
  std::vector<Eigen::Vector3d> path_W;
  std::vector<double> yaws_rad;               // per waypoint, or empty: hold the current yaw
  std::vector<double> segment_max_speed_mps;  // per segment (the planner's cst.ms), or empty
  double height_m = 1.0;     // kTakeOff: hull bottom above ground
  double duration_s = 1.0;   // kHover
  // Contact work (kDock, kSlide, kUndock): the surface by a point on it and its
  // outward unit normal; kSlide: the end of the line on the surface.
  Eigen::Vector3d surface_point_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d surface_normal_W = Eigen::Vector3d::UnitX();
  Eigen::Vector3d line_end_W = Eigen::Vector3d::Zero();
  double contact_force_N = 5.0;      // desired normal push
  double force_band_N = 2.0;         // kDock: success once |F - contact_force_N| <= band (settled)
  double speed_mps = 0.05;           // kDock / kSlide / kUndock speed
  double standoff_m = 0.50;          // kUndock: hull front to surface at the end
  double timeout_s = 0.0;            // <= 0: 1.5 x the trajectory duration + 10 s

  static MicroAction TakeOff(double height_m);
  static MicroAction Hover(double duration_s);
  static MicroAction FollowPath(std::vector<Eigen::Vector3d> path, std::vector<double> yaws = {},
                                std::vector<double> segment_ms = {});
  static MicroAction GoToApproach(const Eigen::Vector3d& p_W, double yaw_rad);
  static MicroAction Dock(const Eigen::Vector3d& surface_point, const Eigen::Vector3d& normal, double force_N);
  static MicroAction Slide(const Eigen::Vector3d& surface_point, const Eigen::Vector3d& normal,
                           const Eigen::Vector3d& line_end, double speed_mps, double force_N);
  static MicroAction Undock(const Eigen::Vector3d& surface_point, const Eigen::Vector3d& normal, double standoff_m);
  static MicroAction Brake();
  static MicroAction Land();
};

enum class PrimitiveState { kIdle, kRunning, kSucceeded, kFailed, kTimedOut };
const char* PrimitiveStateName(PrimitiveState s);

struct PrimitiveStatus {
  PrimitiveState state = PrimitiveState::kIdle;
  std::string reason;
};

struct PrimitiveSupervisorOptions {
  double control_rate_hz = 100.0;
  planning::TrajectoryOptions trajectory;  // max_speed is overridden per mode
  double ground_z_m = 0.0;            // height of the ground for take-off / land
  Eigen::Vector3d body_size_m = VehicleBodySize();
  double contact_settle_s = 1.0;      // kDock: force within band this long
  double contact_lost_s = 0.2;        // kSlide: fail after this long without contact
  double dock_overshoot_m = 0.03;     // kDock: reference this far beyond the surface
  double slide_end_tolerance_m = 0.02;  // kSlide: end reached within this along the surface
  double stop_speed_mps = 0.02;       // "at rest" for completion checks
  Status Validate() const;
};

class PrimitiveSupervisor {
 public:
  // Neither pointer is owned; both must outlive the supervisor.
  PrimitiveSupervisor(VehicleInterface* vehicle, ControlManager* cm, PrimitiveSupervisorOptions options = {});

  // Starts a micro-action at `now`: switches the mode (refusals come back as
  // Failed with the control manager's reason), builds the trajectory.
  Status Start(const MicroAction& action, SimTimeNs now);
  // Sends the reference for `now` and checks completion. After a terminal
  // state it keeps sending the hold reference and returns that state.
  PrimitiveStatus Step(SimTimeNs now);
  // Abandons the current micro-action (the vehicle holds its last reference).
  void Cancel();

  const PrimitiveStatus& status() const { return status_; }
  const std::optional<planning::QuinticTrajectory>& trajectory() const { return traj_; }
  const Reference& last_reference() const { return ref_; }
  const MicroAction& action() const { return action_; }
  // The guard input the supervisor gives the control manager now.
  GuardInput MakeGuardInput(const VehicleState& s) const;
  SimTimeNs ControlPeriodNs() const;

 private:
  Status SwitchMode(ControlMode to);
  Status BuildTrajectory(const std::vector<Eigen::Vector3d>& pts, std::vector<double> yaws, double max_speed,
                         std::vector<double> segment_ms = {});
  PrimitiveStatus Finish(PrimitiveState s, std::string reason);
  double SurfaceDistance(const Eigen::Vector3d& p) const;  // hull front to the action's surface

  VehicleInterface* vehicle_;
  ControlManager* cm_;
  PrimitiveSupervisorOptions options_;
  MicroAction action_;
  PrimitiveStatus status_;
  std::optional<planning::QuinticTrajectory> traj_;
  Reference ref_;
  SimTimeNs t_start_ = 0, t_deadline_ = 0;
  SimTimeNs t_in_band_since_ = -1, t_contact_lost_since_ = -1;
  bool has_surface_ = false;
};

}  // namespace asv::executive
