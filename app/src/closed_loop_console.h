// The live side of a closed-loop run: events.jsonl written as events occur, and
// the `--interactive` console.
//
// EventStream appends each new event of the log to DIR/events.jsonl (the run's
// staging folder) as one line, flushed, so `tail -f` follows a mission; the
// lines are EventJsonLine's, the same bytes WriteRunOutputs writes at the end.
//
// RunConsole reads standard input on its own thread. `help` prints the
// commands; `quit` or the end of input ends the run (the loop polls Deliver);
// any other line goes to the user module. The loop's thread calls Answer after
// each executive cycle: for every user command of that cycle one line on
// stdout, flushed: the simulated time, accepted or rejected (why), and what the
// task planner did (the macro-action it started, suspended, manual control,
// idle, or the plan it keeps).
#pragma once

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "asv/core/status.h"
#include "asv/executive/beliefs.h"
#include "asv/executive/events.h"

namespace asv::executive {
class TaskPlanner;
class UserModule;
}  // namespace asv::executive

namespace asv::app {

class EventStream {
 public:
  EventStream() = default;
  EventStream(const EventStream&) = delete;
  EventStream& operator=(const EventStream&) = delete;
  ~EventStream();
  // IoError naming the file when it cannot be created.
  Status Open(const std::filesystem::path& file);
  // Writes the events of `log` not written yet (nothing before Open).
  void Append(const executive::EventLog& log);

 private:
  std::FILE* f_ = nullptr;
  std::size_t written_ = 0;
};

// The console's help text (the user module's commands, help and quit).
const char* ConsoleHelp();

class RunConsole {
 public:
  // Starts the reader thread. It is detached (a blocked read of a terminal
  // cannot be cancelled) and owns its share of the console's state, so it may
  // outlive the run. Call once.
  void Start();
  // Hands the lines typed since the last call to `us`. Returns true once `quit`
  // was typed or the input ended and every line before it has been handed over
  // (by this call or an earlier one).
  bool Deliver(executive::UserModule* us);
  // "quit" or "end of input".
  std::string end_reason() const;
  // One answer line per user command in log.events()[from, end).
  void Answer(const executive::EventLog& log, std::size_t from, const executive::TaskPlanner& tp,
              const executive::Beliefs& b) const;

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

}  // namespace asv::app
