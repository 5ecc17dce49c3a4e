#include "asv/planning/refine_rrt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace asv::planning {

Status RefineOptions::Validate() const {
  if (shortcut_attempts < 0 || best_path_shortcut_attempts < 0) {
    return Status::InvalidInput("shortcut attempts must be >= 0");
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

RefineResult RefineRrt(RrtSolver& solver, const ValidityChecker& checker, const CostModel& cost,
                       const Waypoint& start, const Waypoint& goal, const StopCondition& stop,
                       const RefineOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&t0] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  RefineResult out;
  RefineSummary& sum = out.summary;
  RandomStream rng(options.seed);

  Points best;
  double best_cost = std::numeric_limits<double>::infinity();
  Points partial;
  double partial_distance = std::numeric_limits<double>::infinity();
  std::string partial_message;
  // No path can cost less than this: reaching it ends the refinement early.
  const double lower_bound = cost.LowerBound(start.p, goal.p);
  bool at_lower_bound = false;
  // Algorithm 1: while time < timeout and not preempted and pathCost >= threshold.
  while (true) {
    sum.termination = stop.Check(best_cost);
    if (sum.termination != StopReason::kNone) break;
    if (best_cost <= lower_bound * (1.0 + 1e-12)) {
      at_lower_bound = true;
      break;
    }
    if (options.max_solves > 0 && sum.solves >= options.max_solves) break;
    if (!best.empty() && solver.Anytime()) break;  // it already had the whole budget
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
      Points pts = ShortcutPath(r.points, checker, cost, options.shortcut_attempts, rng, stop);
      const double c = cost.Evaluate(pts).total;
      if (c < best_cost) {
        best = std::move(pts);
        best_cost = c;
        ++sum.improvements;
      }
    } else if (best.empty() && r.distance_to_goal < partial_distance) {
      partial = std::move(r.points);
      partial_distance = r.distance_to_goal;
      partial_message = r.message;
    }
    if (!best.empty() && options.best_path_shortcut_attempts > 0) {
      Points pts = ShortcutPath(best, checker, cost, options.best_path_shortcut_attempts, rng, stop);
      const double c = cost.Evaluate(pts).total;
      if (c < best_cost) {
        best = std::move(pts);
        best_cost = c;
        ++sum.improvements;
      }
    }
  }
  sum.total_time_s = elapsed();
  if (!best.empty()) {
    sum.status = SolveStatus::kExact;
    out.path = MakePath(best, start.yaw_rad, goal.yaw_rad);
    sum.cost = cost.Evaluate(best);
    sum.message = fmt::format("{} solve(s), {} improvement(s); stopped: {}", sum.solves,
                              sum.improvements,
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
