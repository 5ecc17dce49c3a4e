// Trajectory supervisor (paper, section 1.4 "low-level supervisory system"; the
// TS "exploits concatenations of fifth-order polynomials providing smooth
// trajectories between waypoints [Macfarlane & Croft 2003] while ensuring the
// velocity and tolerance constraints").
//
// One quintic per segment and axis, p(t) = sum c_k t^k, with position, velocity
// and acceleration prescribed at both ends, so p, v, a are continuous at every
// waypoint by construction. Interior waypoints are passed with a velocity along
// the bisector of the two segment directions (slower at sharp turns) and zero
// acceleration; the trajectory starts at rest (or from a given state, so a
// replanned path joins the current motion without a jump) and ends at rest.
// Each segment's duration is the smallest found (by checking the polynomial's
// speed and acceleration) that keeps the speed within the segment's max speed
// (the planner's cst.ms) and the acceleration within the max acceleration.
// Yaw gets its own quintic per segment through the waypoint yaws, taken the
// shortest way around. World frame, metres, seconds, radians.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/core/vehicle_interface.h"

namespace asv::planning {

struct TrajectoryOptions {
  double max_speed_mps = 0.3;      // default segment speed limit (when none is given)
  double max_acc_mps2 = 0.5;       // acceleration limit, every segment
  double max_yaw_rate = 0.5;       // rad/s
  double sample_rate_hz = 100.0;   // reference rate of SampleAtRate()
  // The speed and acceleration checks aim this fraction below the limits, so the
  // continuous-time maximum (found from 16 samples refined by a parabola) stays
  // under the limit.
  double limit_margin = 0.995;
  Status Validate() const;
};

// The current motion a new trajectory starts from (replanning: no jump).
struct TrajectoryStart {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate = 0.0;
};

struct TrajectorySample {
  double t_s = 0.0;  // since the trajectory's start
  Reference ref;     // p, v, a, yaw, yaw rate (contact_force_N = 0)
};

class QuinticTrajectory {
 public:
  // `points`: the waypoints, world frame. `yaws_rad`: one per waypoint, or empty
  // (the yaw is then held at the start yaw). `segment_max_speed_mps`: one per
  // segment (points.size() - 1), or empty (options.max_speed_mps everywhere).
  // With `start`, the trajectory begins at start.p_W with its velocity and
  // acceleration and goes through every point (points[0] included, unless it
  // coincides with start.p_W); without it, it begins at rest at points[0].
  // Consecutive duplicate points (same place and yaw) are merged.
  // Errors (InvalidInput): fewer than 2 points without a start, non-finite
  // values, non-positive limits, sizes that do not match.
  static Result<QuinticTrajectory> Build(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<double>& yaws_rad,
                                         const std::vector<double>& segment_max_speed_mps,
                                         const TrajectoryOptions& options,
                                         const std::optional<TrajectoryStart>& start = {});

  double Duration() const { return seg_t0_.empty() ? 0.0 : seg_t0_.back() + seg_T_.back(); }
  int NumSegments() const { return static_cast<int>(seg_T_.size()); }
  // Time at which the trajectory passes the start of segment i (i == NumSegments():
  // the end), seconds.
  double SegmentStartTime(int i) const;
  double SegmentDuration(int i) const { return seg_T_[static_cast<size_t>(i)]; }
  // The speed limit segment i was built for, m/s.
  double SegmentMaxSpeed(int i) const { return seg_ms_[static_cast<size_t>(i)]; }
  // The knot points (the start and the merged waypoints), world frame.
  const std::vector<Eigen::Vector3d>& Knots() const { return knots_; }

  // The reference at time t (clamped to [0, Duration()]).
  Reference Sample(double t_s) const;
  // Segment index that contains t (the last one for t >= Duration()).
  int SegmentAt(double t_s) const;
  // References at `rate_hz` from t = 0 to the end (the final sample at Duration()).
  std::vector<TrajectorySample> SampleAtRate(double rate_hz) const;

 private:
  QuinticTrajectory() = default;
  // Per segment: coefficients c_k (k = 0..5) of p(t - t0) per axis, and of yaw.
  std::vector<Eigen::Matrix<double, 3, 6>> seg_c_;
  std::vector<Eigen::Matrix<double, 6, 1>> seg_yaw_c_;
  std::vector<double> seg_t0_, seg_T_, seg_ms_;
  std::vector<Eigen::Vector3d> knots_;
};

}  // namespace asv::planning
