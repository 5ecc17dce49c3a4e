#include "asv/bench/plan_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "asv/core/statistics.h"
#include "asv/planning/refine_rrt.h"
#include "asv/planning/scenario_map.h"
#include "asv/planning/supercover.h"

namespace asv::bench {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  const std::size_t i = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(v.size()))) - 1;
  return v[i];
}

namespace {

// One Refine_RRT run with our RRT-Connect and the length-only cost.
planning::RefineResult RunOurs(const planning::ValidityChecker& checker,
                               const planning::CostModel& cost, const Eigen::Vector3d& start,
                               const Eigen::Vector3d& goal, double budget_s, std::uint64_t seed,
                               int lattice_passes) {
  auto solver = planning::MakeRrtConnectSolver(&checker);
  planning::RefineOptions ro;
  ro.seed = seed;
  ro.lattice_passes = lattice_passes;
  return planning::RefineRrt(*solver, checker, cost, Waypoint{start, 0.0}, Waypoint{goal, 0.0},
                             planning::StopCondition::Timeout(budget_s), ro);
}

}  // namespace

Status ScenarioBenchOptions::Validate() const {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!start.allFinite() || !goal.allFinite()) return Status::InvalidInput("start and goal must be finite");
  if (seeds < 1 || compare_seeds < 1) return Status::InvalidInput("seeds and compare_seeds must be >= 1");
  if (lattice_passes < 0) return Status::InvalidInput("lattice_passes must be >= 0");
  if (!positive(budget_s)) return Status::InvalidInput("budget_s must be positive and finite");
  if (!positive(resolution_m)) return Status::InvalidInput("resolution_m must be positive and finite");
  if (!std::isfinite(lattice_m)) return Status::InvalidInput("lattice_m must be finite");
  for (double b : compare_budgets_s) {
    if (!positive(b)) return Status::InvalidInput("compare_budgets_s must be positive and finite");
  }
  return Status::Ok();
}

Status MovingAiBenchOptions::Validate() const {
  if (count < 1) return Status::InvalidInput("count must be >= 1");
  if (first < 0) return Status::InvalidInput("first must be >= 0");
  if (lattice_passes < 0) return Status::InvalidInput("lattice_passes must be >= 0");
  if (!(time_s > 0.0) || !std::isfinite(time_s)) return Status::InvalidInput("time_s must be positive and finite");
  return Status::Ok();
}

Result<ScenarioBenchResult> RunScenarioBench(const Scenario& scenario,
                                             const ScenarioBenchOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  ScenarioBenchResult out;
  out.scenario = scenario.name;
  out.start = options.use_mission ? scenario.mission.start.p : options.start;
  out.goal = options.use_mission ? scenario.mission.target.p : options.goal;
  planning::ScenarioMapOptions mo;
  mo.resolution_m = options.resolution_m;
  auto map = planning::BuildScenarioMap(scenario, mo);
  if (!map.ok()) return map.status();
  out.map_build_s = map->build_time_s;
  out.map_kind = planning::ScenarioMapKindName(map->kind);
  const planning::ValidityOptions vo;
  planning::ClearanceValidityChecker checker(map->map.get(), scenario.bounds, vo);
  std::string why;
  if (planning::CheckEndpoints(checker, out.start, out.goal, &why) != planning::SolveStatus::kExact) {
    return Status::InvalidInput(scenario.name + ": " + why);
  }
  planning::CostOptions co;
  co.weights = planning::CostWeights::LengthOnly();
  co.required_clearance_m = vo.RequiredClearance();
  planning::CostModel cost(map->map.get(), co);

  const double diag = (scenario.bounds.max - scenario.bounds.min).norm();
  const double lattice = options.lattice_m > 0.0 ? options.lattice_m
                                                 : std::max(options.resolution_m, diag / 120.0);
  auto ref = ComputeReferencePath(checker, out.start, out.goal, lattice);
  if (!ref.ok()) return ref.status();
  out.reference_length = ref->length;
  out.reference_time_s = ref->time_s;

  std::vector<double> ratios;
  for (int s = 1; s <= options.seeds; ++s) {
    const planning::RefineResult r = RunOurs(checker, cost, out.start, out.goal, options.budget_s,
                                             static_cast<std::uint64_t>(s), options.lattice_passes);
    ++out.runs;
    if (r.summary.status != planning::SolveStatus::kExact) continue;
    ++out.exact;
    out.first_solution_ms.push_back(1e3 * r.summary.time_to_first_solution_s);
    out.length_at_budget.push_back(r.summary.cost.length);
    ratios.push_back(r.summary.cost.length / out.reference_length);
  }
  out.first_solution_ms_median = Median(out.first_solution_ms);
  out.first_solution_ms_p99 = Quantile(out.first_solution_ms, 0.99);
  out.first_solution_ms_max = Quantile(out.first_solution_ms, 1.0);
  out.ratio_at_budget_median = Median(ratios);
  out.ratio_at_budget_max = Quantile(ratios, 1.0);

  // Side by side: our Refine_RRT and OMPL's stock planners (no shortcutting of
  // theirs) on the same checker.
  const std::vector<planning::PlannerType> types = {
      planning::PlannerType::kRrtConnect, planning::PlannerType::kOmplRrtConnect,
      planning::PlannerType::kOmplRrtStar, planning::PlannerType::kOmplInformedRrtStar,
      planning::PlannerType::kOmplBitStar};
  for (planning::PlannerType t : types) {
    for (double budget : options.compare_budgets_s) {
      PlannerCostRow row;
      row.planner = planning::PlannerTypeName(t);
      row.budget_s = budget;
      std::vector<double> lengths, rs, firsts;
      for (int s = 1; s <= options.compare_seeds; ++s) {
        ++row.runs;
        if (t == planning::PlannerType::kRrtConnect) {
          const auto r = RunOurs(checker, cost, out.start, out.goal, budget,
                                 static_cast<std::uint64_t>(1000 + s), options.lattice_passes);
          if (r.summary.status != planning::SolveStatus::kExact) continue;
          lengths.push_back(r.summary.cost.length);
          firsts.push_back(1e3 * r.summary.time_to_first_solution_s);
        } else {
          auto solver = planning::MakeSolver(t, &checker);
          const auto t0 = std::chrono::steady_clock::now();
          const auto r = solver->Solve(out.start, out.goal, planning::StopCondition::Timeout(budget),
                                       static_cast<std::uint64_t>(s));
          const double ms =
              1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (r.status != planning::SolveStatus::kExact) continue;
          lengths.push_back(cost.Evaluate(r.points).length);
          if (!solver->Anytime()) firsts.push_back(ms);
        }
        ++row.exact;
        rs.push_back(lengths.back() / out.reference_length);
      }
      row.length_median = Median(lengths);
      row.ratio_median = Median(rs);
      row.first_solution_ms_median = Median(firsts);
      out.comparison.push_back(row);
    }
  }
  return out;
}

Result<MovingAiBenchResult> RunMovingAiBench(const std::filesystem::path& scen_file,
                                             const MovingAiBenchOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  auto scen = planning::LoadMovingAiScenario(scen_file);
  if (!scen.ok()) return scen.status();
  std::filesystem::path map_path = scen_file.parent_path() / scen->map_name;
  if (!std::filesystem::exists(map_path)) {
    return Status::NotFound(fmt::format("{}: its map '{}' is not in {}", scen_file.string(),
                                        scen->map_name, scen_file.parent_path().string()));
  }
  auto vox = planning::LoadMovingAiMap(map_path);
  if (!vox.ok()) return vox.status();
  MovingAiBenchResult out;
  out.map = scen->map_name;
  planning::SupercoverValidityChecker checker(&*vox);
  planning::CostOptions co;
  co.weights = planning::CostWeights::LengthOnly();
  planning::CostModel cost(nullptr, co);
  auto solver = planning::MakeRrtConnectSolver(&checker);
  std::vector<double> ratios, firsts;
  const int total = static_cast<int>(scen->queries.size());
  if (options.first >= total) {
    return Status::InvalidInput(fmt::format("{}: first query {} is beyond its {} queries",
                                            scen_file.string(), options.first, total));
  }
  const int end = options.first + std::min(options.count, total - options.first);
  for (int i = options.first; i < end; ++i) {
    const planning::MovingAiQuery& q = scen->queries[static_cast<std::size_t>(i)];
    // Voxel coordinates name cubes; the path runs between their centres.
    const Eigen::Vector3d start = q.start.cast<double>() + Eigen::Vector3d::Constant(0.5);
    const Eigen::Vector3d goal = q.goal.cast<double>() + Eigen::Vector3d::Constant(0.5);
    planning::RefineOptions ro;
    ro.seed = DeriveSeed(options.seed, fmt::format("movingai-{}", i));
    ro.lattice_passes = options.lattice_passes;
    const planning::RefineResult r =
        planning::RefineRrt(*solver, checker, cost, Waypoint{start, 0.0}, Waypoint{goal, 0.0},
                            planning::StopCondition::Timeout(options.time_s), ro);
    MovingAiQueryResult qr;
    qr.exact = r.summary.status == planning::SolveStatus::kExact;
    qr.optimal = q.optimal;
    qr.length = PathLength(r.path);
    qr.time_to_first_ms = 1e3 * r.summary.time_to_first_solution_s;
    // The benchmark's rule, checked independently of the planner: every voxel of
    // every segment's supercover is free, and the path joins start and goal.
    qr.valid = qr.exact && r.path.size() >= 2 && (r.path.front().p - start).norm() < 1e-9 &&
               (r.path.back().p - goal).norm() < 1e-9;
    for (std::size_t k = 0; qr.valid && k + 1 < r.path.size(); ++k) {
      for (const Eigen::Vector3i& v : planning::SupercoverVoxels(r.path[k].p, r.path[k + 1].p)) {
        if (vox->Blocked(v.x(), v.y(), v.z())) {
          qr.valid = false;
          break;
        }
      }
    }
    qr.ratio = q.optimal > 0.0 ? qr.length / q.optimal : 1.0;
    out.valid += qr.valid;
    out.exact += qr.exact;
    if (qr.exact) {
      ratios.push_back(qr.ratio);
      firsts.push_back(qr.time_to_first_ms);
    }
    out.queries.push_back(qr);
  }
  out.ratio_median = Median(ratios);
  out.ratio_max = Quantile(ratios, 1.0);
  out.ratio_min = Quantile(ratios, 0.0);
  out.first_solution_ms_median = Median(firsts);
  return out;
}

}  // namespace asv::bench
