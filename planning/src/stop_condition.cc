#include "asv/planning/stop_condition.h"

namespace asv::planning {

const char* StopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "none";
    case StopReason::kTimeout: return "timeout";
    case StopReason::kCancelled: return "cancelled";
    case StopReason::kCostThreshold: return "cost_threshold";
  }
  return "none";
}

StopCondition StopCondition::Timeout(double timeout_s) {
  StopCondition c;
  c.WithTimeout(timeout_s);
  return c;
}

StopCondition& StopCondition::WithDeadline(Clock::time_point deadline) {
  if (deadline < deadline_) deadline_ = deadline;
  return *this;
}

StopCondition& StopCondition::WithTimeout(double timeout_s) {
  // Budgets beyond a day are treated as none (avoids time_point overflow).
  if (!(timeout_s < 86400.0)) return *this;
  const auto d = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(timeout_s < 0.0 ? 0.0 : timeout_s));
  return WithDeadline(Clock::now() + d);
}

StopCondition& StopCondition::WithStopToken(std::stop_token token) {
  token_ = std::move(token);
  return *this;
}

StopCondition& StopCondition::WithCancelFlag(const std::atomic<bool>* flag) {
  cancel_flag_ = flag;
  return *this;
}

StopCondition& StopCondition::WithCostThreshold(double threshold) {
  cost_threshold_ = threshold;
  return *this;
}

bool StopCondition::Expired() const {
  if (token_.stop_requested()) return true;
  if (cancel_flag_ != nullptr && cancel_flag_->load(std::memory_order_relaxed)) return true;
  return deadline_ != Clock::time_point::max() && Clock::now() >= deadline_;
}

StopReason StopCondition::Check(double best_cost) const {
  if (token_.stop_requested()) return StopReason::kCancelled;
  if (cancel_flag_ != nullptr && cancel_flag_->load(std::memory_order_relaxed)) {
    return StopReason::kCancelled;
  }
  // Algorithm 1 iterates while pathCost >= threshold.
  if (best_cost < cost_threshold_) return StopReason::kCostThreshold;
  if (deadline_ != Clock::time_point::max() && Clock::now() >= deadline_) {
    return StopReason::kTimeout;
  }
  return StopReason::kNone;
}

double StopCondition::RemainingSeconds() const {
  if (deadline_ == Clock::time_point::max()) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(deadline_ - Clock::now()).count();
}

}  // namespace asv::planning
