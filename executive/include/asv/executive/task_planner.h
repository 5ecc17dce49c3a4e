// The task planner (TP): a PRS-like BDI execution cycle (paper section 1.1,
// after Ingrand, Georgeff and Rao). It holds beliefs, pending goals, a method
// library and intentions as stacks of goal frames, and an event queue fed by the
// user module (goals, suspend / resume / abort, teleoperation), the plan
// supervisor (macro-action results) and itself. Each Cycle() drains the queue,
// commits to one pending goal when it has no intention, selects an applicable
// method for the goal on top of the intention stack, and expands the body until
// the next macro-action, which it hands to the plan supervisor. When a
// macro-action fails, the method that issued it fails and the planner selects an
// alternative applicable method for that goal from the current state (failures
// climb the stack when a goal has no method left). User interventions preempt
// the current intention; after suspend or teleoperation the planner re-expands
// the interrupted goal from the current state (sliding autonomy).
// Single-threaded: call from the closed-loop thread.
#pragma once

#include <deque>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/time.h"
#include "asv/core/waypoint.h"
#include "asv/executive/beliefs.h"
#include "asv/executive/events.h"
#include "asv/executive/method_library.h"

namespace asv::executive {

// Arguments of a goal, bound when it is posted. World frame, metres, radians.
struct GoalArgs {
  Waypoint pose;  // GoTo / Inspect: the pose to reach (Inspect: facing the target)
  // VisualInspect: the surface (centre, outward unit normal, width along the
  // horizontal in-surface axis, height along z).
  Eigen::Vector3d surface_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d surface_normal = Eigen::Vector3d::UnitX();
  double surface_width_m = 0.0, surface_height_m = 0.0;
  // PhysicalInspect: the line on the surface to slide along in contact.
  Eigen::Vector3d line_start = Eigen::Vector3d::Zero(), line_end = Eigen::Vector3d::Zero();
  double standoff_m = 0.50;   // approach distance from the surface
  double scan_step_m = 0.50;  // raster step of the visual scan
};

struct Goal {
  GoalKind kind = GoalKind::kHover;
  GoalArgs args;
  std::string origin = "user";  // "mission" or "user"
};

// One macro-action handed to the plan supervisor.
struct MacroAction {
  int id = 0;  // unique per planner; results refer to it
  MacroKind kind = MacroKind::kHover;
  GoalKind goal = GoalKind::kHover;  // the goal whose method issued it
  std::string method;
  GoalArgs args;  // target already resolved (TargetSource::kHome -> home pose)
  StepMode mode = StepMode::kNormal;
};

// What the plan supervisor must do after a cycle.
struct Decision {
  bool cancel_current = false;  // stop the running macro-action (brake to hover)
  std::optional<MacroAction> start;
};

enum class GoalOutcomeKind { kAchieved, kFailed, kPreempted, kAborted };
struct GoalOutcome {
  int goal_id = 0;
  Goal goal;
  GoalOutcomeKind kind = GoalOutcomeKind::kAchieved;
  std::string reason;
  SimTimeNs t = 0;
};

class TaskPlanner {
 public:
  // `library` and `log` must outlive the planner.
  TaskPlanner(const MethodLibrary* library, EventLog* log);

  // Event sources. Goals from the user preempt the current intention when
  // `preempt` is true (the user's new task), else they queue behind it.
  int PostGoal(SimTimeNs t, const Goal& goal, bool preempt);
  void Suspend(SimTimeNs t);
  void Resume(SimTimeNs t);
  void Abort(SimTimeNs t);
  void SetTeleop(SimTimeNs t, bool on);
  // Plan supervisor: the result of macro-action `action_id` (stale ids of
  // cancelled actions are ignored).
  void ReportResult(SimTimeNs t, int action_id, bool success, const std::string& message);

  // One deliberation cycle. `vehicle` gives landed / docked / pose (the planner
  // adds its own suspended / teleop flags).
  Decision Cycle(SimTimeNs t, const Beliefs& vehicle);

  // No intention, nothing pending, nothing running.
  bool Idle() const;
  bool suspended() const { return suspended_; }
  bool teleop() const { return teleop_; }
  const std::vector<GoalOutcome>& outcomes() const { return outcomes_; }
  // The macro-actions the current intention would still issue from `b` (the
  // running one first), assuming every action succeeds; for display.
  std::vector<std::string> PreviewPlan(const Beliefs& b) const;
  std::optional<int> running_action() const { return running_; }

 private:
  struct Frame {
    Frame(GoalKind g, const GoalArgs& a) : goal(g), args(a) {}
    GoalKind goal;
    GoalArgs args;
    const Method* method = nullptr;  // null: not selected yet
    size_t next_step = 0;
    std::set<const Method*> failed;  // methods that failed for this goal instance
  };
  struct Intention {
    int goal_id = 0;
    Goal goal;
    std::vector<Frame> stack;
  };
  struct QueuedEvent {
    enum Kind { kGoal, kResult, kSuspend, kResume, kAbort, kTeleopOn, kTeleopOff };
    QueuedEvent(Kind k, SimTimeNs time) : kind(k), t(time) {}
    Kind kind;
    SimTimeNs t = 0;
    int goal_id = 0;
    Goal goal;
    bool preempt = false;
    int action_id = 0;
    bool success = false;
    std::string message;
  };

  void Handle(const QueuedEvent& e, Decision* d);
  void FailTop(SimTimeNs t, const std::string& why);
  void Finish(SimTimeNs t, GoalOutcomeKind kind, const std::string& reason);
  // Expands the current intention up to its next macro-action.
  void Expand(SimTimeNs t, const Beliefs& b, Decision* d);
  // Resets the frames of the current intention so the goal on top is expanded
  // again from the current state (resume after suspend / teleop).
  void RestartTopGoal(SimTimeNs t, const std::string& why);

  const MethodLibrary* library_;
  EventLog* log_;
  std::deque<QueuedEvent> queue_;
  std::deque<std::pair<int, Goal>> pending_;
  std::optional<Intention> intention_;
  std::optional<int> running_;
  std::optional<MacroAction> running_action_;
  std::vector<GoalOutcome> outcomes_;
  bool suspended_ = false;
  bool teleop_ = false;
  int next_goal_id_ = 1;
  int next_action_id_ = 1;
  Waypoint home_;
  bool home_set_ = false;
};

}  // namespace asv::executive
