// Refine_RRT, Algorithm 1 of the paper (section 1.2): repeat solveRRT while
// time < timeout, not preempted and pathCost >= threshold; keep the cheapest
// path under the cost of equation (1). Each new path is shortcut where that lowers
// the cost (random partial shortcuts between points on the path, Geraerts and
// Overmars, plus greedy waypoint removal), and the best path keeps being
// shortcut between solves. If the stop comes before any solution, the result is
// the path that ends closest to the goal (status partial).
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "asv/core/waypoint.h"
#include "asv/planning/cost.h"
#include "asv/planning/rrt.h"
#include "asv/planning/stop_condition.h"

namespace asv::planning {

struct RefineOptions {
  std::uint64_t seed = 1;
  // Random partial-shortcut attempts after each new solve, and on the best path
  // between solves.
  int shortcut_attempts = 150;
  int best_path_shortcut_attempts = 100;
  // Stop after this many solves (memory and test bound); <= 0: no limit.
  int max_solves = 0;
  Status Validate() const;
};

// Ceres-Summary-style account of one Refine_RRT call.
struct RefineSummary {
  SolveStatus status = SolveStatus::kPartial;
  // kNone: max_solves reached, an anytime planner returned, or the path reached
  // the straight-line lower bound (no cheaper path exists; see message).
  StopReason termination = StopReason::kNone;
  std::string message;
  int solves = 0;          // solveRRT calls
  int improvements = 0;    // times the kept path got cheaper
  // Wall clock from the call to the first feasible (exact) path, as solveRRT
  // returned it, before shortcutting; -1 when no exact path was found.
  double time_to_first_solution_s = -1.0;
  double first_solution_cost = 0.0;  // of that raw path
  double total_time_s = 0.0;
  CostTerms cost;          // of the returned path
  bool usable() const { return status == SolveStatus::kExact || status == SolveStatus::kPartial; }
};

struct RefineResult {
  Path path;  // yaw to the next waypoint, goal yaw at the end
  RefineSummary summary;
};

// `solver`, `checker` and `cost` must outlive the call. `stop` combines the
// timeout, the preemption (cancel) and the cost threshold; the threshold is
// compared with the equation (1) cost of the best exact path.
RefineResult RefineRrt(RrtSolver& solver, const ValidityChecker& checker, const CostModel& cost,
                       const Waypoint& start, const Waypoint& goal, const StopCondition& stop,
                       const RefineOptions& options = {});

// Shortcutting on its own: returns a path no costlier than `points` (same
// endpoints) whose segments are all valid. Deterministic for a given seed.
std::vector<Eigen::Vector3d> ShortcutPath(const std::vector<Eigen::Vector3d>& points,
                                          const ValidityChecker& checker, const CostModel& cost,
                                          int attempts, RandomStream& rng,
                                          const StopCondition& stop);

}  // namespace asv::planning
