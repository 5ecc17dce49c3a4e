#include "asv/executive/primitive_supervisor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "asv/core/pose.h"

namespace asv::executive {
namespace {

std::string Num(double x) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3f", x);
  return b;
}

}  // namespace

const char* MicroActionName(MicroActionKind k) {
  switch (k) {
    case MicroActionKind::kTakeOff: return "take_off";
    case MicroActionKind::kHover: return "hover";
    case MicroActionKind::kFollowPath: return "follow_path";
    case MicroActionKind::kGoToApproach: return "goto_approach";
    case MicroActionKind::kDock: return "dock";
    case MicroActionKind::kSlide: return "slide";
    case MicroActionKind::kUndock: return "undock";
    case MicroActionKind::kBrake: return "brake";
    case MicroActionKind::kLand: return "land";
  }
  return "unknown";
}

const char* PrimitiveStateName(PrimitiveState s) {
  switch (s) {
    case PrimitiveState::kIdle: return "idle";
    case PrimitiveState::kRunning: return "running";
    case PrimitiveState::kSucceeded: return "succeeded";
    case PrimitiveState::kFailed: return "failed";
    case PrimitiveState::kTimedOut: return "timed_out";
  }
  return "unknown";
}

MicroAction MicroAction::TakeOff(double height_m) {
  MicroAction a;
  a.kind = MicroActionKind::kTakeOff;
  a.height_m = height_m;
  return a;
}
MicroAction MicroAction::Hover(double duration_s) {
  MicroAction a;
  a.kind = MicroActionKind::kHover;
  a.duration_s = duration_s;
  return a;
}
MicroAction MicroAction::FollowPath(std::vector<Eigen::Vector3d> path, std::vector<double> yaws,
                                    std::vector<double> segment_ms) {
  MicroAction a;
  a.kind = MicroActionKind::kFollowPath;
  a.path_W = std::move(path);
  a.yaws_rad = std::move(yaws);
  a.segment_max_speed_mps = std::move(segment_ms);
  return a;
}
MicroAction MicroAction::GoToApproach(const Eigen::Vector3d& p_W, double yaw_rad) {
  MicroAction a;
  a.kind = MicroActionKind::kGoToApproach;
  a.path_W = {p_W};
  a.yaws_rad = {yaw_rad};
  return a;
}
MicroAction MicroAction::Dock(const Eigen::Vector3d& surface_point, const Eigen::Vector3d& normal, double force_N) {
  MicroAction a;
  a.kind = MicroActionKind::kDock;
  a.surface_point_W = surface_point;
  a.surface_normal_W = normal.normalized();
  a.contact_force_N = force_N;
  return a;
}
MicroAction MicroAction::Slide(const Eigen::Vector3d& surface_point, const Eigen::Vector3d& normal,
                               const Eigen::Vector3d& line_end, double speed_mps, double force_N) {
  MicroAction a;
  a.kind = MicroActionKind::kSlide;
  a.surface_point_W = surface_point;
  a.surface_normal_W = normal.normalized();
  a.line_end_W = line_end;
  a.speed_mps = speed_mps;
  a.contact_force_N = force_N;
  return a;
}
MicroAction MicroAction::Undock(const Eigen::Vector3d& surface_point, const Eigen::Vector3d& normal,
                                double standoff_m) {
  MicroAction a;
  a.kind = MicroActionKind::kUndock;
  a.surface_point_W = surface_point;
  a.surface_normal_W = normal.normalized();
  a.standoff_m = standoff_m;
  return a;
}
MicroAction MicroAction::Brake() {
  MicroAction a;
  a.kind = MicroActionKind::kBrake;
  return a;
}
MicroAction MicroAction::Land() {
  MicroAction a;
  a.kind = MicroActionKind::kLand;
  return a;
}

Status PrimitiveSupervisorOptions::Validate() const {
  if (!(control_rate_hz > 0) || !(contact_settle_s >= 0) || !(contact_lost_s > 0) || !(dock_overshoot_m >= 0) ||
      !(slide_end_tolerance_m > 0) || !(stop_speed_mps > 0) || !(body_size_m.array() > 0).all())
    return Status::InvalidInput("primitive supervisor: options out of range");
  return trajectory.Validate();
}

PrimitiveSupervisor::PrimitiveSupervisor(VehicleInterface* vehicle, ControlManager* cm,
                                         PrimitiveSupervisorOptions options)
    : vehicle_(vehicle), cm_(cm), options_(std::move(options)) {
  ASV_CHECK(vehicle_ != nullptr && cm_ != nullptr, "primitive supervisor needs a vehicle and a control manager");
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
}

SimTimeNs PrimitiveSupervisor::ControlPeriodNs() const { return SecondsToNs(1.0 / options_.control_rate_hz); }

double PrimitiveSupervisor::SurfaceDistance(const Eigen::Vector3d& p) const {
  return action_.surface_normal_W.dot(p - action_.surface_point_W) - 0.5 * options_.body_size_m.x();
}

GuardInput PrimitiveSupervisor::MakeGuardInput(const VehicleState& s) const {
  GuardInput in;
  in.state = s;
  const Eigen::Vector3d p = s.T_W_B.translation();
  if (has_surface_) in.surface_distance_m = SurfaceDistance(p);
  in.height_above_ground_m = p.z() - 0.5 * options_.body_size_m.z() - options_.ground_z_m;
  return in;
}

Status PrimitiveSupervisor::SwitchMode(ControlMode to) {
  const ControlMode prev = cm_->mode();
  ASV_RETURN_IF_ERROR(cm_->Switch(to, MakeGuardInput(vehicle_->State())));
  if (prev == to) return Status::Ok();
  const Status st = vehicle_->SetMode(to);
  if (!st.ok()) cm_->Reset(prev);
  return st;
}

Status PrimitiveSupervisor::BuildTrajectory(const std::vector<Eigen::Vector3d>& pts, std::vector<double> yaws,
                                            double max_speed, std::vector<double> segment_ms) {
  const VehicleState s = vehicle_->State();
  planning::TrajectoryStart start;
  start.p_W = s.T_W_B.translation();
  start.v_W = s.v_W;
  start.yaw_rad = YawOf(s.T_W_B);
  planning::TrajectoryOptions opt = options_.trajectory;
  opt.max_speed_mps = max_speed;
  for (double& m : segment_ms) m = std::min(m, max_speed);
  auto tr = planning::QuinticTrajectory::Build(pts, yaws, segment_ms, opt, start);
  if (!tr.ok()) return tr.status();
  traj_ = std::move(tr).value();
  return Status::Ok();
}

Status PrimitiveSupervisor::Start(const MicroAction& action, SimTimeNs now) {
  action_ = action;
  traj_.reset();
  t_start_ = now;
  t_in_band_since_ = -1;
  t_contact_lost_since_ = -1;
  status_ = {PrimitiveState::kRunning, ""};
  const VehicleState s = vehicle_->State();
  const Eigen::Vector3d p = s.T_W_B.translation();
  const double yaw = YawOf(s.T_W_B);
  const Eigen::Vector3d& n = action_.surface_normal_W;
  const double half_x = 0.5 * options_.body_size_m.x();
  has_surface_ = action.kind == MicroActionKind::kDock || action.kind == MicroActionKind::kSlide ||
                 action.kind == MicroActionKind::kUndock;
  if (has_surface_ && std::abs(n.norm() - 1.0) > 1e-6)
    return Status::InvalidInput("primitive supervisor: surface normal must be a unit vector");
  auto limit = [&](ControlMode m) { return cm_->Spec(m).speed_limit_mps; };
  Status st;
  double extra_s = 10.0;
  switch (action.kind) {
    case MicroActionKind::kTakeOff: {
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kTakeOff));
      const double z = options_.ground_z_m + 0.5 * options_.body_size_m.z() + action.height_m;
      st = BuildTrajectory({Eigen::Vector3d(p.x(), p.y(), z)}, {yaw}, limit(ControlMode::kTakeOff));
      break;
    }
    case MicroActionKind::kHover:
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kHover));
      st = BuildTrajectory({p}, {yaw}, limit(ControlMode::kHover));
      extra_s = action.duration_s + 10.0;
      break;
    case MicroActionKind::kFollowPath: {
      if (action.path_W.empty()) return Status::InvalidInput("primitive supervisor: follow_path needs waypoints");
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kFreeFlight));
      std::vector<double> yaws = action.yaws_rad;
      st = BuildTrajectory(action.path_W, yaws, limit(ControlMode::kFreeFlight), action.segment_max_speed_mps);
      break;
    }
    case MicroActionKind::kGoToApproach:
      if (action.path_W.size() != 1) return Status::InvalidInput("primitive supervisor: goto_approach needs one pose");
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kApproach));
      st = BuildTrajectory(action.path_W, action.yaws_rad, limit(ControlMode::kApproach));
      break;
    case MicroActionKind::kDock: {
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kDocked));
      // Straight at the surface, to a reference just beyond it: the contact
      // (spring) stops the vehicle and the force controller takes over.
      const Eigen::Vector3d on_surface = p - n * n.dot(p - action.surface_point_W);
      const Eigen::Vector3d target = on_surface + n * (half_x - options_.dock_overshoot_m);
      st = BuildTrajectory({target}, {yaw}, std::min(action.speed_mps, limit(ControlMode::kDocked)));
      extra_s = 10.0 + options_.contact_settle_s;
      break;
    }
    case MicroActionKind::kSlide: {
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kSlide));
      // Along the surface to the line's end, keeping the current normal offset
      // (the normal axis is force-controlled in contact).
      const Eigen::Vector3d target = action.line_end_W + n * n.dot(p - action.line_end_W);
      st = BuildTrajectory({target}, {yaw}, std::min(action.speed_mps, limit(ControlMode::kSlide)));
      break;
    }
    case MicroActionKind::kUndock: {
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kUndock));
      const Eigen::Vector3d on_surface = p - n * n.dot(p - action.surface_point_W);
      st = BuildTrajectory({on_surface + n * (half_x + action.standoff_m)}, {yaw},
                           std::min(action.speed_mps > 0 ? action.speed_mps : 1e9, limit(ControlMode::kUndock)));
      break;
    }
    case MicroActionKind::kBrake:
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kBrake));
      extra_s = 20.0;
      break;
    case MicroActionKind::kLand: {
      ASV_RETURN_IF_ERROR(SwitchMode(ControlMode::kLand));
      const double z = options_.ground_z_m + 0.5 * options_.body_size_m.z();
      st = BuildTrajectory({Eigen::Vector3d(p.x(), p.y(), z)}, {yaw}, std::min(0.2, limit(ControlMode::kLand)));
      break;
    }
  }
  if (!st.ok()) {
    status_ = {PrimitiveState::kFailed, st.message()};
    return st;
  }
  const double dur = traj_ ? traj_->Duration() : 0.0;
  const double timeout = action.timeout_s > 0 ? action.timeout_s : 1.5 * dur + extra_s;
  t_deadline_ = now + SecondsToNs(timeout);
  ref_ = Reference();
  ref_.p_W = p;
  ref_.yaw_rad = yaw;
  return Status::Ok();
}

void PrimitiveSupervisor::Cancel() {
  if (status_.state == PrimitiveState::kRunning) status_ = {PrimitiveState::kFailed, "cancelled"};
}

PrimitiveStatus PrimitiveSupervisor::Finish(PrimitiveState s, std::string reason) {
  status_ = {s, std::string(MicroActionName(action_.kind)) + ": " + std::move(reason)};
  return status_;
}

PrimitiveStatus PrimitiveSupervisor::Step(SimTimeNs now) {
  if (status_.state != PrimitiveState::kRunning) {
    vehicle_->SendReference(ref_);
    return status_;
  }
  const VehicleState s = vehicle_->State();
  const Eigen::Vector3d p = s.T_W_B.translation();
  const double speed = s.v_W.norm();
  const double t = NsToSeconds(now - t_start_);
  const bool contact_work = action_.kind == MicroActionKind::kDock || action_.kind == MicroActionKind::kSlide;
  if (traj_) {
    ref_ = traj_->Sample(t);
    if (contact_work) ref_.contact_force_N = action_.contact_force_N;
  }
  vehicle_->SendReference(ref_);
  const bool traj_done = !traj_ || t >= traj_->Duration();
  const Eigen::Vector3d end = traj_ ? traj_->Sample(traj_->Duration()).p_W : p;
  const double tol = cm_->CurrentSpec().tracking_tolerance_m;
  const Eigen::Vector3d& n = action_.surface_normal_W;

  // Flight-mode invariants (speed, unexpected contact).
  const ControlMode m = cm_->mode();
  if (m == ControlMode::kFreeFlight || m == ControlMode::kApproach || m == ControlMode::kHover) {
    const Status inv = cm_->CheckInvariant(MakeGuardInput(s));
    if (!inv.ok()) return Finish(PrimitiveState::kFailed, inv.message());
  }
  auto succeed_into = [&](ControlMode next, const std::string& what) {
    const Status st = SwitchMode(next);
    if (!st.ok()) return Finish(PrimitiveState::kFailed, what + ", but " + st.message());
    ref_.v_W.setZero();
    ref_.a_W.setZero();
    ref_.yaw_rate = 0.0;
    return Finish(PrimitiveState::kSucceeded, what);
  };

  switch (action_.kind) {
    case MicroActionKind::kTakeOff:
      if (traj_done && (p - end).norm() < tol && speed < cm_->options().hover_max_speed_mps)
        return succeed_into(ControlMode::kHover, "at " + Num(p.z()) + " m");
      break;
    case MicroActionKind::kHover:
      if (t >= action_.duration_s) return Finish(PrimitiveState::kSucceeded, "hovered " + Num(t) + " s");
      break;
    case MicroActionKind::kFollowPath:
      if (traj_done && (p - end).norm() < tol && speed < cm_->options().hover_max_speed_mps)
        return succeed_into(ControlMode::kHover, "path end reached within " + Num((p - end).norm()) + " m");
      break;
    case MicroActionKind::kGoToApproach:
      if (traj_done && (p - end).norm() < tol && speed < cm_->options().dock_max_speed_mps)
        return Finish(PrimitiveState::kSucceeded, "approach pose reached within " + Num((p - end).norm()) + " m");
      break;
    case MicroActionKind::kDock: {
      const double Fn = s.contact_force_W.dot(n);
      if (s.in_contact && std::abs(Fn - action_.contact_force_N) <= action_.force_band_N) {
        if (t_in_band_since_ < 0) t_in_band_since_ = now;
        if (NsToSeconds(now - t_in_band_since_) >= options_.contact_settle_s)
          return Finish(PrimitiveState::kSucceeded, "docked with " + Num(Fn) + " N");
      } else {
        t_in_band_since_ = -1;
      }
      break;
    }
    case MicroActionKind::kSlide: {
      if (!s.in_contact) {
        if (t_contact_lost_since_ < 0) t_contact_lost_since_ = now;
        if (NsToSeconds(now - t_contact_lost_since_) > options_.contact_lost_s)
          return Finish(PrimitiveState::kFailed, "contact lost at " + Num(t) + " s");
      } else {
        t_contact_lost_since_ = -1;
      }
      const Eigen::Vector3d e = (end - p) - n * n.dot(end - p);
      if (traj_done && e.norm() < options_.slide_end_tolerance_m && speed < cm_->options().dock_max_speed_mps)
        return succeed_into(ControlMode::kDocked, "line end reached within " + Num(e.norm()) + " m");
      break;
    }
    case MicroActionKind::kUndock:
      if (traj_done && !s.in_contact && SurfaceDistance(p) >= action_.standoff_m - tol &&
          speed < cm_->options().dock_max_speed_mps)
        return succeed_into(ControlMode::kApproach, "free at " + Num(SurfaceDistance(p)) + " m");
      break;
    case MicroActionKind::kBrake:
      if (speed < options_.stop_speed_mps) {
        ref_ = Reference();
        ref_.p_W = p;
        ref_.yaw_rad = YawOf(s.T_W_B);
        return succeed_into(ControlMode::kHover, "stopped");
      }
      break;
    case MicroActionKind::kLand: {
      const GuardInput in = MakeGuardInput(s);
      if (in.height_above_ground_m <= cm_->options().land_max_height_m && speed < options_.stop_speed_mps)
        return succeed_into(ControlMode::kLanded, "landed");
      break;
    }
  }
  if (now > t_deadline_) {
    std::string why = "timed out after " + Num(t) + " s";
    if (traj_) why += " (position error " + Num((p - end).norm()) + " m, speed " + Num(speed) + " m/s)";
    return Finish(PrimitiveState::kTimedOut, why);
  }
  return status_;
}

}  // namespace asv::executive
