// `asv bench paper [--out DIR] [--perception oracle|vision] [--seeds N|TERMS]
// [--jobs K]` (DIR default out/paper-<perception>): the paper's experiments as a campaign (bench_paper.h) run by the
// sweep runner into DIR/runs/<run-id>/ (resumable: a rerun with the same
// arguments redoes only the runs without a complete report), then
// DIR/paper.json and DIR/paper.md (Tables 1-3, ours beside the paper's, and the
// trends checked); paper.md is also printed. Exit 0 when every run has a
// complete report (failed missions are data), 1 when one has none or the
// campaign was interrupted, 2 bad input (nothing written).
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "asv/core/interrupt.h"
#include "asv/core/io.h"
#include "bench_paper.h"
#include "command.h"
#include "json_text.h"
#include "sweep_runner.h"

namespace asv::app {

namespace {

namespace fs = std::filesystem;

struct PaperArgs {
  std::string out, perception = "oracle", seeds = "10";  // out empty: out/paper-<perception>
  int jobs = 1;
};

// The complete reports by scenario name; the runs without a success (id ->
// status, "no complete report" for a run that left none).
void CollectReports(const Campaign& c, const fs::path& runs_dir, std::map<std::string, std::vector<nlohmann::json>>* by_sc,
                    std::map<std::string, std::string>* failing) {
  for (const CampaignRun& r : c.runs) {
    const fs::path dir = runs_dir / r.id;
    auto text = RunIsComplete(dir) ? ReadFile(dir / "report.json") : Result<std::string>(Status::IoError("none"));
    const nlohmann::json rep = text.ok() ? nlohmann::json::parse(*text, nullptr, false) : nlohmann::json();
    if (!rep.is_object()) {
      (*failing)[r.id] = "no complete report";
      continue;
    }
    (*by_sc)[r.scenario_name].push_back(rep);
    if (!rep.value("success", false)) (*failing)[r.id] = rep.value("status", "?");
  }
}

int RunPaper(const PaperArgs& a) {
  if (a.out.empty()) return ReportStatus("bench paper", Status::InvalidInput("--out: an empty folder name"));
  auto seeds = ParsePaperSeeds(a.seeds);
  if (!seeds.ok()) return ReportStatus("bench paper", seeds.status());
  auto campaign = PaperCampaign({a.perception, *seeds});
  if (!campaign.ok()) return ReportStatus("bench paper", campaign.status());
  const fs::path out = a.out, runs_dir = out / "runs";
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    return ReportStatus("bench paper", Status::InvalidInput("--out " + a.out + ": exists and is not a folder"));
  }
  SweepOptions o;
  o.out_dir = runs_dir;
  o.jobs = a.jobs;
  o.program = "/proc/self/exe";
  const auto t0 = std::chrono::steady_clock::now();
  SetInterruptPolled(true);
  auto outcome = RunSweep(*campaign, o);
  SetInterruptPolled(false);
  if (!outcome.ok()) return ReportStatus("bench paper", outcome.status());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::map<std::string, std::vector<nlohmann::json>> reports;
  std::map<std::string, std::string> failing;
  CollectReports(*campaign, runs_dir, &reports, &failing);
  nlohmann::json res = PaperResults(reports);
  const std::string pose = a.perception == "vision" ? "vo" : "mocap";
  res["campaign"] = {{"seeds", *seeds},
                     {"indoor_and_wall_mode", a.perception + "/" + pose},
                     {"plant_mode", "oracle/mocap"},
                     {"runs", campaign->runs.size()},
                     {"skipped_complete", outcome->skipped},
                     {"run_now", outcome->completed + outcome->errors},
                     {"without_complete_report", outcome->errors},
                     {"jobs", a.jobs},
                     {"wall_s", wall_s}};
  res["failing_runs"] = failing;
  std::string seed_text;
  for (std::size_t i = 0; i < seeds->size(); ++i) {
    std::size_t j = i;  // the end of a run of consecutive seeds
    while (j + 1 < seeds->size() && (*seeds)[j + 1] == (*seeds)[j] + 1) ++j;
    seed_text += fmt::format("{}{}", seed_text.empty() ? "" : ",", (*seeds)[i]);
    if (j > i) seed_text += fmt::format("-{}", (*seeds)[j]);
    i = j;
  }
  const std::vector<std::string> context = {
      fmt::format("Campaign: {} runs (seeds {}; indoor and wall rows {}/{}, plant rows oracle/mocap), run folders in "
                  "{}.", campaign->runs.size(), seed_text, a.perception, pose, runs_dir.string()),
      fmt::format("This invocation: {} run(s) run with --jobs {} ({} complete already) in {:.0f} s wall clock; {} run(s) "
                  "without a complete report.", outcome->completed + outcome->errors, a.jobs, outcome->skipped, wall_s,
                  outcome->errors)};
  const std::string md = PaperMarkdown(res, context, failing);
  Status s = WriteFileAtomic(out / "paper.json", JsonText(res, 1) + "\n");
  if (s.ok()) s = WriteFileAtomic(out / "paper.md", md);
  if (!s.ok()) return ReportStatus("bench paper", s);
  std::fputs(md.c_str(), stdout);
  std::fprintf(stderr, "asv bench paper: %s and %s\n", (out / "paper.md").string().c_str(),
               (out / "paper.json").string().c_str());
  return outcome->errors > 0 || outcome->interrupted ? 1 : 0;
}

}  // namespace

void AddBenchPaperCommand(CLI::App& root, CommandTable& table) {
  CLI::App* bench = FindOrAddSubcommand(root, "bench", "Benchmarks");
  CLI::App* sub = bench->add_subcommand("paper", "The paper's Tables 1-3 reproduced, ours beside the paper's");
  auto a = std::make_shared<PaperArgs>();
  sub->add_option("--out", a->out, "folder: runs/<run-id>/, paper.md, paper.json (a rerun resumes; default out/paper-<perception>)");
  sub->add_option("--perception", a->perception, "of the indoor and wall rows: oracle (motion capture) or vision "
                                                 "(VO pose); the plant rows always fly the oracle")->capture_default_str();
  sub->add_option("--seeds", a->seeds, "N (seeds 1..N) or seed terms (1-3, 2,5-6)")->capture_default_str();
  sub->add_option("--jobs", a->jobs, "runs at a time (processes)")->check(CLI::Range(1, 256))->capture_default_str();
  table.Add(sub, [a, sub] {
    PaperArgs args = *a;
    if (sub->count("--out") == 0) args.out = "out/paper-" + args.perception;
    return RunPaper(args);
  });
}

}  // namespace asv::app
