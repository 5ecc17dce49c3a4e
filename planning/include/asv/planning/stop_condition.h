// A combined stop condition for anytime planning: time budget OR cancel request
// OR cost threshold reached, like OMPL's PlannerTerminationCondition (the paper's
// Refine_RRT stops on timeout, interrupt or cost threshold, Algorithm 1). It is a
// value: copy it, tighten it (Earlier), add a cancel source. The cancel sources
// are std::stop_token or a std::atomic<bool> owned by the caller, so another
// thread may cancel at any time; checks are lock-free.
#pragma once

#include <atomic>
#include <chrono>
#include <limits>
#include <stop_token>

namespace asv::planning {

enum class StopReason { kNone, kTimeout, kCancelled, kCostThreshold };
const char* StopReasonName(StopReason r);

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  // Never stops by itself (add a budget, a cancel source or a threshold).
  StopCondition() = default;
  // Stops `timeout_s` seconds of wall-clock time from now.
  static StopCondition Timeout(double timeout_s);

  StopCondition& WithDeadline(Clock::time_point deadline);
  // The earlier of the current deadline and now + timeout_s.
  StopCondition& WithTimeout(double timeout_s);
  StopCondition& WithStopToken(std::stop_token token);
  // `flag` must outlive every copy of this condition (the caller owns it).
  StopCondition& WithCancelFlag(const std::atomic<bool>* flag);
  // Stop once a path of cost < threshold exists (Algorithm 1: pathCost >= threshold
  // keeps iterating).
  StopCondition& WithCostThreshold(double threshold);

  // Why to stop now given the best cost found so far (+inf: none yet); kNone to go on.
  StopReason Check(double best_cost = std::numeric_limits<double>::infinity()) const;
  bool ShouldStop(double best_cost = std::numeric_limits<double>::infinity()) const {
    return Check(best_cost) != StopReason::kNone;
  }
  // True when time or cancel says stop (ignores the cost threshold): for inner
  // loops that have no cost yet.
  bool Expired() const;

  Clock::time_point deadline() const { return deadline_; }
  double cost_threshold() const { return cost_threshold_; }
  // Seconds left before the deadline (may be negative; +inf without one).
  double RemainingSeconds() const;

 private:
  Clock::time_point deadline_ = Clock::time_point::max();
  std::stop_token token_;
  const std::atomic<bool>* cancel_flag_ = nullptr;
  double cost_threshold_ = -std::numeric_limits<double>::infinity();
};

}  // namespace asv::planning
