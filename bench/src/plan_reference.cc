// The reference optimum of the planning benchmark: Lazy Theta* (Nash, Koenig and
// Tovey 2010, planning/lattice_search.h) on a 26-connected lattice over the
// validity checker (the same inflated map as the planners), then random partial
// shortcuts to convergence.
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "asv/bench/plan_bench.h"
#include "asv/planning/lattice_search.h"
#include "asv/planning/refine_rrt.h"

namespace asv::bench {

Result<ReferencePath> ComputeReferencePath(const planning::ValidityChecker& checker,
                                           const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                           double h, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(h > 0.0)) return Status::InvalidInput("reference lattice spacing must be > 0");
  if (!checker.StateValid(start) || !checker.StateValid(goal)) {
    return Status::InvalidInput("reference path: start or goal is not valid");
  }
  planning::LatticeSearchOptions lo;
  lo.spacing_m = h;
  lo.max_expansions = 0;
  const planning::LatticeSearchResult search = planning::LazyThetaStar(checker, start, goal, lo);
  if (search.status == planning::LatticeSearchStatus::kInvalidInput) {
    return Status::InvalidInput("reference lattice too large; use a coarser spacing");
  }
  if (search.status != planning::LatticeSearchStatus::kFound) {
    return Status::Failed("reference path: the lattice search found no path");
  }
  ReferencePath out;
  out.expanded = search.expanded;
  std::vector<Eigen::Vector3d> pts = search.points;
  planning::CostOptions co;
  co.weights = planning::CostWeights::LengthOnly();
  planning::CostModel cost(nullptr, co);
  RandomStream rng(seed);
  double len = PathLength(planning::MakePath(pts, 0, 0));
  for (int round = 0; round < 20; ++round) {
    pts = planning::ShortcutPath(pts, checker, cost, 20000, rng, planning::StopCondition{});
    const double next = cost.Evaluate(pts).length;
    const bool converged = next > len * (1.0 - 1e-6);
    len = next;
    if (converged) break;
  }
  out.points = std::move(pts);
  out.length = len;
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace asv::bench
