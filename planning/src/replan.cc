#include "asv/planning/replan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace asv::planning {

const char* ReactionName(Reaction r) {
  switch (r) {
    case Reaction::kBrake: return "brake";
    case Reaction::kEscape: return "escape";
    case Reaction::kReplan: return "replan";
  }
  return "replan";
}

Status ReactionOptions::Validate() const {
  if (!(brake_time_s >= 0.0 && escape_time_s > brake_time_s)) {
    return Status::InvalidInput("reaction thresholds must satisfy 0 <= T_b < T_e");
  }
  return Status::Ok();
}

Status RepTimeEstimator::Options::Validate() const {
  if (window < 1 || !(safety_factor > 0.0) || !(min_s > 0.0 && max_s >= min_s) ||
      !(initial_s >= min_s && initial_s <= max_s)) {
    return Status::InvalidInput("estimatedRepTime: window >= 1, factor > 0, 0 < min <= initial <= max required");
  }
  return Status::Ok();
}

RepTimeEstimator::RepTimeEstimator(const Options& options) : options_(options) {
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
}

Status DeviationOptions::Validate() const {
  if (!(max_range_m > 0.0)) return Status::InvalidInput("deviation: maxRange must be > 0");
  return Status::Ok();
}

Status ThresholdOptions::Validate() const {
  if (!(base_slack >= 0.0) || !(urgency_slack >= 0.0)) return Status::InvalidInput("threshold: slacks must be >= 0");
  return Status::Ok();
}

Status ReplanOptions::Validate() const {
  ASV_RETURN_IF_ERROR(deviation.Validate());
  ASV_RETURN_IF_ERROR(threshold.Validate());
  return refine.Validate();
}

Status EscapeOptions::Validate() const {
  if (!(min_radius_m > 0.0 && max_radius_m >= min_radius_m) || candidates < 1 || !(min_obstacle_distance_m >= 0.0) ||
      !(target_margin_m >= 0.0) || !(plan_timeout_s > 0.0)) {
    return Status::InvalidInput("escape: 0 < min radius <= max radius, candidates >= 1, margins >= 0, timeout > 0");
  }
  return Status::Ok();
}

ReactionDecision DecideReaction(double d_obs_m, double v_mean_mps, const ReactionOptions& o) {
  ReactionDecision d;
  d.ttc_s = v_mean_mps > 0.0 ? std::max(0.0, d_obs_m) / v_mean_mps
                             : std::numeric_limits<double>::infinity();
  if (d.ttc_s <= o.brake_time_s) {
    d.reaction = Reaction::kBrake;
  } else if (d.ttc_s <= o.escape_time_s) {
    d.reaction = Reaction::kEscape;
  } else {
    d.reaction = Reaction::kReplan;
  }
  return d;
}

void RepTimeEstimator::Record(double seconds) {
  recent_.push_back(std::max(0.0, seconds));
  while (recent_.size() > std::max<std::size_t>(1, options_.window)) recent_.pop_front();
}

double RepTimeEstimator::Estimate() const {
  if (recent_.empty()) return options_.initial_s;
  const double worst = *std::max_element(recent_.begin(), recent_.end());
  return std::clamp(options_.safety_factor * worst, options_.min_s, options_.max_s);
}

namespace {
std::vector<double> CumulativeLength(const Path& path) {
  std::vector<double> cum(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) cum[i] = cum[i - 1] + (path[i].p - path[i - 1].p).norm();
  return cum;
}
double SegmentYaw(const Path& path, std::size_t seg) {
  if (seg + 1 >= path.size()) return path.empty() ? 0.0 : path.back().yaw_rad;
  const Eigen::Vector2d d = (path[seg + 1].p - path[seg].p).head<2>();
  return d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : path[seg].yaw_rad;
}
}  // namespace

PathLocation LocateOnPath(const Path& path, const Eigen::Vector3d& p) {
  PathLocation best;
  if (path.empty()) return best;
  best.point = path.front().p;
  if (path.size() == 1) return best;
  const std::vector<double> cum = CumulativeLength(path);
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d a = path[i].p, d = path[i + 1].p - a;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d q = a + d * t;
    const double dist = (q - p).norm();
    if (dist < best_d - 1e-12) {
      best_d = dist;
      best.segment = i;
      best.point = q;
      best.arc_length_m = cum[i] + t * std::sqrt(l2);
    }
  }
  return best;
}

PathLocation PointAtArcLength(const Path& path, double s) {
  PathLocation loc;
  if (path.empty()) return loc;
  loc.point = path.front().p;
  if (path.size() == 1) return loc;
  const std::vector<double> cum = CumulativeLength(path);
  s = std::clamp(s, 0.0, cum.back());
  std::size_t i = 0;
  while (i + 2 < path.size() && cum[i + 1] < s) ++i;
  const double l = cum[i + 1] - cum[i];
  const double t = l > 0.0 ? (s - cum[i]) / l : 0.0;
  loc.segment = i;
  loc.arc_length_m = s;
  loc.point = path[i].p + (path[i + 1].p - path[i].p) * t;
  return loc;
}

Result<DeviationPoint> SelectDeviationWaypoint(const Eigen::Vector3d& q_c,
                                               const Eigen::Vector3d& q_obs, const Path& path_old,
                                               double t_rp_s, double v_mean_mps,
                                               const DeviationOptions& options) {
  if (path_old.size() < 2) return Status::InvalidInput("selectDeviationWP needs a path of two or more waypoints");
  const std::vector<double> cum = CumulativeLength(path_old);
  const double s_c = LocateOnPath(path_old, q_c).arc_length_m;
  const double s_obs = LocateOnPath(path_old, q_obs).arc_length_m;
  // q_rp: where the vehicle is after t_rp if it keeps following path_old.
  const double s_rp = s_c + std::max(0.0, v_mean_mps) * std::max(0.0, t_rp_s);
  const double s_limit = s_obs - options.max_range_m;  // q'_obs: maxRange before q_obs
  if (s_rp > s_limit) {
    return Status::Failed(fmt::format(
        "no safe deviation: after {:.3f} s the vehicle is {:.3f} m along the path, past the point "
        "{:.3f} m before the obstacle (maxRange {:.3f} m)",
        t_rp_s, s_rp, s_limit, options.max_range_m));
  }
  DeviationPoint out;
  out.q_rp = PointAtArcLength(path_old, s_rp).point;
  // A waypoint that follows q_rp and precedes q_obs keeping maxRange from it.
  for (std::size_t k = 0; k < path_old.size(); ++k) {
    if (cum[k] <= s_rp || cum[k] > s_limit) continue;
    if ((path_old[k].p - q_obs).norm() < options.max_range_m) continue;
    out.kind = DeviationKind::kWaypoint;
    out.old_index = k;
    out.arc_length_m = cum[k];
    out.waypoint = path_old[k];
    return out;
  }
  // Otherwise the midpoint q_m of q_rp and q'_obs (taken along the path, which is
  // the straight midpoint when both lie on the segment meeting the obstacle).
  const PathLocation m = PointAtArcLength(path_old, 0.5 * (s_rp + s_limit));
  out.kind = DeviationKind::kMidpoint;
  out.old_index = m.segment;
  out.arc_length_m = m.arc_length_m;
  out.waypoint = Waypoint{m.point, SegmentYaw(path_old, m.segment)};
  return out;
}

double SetThreshold(const CostModel& cost, const Eigen::Vector3d& wp_rp,
                    const Eigen::Vector3d& q_goal, double t_rp_s, double t_ttc_s,
                    const ThresholdOptions& options) {
  const double urgency = t_ttc_s > 0.0 ? std::min(1.0, std::max(0.0, t_rp_s) / t_ttc_s) : 1.0;
  return cost.LowerBound(wp_rp, q_goal) * (1.0 + options.base_slack + options.urgency_slack * urgency);
}

Result<ReplanResult> Replan(RrtSolver& solver, const ValidityChecker& checker,
                            const CostModel& cost, RepTimeEstimator& estimator,
                            const Eigen::Vector3d& q_c, const Waypoint& q_goal,
                            const Path& path_old, const Eigen::Vector3d& q_obs, double t_ttc_s,
                            double v_mean_mps, const ReplanOptions& options,
                            const StopCondition& cancel) {
  ASV_RETURN_IF_ERROR(options.Validate());
  ReplanResult out;
  out.t_rp_s = estimator.Estimate();
  auto dev = SelectDeviationWaypoint(q_c, q_obs, path_old, out.t_rp_s, v_mean_mps, options.deviation);
  if (!dev.ok()) return dev.status();
  out.deviation = *dev;
  out.threshold = SetThreshold(cost, dev->waypoint.p, q_goal.p, out.t_rp_s, t_ttc_s, options.threshold);
  StopCondition stop = cancel;
  stop.WithTimeout(out.t_rp_s).WithCostThreshold(out.threshold);
  RefineResult r = RefineRrt(solver, checker, cost, dev->waypoint, q_goal, stop, options.refine);
  out.summary = r.summary;
  estimator.Record(r.summary.time_to_first_solution_s >= 0.0 ? r.summary.time_to_first_solution_s
                                                             : r.summary.total_time_s);
  if (r.summary.status != SolveStatus::kExact) {
    return Status::Failed(fmt::format("replanning from the deviation point found no path: {}",
                                      r.summary.message));
  }
  out.new_path = std::move(r.path);
  // The old path from q_c to the deviation point, then the new path.
  const double s_c = LocateOnPath(path_old, q_c).arc_length_m;
  const std::vector<double> cum = CumulativeLength(path_old);
  out.joined.push_back(Waypoint{q_c, SegmentYaw(path_old, LocateOnPath(path_old, q_c).segment)});
  for (std::size_t k = 0; k < path_old.size(); ++k) {
    if (cum[k] > s_c + 1e-9 && cum[k] < dev->arc_length_m - 1e-9) out.joined.push_back(path_old[k]);
  }
  if ((out.joined.back().p - out.new_path.front().p).norm() < 1e-9) out.joined.pop_back();
  out.joined.insert(out.joined.end(), out.new_path.begin(), out.new_path.end());
  // Yaw to the next waypoint along the joined path, the goal's yaw at the end.
  out.joined = MakePath(Positions(out.joined), out.joined.front().yaw_rad, q_goal.yaw_rad);
  return out;
}

Result<EscapeResult> Escape(RrtSolver& solver, const ValidityChecker& checker,
                            const CostModel& cost, const Eigen::Vector3d& q_c, double yaw_c_rad,
                            const Eigen::Vector3d& q_obs, const EscapeOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  RandomStream rng(options.seed);
  const Eigen::Vector3d heading(std::cos(yaw_c_rad), std::sin(yaw_c_rad), 0.0);
  struct Candidate {
    Eigen::Vector3d p;
    double score;
    bool preferred;
  };
  std::vector<Candidate> cands;
  for (int i = 0; i < options.candidates; ++i) {
    Eigen::Vector3d dir(rng.Normal(), rng.Normal(), rng.Normal());
    if (dir.norm() < 1e-9) continue;
    dir.normalize();
    const double r = rng.Uniform(options.min_radius_m, options.max_radius_m);
    const Eigen::Vector3d p = q_c + dir * r;
    if (!checker.StateValid(p) || checker.Clearance(p) < options.target_margin_m) continue;
    if (options.admissible && !options.admissible(p)) continue;
    const double d_obs = (p - q_obs).norm();
    if (d_obs < options.min_obstacle_distance_m) continue;
    // Prefer far from the obstacle, close to the current heading, and short.
    const double turn = std::acos(std::clamp(dir.dot(heading), -1.0, 1.0));
    const bool preferred = options.preferred && options.preferred(p);
    cands.push_back({p, d_obs - 0.5 * turn - 0.25 * r, preferred});
  }
  if (cands.empty()) {
    return Status::Failed("escape: no safe target in free space around the vehicle");
  }
  std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
    if (a.preferred != b.preferred) return a.preferred;
    return a.score > b.score;
  });
  EscapeResult out;
  for (const Candidate& c : cands) {
    if (checker.MotionValid(q_c, c.p)) {
      Path straight = MakePath({q_c, c.p}, yaw_c_rad, yaw_c_rad);
      if (options.path_admissible && !options.path_admissible(straight)) continue;
      out.target = Waypoint{c.p, yaw_c_rad};
      out.path = std::move(straight);
      out.straight = true;
      return out;
    }
  }
  RefineOptions ro;
  ro.seed = DeriveSeed(options.seed, "escape");
  ro.max_solves = options.plan_max_solves;
  for (const Candidate& c : cands) {
    Waypoint start{q_c, yaw_c_rad}, target{c.p, yaw_c_rad};
    RefineResult r = RefineRrt(solver, checker, cost, start, target,
                               StopCondition::Timeout(options.plan_timeout_s), ro);
    if (r.summary.status == SolveStatus::kExact) {
      if (options.path_admissible && !options.path_admissible(r.path)) continue;
      out.target = target;
      out.path = std::move(r.path);
      return out;
    }
    if (r.summary.status == SolveStatus::kInvalidStart) break;
  }
  return Status::Failed("escape: no safe target reachable from the vehicle's position");
}

}  // namespace asv::planning
