#include "asv/executive/plan_supervisor.h"

#include <algorithm>

#include "asv/core/check.h"
#include "asv/core/pose.h"
#include "macro_expansion.h"
#include "micro_executors.h"
#include "reaction_controller.h"
#include "supervisor_context.h"

namespace asv::executive {

namespace {

ExpansionOptions ExpansionFrom(const PlanSupervisorOptions& o) {
  ExpansionOptions e;
  e.speed_min_mps = o.speed_min_mps;
  e.speed_max_mps = o.speed_max_mps;
  e.take_off_height_m = o.take_off_height_m;
  e.hover_s = o.hover_s;
  e.observe_s = o.observe_s;
  e.contact_force_N = o.contact_force_N;
  return e;
}

ReactionControllerOptions ReactionsFrom(const PlanSupervisorOptions& o, const Aabb& bounds) {
  ReactionControllerOptions r;
  r.monitor.clearance_m = o.monitor_clearance_m;
  r.policy.brake_time_s = o.brake_time_s;
  r.policy.escape_time_s = o.escape_time_s;
  r.replan_time_s = o.replan_time_s;
  r.brake_decel_mps2 = o.brake_decel_mps2;
  r.teleop.frame = TeleopFrame::kWorld;
  r.teleop.bounds = bounds;
  return r;
}

}  // namespace

const char* MacroStatusName(MacroStatus s) {
  switch (s) {
    case MacroStatus::kSucceeded: return "succeeded";
    case MacroStatus::kFailed: return "failed";
  }
  return "?";
}

Status PlanSupervisorOptions::Validate() const {
  if (!(speed_min_mps > 0 && speed_max_mps >= speed_min_mps)) return Status::InvalidInput("speeds need 0 < min <= max");
  if (!(max_acc_mps2 > 0 && max_yaw_rate > 0)) return Status::InvalidInput("limits must be positive");
  if (!(brake_time_s > 0 && escape_time_s > brake_time_s)) return Status::InvalidInput("need 0 < T_b < T_e");
  if (!(plan_timeout_s > 0) || plan_max_solves < 1) return Status::InvalidInput("planning budget must be positive");
  if (!(pose_degrade_dwell_s >= 0) || !(pose_recover_dwell_s >= 0)) return Status::InvalidInput("pose dwell times must be >= 0");
  if (!(brake_decel_mps2 > 0) || !(replan_time_s > 0)) return Status::InvalidInput("brake deceleration and t_rp must be positive");
  if (!(vehicle_radius_m > 0) || !(min_distance_m >= 0) || !(approach_min_distance_m >= 0) || !(monitor_clearance_m >= 0))
    return Status::InvalidInput("vehicle radius > 0 and distances >= 0 required");
  if (!(unknown_max_pitch_rad > 0 && unknown_max_pitch_rad <= 1.5707963267948966))
    return Status::InvalidInput("unknown_max_pitch_rad must be in (0, pi/2]");
  if (!(unknown_max_descent_rad > 0 && unknown_max_descent_rad <= 1.5707963267948966))
    return Status::InvalidInput("unknown_max_descent_rad must be in (0, pi/2]");
  if (!(camera_half_vfov_rad > 0 && camera_half_vfov_rad <= 1.5707963267948966))
    return Status::InvalidInput("camera_half_vfov_rad must be in (0, pi/2]");
  if (!(camera_half_hfov_rad > 0 && camera_half_hfov_rad < 1.5707963267948966) || !(stereo_baseline_m >= 0) ||
      !(stereo_min_range_m > 0) || !(stereo_max_range_m > stereo_min_range_m))
    return Status::InvalidInput(
        "camera_half_hfov_rad must be in (0, pi/2), the stereo baseline >= 0 and its range 0 < min < max");
  return Status::Ok();
}

struct PlanSupervisor::Impl {
  Impl(const mapping::VoxelGrid* g, const Aabb& b, VehicleInterface* v, EventLog* l, const PlanSupervisorOptions& o)
      : ctx(g, b, v, l, o), reactions(&ctx, ReactionsFrom(o, b)) {}

  SupervisorContext ctx;
  ReactionController reactions;
  std::optional<MacroAction> action;
  std::optional<MacroResult> pending_result;
  bool teleop = false;
  Eigen::Vector4d teleop_v = Eigen::Vector4d::Zero();
  bool pose_degraded = false;   // after the hysteresis
  bool pose_reported = false;   // as last reported by the pose source
  SimTimeNs pose_reported_since = 0;
  double md_m = -1.0;  // required_clearance_m()

  void Finish(bool ok, const std::string& msg) {
    ASV_CHECK(action.has_value(), "Finish without an action");
    MacroResult r;
    r.action_id = action->id;
    r.status = ok ? MacroStatus::kSucceeded : MacroStatus::kFailed;
    r.message = msg;
    pending_result = r;
    ctx.micros.clear();
    ctx.ClearTrajectory();
    ctx.micro_started = false;
    ctx.hold_pose = ctx.RefPose();
    action.reset();
  }

  std::optional<MacroResult> TakeResult() {
    auto r = pending_result;
    pending_result.reset();
    return r;
  }

  // Starts the front micro-action (and those that replace it); false when it
  // failed (the macro-action then fails).
  bool StartFront(SimTimeNs t) {
    for (;;) {
      const MicroOutcome o = ExecutorFor(ctx.micros.front().kind).Start(ctx, t);
      if (o.status == MicroStatus::kReplaced) continue;
      if (o.status == MicroStatus::kFailed) {
        Finish(false, o.message);
        return false;
      }
      ctx.micro_started = true;
      ctx.micro_t0 = t;
      return true;
    }
  }

  void Apply(SimTimeNs t, QueueEdit e) {
    if (e.pop_front) ctx.micros.pop_front();
    for (auto it = e.push_front.rbegin(); it != e.push_front.rend(); ++it) ctx.micros.push_front(std::move(*it));
    if (e.in_reaction) ctx.in_reaction = true;
    ctx.micro_started = false;
    if (e.start_now) StartFront(t);
  }

  // md of what runs now (see required_clearance_m()).
  void UpdateRequiredClearance(SimTimeNs t) {
    const ControlMode mode = ctx.State().mode;
    if (teleop || mode == ControlMode::kLanded || mode == ControlMode::kDocked || mode == ControlMode::kSlide ||
        mode == ControlMode::kTeleop || mode == ControlMode::kTakeOff || mode == ControlMode::kLand) {
      md_m = -1.0;
      return;
    }
    if (reactions.pose_hold() || ctx.micros.empty()) return;  // holding where the last segment ended
    const MicroSpec& m = ctx.micros.front();
    if (m.kind == MicroKind::kPrimitive) {
      md_m = -1.0;
    } else if (m.kind == MicroKind::kTrajectory && ctx.traj && !ctx.traj_cst.empty()) {
      const size_t seg = std::min(static_cast<size_t>(ctx.TrajectorySegment(t)), ctx.traj_cst.size() - 1);
      md_m = ctx.traj_cst[seg].min_distance_m;
    }
  }

  // Runs the queue for one tick: starts and steps micro-actions until one is
  // running (or the macro-action ends).
  std::optional<MacroResult> RunQueue(SimTimeNs t) {
    for (int guard = 0; guard < 64; ++guard) {
      if (ctx.micros.empty()) {
        ctx.log->Emit(t, "macro_done").Add("action_id", std::int64_t{action->id});
        Finish(true, "done");
        ctx.SendHold(0.0);
        return TakeResult();
      }
      if (!ctx.micro_started && !StartFront(t)) {
        ctx.SendHold(0.0);
        return TakeResult();
      }
      const MicroOutcome o = ExecutorFor(ctx.micros.front().kind).Step(ctx, t);
      UpdateRequiredClearance(t);
      if (o.status == MicroStatus::kRunning && ctx.look_at) {
        Apply(t, reactions.LookAtUnknown(t));
        return std::nullopt;
      }
      if (o.status == MicroStatus::kRunning && ctx.keep_out_at) {
        Apply(t, reactions.KeepOutUnknown(t));
        return std::nullopt;
      }
      if (o.status == MicroStatus::kRunning && ctx.step_back_to) {
        Apply(t, reactions.StepBackToSee(t));
        return std::nullopt;
      }
      if (o.status == MicroStatus::kRunning) return std::nullopt;
      if (o.status == MicroStatus::kFailed) {
        Finish(false, o.message);
        return TakeResult();
      }
      ctx.micros.pop_front();
      ctx.micro_started = false;
    }
    return std::nullopt;
  }

  // The hysteresis of the pose's health: a reported change takes effect once
  // it has lasted its dwell time.
  void UpdatePoseHealth(SimTimeNs t) {
    if (pose_reported == pose_degraded) return;
    const double dwell = pose_reported ? ctx.opt.pose_degrade_dwell_s : ctx.opt.pose_recover_dwell_s;
    if (NsToSeconds(t - pose_reported_since) + 1e-9 < dwell) return;
    pose_degraded = pose_reported;
    if (pose_degraded) {
      reactions.OnPoseDegraded(t, teleop);
    } else if (reactions.pose_hold()) {
      reactions.OnPoseRecovered(t, action.has_value());
    } else {
      ctx.log->Emit(t, "pose_recovered").Add("reaction", std::string("none"));
    }
  }

  std::optional<MacroResult> Step(SimTimeNs t) {
    UpdatePoseHealth(t);
    if (teleop) {
      reactions.StepTeleop(t, teleop_v);
      md_m = -1.0;
      return std::nullopt;
    }
    if (reactions.pose_hold()) {
      reactions.StepPoseHold(t);
      return std::nullopt;
    }
    if (pending_result) {
      ctx.SendHold(0.0);
      return TakeResult();
    }
    if (!action) {
      if (!ctx.have_ref) ctx.hold_pose = ctx.Pose();
      ctx.SendHold(ctx.State().mode == ControlMode::kDocked ? ctx.opt.contact_force_N : 0.0);
      UpdateRequiredClearance(t);
      return std::nullopt;
    }
    return RunQueue(t);
  }
};

PlanSupervisor::PlanSupervisor(const mapping::VoxelGrid* grid, const Aabb& bounds, VehicleInterface* vehicle,
                               EventLog* log, const PlanSupervisorOptions& options) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
  impl_ = std::make_unique<Impl>(grid, bounds, vehicle, log, options);
}
PlanSupervisor::~PlanSupervisor() = default;

void PlanSupervisor::Start(SimTimeNs /*t*/, const MacroAction& action) {
  Impl& d = *impl_;
  ASV_CHECK(!d.action.has_value(), "PlanSupervisor::Start while a macro-action runs");
  d.action = action;
  d.ctx.micros.clear();
  d.ctx.micro_started = false;
  d.ctx.looked_at.clear();
  d.ctx.descent_replans = 0;
  d.ctx.keep_outs = 0;
  d.ctx.stepped_back_for.clear();
  d.ctx.map.ClearKeptOut();
  d.pending_result.reset();
  for (auto& m : ExpandMacro(action, d.ctx.Pose(), d.ctx.bounds, ExpansionFrom(d.ctx.opt))) d.ctx.micros.push_back(m);
}

void PlanSupervisor::Cancel(SimTimeNs t, const std::string& why) {
  Impl& d = *impl_;
  if (!d.action) return;
  d.ctx.log->Emit(t, "macro_cancelled").Add("action_id", std::int64_t{d.action->id}).Add("reason", why);
  d.ctx.micros.clear();
  d.ctx.ClearTrajectory();
  d.ctx.micro_started = false;
  d.action.reset();
  d.pending_result.reset();
  // Brake: hold where the vehicle is now (the controller absorbs the motion).
  const VehicleState s = d.ctx.State();
  d.ctx.hold_pose = d.ctx.Pose();
  d.ctx.RestAt(d.ctx.hold_pose);
  d.ctx.have_ref = true;
  if (s.mode != ControlMode::kLanded && s.mode != ControlMode::kDocked) d.ctx.RequestMode(t, ControlMode::kHover);
}

void PlanSupervisor::SetTeleop(SimTimeNs t, bool on) {
  Impl& d = *impl_;
  if (d.teleop == on) return;
  d.teleop = on;
  d.teleop_v.setZero();
  d.ctx.RequestMode(t, on ? ControlMode::kTeleop : ControlMode::kHover);
  if (on) {
    d.reactions.StartTeleop(t);
  } else {
    d.ctx.hold_pose = d.ctx.Pose();
    d.ctx.RestAt(d.ctx.hold_pose);
  }
}

void PlanSupervisor::SetTeleopVelocity(const Eigen::Vector4d& v) { impl_->teleop_v = v; }

void PlanSupervisor::SetSpeedLimits(double vmin, double vmax) {
  impl_->ctx.opt.speed_min_mps = vmin;
  impl_->ctx.opt.speed_max_mps = vmax;
}

void PlanSupervisor::OnMapUpdated(SimTimeNs t) {
  Impl& d = *impl_;
  if (!d.reactions.pose_hold()) d.ctx.NoteView();
  if (d.teleop || d.reactions.pose_hold() || !d.action) return;
  if (auto e = d.reactions.OnMapUpdated(t)) d.Apply(t, std::move(*e));
}

void PlanSupervisor::SetPoseDegraded(SimTimeNs t, bool reported) {
  Impl& d = *impl_;
  if (reported != d.pose_reported) {
    d.pose_reported = reported;
    d.pose_reported_since = t;
  }
  if (!reported) d.reactions.NoteGoodPose(t, d.ctx.Pose());
  d.UpdatePoseHealth(t);
}

void PlanSupervisor::SetVisionMeasuring(bool measuring) { impl_->ctx.vision_measuring = measuring; }

bool PlanSupervisor::pose_degraded() const { return impl_->pose_degraded; }

std::optional<MacroResult> PlanSupervisor::Step(SimTimeNs t) { return impl_->Step(t); }

bool PlanSupervisor::busy() const { return impl_->action.has_value(); }
double PlanSupervisor::required_clearance_m() const { return impl_->md_m; }
const SupervisorStats& PlanSupervisor::stats() const { return impl_->ctx.stats; }
Path PlanSupervisor::current_path() const { return impl_->ctx.traj_path; }

}  // namespace asv::executive
