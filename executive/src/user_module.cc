#include "asv/executive/user_module.h"

#include <cmath>

#include <fmt/format.h>

#include "asv/core/pose.h"

namespace asv::executive {

Goal MakeGoal(CommandKind kind, const std::vector<double>& v, double standoff_m, double scan_step_m) {
  Goal g;
  g.args.standoff_m = standoff_m;
  g.args.scan_step_m = scan_step_m;
  switch (kind) {
    case CommandKind::kTakeOff: g.kind = GoalKind::kTakeOff; break;
    case CommandKind::kLand: g.kind = GoalKind::kLand; break;
    case CommandKind::kHover: g.kind = GoalKind::kHover; break;
    case CommandKind::kHome: g.kind = GoalKind::kReturnHome; break;
    case CommandKind::kGoTo:
    case CommandKind::kInspect:
      g.kind = kind == CommandKind::kGoTo ? GoalKind::kGoTo : GoalKind::kInspect;
      g.args.pose.p = Eigen::Vector3d(v[0], v[1], v[2]);
      g.args.pose.yaw_rad = WrapAngle(DegToRad(v[3]));
      break;
    case CommandKind::kVisualInspect:
      g.kind = GoalKind::kVisualInspect;
      g.args.surface_center = Eigen::Vector3d(v[0], v[1], v[2]);
      g.args.surface_normal = Eigen::Vector3d(v[3], v[4], v[5]).normalized();
      g.args.surface_width_m = v[6];
      g.args.surface_height_m = v[7];
      break;
    case CommandKind::kPhysicalInspect:
      g.kind = GoalKind::kPhysicalInspect;
      g.args.line_start = Eigen::Vector3d(v[0], v[1], v[2]);
      g.args.line_end = Eigen::Vector3d(v[3], v[4], v[5]);
      break;
    default: break;
  }
  return g;
}

UserModule::UserModule(std::vector<UserCommand> script, EventLog* log, double standoff_m, double scan_step_m)
    : script_(std::move(script)), log_(log), standoff_m_(standoff_m), scan_step_m_(scan_step_m) {}

void UserModule::Push(std::string line) {
  std::lock_guard<std::mutex> lock(mu_);
  typed_.push_back(std::move(line));
}

bool UserModule::Apply(SimTimeNs t, const UserCommand& c, TaskPlanner* tp, UserEffects* fx, std::string* why) {
  switch (c.kind) {
    case CommandKind::kTakeOff:
    case CommandKind::kLand:
    case CommandKind::kHover:
    case CommandKind::kHome:
    case CommandKind::kGoTo:
    case CommandKind::kInspect:
    case CommandKind::kVisualInspect:
    case CommandKind::kPhysicalInspect:
      if (tp->teleop()) {
        *why = "the user holds manual control; 'teleop off' first";
        return false;
      }
      tp->PostGoal(t, MakeGoal(c.kind, c.values, standoff_m_, scan_step_m_), /*preempt=*/true);
      return true;
    case CommandKind::kSuspend:
      if (tp->suspended()) {
        *why = "already suspended";
        return false;
      }
      tp->Suspend(t);
      return true;
    case CommandKind::kResume:
      if (!tp->suspended()) {
        *why = "nothing is suspended";
        return false;
      }
      tp->Resume(t);
      return true;
    case CommandKind::kAbort: tp->Abort(t); return true;
    case CommandKind::kTeleopOn:
      if (tp->teleop()) {
        *why = "teleoperation is already on";
        return false;
      }
      tp->SetTeleop(t, true);
      fx->teleop_velocity = Eigen::Vector4d::Zero();
      return true;
    case CommandKind::kTeleopOff:
      if (!tp->teleop()) {
        *why = "teleoperation is not on";
        return false;
      }
      tp->SetTeleop(t, false);
      return true;
    case CommandKind::kTeleopVel:
      if (!tp->teleop()) {
        *why = "velocity commands need 'teleop on' first";
        return false;
      }
      fx->teleop_velocity = Eigen::Vector4d(c.values[0], c.values[1], c.values[2], DegToRad(c.values[3]));
      return true;
    case CommandKind::kSpeed: fx->speed_limits = std::make_pair(c.values[0], c.values[1]); return true;
  }
  return false;
}

UserEffects UserModule::Poll(SimTimeNs t, TaskPlanner* tp) {
  UserEffects fx;
  std::vector<std::pair<std::optional<UserCommand>, std::string>> due;
  while (next_ < script_.size() && script_[next_].t <= t) {
    due.emplace_back(script_[next_], "");
    ++next_;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    while (!typed_.empty()) {
      auto c = ParseCommand(typed_.front());
      if (c.ok()) {
        c->t = t;
        due.emplace_back(*c, "");
      } else {
        due.emplace_back(std::nullopt, typed_.front() + "\x1f" + c.status().message());
      }
      typed_.pop_front();
    }
  }
  for (auto& [cmd, bad] : due) {
    if (!cmd) {
      const size_t sep = bad.find('\x1f');
      ++rejected_;
      log_->Emit(t, "user_command_rejected").Add("command", bad.substr(0, sep)).Add("reason", bad.substr(sep + 1));
      continue;
    }
    std::string why;
    const bool ok = Apply(t, *cmd, tp, &fx, &why);
    Event& e = log_->Emit(t, ok ? "user_command" : "user_command_rejected").Add("command", cmd->text);
    if (cmd->line) e.Add("line", std::int64_t{cmd->line});
    if (!ok) {
      ++rejected_;
      e.Add("reason", why);
    }
  }
  return fx;
}

}  // namespace asv::executive
