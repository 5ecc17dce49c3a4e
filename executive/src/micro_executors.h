// One executor per micro-action kind (micro_action.h): Start begins the front
// micro-action of the supervisor's queue, Step runs it for one control tick.
// The plan supervisor dispatches on the micro-action's kind through
// ExecutorFor, a table, and handles the queue and the macro-action's result.
#pragma once

#include <memory>
#include <string>

#include "asv/core/time.h"
#include "micro_action.h"
#include "supervisor_context.h"

namespace asv::executive {

enum class MicroStatus {
  kRunning,   // started / still running
  kDone,      // finished: the supervisor pops it and starts the next
  kReplaced,  // Start only: the queue's front changed (planned, retried, backed off); start the new front
  kFailed,    // the macro-action fails with the message
};
const char* MicroStatusName(MicroStatus s);

struct MicroOutcome {
  MicroStatus status = MicroStatus::kRunning;
  std::string message;  // kFailed: why
};

class MicroExecutor {
 public:
  virtual ~MicroExecutor() = default;
  // Precondition: !ctx.micros.empty(); starts ctx.micros.front() at t.
  virtual MicroOutcome Start(SupervisorContext& ctx, SimTimeNs t) const = 0;
  // Precondition: the front was started; sends this tick's reference.
  virtual MicroOutcome Step(SupervisorContext& ctx, SimTimeNs t) const = 0;
};

// The executor of a kind (static, stateless: all state is in the context).
const MicroExecutor& ExecutorFor(MicroKind kind);

}  // namespace asv::executive
