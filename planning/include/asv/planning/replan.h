// Reacting to an obstacle on the current path (section 1.2, Fig. 4 and
// Algorithm 2): the Brake / Escape / Replan policy on the time to collision,
// Replan's estimatedRepTime, selectDeviationWP and setThreshold, and the Escape
// path. Free of executive types: the plan supervisor passes positions, paths
// and times. World frame, metres, seconds.
#pragma once

#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/core/waypoint.h"
#include "asv/planning/cost.h"
#include "asv/planning/refine_rrt.h"

namespace asv::planning {

// ---- Reaction policy ----------------------------------------------------
enum class Reaction { kBrake, kEscape, kReplan };
const char* ReactionName(Reaction r);

struct ReactionOptions {
  double brake_time_s = 1.0;   // T_b
  double escape_time_s = 4.0;  // T_e (> T_b)
  Status Validate() const;
};

struct ReactionDecision {
  Reaction reaction = Reaction::kReplan;
  double ttc_s = 0.0;  // t_ttc = d_obs / v_mean (+inf when v_mean <= 0)
};

// Brake if t_ttc <= T_b, Escape if T_b < t_ttc <= T_e, Replan if t_ttc > T_e;
// d_obs: obstacle distance along the trajectory (m), v_mean: mean speed (m/s).
ReactionDecision DecideReaction(double d_obs_m, double v_mean_mps, const ReactionOptions& options);

// ---- Algorithm 2 ----------------------------------------------------------
// estimatedRepTime from the planner's measured recent behaviour: a safety factor
// times the largest of the last `window` measured Refine times (a replan given
// that budget would have finished in each of them), clamped to [min, max];
// `initial_s` before any measurement.
class RepTimeEstimator {
 public:
  struct Options {
    std::size_t window = 8;
    double safety_factor = 1.5;
    double min_s = 0.005;
    double max_s = 2.0;
    double initial_s = 0.05;
    Status Validate() const;
  };
  RepTimeEstimator() : RepTimeEstimator(Options{}) {}
  // Precondition: options.Validate().ok().
  explicit RepTimeEstimator(const Options& options);
  // Records the wall-clock time one planning call took until it had a usable
  // (exact) path: its time to first solution, seconds.
  void Record(double seconds);
  double Estimate() const;
  std::size_t samples() const { return recent_.size(); }

 private:
  Options options_;
  std::deque<double> recent_;
};

// Where a position lies along a path: the segment index and the arc length.
struct PathLocation {
  std::size_t segment = 0;  // between waypoints segment and segment + 1
  double arc_length_m = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};
// The closest point of the path to p.
PathLocation LocateOnPath(const Path& path, const Eigen::Vector3d& p);
// The point at arc length s (clamped to [0, length]).
PathLocation PointAtArcLength(const Path& path, double s_m);

enum class DeviationKind { kWaypoint, kMidpoint };
struct DeviationPoint {
  DeviationKind kind = DeviationKind::kWaypoint;
  Waypoint waypoint;          // wp_rp
  std::size_t old_index = 0;  // kWaypoint: its index in path_old; kMidpoint: the segment it lies on
  double arc_length_m = 0.0;  // along path_old
  Eigen::Vector3d q_rp = Eigen::Vector3d::Zero();  // position after t_rp
};

struct DeviationOptions {
  double max_range_m = 1.0;  // maxRange: the range kept from q_obs
  Status Validate() const;
};

// selectDeviationWP(q_c, q_obs, path_old, t_rp), as the paper describes it: q_rp
// is where the vehicle will be after t_rp following path_old from q_c at
// v_mean; if a waypoint of path_old follows q_rp and precedes q_obs by at least
// maxRange (along the path and in straight line) the first such waypoint is the
// deviation waypoint; otherwise q_rp is on the segment that meets the obstacle and
// the deviation point is the midpoint of q_rp and q'_obs, the point of the path
// at maxRange before q_obs. Fails (kFailed) when q_rp is already within maxRange of
// q_obs: no safe deviation, the caller escapes or brakes.
Result<DeviationPoint> SelectDeviationWaypoint(const Eigen::Vector3d& q_c,
                                               const Eigen::Vector3d& q_obs, const Path& path_old,
                                               double t_rp_s, double v_mean_mps,
                                               const DeviationOptions& options);

// setThreshold(wp_rp, q_goal, t_rp, t_ttc): the straight-line cost lower bound
// times 1 + base_slack + urgency_slack * min(1, t_rp / t_ttc); the less time
// there is before the obstacle, the sooner a path is accepted.
struct ThresholdOptions {
  double base_slack = 0.05;
  double urgency_slack = 0.5;
  Status Validate() const;
};
double SetThreshold(const CostModel& cost, const Eigen::Vector3d& wp_rp,
                    const Eigen::Vector3d& q_goal, double t_rp_s, double t_ttc_s,
                    const ThresholdOptions& options = {});

struct ReplanOptions {
  DeviationOptions deviation;
  ThresholdOptions threshold;
  RefineOptions refine;
  Status Validate() const;
};

struct ReplanResult {
  DeviationPoint deviation;
  double t_rp_s = 0.0;
  double threshold = 0.0;
  Path new_path;  // from the deviation waypoint to the goal
  // The path to fly: path_old from q_c to the deviation waypoint, then new_path.
  Path joined;
  RefineSummary summary;
};

// Algorithm 2, Replan(q_goal, path_old, q_obs, t_ttc) with q_c the current
// position. Records the measured time in `estimator`. `cancel` (may be default)
// preempts. Fails when no deviation point exists or the refine found no exact path.
Result<ReplanResult> Replan(RrtSolver& solver, const ValidityChecker& checker,
                            const CostModel& cost, RepTimeEstimator& estimator,
                            const Eigen::Vector3d& q_c, const Waypoint& q_goal,
                            const Path& path_old, const Eigen::Vector3d& q_obs, double t_ttc_s,
                            double v_mean_mps, const ReplanOptions& options,
                            const StopCondition& cancel = {});

// ---- Escape -----------------------------------------------------------------
struct EscapeOptions {
  // Candidate targets on spheres of these radii around q_c (metres): close.
  double min_radius_m = 1.0;
  double max_radius_m = 3.0;
  int candidates = 64;
  // Far enough from the obstacle to replan from: distance to q_obs (m)...
  double min_obstacle_distance_m = 1.5;
  // ...and a free margin beyond the required clearance at the target (m).
  double target_margin_m = 0.2;
  std::uint64_t seed = 7;
  // For a path when no straight escape is valid: Refine_RRT per candidate with
  // at most plan_max_solves solves (seeded from `seed`), within plan_timeout_s
  // of wall-clock. A solve that finds a path ends there, so with a solve limit
  // the path does not depend on the machine's speed; without one (<= 0) the
  // refinement restarts until the timeout, and a faster or idler machine
  // returns another path.
  double plan_timeout_s = 0.02;
  int plan_max_solves = 3;
  // When set, candidate targets for which it is true come first, whatever
  // their score: e.g. targets in cubes observed free, so that a map that keeps
  // unknown space retreats into space the camera has seen.
  std::function<bool(const Eigen::Vector3d&)> preferred;
  // When set, only targets for which it is true are candidates, and only a
  // path (straight or planned) for which `path_admissible` is true (when set)
  // is taken: e.g. targets and paths that keep the clearance from unknown
  // space as well as from obstacles. No admissible candidate: the escape fails.
  std::function<bool(const Eigen::Vector3d&)> admissible;
  std::function<bool(const Path&)> path_admissible;
  Status Validate() const;
};

struct EscapeResult {
  Waypoint target;  // q_target
  Path path;        // from q_c to q_target
  bool straight = false;
};

// Selects a close, safe target in free space away from q_obs (the candidates
// `options.preferred` accepts first, then the one that deviates least from the
// current heading and lies farthest from the obstacle) and a path to it: the
// straight segment when valid, else a Refine_RRT path. Fails when no candidate
// is valid (and admissible, with a admissible path).
Result<EscapeResult> Escape(RrtSolver& solver, const ValidityChecker& checker,
                            const CostModel& cost, const Eigen::Vector3d& q_c, double yaw_c_rad,
                            const Eigen::Vector3d& q_obs, const EscapeOptions& options);

}  // namespace asv::planning
