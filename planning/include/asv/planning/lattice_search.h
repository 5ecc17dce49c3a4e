// Any-angle graph search on a regular lattice over a validity checker: Lazy
// Theta* (Nash, Koenig and Tovey 2010) on the 26-connected lattice of spacing
// `spacing_m` anchored at the start and clipped to checker.Bounds(). A node is
// a lattice point whose state is valid; a vertex keeps the parent of its
// predecessor when the straight segment between them is valid (checked lazily,
// on expansion), so paths bend only where an obstacle forces it. The goal is a
// node joined to the lattice points within sqrt(3) spacings of it.
//
// Used as a seed for Refine_RRT (a path of the class a graph search finds,
// independent of the first RRT path's class) and by the planning benchmark for
// its reference optimum. Storage is sparse (only touched nodes), so the cost of
// a search grows with the nodes it expands, not with the size of the bounds.
// Deterministic: no randomness, ties broken by the lattice index.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/planning/stop_condition.h"
#include "asv/planning/validity.h"

namespace asv::planning {

struct LatticeSearchOptions {
  double spacing_m = 1.0;  // lattice spacing, checker units (metres; voxels for Moving AI)
  // Weight w of the straight-line heuristic (weighted A*: f = g + w h). 1: the
  // shortest path of the lattice search; w > 1 expands fewer nodes and returns a
  // path at most w times longer than that one.
  double heuristic_weight = 1.0;
  // Bound on expanded nodes (time and memory: about 40 bytes per touched node);
  // <= 0: no bound.
  long long max_expansions = 200000;
  // spacing_m positive and finite, heuristic_weight finite and >= 1.
  Status Validate() const;
};

enum class LatticeSearchStatus {
  kFound,          // `points` joins start and goal
  kNoPath,         // the lattice holds no path (its spacing may be too coarse)
  kStopped,        // the stop condition or max_expansions came first
  kInvalidInput,   // options invalid, start / goal not valid states, or more than
                   // 2^20 lattice points along an axis of the bounds
};

struct LatticeSearchResult {
  LatticeSearchStatus status = LatticeSearchStatus::kNoPath;
  // Start first, goal last; every segment MotionValid on the checker. Empty
  // unless kFound.
  std::vector<Eigen::Vector3d> points;
  std::size_t expanded = 0;
};

// `stop` is polled every 64 expansions (time and cancel; its cost threshold is
// not used). Complexity: O(E log E) for E touched nodes, with one StateValid per
// touched node and up to 26 MotionValid per expansion.
LatticeSearchResult LazyThetaStar(const ValidityChecker& checker, const Eigen::Vector3d& start,
                                  const Eigen::Vector3d& goal, const LatticeSearchOptions& options,
                                  const StopCondition& stop = StopCondition{});

}  // namespace asv::planning
