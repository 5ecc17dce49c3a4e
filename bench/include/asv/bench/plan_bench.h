// Measuring code for `asv bench plan` and bench/plan_bench.cc:
// first-solution times and cost after a budget on a scenario's map
// with a reference optimum computed here, OMPL's planners side by side on the same
// validity checker, and the Moving AI 3D voxel benchmark.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/planning/cost.h"
#include "asv/planning/rrt.h"
#include "asv/planning/validity.h"

namespace asv::bench {

// A reference shortest path for the length-only cost on `checker` (the same
// inflated map the planners see): Lazy Theta* (Nash et al.) on a lattice of
// spacing `lattice_m` anchored at the start, 26-connected, then shortcut to
// convergence. Any-angle, so it is a close upper bound of the optimum; a planner
// may beat it slightly. Fails when the lattice search finds no path.
struct ReferencePath {
  std::vector<Eigen::Vector3d> points;
  double length = 0.0;
  double time_s = 0.0;
  std::size_t expanded = 0;
};
Result<ReferencePath> ComputeReferencePath(const planning::ValidityChecker& checker,
                                           const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                           double lattice_m, std::uint64_t seed = 1);

struct ScenarioBenchOptions {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // default: the scenario's mission
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  bool use_mission = true;
  int seeds = 50;
  double budget_s = 0.020;  // the "after 20 ms" figure
  double resolution_m = 0.10;
  double lattice_m = 0.0;  // reference lattice; <= 0: a size from the bounds
  // OMPL comparison: budgets (s) and seeds per planner and budget; empty: skipped.
  std::vector<double> compare_budgets_s = {0.005, 0.020, 0.100};
  int compare_seeds = 10;
  // Refine_RRT's lattice passes (RefineOptions::lattice_passes); 0: RRT restarts only.
  int lattice_passes = 3;
  // start / goal finite, seeds >= 1, budget_s and resolution_m positive and
  // finite, lattice_m finite, compare budgets positive and finite, compare_seeds >= 1, lattice_passes >= 0.
  Status Validate() const;
};

struct PlannerCostRow {
  std::string planner;
  double budget_s = 0.0;
  int runs = 0;
  int exact = 0;          // runs that reached the goal
  double length_median = 0.0;  // over exact runs
  double ratio_median = 0.0;   // length / reference
  double first_solution_ms_median = 0.0;
};

struct ScenarioBenchResult {
  std::string scenario;
  Eigen::Vector3d start, goal;
  std::string map_kind;
  double map_build_s = 0.0;
  double reference_length = 0.0;
  double reference_time_s = 0.0;
  int runs = 0;
  int exact = 0;
  std::vector<double> first_solution_ms;  // per seed
  std::vector<double> length_at_budget;   // per seed
  double first_solution_ms_median = 0.0, first_solution_ms_p99 = 0.0, first_solution_ms_max = 0.0;
  double ratio_at_budget_median = 0.0, ratio_at_budget_max = 0.0;
  std::vector<PlannerCostRow> comparison;
};

Result<ScenarioBenchResult> RunScenarioBench(const Scenario& scenario,
                                             const ScenarioBenchOptions& options);

struct MovingAiBenchOptions {
  int count = 200;        // N queries of the file (fewer when it ends)
  double time_s = 0.100;  // Refine_RRT budget per query
  std::uint64_t seed = 1;
  int lattice_passes = 3;  // as ScenarioBenchOptions::lattice_passes
  // The queries first .. first + count - 1 (0-based) of the file.
  int first = 0;
  Status Validate() const;  // count >= 1, first >= 0, time_s positive and finite, lattice_passes >= 0
};

struct MovingAiQueryResult {
  bool valid = false;  // every segment's supercover voxels free
  bool exact = false;  // the planner reached the goal
  double length = 0.0;
  double optimal = 0.0;
  double ratio = 0.0;
  double time_to_first_ms = 0.0;
};

struct MovingAiBenchResult {
  std::string map;
  std::vector<MovingAiQueryResult> queries;
  int valid = 0, exact = 0;
  double ratio_median = 0.0, ratio_max = 0.0, ratio_min = 0.0;
  double first_solution_ms_median = 0.0;
};

Result<MovingAiBenchResult> RunMovingAiBench(const std::filesystem::path& scen_file,
                                             const MovingAiBenchOptions& options);

// Order statistics of a sample (q in [0, 1], nearest rank); 0 for an empty one.
double Quantile(std::vector<double> v, double q);

}  // namespace asv::bench
