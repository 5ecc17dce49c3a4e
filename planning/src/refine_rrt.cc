#include "asv/planning/refine_rrt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "asv/planning/lattice_search.h"

namespace asv::planning {

Status RefineOptions::Validate() const {
  if (shortcut_attempts < 0 || best_path_shortcut_attempts < 0) {
    return Status::InvalidInput("shortcut attempts must be >= 0");
  }
  if (lattice_passes < 0 || !(lattice_divisions > 0.0) || !std::isfinite(lattice_divisions)) {
    return Status::InvalidInput("lattice passes must be >= 0 and lattice divisions positive");
  }
  if (!(lattice_min_excess >= 0.0) || !std::isfinite(lattice_min_excess)) {
    return Status::InvalidInput("lattice min excess must be finite and >= 0");
  }
  if (!(lattice_heuristic_weight >= 1.0) || !std::isfinite(lattice_heuristic_weight)) {
    return Status::InvalidInput("lattice heuristic weight must be finite and >= 1");
  }
  return Status::Ok();
}

namespace {

using Points = std::vector<Eigen::Vector3d>;

// The cost of the window pts[lo..hi] (segments inside it and the angular terms at
// each of its points, using pts[lo - 1] and pts[hi + 1] when they exist). The
// cost of a path changes, when pts[lo + 1 .. hi - 1] is replaced, only by the
// difference of this window's cost.
double WindowCost(const CostModel& cost, const Points& pts, std::size_t lo, std::size_t hi,
                  const Eigen::Vector3d* before, const Eigen::Vector3d* after) {
  double c = 0.0;
  for (std::size_t i = lo; i < hi; ++i) c += cost.SegmentCost(pts[i], pts[i + 1]);
  if (cost.options().weights.angular > 0.0) {
    for (std::size_t i = lo; i <= hi; ++i) {
      const Eigen::Vector3d* prev = i > lo ? &pts[i - 1] : before;
      const Eigen::Vector3d* next = i < hi ? &pts[i + 1] : after;
      if (prev != nullptr && next != nullptr) c += cost.JunctionCost(*prev, pts[i], *next);
    }
  }
  return c;
}

bool WindowYawOk(const ValidityChecker& checker, const Points& window,
                 const Eigen::Vector3d* before, const Eigen::Vector3d* after) {
  if (checker.MaxYawChange() >= 3.141592653589793) return true;
  Points w;
  if (before) w.push_back(*before);
  w.insert(w.end(), window.begin(), window.end());
  if (after) w.push_back(*after);
  return YawLimitOk(checker, w);
}

// Greedy pass: from each kept waypoint jump to the farthest later one that is
// directly reachable at lower cost.
Points GreedyShortcut(const Points& in, const ValidityChecker& checker, const CostModel& cost,
                      const StopCondition& stop) {
  if (in.size() <= 2) return in;
  Points out = {in.front()};
  std::size_t i = 0;
  while (i + 1 < in.size()) {
    std::size_t next = i + 1;
    for (std::size_t j = in.size() - 1; j > i + 1 && !stop.Expired(); --j) {
      const Eigen::Vector3d* before = out.size() >= 2 ? &out[out.size() - 2] : nullptr;
      const Eigen::Vector3d* after = j + 1 < in.size() ? &in[j + 1] : nullptr;
      const Points old_w(in.begin() + static_cast<std::ptrdiff_t>(i),
                         in.begin() + static_cast<std::ptrdiff_t>(j) + 1);
      const Points new_w = {in[i], in[j]};
      if (WindowCost(cost, new_w, 0, 1, before, after) >=
          WindowCost(cost, old_w, 0, old_w.size() - 1, before, after)) {
        continue;
      }
      if (!WindowYawOk(checker, new_w, before, after)) continue;
      if (checker.MotionValid(in[i], in[j])) {
        next = j;
        break;
      }
    }
    out.push_back(in[next]);
    i = next;
  }
  return out;
}

}  // namespace

Points ShortcutPath(const Points& points, const ValidityChecker& checker, const CostModel& cost,
                    int attempts, RandomStream& rng, const StopCondition& stop) {
  Points pts = GreedyShortcut(points, checker, cost, stop);
  // Random partial shortcuts: two random points q1, q2 on different segments
  // (by arc length); the window pts[ia] .. pts[ib + 1] becomes pts[ia], q1, q2,
  // pts[ib + 1] when q1-q2 is valid and the cost drops.
  std::vector<double> cum;
  auto rebuild = [&] {
    cum.assign(pts.size(), 0.0);
    for (std::size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).norm();
  };
  rebuild();
  constexpr double kMinPiece = 1e-6;
  for (int it = 0; it < attempts && pts.size() >= 3; ++it) {
    if ((it & 7) == 0 && stop.Expired()) break;
    const double total = cum.back();
    double s1 = rng.Uniform(0.0, total), s2 = rng.Uniform(0.0, total);
    if (s1 > s2) std::swap(s1, s2);
    const std::size_t ia = static_cast<std::size_t>(
        std::upper_bound(cum.begin(), cum.end(), s1) - cum.begin()) - 1;
    const std::size_t ib = static_cast<std::size_t>(
        std::upper_bound(cum.begin(), cum.end(), s2) - cum.begin()) - 1;
    if (ia >= ib || ib + 1 >= pts.size()) continue;
    auto at = [&](std::size_t seg, double s) {
      const double l = cum[seg + 1] - cum[seg];
      const double t = l > 0.0 ? (s - cum[seg]) / l : 0.0;
      return Eigen::Vector3d(pts[seg] + (pts[seg + 1] - pts[seg]) * t);
    };
    const Eigen::Vector3d q1 = at(ia, s1), q2 = at(ib, s2);
    const bool keep_q1 = (q1 - pts[ia]).norm() > kMinPiece;
    const bool keep_q2 = (q2 - pts[ib + 1]).norm() > kMinPiece;
    Points new_w = {pts[ia]};
    if (keep_q1) new_w.push_back(q1);
    if (keep_q2) new_w.push_back(q2);
    new_w.push_back(pts[ib + 1]);
    // q1 and q2 lie on valid segments: only the new straight piece needs a check.
    const Eigen::Vector3d& piece_a = keep_q1 ? q1 : pts[ia];
    const Eigen::Vector3d& piece_b = keep_q2 ? q2 : pts[ib + 1];
    const Eigen::Vector3d* before = ia > 0 ? &pts[ia - 1] : nullptr;
    const Eigen::Vector3d* after = ib + 2 < pts.size() ? &pts[ib + 2] : nullptr;
    const Points old_w(pts.begin() + static_cast<std::ptrdiff_t>(ia),
                       pts.begin() + static_cast<std::ptrdiff_t>(ib) + 2);
    const double c_new = WindowCost(cost, new_w, 0, new_w.size() - 1, before, after);
    const double c_old = WindowCost(cost, old_w, 0, old_w.size() - 1, before, after);
    if (!(c_new < c_old - 1e-12)) continue;
    if (!WindowYawOk(checker, new_w, before, after)) continue;
    if (!checker.MotionValid(piece_a, piece_b)) continue;
    Points next(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(ia));
    next.insert(next.end(), new_w.begin(), new_w.end());
    next.insert(next.end(), pts.begin() + static_cast<std::ptrdiff_t>(ib) + 2, pts.end());
    pts = std::move(next);
    rebuild();
  }
  return GreedyShortcut(pts, checker, cost, stop);
}

namespace {

// The best exact path of a Refine_RRT call and how a candidate gets in: it is
// shortcut first and kept when its cost of equation (1) is lower.
struct Incumbent {
  Points points;
  double cost = std::numeric_limits<double>::infinity();
  int improvements = 0;

  bool empty() const { return points.empty(); }
  void Offer(const Points& raw, int attempts, const ValidityChecker& checker, const CostModel& model,
             RandomStream& rng, const StopCondition& stop) {
    Points pts = ShortcutPath(raw, checker, model, attempts, rng, stop);
    // The lattice's paths are not built under the yaw-change limit.
    if (!YawLimitOk(checker, pts)) return;
    const double c = model.Evaluate(pts).total;
    if (c < cost) {
      points = std::move(pts);
      cost = c;
      ++improvements;
    }
  }
};

double Length(const Points& pts) {
  double l = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) l += (pts[i] - pts[i - 1]).norm();
  return l;
}

// The lattice passes of one call (RefineOptions::lattice_passes).
class LatticePhase {
 public:
  explicit LatticePhase(const RefineOptions& o) : o_(o) {}
  int searches() const { return searches_; }
  int paths() const { return paths_; }
  // Whether the next iteration is a pass. Another class can save at most
  // best - lower_bound: below the excess the passes are not worth their time.
  bool Due(const Incumbent& best, double lower_bound) const {
    return !best.empty() && passes_ < o_.lattice_passes &&
           best.cost > lower_bound * (1.0 + o_.lattice_min_excess);
  }
  // One pass: a path found by graph search over the whole free space, whatever
  // the class of the paths so far, offered to `best`. It may use half the time
  // left; a pass that runs out ends the phase (a finer one costs more).
  void Run(Incumbent& best, const ValidityChecker& checker, const CostModel& cost,
           const Eigen::Vector3d& start, const Eigen::Vector3d& goal, RandomStream& rng,
           const StopCondition& stop) {
    if (passes_ == 0) length_ = Length(best.points);
    const double h = std::max(length_ / (o_.lattice_divisions * std::ldexp(1.0, 2 * passes_++)),
                              checker.Resolution());
    if (h == last_spacing_) return;  // clamped at the resolution: already searched
    last_spacing_ = h;
    ++searches_;
    LatticeSearchOptions lo;
    lo.spacing_m = h;
    lo.max_expansions = o_.lattice_max_expansions;
    lo.heuristic_weight = o_.lattice_heuristic_weight;
    StopCondition pass_stop = stop;
    pass_stop.WithTimeout(0.5 * stop.RemainingSeconds());
    const LatticeSearchResult ls = LazyThetaStar(checker, start, goal, lo, pass_stop);
    if (ls.status == LatticeSearchStatus::kFound) {
      ++paths_;
      best.Offer(ls.points, o_.shortcut_attempts, checker, cost, rng, stop);
    } else if (ls.status == LatticeSearchStatus::kStopped) {
      passes_ = o_.lattice_passes;
    }
  }

 private:
  const RefineOptions& o_;
  int passes_ = 0, searches_ = 0, paths_ = 0;
  double last_spacing_ = 0.0;
  double length_ = 0.0;  // of the best path when the phase began
};

}  // namespace

RefineResult RefineRrt(RrtSolver& solver, const ValidityChecker& checker, const CostModel& cost,
                       const Waypoint& start, const Waypoint& goal, const StopCondition& stop,
                       const RefineOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&t0] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  RefineResult out;
  RefineSummary& sum = out.summary;
  RandomStream rng(options.seed);

  Incumbent best;
  Points partial;
  double partial_distance = std::numeric_limits<double>::infinity();
  std::string partial_message;
  // No path can cost less than this: reaching it ends the refinement early.
  const double lower_bound = cost.LowerBound(start.p, goal.p);
  bool at_lower_bound = false;
  LatticePhase lattice(options);
  // Algorithm 1: while time < timeout and not preempted and pathCost >= threshold.
  while (true) {
    sum.termination = stop.Check(best.cost);
    if (sum.termination != StopReason::kNone) break;
    if (best.cost <= lower_bound * (1.0 + 1e-12)) {
      at_lower_bound = true;
      break;
    }
    if (!best.empty() && solver.Anytime()) break;  // it already had the whole budget
    const bool lattice_turn = lattice.Due(best, lower_bound);
    if (!lattice_turn && options.max_solves > 0 && sum.solves >= options.max_solves) break;
    if (lattice_turn) {
      lattice.Run(best, checker, cost, start.p, goal.p, rng, stop);
    } else {
      SolveResult r = solver.Solve(start.p, goal.p, stop, rng.engine()());
      ++sum.solves;
      if (r.status == SolveStatus::kInvalidStart || r.status == SolveStatus::kInvalidGoal) {
        sum.status = r.status;
        sum.message = r.message;
        sum.total_time_s = elapsed();
        return out;
      }
      if (r.status == SolveStatus::kExact) {
        if (best.empty()) {
          // The first feasible path exists now (before its shortcutting).
          sum.time_to_first_solution_s = elapsed();
          sum.first_solution_cost = cost.Evaluate(r.points).total;
        }
        best.Offer(r.points, options.shortcut_attempts, checker, cost, rng, stop);
      } else if (best.empty() && r.distance_to_goal < partial_distance) {
        partial = std::move(r.points);
        partial_distance = r.distance_to_goal;
        partial_message = r.message;
      }
    }
    if (!best.empty() && options.best_path_shortcut_attempts > 0) {
      best.Offer(best.points, options.best_path_shortcut_attempts, checker, cost, rng, stop);
    }
  }
  sum.improvements = best.improvements;
  sum.lattice_passes = lattice.searches();
  sum.lattice_paths = lattice.paths();
  sum.total_time_s = elapsed();
  if (!best.empty()) {
    sum.status = SolveStatus::kExact;
    out.path = MakePath(best.points, start.yaw_rad, goal.yaw_rad);
    sum.cost = cost.Evaluate(best.points);
    sum.message = fmt::format("{} solve(s), {} lattice path(s), {} improvement(s); stopped: {}",
                              sum.solves, sum.lattice_paths, sum.improvements,
                              at_lower_bound ? "the straight-line lower bound was reached"
                                             : StopReasonName(sum.termination));
    return out;
  }
  sum.status = SolveStatus::kPartial;
  if (partial.empty()) partial = {start.p};
  out.path = MakePath(partial, start.yaw_rad, start.yaw_rad);
  if (out.path.size() >= 2) out.path.back().yaw_rad = out.path[out.path.size() - 2].yaw_rad;
  sum.cost = cost.Evaluate(partial);
  sum.message = fmt::format("no path to the goal before the stop ({}); {}",
                            StopReasonName(sum.termination),
                            partial_message.empty() ? std::string("the path ends at the start")
                                                    : partial_message);
  return out;
}

}  // namespace asv::planning
