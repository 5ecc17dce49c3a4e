// Refine_RRT, Algorithm 1 of the paper (section 1.2): repeat solveRRT while
// time < timeout, not preempted and pathCost >= threshold; keep the cheapest
// path under the cost of equation (1). After the first exact path, lattice passes
// (any-angle graph search, RefineOptions::lattice_passes) offer paths of other
// homotopy classes. Each new path is shortcut where that lowers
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
  // Lattice passes do not count as solves: they are bounded by lattice_passes.
  int max_solves = 0;
  // Lattice passes after the first exact path, before further solves: pass k
  // (k = 0 .. lattice_passes - 1) runs Lazy Theta* (lattice_search.h) at the
  // spacing max(checker.Resolution(), L / (lattice_divisions * 4^k)), L the
  // length of the best path when the passes begin (a pass whose spacing is
  // clamped to the one before is skipped); its path, shortcut like a solve's,
  // replaces the best when cheaper. A graph search sees every corridor of the
  // lattice, so the result leaves the homotopy class of the first RRT path when
  // the lattice holds a cheaper one. A pass may use half the time left and at
  // most lattice_max_expansions expansions; one that runs out ends the passes.
  // 0 (the default): RRT restarts only, as before the passes existed; a pass
  // costs up to a few milliseconds where the RRT's first path takes tens of
  // microseconds, so callers with tight planning times opt in. 3 passes are
  // what the planning benchmark (`asv bench plan`) measures.
  // The passes run only while the best cost exceeds the straight-line lower
  // bound (CostModel::LowerBound) by more than this fraction: no other class can
  // save more than that excess.
  double lattice_min_excess = 0.02;
  // The passes search with weighted A* (LatticeSearchOptions::heuristic_weight):
  // the class they find is at most that factor longer than the lattice's best.
  int lattice_passes = 0;
  double lattice_divisions = 16.0;
  double lattice_heuristic_weight = 1.2;
  long long lattice_max_expansions = 100000;  // per pass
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
  int lattice_passes = 0;  // lattice searches run (RefineOptions::lattice_passes)
  int lattice_paths = 0;   // of them, those that found a path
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
