// The User module (US, paper section 1): delivers the user's goals and
// interventions to the task planner at their simulated time. Sources: a
// script of timed commands and an interactive queue (fed from stdin by the app
// on its own thread; Push is thread-safe, everything else runs on the loop).
// Goals preempt the current task; suspend / resume / abort / teleop go to the
// task planner; teleop velocities and speed limits are handed to the caller
// (plan supervisor / teleoperation). A command that does not apply now (e.g.
// velocities while not teleoperating) is rejected with a message and an event,
// and the mission goes on undisturbed.
#pragma once

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/executive/command_script.h"
#include "asv/executive/events.h"
#include "asv/executive/task_planner.h"

namespace asv::executive {

// What a command asks of the layers below the task planner.
struct UserEffects {
  // Teleoperation velocity in W (m/s) and yaw rate (rad/s).
  std::optional<Eigen::Vector4d> teleop_velocity;
  // New speed limits (m/s).
  std::optional<std::pair<double, double>> speed_limits;
};

class UserModule {
 public:
  // `log` must outlive the module. `standoff_m` / `scan_step_m` are the
  // defaults for vinspect / pinspect goals.
  UserModule(std::vector<UserCommand> script, EventLog* log, double standoff_m = 0.50,
             double scan_step_m = 0.50);

  // Thread-safe: a line typed by the user; parsed when the loop polls.
  void Push(std::string line);

  // Delivers every command due at time t (script commands with time <= t, then
  // typed lines) to `tp`; returns what the lower layers must apply.
  UserEffects Poll(SimTimeNs t, TaskPlanner* tp);

  // Applies one command now (false when rejected; the reason is in `why`).
  bool Apply(SimTimeNs t, const UserCommand& c, TaskPlanner* tp, UserEffects* fx, std::string* why);

  bool ScriptDone() const { return next_ >= script_.size(); }
  int rejected() const { return rejected_; }

 private:
  std::vector<UserCommand> script_;
  size_t next_ = 0;
  EventLog* log_;
  double standoff_m_, scan_step_m_;
  std::mutex mu_;
  std::deque<std::string> typed_;  // guarded by mu_
  int rejected_ = 0;
};

// Goal for a mission task of a scenario kind, used by the runner.
Goal MakeGoal(CommandKind kind, const std::vector<double>& values, double standoff_m, double scan_step_m);

}  // namespace asv::executive
