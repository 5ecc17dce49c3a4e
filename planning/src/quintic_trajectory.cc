#include "asv/planning/quintic_trajectory.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "asv/core/pose.h"

namespace asv::planning {
namespace {

// Quintic coefficients (in t, t in [0, T]) of one scalar with boundary values
// p, v, a at both ends (the standard closed form; Macfarlane & Croft, eq. 3).
inline void QuinticCoefficients(double p0, double v0, double a0, double p1, double v1,
                                double a1, double T, double* c) {
  const double h = p1 - p0;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  c[0] = p0;
  c[1] = v0;
  c[2] = 0.5 * a0;
  c[3] = (20.0 * h - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3);
  c[4] = (-30.0 * h + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T4);
  c[5] = (12.0 * h - 6.0 * (v1 + v0) * T + (a1 - a0) * T2) / (2.0 * T5);
}

struct Boundary {
  Eigen::Vector3d p, v, a;
  double yaw, yaw_rate;
};

// Maximum over [0, T] of |first derivative| (speed) and |second derivative| of a
// 3-axis quintic, from 16 uniform samples refined by a parabola through the
// largest sample and its neighbours.
void MaxSpeedAcc(const Eigen::Matrix<double, 3, 6>& c, double T, double* vmax, double* amax) {
  constexpr int kN = 16;
  double vs[kN + 1], as[kN + 1];
  for (int i = 0; i <= kN; ++i) {
    const double t = T * i / kN;
    const Eigen::Vector3d v =
        c.col(1) + t * (2.0 * c.col(2) + t * (3.0 * c.col(3) + t * (4.0 * c.col(4) + t * 5.0 * c.col(5))));
    const Eigen::Vector3d a =
        2.0 * c.col(2) + t * (6.0 * c.col(3) + t * (12.0 * c.col(4) + t * 20.0 * c.col(5)));
    vs[i] = v.norm();
    as[i] = a.norm();
  }
  auto refine = [](const double* f) {
    int k = 0;
    for (int i = 1; i <= kN; ++i)
      if (f[i] > f[k]) k = i;
    if (k == 0 || k == kN) return f[k];
    const double den = f[k - 1] - 2.0 * f[k] + f[k + 1];
    if (den >= 0.0) return f[k];
    const double num = f[k - 1] - f[k + 1];
    return f[k] - num * num / (8.0 * den);  // parabola vertex value
  };
  *vmax = refine(vs);
  *amax = refine(as);
}

double MaxYawRate(const Eigen::Matrix<double, 6, 1>& c, double T) {
  constexpr int kN = 16;
  double m = 0.0;
  for (int i = 0; i <= kN; ++i) {
    const double t = T * i / kN;
    m = std::max(m, std::abs(c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))));
  }
  return m;
}

}  // namespace

Status TrajectoryOptions::Validate() const {
  if (!(max_speed_mps > 0.0) || !std::isfinite(max_speed_mps))
    return Status::InvalidInput("trajectory: max speed must be > 0, got " + std::to_string(max_speed_mps));
  if (!(max_acc_mps2 > 0.0) || !std::isfinite(max_acc_mps2))
    return Status::InvalidInput("trajectory: max acceleration must be > 0, got " + std::to_string(max_acc_mps2));
  if (!(max_yaw_rate > 0.0) || !std::isfinite(max_yaw_rate))
    return Status::InvalidInput("trajectory: max yaw rate must be > 0");
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz))
    return Status::InvalidInput("trajectory: sample rate must be > 0, got " + std::to_string(sample_rate_hz));
  if (!(limit_margin > 0.5 && limit_margin <= 1.0))
    return Status::InvalidInput("trajectory: limit margin must be in (0.5, 1]");
  return Status::Ok();
}

namespace {

// The inputs of Build, checked (sizes agree, everything finite, speeds > 0).
Status CheckBuildInputs(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& yaws_rad,
                        const std::vector<double>& segment_max_speed_mps,
                        const std::optional<TrajectoryStart>& start) {
  if (points.empty() || (points.size() < 2 && !start))
    return Status::InvalidInput("trajectory: need at least 2 waypoints (or a start state and 1)");
  if (!yaws_rad.empty() && yaws_rad.size() != points.size())
    return Status::InvalidInput("trajectory: " + std::to_string(yaws_rad.size()) + " yaws for " +
                                std::to_string(points.size()) + " waypoints");
  const size_t n_given_segs = start ? points.size() : points.size() - 1;
  if (!segment_max_speed_mps.empty() && segment_max_speed_mps.size() != n_given_segs)
    return Status::InvalidInput("trajectory: " + std::to_string(segment_max_speed_mps.size()) +
                                " segment speeds for " + std::to_string(n_given_segs) + " segments");
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) return Status::InvalidInput("trajectory: waypoint " + std::to_string(i) + " is not finite");
  for (double y : yaws_rad)
    if (!std::isfinite(y)) return Status::InvalidInput("trajectory: a yaw is not finite");
  for (double s : segment_max_speed_mps)
    if (!(s > 0.0) || !std::isfinite(s)) return Status::InvalidInput("trajectory: segment max speeds must be > 0");
  if (start && !(start->p_W.allFinite() && start->v_W.allFinite() && start->a_W.allFinite() &&
                 std::isfinite(start->yaw_rad) && std::isfinite(start->yaw_rate)))
    return Status::InvalidInput("trajectory: start state is not finite");

  return Status::Ok();
}

// The quintic of one segment between boundaries b0 and b1 (position and yaw),
// lengthened from *T until it keeps the speed ms, the acceleration and the yaw
// rate limits (times the margin; a faster start raises its own limits).
void FitSegment(const Boundary& b0, const Boundary& b1, double ms, const TrajectoryOptions& options, double* T,
                Eigen::Matrix<double, 3, 6>* c, Eigen::Matrix<double, 6, 1>* yc) {
  const double amax = options.max_acc_mps2;
  // A start faster than the limit cannot be helped: the limit for this
  // segment is then the start speed (and acceleration).
  const double vlim = std::max(ms, b0.v.norm()) * options.limit_margin;
  const double alim = std::max(amax, b0.a.norm()) * options.limit_margin;
  const double wlim = std::max(options.max_yaw_rate, std::abs(b0.yaw_rate)) * options.limit_margin;
  // Lengthening a segment lowers its peak speed and acceleration towards the
  // boundary values, which are inside the limits. Rest to rest, peak speed
  // scales as 1 / T and acceleration as 1 / T^2, so the first step is exact;
  // with boundary velocities the step grows each round.
  for (int iter = 0;; ++iter) {
    for (int ax = 0; ax < 3; ++ax) {
      double cc[6];
      QuinticCoefficients(b0.p[ax], b0.v[ax], b0.a[ax], b1.p[ax], b1.v[ax], b1.a[ax], (*T), cc);
      for (int k = 0; k < 6; ++k) (*c)(ax, k) = cc[k];
    }
    QuinticCoefficients(b0.yaw, b0.yaw_rate, 0.0, b1.yaw, b1.yaw_rate, 0.0, (*T), yc->data());
    double vm = 0.0, am = 0.0;
    MaxSpeedAcc(*c, (*T), &vm, &am);
    const double wm = MaxYawRate(*yc, (*T));
    const double scale = std::max({vm / vlim, std::sqrt(am / alim), wm / wlim});
    if (scale <= 1.0 || iter == 60) {
      break;
    }
    (*T) *= std::min(2.0, 1.0 + (scale - 1.0) * (1.0 + 0.25 * iter) + 1e-3);
  }
}

// Knots: (start,) waypoints; yaws unwrapped the shortest way; per-segment max
// speed MS[i] of the segment from knot i. Consecutive duplicates (position and
// yaw within 1e-9) are merged, keeping the lower segment speed.
struct KnotList {
  std::vector<Eigen::Vector3d> P;
  std::vector<double> Y, MS;
};

KnotList MakeKnots(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& yaws_rad,
                const std::vector<double>& segment_max_speed_mps, const TrajectoryOptions& options,
                const std::optional<TrajectoryStart>& start) {
  KnotList k;
  k.P.reserve(points.size() + 1);
  k.Y.reserve(points.size() + 1);
  k.MS.reserve(points.size() + 1);
  const double yaw0 = start ? start->yaw_rad : (yaws_rad.empty() ? 0.0 : yaws_rad[0]);
  k.P.push_back(start ? start->p_W : points[0]);
  k.Y.push_back(yaw0);
  const size_t first = start ? 0 : 1;
  for (size_t i = first; i < points.size(); ++i) {
    const double yaw_i = yaws_rad.empty() ? yaw0 : k.Y.back() + WrapAngle(yaws_rad[i] - k.Y.back());
    const double ms = segment_max_speed_mps.empty() ? options.max_speed_mps : segment_max_speed_mps[i - first];
    if ((points[i] - k.P.back()).norm() < 1e-9 && std::abs(yaw_i - k.Y.back()) < 1e-9) {
      if (!k.MS.empty()) k.MS.back() = std::min(k.MS.back(), ms);
      continue;  // duplicate
    }
    k.P.push_back(points[i]);
    k.Y.push_back(yaw_i);
    k.MS.push_back(ms);
  }
  return k;
}

}  // namespace

Result<QuinticTrajectory> QuinticTrajectory::Build(const std::vector<Eigen::Vector3d>& points,
                                                   const std::vector<double>& yaws_rad,
                                                   const std::vector<double>& segment_max_speed_mps,
                                                   const TrajectoryOptions& options,
                                                   const std::optional<TrajectoryStart>& start) {
  ASV_RETURN_IF_ERROR(options.Validate());
  ASV_RETURN_IF_ERROR(CheckBuildInputs(points, yaws_rad, segment_max_speed_mps, start));

  KnotList knots = MakeKnots(points, yaws_rad, segment_max_speed_mps, options, start);
  std::vector<Eigen::Vector3d>& P = knots.P;
  std::vector<double>& Y = knots.Y;
  std::vector<double>& MS = knots.MS;
  QuinticTrajectory traj;
  traj.knots_ = P;
  const size_t ns = P.size() - 1;
  if (ns == 0) {
    // Everything coincides with the start: a single degenerate segment that
    // brings a moving start to rest is not needed when the start is at rest.
    const bool moving = start && (start->v_W.norm() > 1e-9 || start->a_W.norm() > 1e-9 ||
                                  std::abs(start->yaw_rate) > 1e-9);
    if (!moving) {
      traj.seg_c_.push_back(Eigen::Matrix<double, 3, 6>::Zero());
      traj.seg_c_.back().col(0) = P[0];
      Eigen::Matrix<double, 6, 1> yc = Eigen::Matrix<double, 6, 1>::Zero();
      yc[0] = Y[0];
      traj.seg_yaw_c_.push_back(yc);
      traj.seg_t0_.push_back(0.0);
      traj.seg_T_.push_back(0.0);
      traj.seg_ms_.push_back(options.max_speed_mps);
      return traj;
    }
    P.push_back(P[0]);
    Y.push_back(Y[0]);
    MS.push_back(options.max_speed_mps);
  }
  const size_t nseg = P.size() - 1;
  const double amax = options.max_acc_mps2;

  // Boundary conditions at every knot.
  std::vector<Boundary> B(nseg + 1);
  std::vector<Eigen::Vector3d> u(nseg);
  std::vector<double> L(nseg);
  for (size_t i = 0; i < nseg; ++i) {
    const Eigen::Vector3d d = P[i + 1] - P[i];
    L[i] = d.norm();
    u[i] = L[i] > 1e-12 ? Eigen::Vector3d(d / L[i]) : Eigen::Vector3d::Zero();
  }
  for (size_t k = 0; k <= nseg; ++k) {
    B[k].p = P[k];
    B[k].yaw = Y[k];
    B[k].a.setZero();
    B[k].v.setZero();
    B[k].yaw_rate = 0.0;
    if (k > 0 && k < nseg) {
      // Pass-through speed: the lower of the two limits, reduced at turns by the
      // bisector length cos(theta / 2), and no more than can be shed over the
      // shorter neighbouring segment at half the acceleration limit.
      // The 0.95 * margin keeps the boundary itself strictly inside the limit,
      // so the duration search below can always succeed.
      const double s = 0.95 * options.limit_margin *
                       std::min({MS[k - 1], MS[k], std::sqrt(amax * std::min(L[k - 1], L[k]))});
      B[k].v = 0.5 * s * (u[k - 1] + u[k]);
    }
  }
  if (start) {
    B[0].v = start->v_W;
    B[0].a = start->a_W;
    B[0].yaw_rate = start->yaw_rate;
  }
  // Provisional durations from the rest-to-rest bounds: peak speed 1.875 L / T,
  // peak acceleration 5.7735 L / T^2 (10 / sqrt(3)).
  std::vector<double> T(nseg);
  for (size_t i = 0; i < nseg; ++i) {
    const double dyaw = std::abs(Y[i + 1] - Y[i]);
    T[i] = std::max({1.875 * L[i] / MS[i], std::sqrt(5.7735 * L[i] / amax),
                     1.875 * dyaw / options.max_yaw_rate, 1e-3});
  }
  // Interior yaw rates: the smaller neighbouring mean rate when both turn the
  // same way, else 0 (no overshoot of the yaw waypoint).
  for (size_t k = 1; k < nseg; ++k) {
    const double r0 = (Y[k] - Y[k - 1]) / T[k - 1], r1 = (Y[k + 1] - Y[k]) / T[k];
    B[k].yaw_rate = (r0 * r1 > 0.0) ? (r0 > 0 ? 1.0 : -1.0) * std::min(std::abs(r0), std::abs(r1)) : 0.0;
  }

  traj.seg_c_.resize(nseg);
  traj.seg_yaw_c_.resize(nseg);
  traj.seg_t0_.resize(nseg);
  traj.seg_T_.resize(nseg);
  traj.seg_ms_.resize(nseg);
  double t0 = 0.0;
  for (size_t i = 0; i < nseg; ++i) {
    const Boundary& b0 = B[i];
    const Boundary& b1 = B[i + 1];
    double Ti = T[i];
    Eigen::Matrix<double, 3, 6> c;
    Eigen::Matrix<double, 6, 1> yc;
    FitSegment(b0, b1, MS[i], options, &Ti, &c, &yc);
    traj.seg_c_[i] = c;
    traj.seg_yaw_c_[i] = yc;
    traj.seg_t0_[i] = t0;
    traj.seg_T_[i] = Ti;
    traj.seg_ms_[i] = MS[i];
    t0 += Ti;
  }
  return traj;
}

double QuinticTrajectory::SegmentStartTime(int i) const {
  if (i >= NumSegments()) return Duration();
  return seg_t0_[static_cast<size_t>(i)];
}

int QuinticTrajectory::SegmentAt(double t_s) const {
  const auto it = std::upper_bound(seg_t0_.begin(), seg_t0_.end(), t_s);
  const int k = static_cast<int>(it - seg_t0_.begin()) - 1;
  return std::clamp(k, 0, NumSegments() - 1);
}

Reference QuinticTrajectory::Sample(double t_s) const {
  Reference r;
  const double tc = std::clamp(t_s, 0.0, Duration());
  const int k = SegmentAt(tc);
  const auto& c = seg_c_[static_cast<size_t>(k)];
  const auto& y = seg_yaw_c_[static_cast<size_t>(k)];
  const double t = std::min(tc - seg_t0_[static_cast<size_t>(k)], seg_T_[static_cast<size_t>(k)]);
  r.p_W = c.col(0) + t * (c.col(1) + t * (c.col(2) + t * (c.col(3) + t * (c.col(4) + t * c.col(5)))));
  r.v_W = c.col(1) + t * (2.0 * c.col(2) + t * (3.0 * c.col(3) + t * (4.0 * c.col(4) + t * 5.0 * c.col(5))));
  r.a_W = 2.0 * c.col(2) + t * (6.0 * c.col(3) + t * (12.0 * c.col(4) + t * 20.0 * c.col(5)));
  r.yaw_rad = WrapAngle(y[0] + t * (y[1] + t * (y[2] + t * (y[3] + t * (y[4] + t * y[5])))));
  r.yaw_rate = y[1] + t * (2 * y[2] + t * (3 * y[3] + t * (4 * y[4] + t * 5 * y[5])));
  return r;
}

std::vector<TrajectorySample> QuinticTrajectory::SampleAtRate(double rate_hz) const {
  std::vector<TrajectorySample> out;
  const double D = Duration();
  const double dt = 1.0 / rate_hz;
  const auto n = static_cast<long>(std::floor(D / dt + 1e-9));
  out.reserve(static_cast<size_t>(n) + 2);
  for (long i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * dt;
    out.push_back({t, Sample(t)});
  }
  if (D - static_cast<double>(n) * dt > 1e-9) out.push_back({D, Sample(D)});
  return out;
}

}  // namespace asv::planning
