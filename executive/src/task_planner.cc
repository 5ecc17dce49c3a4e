#include "asv/executive/task_planner.h"

#include <fmt/format.h>

#include "asv/core/check.h"

namespace asv::executive {

namespace {

// Bound on expansion steps per cycle: the goal graph is acyclic (checked on
// load) so expansion terminates; this guards against a logic error only.
constexpr int kMaxExpansionsPerCycle = 256;

std::string_view OutcomeName(GoalOutcomeKind k) {
  switch (k) {
    case GoalOutcomeKind::kAchieved: return "achieved";
    case GoalOutcomeKind::kFailed: return "failed";
    case GoalOutcomeKind::kPreempted: return "preempted";
    case GoalOutcomeKind::kAborted: return "aborted";
  }
  return "?";
}

// Effects of a macro-action on the beliefs, for PreviewPlan.
void ApplyEffect(MacroKind k, Beliefs* b) {
  switch (k) {
    case MacroKind::kTakeOff: b->landed = false; break;
    case MacroKind::kLand: b->landed = true; b->docked = false; break;
    case MacroKind::kDock: b->docked = true; break;
    case MacroKind::kUndock: b->docked = false; break;
    default: break;
  }
}

}  // namespace

TaskPlanner::TaskPlanner(const MethodLibrary* library, EventLog* log) : library_(library), log_(log) {
  ASV_CHECK(library_ != nullptr && log_ != nullptr, "TaskPlanner needs a library and a log");
}

int TaskPlanner::PostGoal(SimTimeNs t, const Goal& goal, bool preempt) {
  QueuedEvent e{QueuedEvent::kGoal, t};
  e.goal_id = next_goal_id_++;
  e.goal = goal;
  e.preempt = preempt;
  queue_.push_back(e);
  return e.goal_id;
}
void TaskPlanner::Suspend(SimTimeNs t) { queue_.emplace_back(QueuedEvent::kSuspend, t); }
void TaskPlanner::Resume(SimTimeNs t) { queue_.emplace_back(QueuedEvent::kResume, t); }
void TaskPlanner::Abort(SimTimeNs t) { queue_.emplace_back(QueuedEvent::kAbort, t); }
void TaskPlanner::SetTeleop(SimTimeNs t, bool on) {
  queue_.emplace_back(on ? QueuedEvent::kTeleopOn : QueuedEvent::kTeleopOff, t);
}
void TaskPlanner::ReportResult(SimTimeNs t, int action_id, bool success, const std::string& message) {
  QueuedEvent e{QueuedEvent::kResult, t};
  e.action_id = action_id;
  e.success = success;
  e.message = message;
  queue_.push_back(e);
}

bool TaskPlanner::Idle() const { return !intention_ && pending_.empty() && !running_ && queue_.empty(); }

void TaskPlanner::Finish(SimTimeNs t, GoalOutcomeKind kind, const std::string& reason) {
  ASV_CHECK(intention_.has_value(), "Finish without an intention");
  GoalOutcome o{intention_->goal_id, intention_->goal, kind, reason, t};
  log_->Emit(t, "goal_end")
      .Add("goal_id", std::int64_t{o.goal_id})
      .Add("goal", std::string(GoalName(o.goal.kind)))
      .Add("outcome", std::string(OutcomeName(kind)))
      .Add("reason", reason);
  outcomes_.push_back(std::move(o));
  intention_.reset();
}

void TaskPlanner::Handle(const QueuedEvent& e, Decision* d) {
  switch (e.kind) {
    case QueuedEvent::kGoal:
      log_->Emit(e.t, "goal_posted")
          .Add("goal_id", std::int64_t{e.goal_id})
          .Add("goal", std::string(GoalName(e.goal.kind)))
          .Add("origin", e.goal.origin)
          .Add("preempt", e.preempt);
      if (e.preempt && intention_) {
        if (running_) d->cancel_current = true;
        running_.reset();
        running_action_.reset();
        Finish(e.t, GoalOutcomeKind::kPreempted, fmt::format("preempted by goal {}", e.goal_id));
        pending_.emplace_front(e.goal_id, e.goal);
        suspended_ = false;  // a new task from the user supersedes a suspension
      } else if (e.preempt) {
        pending_.emplace_front(e.goal_id, e.goal);
        suspended_ = false;
      } else {
        pending_.emplace_back(e.goal_id, e.goal);
      }
      break;
    case QueuedEvent::kResult:
      if (!running_ || *running_ != e.action_id) {
        log_->Emit(e.t, "stale_result").Add("action_id", std::int64_t{e.action_id});
        break;
      }
      running_.reset();
      running_action_.reset();
      if (!intention_) break;
      if (e.success) {
        ++intention_->stack.back().next_step;
      } else {
        FailTop(e.t, e.message);
      }
      break;
    case QueuedEvent::kSuspend:
    case QueuedEvent::kTeleopOn: {
      const bool teleop = e.kind == QueuedEvent::kTeleopOn;
      if (running_) d->cancel_current = true;
      running_.reset();
      running_action_.reset();
      if (teleop) teleop_ = true;
      else suspended_ = true;
      log_->Emit(e.t, teleop ? "teleop_on" : "suspended")
          .Add("has_intention", intention_.has_value());
      break;
    }
    case QueuedEvent::kResume:
    case QueuedEvent::kTeleopOff: {
      const bool teleop = e.kind == QueuedEvent::kTeleopOff;
      if (teleop) {
        if (!teleop_) break;
        teleop_ = false;
      } else {
        if (!suspended_) break;
        suspended_ = false;
      }
      log_->Emit(e.t, teleop ? "teleop_off" : "resumed").Add("has_intention", intention_.has_value());
      if (intention_ && !suspended_ && !teleop_) {
        RestartTopGoal(e.t, teleop ? "autonomy restored" : "resumed");
      }
      break;
    }
    case QueuedEvent::kAbort:
      if (running_) d->cancel_current = true;
      running_.reset();
      running_action_.reset();
      suspended_ = false;
      teleop_ = false;
      if (intention_) Finish(e.t, GoalOutcomeKind::kAborted, "aborted by the user");
      while (!pending_.empty()) {
        log_->Emit(e.t, "goal_dropped").Add("goal_id", std::int64_t{pending_.front().first});
        pending_.pop_front();
      }
      log_->Emit(e.t, "aborted");
      break;
  }
}

void TaskPlanner::RestartTopGoal(SimTimeNs t, const std::string& why) {
  // Replan from the current state: the goal that was being executed is
  // expanded again, its method re-selected with the beliefs of now. Frames above
  // it (sub-goals) are dropped; failures recorded so far stay recorded.
  Frame& top = intention_->stack.back();
  top.method = nullptr;
  top.next_step = 0;
  log_->Emit(t, "task_replan").Add("goal", std::string(GoalName(top.goal))).Add("reason", why);
}

void TaskPlanner::FailTop(SimTimeNs t, const std::string& why) {
  Frame& top = intention_->stack.back();
  if (top.method) {
    top.failed.insert(top.method);
    log_->Emit(t, "method_failed")
        .Add("goal", std::string(GoalName(top.goal)))
        .Add("method", top.method->name)
        .Add("reason", why);
  }
  top.method = nullptr;
  top.next_step = 0;
}

void TaskPlanner::Expand(SimTimeNs t, const Beliefs& b, Decision* d) {
  for (int guard = 0; guard < kMaxExpansionsPerCycle; ++guard) {
    if (!intention_) {
      if (pending_.empty()) return;
      auto [id, goal] = pending_.front();
      pending_.pop_front();
      intention_ = Intention{id, goal, {Frame(goal.kind, goal.args)}};
      log_->Emit(t, "goal_committed").Add("goal_id", std::int64_t{id}).Add("goal", std::string(GoalName(goal.kind)));
      continue;
    }
    if (intention_->stack.empty()) {
      Finish(t, GoalOutcomeKind::kAchieved, "all methods completed");
      continue;
    }
    Frame& top = intention_->stack.back();
    if (!top.method) {
      for (const Method* m : library_->MethodsFor(top.goal)) {
        if (top.failed.count(m) || !m->context.Holds(b)) continue;
        top.method = m;
        top.next_step = 0;
        break;
      }
      if (!top.method) {
        const std::string why = fmt::format("no applicable method left for {}", GoalName(top.goal));
        log_->Emit(t, "no_method").Add("goal", std::string(GoalName(top.goal)));
        intention_->stack.pop_back();
        if (intention_->stack.empty()) {
          Finish(t, GoalOutcomeKind::kFailed, why);
        } else {
          FailTop(t, why);
        }
        continue;
      }
      log_->Emit(t, "method_selected")
          .Add("goal", std::string(GoalName(top.goal)))
          .Add("method", top.method->name)
          .Add("context", top.method->context.ToString());
    }
    if (top.next_step >= top.method->body.size()) {
      log_->Emit(t, "goal_achieved").Add("goal", std::string(GoalName(top.goal))).Add("method", top.method->name);
      intention_->stack.pop_back();
      if (!intention_->stack.empty()) ++intention_->stack.back().next_step;
      continue;
    }
    const MethodStep& step = top.method->body[top.next_step];
    GoalArgs args = top.args;
    if (step.target == TargetSource::kHome) args.pose = home_;
    if (step.is_goal) {
      intention_->stack.push_back(Frame(step.goal, args));
      continue;
    }
    MacroAction a;
    a.id = next_action_id_++;
    a.kind = step.action;
    a.goal = top.goal;
    a.method = top.method->name;
    a.args = args;
    a.mode = step.mode;
    running_ = a.id;
    running_action_ = a;
    d->start = a;
    return;
  }
  ASV_CHECK(false, "task planner expansion did not terminate");
}

Decision TaskPlanner::Cycle(SimTimeNs t, const Beliefs& vehicle) {
  if (!home_set_) {
    home_ = vehicle.pose;
    home_set_ = true;
  }
  Decision d;
  while (!queue_.empty()) {
    QueuedEvent e = std::move(queue_.front());
    queue_.pop_front();
    Handle(e, &d);
  }
  if (suspended_ || teleop_ || running_) return d;
  Beliefs b = vehicle;
  b.suspended = suspended_;
  b.teleop = teleop_;
  b.home = home_;
  Expand(t, b, &d);
  return d;
}

std::vector<std::string> TaskPlanner::PreviewPlan(const Beliefs& start) const {
  std::vector<std::string> out;
  if (!intention_) return out;
  Beliefs b = start;
  std::vector<Frame> stack = intention_->stack;
  if (running_action_) {
    out.emplace_back(MacroName(running_action_->kind));
    ApplyEffect(running_action_->kind, &b);
    if (!stack.empty()) ++stack.back().next_step;
  }
  for (int guard = 0; guard < kMaxExpansionsPerCycle && !stack.empty(); ++guard) {
    Frame& top = stack.back();
    if (!top.method) {
      for (const Method* m : library_->MethodsFor(top.goal)) {
        if (!top.failed.count(m) && m->context.Holds(b)) {
          top.method = m;
          break;
        }
      }
      if (!top.method) break;
    }
    if (top.next_step >= top.method->body.size()) {
      stack.pop_back();
      if (!stack.empty()) ++stack.back().next_step;
      continue;
    }
    const MethodStep& s = top.method->body[top.next_step];
    if (s.is_goal) {
      stack.push_back(Frame(s.goal, top.args));
    } else {
      out.emplace_back(MacroName(s.action));
      ApplyEffect(s.action, &b);
      ++top.next_step;
    }
  }
  return out;
}

}  // namespace asv::executive
