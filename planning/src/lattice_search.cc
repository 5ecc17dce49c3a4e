#include "asv/planning/lattice_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>

namespace asv::planning {

Status LatticeSearchOptions::Validate() const {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    return Status::InvalidInput("lattice search: spacing_m must be positive and finite");
  }
  if (!(heuristic_weight >= 1.0) || !std::isfinite(heuristic_weight)) {
    return Status::InvalidInput("lattice search: heuristic_weight must be finite and >= 1");
  }
  return Status::Ok();
}

namespace {

constexpr std::int64_t kMaxPerAxis = std::int64_t{1} << 20;

// The lattice start + spacing * (lo + (i, j, k)), 0 <= i < n.x() etc., with a
// dense index (k * n.y() + j) * n.x() + i; the goal has index count().
class Lattice {
 public:
  Lattice(const Aabb& b, const Eigen::Vector3d& start, const Eigen::Vector3d& goal, double h)
      : start_(start), goal_(goal), h_(h) {
    for (int a = 0; a < 3; ++a) {
      const double lo = std::ceil((b.min[a] - start[a]) / h - 1e-9);
      const double hi = std::floor((b.max[a] - start[a]) / h + 1e-9);
      // Checked before the casts: the start inside the bounds, the axis not too fine.
      fits_ = fits_ && lo <= 0.0 && hi >= 0.0 && hi - lo < static_cast<double>(kMaxPerAxis);
      if (!fits_) return;
      lo_[a] = static_cast<std::int64_t>(lo);
      n_[a] = static_cast<std::int64_t>(hi - lo) + 1;
    }
  }
  bool Fits() const { return fits_; }
  std::int64_t count() const { return n_.x() * n_.y() * n_.z(); }
  std::int64_t goal_id() const { return count(); }
  std::int64_t start_id() const { return Id(-lo_.x(), -lo_.y(), -lo_.z()); }
  std::int64_t Id(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (k * n_.y() + j) * n_.x() + i;
  }
  Eigen::Vector3d Pos(std::int64_t id) const {
    if (id == goal_id()) return goal_;
    const std::int64_t i = id % n_.x(), j = (id / n_.x()) % n_.y(), k = id / (n_.x() * n_.y());
    return start_ + h_ * Eigen::Vector3d(static_cast<double>(lo_.x() + i),
                                         static_cast<double>(lo_.y() + j),
                                         static_cast<double>(lo_.z() + k));
  }
  // f(m) for every lattice neighbour m of `id` (26-connected) and the goal when
  // `id` lies within sqrt(3) spacings of it. The goal has no lattice neighbours.
  template <typename F>
  void Neighbours(std::int64_t id, F&& f) const {
    if (id == goal_id()) return;
    const std::int64_t i = id % n_.x(), j = (id / n_.x()) % n_.y(), k = id / (n_.x() * n_.y());
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (!di && !dj && !dk) continue;
          const std::int64_t a = i + di, b = j + dj, c = k + dk;
          if (a < 0 || b < 0 || c < 0 || a >= n_.x() || b >= n_.y() || c >= n_.z()) continue;
          f(Id(a, b, c));
        }
    if ((Pos(id) - goal_).norm() <= std::sqrt(3.0) * h_ + 1e-9) f(goal_id());
  }

 private:
  Eigen::Vector3d start_, goal_;
  double h_;
  bool fits_ = true;
  Eigen::Matrix<std::int64_t, 3, 1> lo_ = Eigen::Matrix<std::int64_t, 3, 1>::Zero();
  Eigen::Matrix<std::int64_t, 3, 1> n_ = Eigen::Matrix<std::int64_t, 3, 1>::Ones();
};

struct Node {
  double g = std::numeric_limits<double>::infinity();
  std::int64_t parent = -1;
  std::int8_t valid = -1;  // -1 not yet checked
  bool closed = false;
};

// The nodes touched by a search: a dense array for small lattices (no hashing
// in the inner loop), a hash map beyond kDenseNodes.
class NodeStore {
 public:
  static constexpr std::int64_t kDenseNodes = std::int64_t{1} << 18;
  explicit NodeStore(std::int64_t ids) {
    if (ids <= kDenseNodes) dense_.resize(static_cast<std::size_t>(ids));
  }
  Node& operator[](std::int64_t id) {
    return dense_.empty() ? sparse_[id] : dense_[static_cast<std::size_t>(id)];
  }
  const Node* Find(std::int64_t id) const {
    if (!dense_.empty()) return &dense_[static_cast<std::size_t>(id)];
    auto it = sparse_.find(id);
    return it == sparse_.end() ? nullptr : &it->second;
  }

 private:
  std::vector<Node> dense_;
  std::unordered_map<std::int64_t, Node> sparse_;
};

}  // namespace

LatticeSearchResult LazyThetaStar(const ValidityChecker& checker, const Eigen::Vector3d& start,
                                  const Eigen::Vector3d& goal, const LatticeSearchOptions& options,
                                  const StopCondition& stop) {
  LatticeSearchResult out;
  out.status = LatticeSearchStatus::kInvalidInput;
  if (!options.Validate().ok() || !start.allFinite() || !goal.allFinite()) return out;
  const Lattice lat(checker.Bounds(), start, goal, options.spacing_m);
  if (!lat.Fits() || !checker.StateValid(start) || !checker.StateValid(goal)) return out;
  NodeStore nodes(lat.count() + 1);
  auto node = [&nodes](std::int64_t id) -> Node& { return nodes[id]; };
  auto state_ok = [&](std::int64_t id) {
    Node& n = node(id);
    if (n.valid < 0) n.valid = checker.StateValid(lat.Pos(id)) ? 1 : 0;
    return n.valid == 1;
  };
  using Entry = std::pair<double, std::int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const std::int64_t start_id = lat.start_id(), goal_id = lat.goal_id();
  node(start_id) = Node{0.0, start_id, 1, false};
  const double w = options.heuristic_weight;
  open.push({w * (goal - start).norm(), start_id});
  bool found = false;
  while (!open.empty()) {
    if ((out.expanded & 63) == 0 && stop.Expired()) break;
    if (options.max_expansions > 0 && static_cast<long long>(out.expanded) >= options.max_expansions) break;
    const std::int64_t s = open.top().second;
    open.pop();
    if (node(s).closed) continue;
    const Eigen::Vector3d ps = lat.Pos(s);
    // SetVertex: the parent was assumed visible; if it is not, take the best
    // closed lattice neighbour with a valid edge.
    if (s != start_id && !checker.MotionValid(lat.Pos(node(s).parent), ps)) {
      Node& ns = node(s);
      ns.g = std::numeric_limits<double>::infinity();
      lat.Neighbours(s, [&](std::int64_t m) {
        const Node* nm = nodes.Find(m);
        if (nm == nullptr || !nm->closed) return;
        const double c = nm->g + (lat.Pos(m) - ps).norm();
        if (c < ns.g && checker.MotionValid(lat.Pos(m), ps)) {
          ns.g = c;
          ns.parent = m;
        }
      });
      if (!std::isfinite(ns.g)) continue;
    }
    node(s).closed = true;
    ++out.expanded;
    if (s == goal_id) {
      found = true;
      break;
    }
    const std::int64_t p = node(s).parent;
    const double gp = node(p).g;
    const Eigen::Vector3d pp = lat.Pos(p);
    lat.Neighbours(s, [&](std::int64_t m) {
      const Eigen::Vector3d pm = lat.Pos(m);
      const double c = gp + (pp - pm).norm();
      {
        const Node& nm = node(m);
        if (nm.closed || !(c < nm.g)) return;
      }
      if (!state_ok(m)) return;
      if (!checker.MotionValid(ps, pm)) return;  // a lattice edge exists for the fallback
      Node& nm = node(m);
      nm.g = c;
      nm.parent = p;
      open.push({c + w * (pm - goal).norm(), m});
    });
  }
  if (!found) {
    out.status = open.empty() ? LatticeSearchStatus::kNoPath : LatticeSearchStatus::kStopped;
    return out;
  }
  for (std::int64_t id = goal_id; id != start_id; id = node(id).parent) out.points.push_back(lat.Pos(id));
  out.points.push_back(start);
  std::reverse(out.points.begin(), out.points.end());
  out.status = LatticeSearchStatus::kFound;
  return out;
}

}  // namespace asv::planning
