// `asv sweep merge`: the reports of a campaign's runs, from one or more sweep
// folders (shards may have written to one shared folder or to one each),
// summarised per scenario and mode.
//
// summary.json:
//   runs           run reports found plus runs listed in a campaign.json without one
//   complete       runs with a complete report (sweep_runner.h, RunIsComplete)
//   wall_clock_metrics  names of the metrics measured in wall-clock time (they
//                  differ between two executions of the same campaign; everything
//                  else is a function of the reports' simulated content)
//   groups         one per (scenario, perception, pose, faults), sorted by them:
//                  runs, successes, collision_runs (runs with a collision),
//                  collisions (their sum), run_ids, and `metrics`: for every
//                  top-level number of report.json but `seed`, {n, mean, std,
//                  min, max} over the complete runs where it is a number (std:
//                  the sample standard deviation, 0 for one run), and
//                  `values`: the per-run numbers (run-id order) of the
//                  DistributionMetrics present (the box plots of summary.html)
//   failing_runs   every run that did not succeed: id, scenario, mode, status
//                  (report.json's, "interrupted", or "no report")
// The runs are taken in run-id order whatever folder they are in, so the sums
// are the same floating-point operations for a sharded and an unsharded sweep.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "asv/core/status.h"

namespace asv::app {

// {n, mean, std, min, max} of `v` (std: the sample standard deviation, 0 for
// one value). Precondition: `v` is not empty.
nlohmann::json MetricStats(const std::vector<double>& v);

// te_s, lp_m, nr, ate_rmse_m.
const std::vector<std::string>& DistributionMetrics();

// InvalidInput naming the folder when one is not a folder, when one run id is
// in two folders, or when the folders hold no run report at all.
Result<nlohmann::json> MergeSweepFolders(const std::vector<std::filesystem::path>& dirs);

// summary.md: the success table, one metrics table per group (mean / STD / max
// / min, the paper's layout) and the failing runs.
std::string SummaryMarkdown(const nlohmann::json& summary);

// The mode of a report: "<perception>/<pose>" and, with faults,
// " <kind>:<start>:<duration>" joined with '+'.
std::string ReportMode(const nlohmann::json& report);

}  // namespace asv::app
