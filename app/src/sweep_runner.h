// Runs one shard of a campaign (`asv sweep`): each run is an `asv run` child
// process (fork + exec of `program`) writing DIR/<run-id>/, at most `jobs` at a
// time, in campaign order.
//
// Resuming: a run whose DIR/<run-id>/report.json parses and whose status is not
// "interrupted" is complete and skipped. Any other run is redone: its stale
// staging folders (DIR/.<run-id>.tmp-<pid>, left by a killed `asv run`) are
// removed and an existing DIR/<run-id>/ (an interrupted run's) is replaced with
// --force. `asv run` builds its folder under a staging name inside DIR and renames
// it when complete, so DIR/<run-id>/ is either absent or whole.
// Each run's standard output and error go to DIR/logs/<run-id>.log.
// DIR/campaign.json lists the campaign's runs (every shard writes the same
// file); a DIR whose campaign.json lists other runs is refused.
// On SIGINT / SIGTERM (asv/core/interrupt.h, polled) the children get SIGTERM,
// write their reports as "interrupted" and the sweep returns after they end;
// if the sweep process dies, its children get SIGTERM too (PR_SET_PDEATHSIG).
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

#include "asv/core/status.h"
#include "sweep_campaign.h"
#include "sweep_shard.h"

namespace asv::app {

struct SweepOptions {
  std::filesystem::path out_dir;
  ShardSpec shard;
  int jobs = 1;                // child processes at a time, >= 1
  std::string program;         // the `asv` binary to exec (the command passes /proc/self/exe)
  std::FILE* progress = stderr;  // one line per finished run; nullptr: none
};

struct SweepOutcome {
  int total = 0;      // runs in this shard
  int skipped = 0;    // complete before the sweep started
  int completed = 0;  // ran now and left a complete report
  int mission_failures = 0;  // complete, success false (counted in completed or skipped)
  int errors = 0;     // ran now and left no complete report (crash, bad input, interrupt)
  bool interrupted = false;
};

// Whether DIR/<id>/report.json is a complete run's report (see above).
bool RunIsComplete(const std::filesystem::path& run_dir);

// InvalidInput when out_dir holds another campaign; IoError when it cannot be
// written. A run's failure is counted, not an error.
Result<SweepOutcome> RunSweep(const Campaign& campaign, const SweepOptions& options);

}  // namespace asv::app
