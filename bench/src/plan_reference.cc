// The reference optimum of the planning benchmark: Lazy Theta* (Nash, Koenig and
// Tovey 2010) on a 26-connected lattice over the validity checker (the same
// inflated map as the planners), then random partial shortcuts to convergence.
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>

#include <fmt/format.h>

#include "asv/bench/plan_bench.h"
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
  const Aabb b = checker.Bounds();
  Eigen::Vector3i lo, n;
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::ceil((b.min[a] - start[a]) / h - 1e-9));
    const int hi = static_cast<int>(std::floor((b.max[a] - start[a]) / h + 1e-9));
    n[a] = hi - lo[a] + 1;
  }
  const std::int64_t count = static_cast<std::int64_t>(n.x()) * n.y() * n.z();
  if (count > 40'000'000) return Status::InvalidInput("reference lattice too large; use a coarser spacing");
  const int goal_id = static_cast<int>(count);
  auto pos = [&](int id) -> Eigen::Vector3d {
    if (id == goal_id) return goal;
    const int i = id % n.x(), j = (id / n.x()) % n.y(), k = id / (n.x() * n.y());
    return start + h * Eigen::Vector3d(lo.x() + i, lo.y() + j, lo.z() + k);
  };
  auto id_of = [&](int i, int j, int k) { return (k * n.y() + j) * n.x() + i; };
  const int start_id = id_of(-lo.x(), -lo.y(), -lo.z());
  std::vector<double> g(count + 1, std::numeric_limits<double>::infinity());
  std::vector<int> parent(count + 1, -1);
  std::vector<std::int8_t> valid(count + 1, -1);
  std::vector<std::uint8_t> closed(count + 1, 0);
  auto state_ok = [&](int id) {
    if (valid[id] < 0) valid[id] = checker.StateValid(pos(id)) ? 1 : 0;
    return valid[id] == 1;
  };
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g[start_id] = 0.0;
  parent[start_id] = start_id;
  open.push({(goal - start).norm(), start_id});
  const double goal_radius = std::sqrt(3.0) * h + 1e-9;
  ReferencePath out;
  auto neighbours = [&](int id, auto&& f) {
    const Eigen::Vector3d p = pos(id);
    if (id != goal_id) {
      const int i = id % n.x(), j = (id / n.x()) % n.y(), k = id / (n.x() * n.y());
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (!di && !dj && !dk) continue;
            const int a = i + di, bb = j + dj, c = k + dk;
            if (a < 0 || bb < 0 || c < 0 || a >= n.x() || bb >= n.y() || c >= n.z()) continue;
            f(id_of(a, bb, c));
          }
      if ((p - goal).norm() <= goal_radius) f(goal_id);
    }
  };
  bool found = false;
  while (!open.empty()) {
    const int s = open.top().second;
    open.pop();
    if (closed[s]) continue;
    const Eigen::Vector3d ps = pos(s);
    // Lazy Theta* SetVertex: the parent was assumed visible; if not, take the
    // best closed lattice neighbour with a valid edge.
    if (s != start_id && !checker.MotionValid(pos(parent[s]), ps)) {
      g[s] = std::numeric_limits<double>::infinity();
      neighbours(s, [&](int m) {
        if (!closed[m]) return;
        const double c = g[m] + (pos(m) - ps).norm();
        if (c < g[s] && checker.MotionValid(pos(m), ps)) {
          g[s] = c;
          parent[s] = m;
        }
      });
      if (!std::isfinite(g[s])) continue;
    }
    closed[s] = 1;
    ++out.expanded;
    if (s == goal_id) {
      found = true;
      break;
    }
    auto relax = [&](int m) {
      if (closed[m] || !state_ok(m)) return;
      const Eigen::Vector3d pm = pos(m);
      if (!checker.MotionValid(ps, pm)) return;  // a lattice edge exists for the fallback
      const int p = parent[s];
      const double c = g[p] + (pos(p) - pm).norm();
      if (c < g[m]) {
        g[m] = c;
        parent[m] = p;
        open.push({c + (pm - goal).norm(), m});
      }
    };
    neighbours(s, relax);  // the goal is a neighbour of the lattice nodes near it
  }
  if (!found) return Status::Failed("reference path: the lattice search found no path");
  std::vector<Eigen::Vector3d> pts;
  for (int id = goal_id; id != start_id; id = parent[id]) pts.push_back(pos(id));
  pts.push_back(start);
  std::reverse(pts.begin(), pts.end());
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
