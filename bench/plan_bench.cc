// Google Benchmark program for the path planner: the time to a first
// solution of Refine_RRT (our RRT-Connect, shortcut once) on indoor-test1 and on
// the plant (plant-HH when it is in the catalogue, else plant-HL), and one
// Refine_RRT call with a 20 ms budget (3 lattice passes), and on indoor-test1
// the first path plus 3 lattice passes without a time budget. The acceptance figures themselves
// (medians, p99 over seeds, ratios to the reference optimum, the OMPL table) come
// from `asv bench plan`, which shares bench/src/plan_bench.cc.
#include <benchmark/benchmark.h>

#include <memory>

#include "asv/core/scenario_catalog.h"
#include "asv/planning/refine_rrt.h"
#include "asv/planning/scenario_map.h"

namespace {

using namespace asv;

struct Problem {
  Scenario scenario;
  planning::ScenarioMap map;
  std::unique_ptr<planning::ClearanceValidityChecker> checker;
  std::unique_ptr<planning::CostModel> cost;
};

std::unique_ptr<Problem> Load(const std::string& name) {
  auto sc = ResolveScenario(name);
  if (!sc.ok()) return nullptr;
  auto p = std::make_unique<Problem>();
  p->scenario = *sc;
  auto map = planning::BuildScenarioMap(p->scenario);
  if (!map.ok()) return nullptr;
  p->map = std::move(*map);
  p->checker = std::make_unique<planning::ClearanceValidityChecker>(
      p->map.map.get(), p->scenario.bounds, planning::ValidityOptions{});
  planning::CostOptions co;
  co.weights = planning::CostWeights::LengthOnly();
  co.required_clearance_m = p->checker->required_clearance();
  p->cost = std::make_unique<planning::CostModel>(p->map.map.get(), co);
  return p;
}

Problem* Get(const std::string& name) {
  // Built once per program run (rasterising the plant takes seconds).
  static std::unique_ptr<Problem> indoor = Load("indoor-test1");
  static std::unique_ptr<Problem> plant = [] {
    auto p = Load("plant-HH");
    return p ? std::move(p) : Load("plant-HL");
  }();
  return name == "indoor" ? indoor.get() : plant.get();
}

void Run(benchmark::State& state, const std::string& name, double budget_s, int max_solves,
         int lattice_passes) {
  Problem* p = Get(name);
  if (p == nullptr) {
    state.SkipWithError("scenario not available");
    return;
  }
  auto solver = planning::MakeRrtConnectSolver(p->checker.get());
  std::uint64_t seed = 1;
  double length = 0.0;
  for (auto _ : state) {
    planning::RefineOptions ro;
    ro.seed = seed++;
    ro.max_solves = max_solves;
    ro.lattice_passes = lattice_passes;
    auto r = planning::RefineRrt(*solver, *p->checker, *p->cost, p->scenario.mission.start,
                                 p->scenario.mission.target,
                                 planning::StopCondition::Timeout(budget_s), ro);
    length += r.summary.cost.length;
    benchmark::DoNotOptimize(r);
  }
  state.counters["length_m"] = benchmark::Counter(length, benchmark::Counter::kAvgIterations);
}

void BM_FirstSolutionIndoor(benchmark::State& s) { Run(s, "indoor", 1.0, 1, 0); }
void BM_FirstSolutionPlant(benchmark::State& s) { Run(s, "plant", 1.0, 1, 0); }
void BM_Refine20msPlant(benchmark::State& s) { Run(s, "plant", 0.020, 0, 3); }
// One call with max_solves 1 and 3 lattice passes: the first path and the
// lattice's, no time budget (what an iteration-bounded caller pays for them).
void BM_LatticePassesIndoor(benchmark::State& s) { Run(s, "indoor", 1e9, 1, 3); }

BENCHMARK(BM_FirstSolutionIndoor)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FirstSolutionPlant)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Refine20msPlant)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LatticePassesIndoor)->Unit(benchmark::kMicrosecond);

}  // namespace
