// `asv sweep CAMPAIGN.yaml --out DIR [--shard i/N] [--shards N] [--jobs K]`: a
// campaign of closed-loop runs (sweep_campaign.h), this process's shard of it
// (sweep_shard.h) run as `asv run` children (sweep_runner.h).
// `asv sweep merge DIR... --out SUMMARY [--force]`: SUMMARY/summary.json and
// summary.md over the runs of the sweep folders (sweep_merge.h) and
// summary.html (sweep_html.h).
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "asv/core/interrupt.h"
#include "asv/core/io.h"
#include "command.h"
#include "json_text.h"
#include "sweep_campaign.h"
#include "sweep_html.h"
#include "sweep_merge.h"
#include "sweep_runner.h"
#include "sweep_shard.h"

namespace asv::app {

namespace {

// Each run's folder relative to the summary folder (for summary.html's links).
std::map<std::string, std::string> RunLinks(const nlohmann::json& summary, const std::vector<std::filesystem::path>& dirs,
                                            const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> links;
  std::error_code ec;
  const fs::path base = fs::absolute(out, ec).lexically_normal();
  for (const auto& g : summary["groups"]) {
    for (const auto& id : g["run_ids"]) {
      for (const fs::path& d : dirs) {
        const fs::path run = fs::absolute(d / id.get<std::string>(), ec).lexically_normal();
        if (fs::exists(run / "report.json", ec)) {
          links[id.get<std::string>()] = run.lexically_relative(base).generic_string();
          break;
        }
      }
    }
  }
  return links;
}

int RunMerge(const std::vector<std::string>& dirs, const std::string& out, bool force) {
  std::vector<std::filesystem::path> paths(dirs.begin(), dirs.end());
  auto summary = MergeSweepFolders(paths);
  if (!summary.ok()) return ReportStatus("sweep merge", summary.status());
  auto staged = StagedDirectory::Create(out, force, paths);
  if (!staged.ok()) return ReportStatus("sweep merge", staged.status());
  Status s = WriteFileAtomic(staged->path() / "summary.json", JsonText(*summary, 1) + "\n");
  if (s.ok()) s = WriteFileAtomic(staged->path() / "summary.md", SummaryMarkdown(*summary));
  if (s.ok()) s = WriteFileAtomic(staged->path() / "summary.html", SummaryHtml(*summary, RunLinks(*summary, paths, out)));
  if (s.ok()) s = staged->Commit();
  if (!s.ok()) return ReportStatus("sweep merge", s);
  std::fprintf(stderr, "asv sweep merge: %d runs (%d complete, %zu not successful) in %zu groups -> %s\n",
               (*summary)["runs"].get<int>(), (*summary)["complete"].get<int>(), (*summary)["failing_runs"].size(),
               (*summary)["groups"].size(), (std::filesystem::path(out) / "summary.json").string().c_str());
  return 0;
}

}  // namespace

void AddSweepCommand(CLI::App& root, CommandTable& table) {
  struct Args {
    std::string campaign, out, shard;
    int shards = 0;
    int jobs = 1;
    std::vector<std::string> merge_dirs;
    std::string merge_out;
    bool merge_force = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = root.add_subcommand("sweep", "A campaign of runs (scenarios x seeds x modes x faults), sharded");
  sub->add_option("campaign", args->campaign, "campaign file (YAML)");
  sub->add_option("--out", args->out, "sweep folder: one DIR/<run-id>/ per run");
  sub->add_option("--shard", args->shard, "i/N: run only shard i of N (default: from SLURM_ARRAY_TASK_ID/_COUNT, "
                                          "JOB_COMPLETION_INDEX with --shards, else everything)");
  sub->add_option("--shards", args->shards, "shard count when the index comes from JOB_COMPLETION_INDEX")
      ->check(CLI::Range(1, kMaxShards));
  sub->add_option("--jobs", args->jobs, "runs at a time (processes)")->check(CLI::Range(1, 256));
  CLI::App* merge = sub->add_subcommand("merge", "Summary of sweep folders: summary.json, summary.md, summary.html");
  merge->add_option("dirs", args->merge_dirs, "sweep folders")->required();
  merge->add_option("--out", args->merge_out, "summary folder")->required();
  merge->add_flag("--force", args->merge_force, "replace an existing summary folder");
  // main runs the first parsed entry: merge before sweep (sweep is parsed too).
  table.Add(merge, [args] { return RunMerge(args->merge_dirs, args->merge_out, args->merge_force); });
  table.Add(sub, [args] {
    if (args->campaign.empty() || args->out.empty()) {
      return ReportStatus("sweep", Status::InvalidInput("give a campaign file and --out DIR (asv sweep --help)"));
    }
    auto campaign = LoadCampaign(args->campaign);
    if (!campaign.ok()) return ReportStatus("sweep", campaign.status());
    Result<ShardSpec> shard = ShardSpec{};
    if (!args->shard.empty()) {
      shard = ParseShard(args->shard);
    } else {
      shard = ShardFromEnvironment([](const char* n) { return std::getenv(n); },
                                   args->shards > 0 ? std::optional<int>(args->shards) : std::nullopt);
    }
    if (!shard.ok()) return ReportStatus("sweep", shard.status());
    SweepOptions o;
    o.out_dir = args->out;
    o.shard = *shard;
    o.jobs = args->jobs;
    o.program = "/proc/self/exe";
    SetInterruptPolled(true);  // SIGINT / SIGTERM: the children stop and report "interrupted"
    auto outcome = RunSweep(*campaign, o);
    SetInterruptPolled(false);
    if (!outcome.ok()) return ReportStatus("sweep", outcome.status());
    std::fprintf(stderr, "asv sweep: shard %d/%d finished: %d runs, %d skipped, %d run now, %d mission(s) failed, "
                 "%d without a complete report%s\n", o.shard.index, o.shard.count, outcome->total, outcome->skipped,
                 outcome->completed + outcome->errors, outcome->mission_failures, outcome->errors,
                 outcome->interrupted ? " (interrupted: rerun to finish)" : "");
    return outcome->errors > 0 || outcome->interrupted ? 1 : 0;
  });
}

}  // namespace asv::app
