// `asv bench plan --scenario NAME [--seeds N] [--budget S] [--lattice-passes K] [--json]` and
// `asv bench plan --movingai FILE.3dscen [--first I] [--count N] [--time S] [--json]`: the
// planner's acceptance figures. For a scenario: first-solution time
// (median, p99) of Refine_RRT with our RRT-Connect (with K lattice passes,
// RefineOptions::lattice_passes; 3 unless given), its path length after the
// budget against a reference optimum computed on the same inflated map (Lazy
// Theta* + shortcutting), and OMPL's RRTConnect, RRT*, Informed RRT* and BIT* on the
// same validity checker at 5, 20 and 100 ms. For Moving AI: per query validity
// under the benchmark's rules (supercover voxels free), our length, the optimal
// 26-connected cost and their ratio.
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "asv/bench/plan_bench.h"
#include "asv/core/scenario_catalog.h"
#include "command.h"
#include "json_text.h"

namespace asv::app {
namespace {

struct BenchPlanArgs {
  std::string scenario;
  std::string movingai;
  int count = 200;
  int first = 0;
  int lattice_passes = 3;
  double time_s = 0.100;
  int seeds = 50;
  double budget_s = 0.020;
  int compare_seeds = 10;
  bool no_compare = false;
  double lattice_m = 0.0;
  std::uint64_t seed = 1;
  bool json = false;
};

int RunScenario(const BenchPlanArgs& a) {
  auto sc = ResolveScenario(a.scenario);
  if (!sc.ok()) return ReportStatus("bench plan", sc.status());
  bench::ScenarioBenchOptions o;
  o.seeds = a.seeds;
  o.budget_s = a.budget_s;
  o.compare_seeds = a.compare_seeds;
  o.lattice_m = a.lattice_m;
  o.lattice_passes = a.lattice_passes;
  if (a.no_compare) o.compare_budgets_s.clear();
  auto r = bench::RunScenarioBench(*sc, o);
  if (!r.ok()) return ReportStatus("bench plan", r.status());
  nlohmann::json j;
  j["scenario"] = r->scenario;
  j["start"] = {r->start.x(), r->start.y(), r->start.z()};
  j["goal"] = {r->goal.x(), r->goal.y(), r->goal.z()};
  j["map"] = r->map_kind;
  j["map_build_s"] = r->map_build_s;
  j["reference_length_m"] = r->reference_length;
  j["reference_time_s"] = r->reference_time_s;
  j["runs"] = r->runs;
  j["exact"] = r->exact;
  j["budget_ms"] = 1e3 * a.budget_s;
  j["lattice_passes"] = a.lattice_passes;
  j["first_solution_ms_median"] = r->first_solution_ms_median;
  j["first_solution_ms_p99"] = r->first_solution_ms_p99;
  j["first_solution_ms_max"] = r->first_solution_ms_max;
  j["length_ratio_at_budget_median"] = r->ratio_at_budget_median;
  j["length_ratio_at_budget_max"] = r->ratio_at_budget_max;
  nlohmann::json cmp = nlohmann::json::array();
  for (const auto& row : r->comparison) {
    cmp.push_back({{"planner", row.planner}, {"budget_ms", 1e3 * row.budget_s}, {"runs", row.runs},
                   {"exact", row.exact}, {"length_median_m", row.length_median},
                   {"ratio_median", row.ratio_median},
                   {"first_solution_ms_median", row.first_solution_ms_median}});
  }
  j["comparison"] = cmp;
  if (a.json) {
    std::printf("%s\n", JsonText(j, 2).c_str());
    return 0;
  }
  std::printf("%s: reference %.3f m (%.2f s); %d/%d exact; lattice passes %d\n", r->scenario.c_str(),
              r->reference_length, r->reference_time_s, r->exact, r->runs, a.lattice_passes);
  std::printf("first solution ms: median %.3f p99 %.3f max %.3f; length/reference after %.0f ms: "
              "median %.4f max %.4f\n",
              r->first_solution_ms_median, r->first_solution_ms_p99, r->first_solution_ms_max,
              1e3 * a.budget_s, r->ratio_at_budget_median, r->ratio_at_budget_max);
  std::printf("%-22s %9s %6s %12s %8s\n", "planner", "budget_ms", "exact", "length_m", "ratio");
  for (const auto& row : r->comparison) {
    std::printf("%-22s %9.0f %3d/%-3d %11.3f %8.4f\n", row.planner.c_str(), 1e3 * row.budget_s,
                row.exact, row.runs, row.length_median, row.ratio_median);
  }
  return 0;
}

int RunMovingAi(const BenchPlanArgs& a) {
  bench::MovingAiBenchOptions o;
  o.count = a.count;
  o.time_s = a.time_s;
  o.seed = a.seed;
  o.first = a.first;
  o.lattice_passes = a.lattice_passes;
  auto r = bench::RunMovingAiBench(a.movingai, o);
  if (!r.ok()) return ReportStatus("bench plan", r.status());
  nlohmann::json j;
  j["map"] = r->map;
  j["time_s"] = a.time_s;
  j["first"] = a.first;
  j["lattice_passes"] = a.lattice_passes;
  j["count"] = static_cast<int>(r->queries.size());
  j["valid"] = r->valid;
  j["exact"] = r->exact;
  j["ratio_median"] = r->ratio_median;
  j["ratio_max"] = r->ratio_max;
  j["ratio_min"] = r->ratio_min;
  j["first_solution_ms_median"] = r->first_solution_ms_median;
  nlohmann::json qs = nlohmann::json::array();
  for (const auto& q : r->queries) {
    qs.push_back({{"valid", q.valid}, {"exact", q.exact}, {"length", q.length},
                  {"optimal", q.optimal}, {"ratio", q.ratio}});
  }
  j["queries"] = qs;
  if (a.json) {
    std::printf("%s\n", JsonText(j, 2).c_str());
  } else {
    std::printf("%s: %d queries, %d valid, %d exact; length/optimal median %.4f max %.4f min %.4f\n",
                r->map.c_str(), static_cast<int>(r->queries.size()), r->valid, r->exact,
                r->ratio_median, r->ratio_max, r->ratio_min);
  }
  return r->valid == static_cast<int>(r->queries.size()) ? 0 : 1;
}

}  // namespace

void AddBenchPlanCommand(CLI::App& root, CommandTable& table) {
  CLI::App* group = FindOrAddSubcommand(root, "bench", "Benchmarks");
  CLI::App* sub = group->add_subcommand("plan", "Path planner benchmark (scenario or Moving AI 3D)");
  auto a = std::make_shared<BenchPlanArgs>();
  auto* o_sc = sub->add_option("--scenario", a->scenario, "scenario name or YAML path");
  auto* o_ma = sub->add_option("--movingai", a->movingai, "Moving AI .3dscen file");
  o_sc->excludes(o_ma);
  sub->add_option("--count", a->count, "Moving AI: N queries (the whole file: --count 100000)")
      ->capture_default_str();
  sub->add_option("--first", a->first, "Moving AI: index of the first query (0-based)")->capture_default_str();
  sub->add_option("--lattice-passes", a->lattice_passes,
                  "Refine_RRT lattice passes (0: RRT restarts only, the planner's default)")
      ->capture_default_str();
  sub->add_option("--time", a->time_s, "Moving AI: budget per query, s")->capture_default_str();
  sub->add_option("--seeds", a->seeds, "scenario: seeds")->capture_default_str();
  sub->add_option("--budget", a->budget_s, "scenario: refine budget, s")->capture_default_str();
  sub->add_option("--compare-seeds", a->compare_seeds, "scenario: seeds per planner and budget")
      ->capture_default_str();
  sub->add_flag("--no-compare", a->no_compare, "scenario: skip the OMPL comparison");
  sub->add_option("--lattice", a->lattice_m, "scenario: reference lattice spacing, m (0: auto)");
  sub->add_option("--seed", a->seed, "Moving AI: master seed")->capture_default_str();
  sub->add_flag("--json", a->json, "print one JSON object");
  table.Add(sub, [a] {
    if (!a->movingai.empty()) return RunMovingAi(*a);
    if (!a->scenario.empty()) return RunScenario(*a);
    return ReportStatus("bench plan", Status::InvalidInput("give --scenario NAME or --movingai FILE"));
  });
}

}  // namespace asv::app
