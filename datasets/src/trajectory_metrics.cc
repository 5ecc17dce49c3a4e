#include "asv/datasets/trajectory_metrics.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>
#include <fmt/format.h>

namespace asv::datasets {

Result<Alignment> ParseAlignment(const std::string& name) {
  if (name == "none") return Alignment::kNone;
  if (name == "se3") return Alignment::kSe3;
  if (name == "sim3") return Alignment::kSim3;
  return Status::InvalidInput(fmt::format("unknown alignment '{}' (expected se3, sim3 or none)", name));
}

const char* AlignmentName(Alignment a) {
  switch (a) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kSim3:
      return "sim3";
  }
  return "?";
}

Result<RpeUnit> ParseRpeUnit(const std::string& name) {
  if (name == "m") return RpeUnit::kMeters;
  if (name == "frames") return RpeUnit::kFrames;
  return Status::InvalidInput(fmt::format("unknown RPE unit '{}' (expected m or frames)", name));
}

Status RpeOptions::Validate() const {
  if (!(std::isfinite(delta) && delta > 0)) {
    return Status::InvalidInput(fmt::format("RPE delta must be positive, got {}", delta));
  }
  if (unit == RpeUnit::kFrames && delta != std::floor(delta)) {
    return Status::InvalidInput(fmt::format("RPE delta in frames must be an integer, got {}", delta));
  }
  return Status::Ok();
}

Status TrajectoryEvalOptions::Validate() const {
  if (!(std::isfinite(max_time_diff_s) && max_time_diff_s >= 0)) {
    return Status::InvalidInput(fmt::format("max time difference must be >= 0 s, got {}", max_time_diff_s));
  }
  if (compute_rpe) return rpe.Validate();
  return Status::Ok();
}

Result<Association> AssociateTrajectories(const Trajectory& ref, const Trajectory& est,
                                          double max_time_diff_s) {
  Association a;
  if (ref.empty() || est.empty()) return Status::InvalidInput("cannot associate an empty trajectory");
  if (!ref.has_timestamps || !est.has_timestamps) {
    if (ref.size() != est.size()) {
      return Status::InvalidInput(fmt::format(
          "trajectories without time stamps are paired by index and need the same number of poses "
          "(reference {}, estimate {})",
          ref.size(), est.size()));
    }
    for (std::size_t i = 0; i < ref.size(); ++i) {
      a.ref_index.push_back(i);
      a.est_index.push_back(i);
    }
    return a;
  }
  // As evo: walk the shorter trajectory, nearest stamp of the longer one
  // (the first of equally near ones, like numpy's argmin).
  const bool est_longer = est.size() > ref.size();
  const Trajectory& shorter = est_longer ? ref : est;
  const Trajectory& longer = est_longer ? est : ref;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const double t = shorter.t_s[i];
    auto it = std::lower_bound(longer.t_s.begin(), longer.t_s.end(), t);
    std::size_t best = longer.size();
    double best_diff = 0.0;
    if (it != longer.t_s.end()) {
      best = static_cast<std::size_t>(it - longer.t_s.begin());
      best_diff = *it - t;
    }
    if (it != longer.t_s.begin()) {
      const std::size_t prev = static_cast<std::size_t>(it - longer.t_s.begin()) - 1;
      const double d = t - longer.t_s[prev];
      if (best == longer.size() || d <= best_diff) {
        best = prev;
        best_diff = d;
      }
    }
    if (best < longer.size() && best_diff <= max_time_diff_s) {
      a.ref_index.push_back(est_longer ? i : best);
      a.est_index.push_back(est_longer ? best : i);
    }
  }
  if (a.size() == 0) {
    return Status::InvalidInput(
        fmt::format("no poses associate within {} s (reference {:.6f}..{:.6f} s, estimate {:.6f}..{:.6f} s)",
                    max_time_diff_s, ref.t_s.front(), ref.t_s.back(), est.t_s.front(), est.t_s.back()));
  }
  return a;
}

Result<Similarity3> UmeyamaAlignment(const std::vector<Eigen::Vector3d>& src,
                                     const std::vector<Eigen::Vector3d>& dst, Alignment mode) {
  ASV_CHECK(src.size() == dst.size(), "Umeyama alignment needs point lists of equal size");
  Similarity3 sim;
  if (mode == Alignment::kNone) return sim;
  const std::size_t n = src.size();
  if (n < 3) {
    return Status::InvalidInput(fmt::format("alignment needs at least 3 associated poses, got {}", n));
  }
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_y = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_x += src[i];
    mean_y += dst[i];
  }
  mean_x /= static_cast<double>(n);
  mean_y /= static_cast<double>(n);
  double sigma_x = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d dx = src[i] - mean_x;
    sigma_x += dx.squaredNorm();
    cov += (dst[i] - mean_y) * dx.transpose();
  }
  sigma_x /= static_cast<double>(n);
  cov /= static_cast<double>(n);
  if (!(sigma_x > 0.0)) {
    return Status::InvalidInput("alignment is undefined: all estimated positions coincide");
  }
  // Umeyama eq. 38-42: cov = U D V^T; S = diag(1, 1, det(U V^T)).
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1.0;
  sim.R = svd.matrixU() * S * svd.matrixV().transpose();
  sim.scale = mode == Alignment::kSim3 ? (svd.singularValues().asDiagonal() * S).trace() / sigma_x : 1.0;
  sim.t = mean_y - sim.scale * sim.R * mean_x;
  return sim;
}

ErrorStats ComputeErrorStats(std::vector<double> e) {
  ErrorStats s;
  s.n = e.size();
  if (e.empty()) return s;
  double sum = 0.0, sq = 0.0;
  for (double v : e) {
    sum += v;
    sq += v * v;
  }
  const double n = static_cast<double>(e.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sq / n);
  double var = 0.0;
  for (double v : e) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / n);
  std::sort(e.begin(), e.end());
  s.min = e.front();
  s.max = e.back();
  const std::size_t m = e.size() / 2;
  s.median = e.size() % 2 ? e[m] : 0.5 * (e[m - 1] + e[m]);
  return s;
}

namespace {

// T^-1 for a rigid T, with R^T as the inverse rotation (as evo's se3_inverse).
Eigen::Matrix4d RigidInverse(const Eigen::Matrix4d& T) {
  Eigen::Matrix4d inv = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d Rt = T.topLeftCorner<3, 3>().transpose();
  inv.topLeftCorner<3, 3>() = Rt;
  inv.topRightCorner<3, 1>() = -Rt * T.topRightCorner<3, 1>();
  return inv;
}

std::vector<std::pair<std::size_t, std::size_t>> PairsFromDelta(const std::vector<Transform>& poses,
                                                                const RpeOptions& o) {
  std::vector<std::size_t> ids;
  if (o.unit == RpeUnit::kFrames) {
    const auto d = static_cast<std::size_t>(o.delta);
    for (std::size_t i = 0; i < poses.size(); i += d) ids.push_back(i);
  } else {
    // evo filters.filter_pairs_by_path with all_pairs = False.
    double path = 0.0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (i > 0) path += (poses[i].translation() - poses[i - 1].translation()).norm();
      if (path >= o.delta) {
        ids.push_back(i);
        path = 0.0;
      }
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

}  // namespace

Result<RpeResult> ComputeRpe(const std::vector<Transform>& ref, const std::vector<Transform>& est,
                             const RpeOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  ASV_CHECK(ref.size() == est.size(), "RPE needs associated pose lists of equal size");
  RpeResult r;
  r.pairs = PairsFromDelta(options.pairs_from_reference ? ref : est, options);
  if (r.pairs.empty()) {
    return Status::InvalidInput(fmt::format(
        "RPE: delta {} {} produced no pose pairs (trajectory of {} poses); try a smaller delta", options.delta,
        options.unit == RpeUnit::kMeters ? "m" : "frames", est.size()));
  }
  std::vector<double> trans, rot, pct;
  // Reference path length up to each pose, for the per-metre error.
  std::vector<double> ref_path(ref.size(), 0.0);
  for (std::size_t i = 1; i < ref.size(); ++i) {
    ref_path[i] = ref_path[i - 1] + (ref[i].translation() - ref[i - 1].translation()).norm();
  }
  for (const auto& [i, j] : r.pairs) {
    const Eigen::Matrix4d Q_rel = RigidInverse(ref[i].matrix()) * ref[j].matrix();
    const Eigen::Matrix4d P_rel = RigidInverse(est[i].matrix()) * est[j].matrix();
    const Eigen::Matrix4d E = RigidInverse(Q_rel) * P_rel;
    const double e_t = E.topRightCorner<3, 1>().norm();
    trans.push_back(e_t);
    const double c = std::clamp((E.topLeftCorner<3, 3>().trace() - 1.0) / 2.0, -1.0, 1.0);
    rot.push_back(RadToDeg(std::acos(c)));
    const double len = ref_path[j] - ref_path[i];
    if (len >= 1e-3) pct.push_back(100.0 * e_t / len);
  }
  r.trans_m = ComputeErrorStats(std::move(trans));
  r.rot_deg = ComputeErrorStats(std::move(rot));
  r.trans_pct = ComputeErrorStats(std::move(pct));
  return r;
}

KittiSegmentErrors ComputeKittiSegmentErrors(const std::vector<Transform>& ref, const std::vector<Transform>& est) {
  ASV_CHECK(ref.size() == est.size(), "KITTI segment errors need associated pose lists of equal size");
  KittiSegmentErrors out;
  std::vector<double> dist(ref.size(), 0.0);
  for (std::size_t i = 1; i < ref.size(); ++i) {
    dist[i] = dist[i - 1] + (ref[i].translation() - ref[i - 1].translation()).norm();
  }
  const double path = dist.empty() ? 0.0 : dist.back();
  if (path > 100.0) {
    for (int k = 1; k <= 8; ++k) out.lengths_m.push_back(100.0 * k);
  } else {
    out.lengths_m.push_back(10.0);
  }
  double t_sum = 0.0, r_sum = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    for (const double len : out.lengths_m) {
      // The devkit's lastFrameFromSegmentLength: the first j with dist[j] > dist[i] + len.
      const auto it = std::upper_bound(dist.begin() + i, dist.end(), dist[i] + len);
      if (it == dist.end()) continue;
      const std::size_t j = static_cast<std::size_t>(it - dist.begin());
      const Eigen::Matrix4d Q_rel = RigidInverse(ref[i].matrix()) * ref[j].matrix();
      const Eigen::Matrix4d P_rel = RigidInverse(est[i].matrix()) * est[j].matrix();
      const Eigen::Matrix4d E = RigidInverse(P_rel) * Q_rel;
      const double c = std::clamp((E.topLeftCorner<3, 3>().trace() - 1.0) / 2.0, -1.0, 1.0);
      t_sum += E.topRightCorner<3, 1>().norm() / len;
      r_sum += std::acos(c) / len;
      ++out.segments;
    }
  }
  if (out.segments > 0) {
    out.t_rel_pct = 100.0 * t_sum / static_cast<double>(out.segments);
    out.r_rel_deg_per_100m = 100.0 * RadToDeg(r_sum / static_cast<double>(out.segments));
  }
  return out;
}

Result<TrajectoryEvaluation> EvaluateTrajectory(const Trajectory& ref, const Trajectory& est,
                                                const TrajectoryEvalOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  auto assoc = AssociateTrajectories(ref, est, options.max_time_diff_s);
  if (!assoc.ok()) return assoc.status();
  TrajectoryEvaluation ev;
  ev.n_ref = ref.size();
  ev.n_est = est.size();
  ev.n_matched = assoc->size();
  ev.alignment = options.alignment;
  std::vector<Transform> Q, P;
  std::vector<Eigen::Vector3d> p_ref, p_est;
  for (std::size_t k = 0; k < assoc->size(); ++k) {
    Q.push_back(ref.T_W_B[assoc->ref_index[k]]);
    P.push_back(est.T_W_B[assoc->est_index[k]]);
    p_ref.push_back(Q.back().translation());
    p_est.push_back(P.back().translation());
  }
  auto sim = UmeyamaAlignment(p_est, p_ref, options.alignment);
  if (!sim.ok()) return sim.status();
  ev.T_ref_est = *sim;
  std::vector<double> errors;
  for (std::size_t k = 0; k < P.size(); ++k) {
    if (options.alignment != Alignment::kNone) {
      Transform aligned = Transform::Identity();
      aligned.linear() = sim->R * P[k].linear();
      aligned.translation() = sim->Apply(P[k].translation());
      P[k] = aligned;
    }
    errors.push_back((P[k].translation() - Q[k].translation()).norm());
    if (k > 0) ev.ref_path_length_m += (Q[k].translation() - Q[k - 1].translation()).norm();
  }
  ev.ate_m = ComputeErrorStats(std::move(errors));
  if (options.compute_rpe) {
    auto rpe = ComputeRpe(Q, P, options.rpe);
    if (rpe.ok()) {
      ev.rpe = std::move(*rpe);
      ev.has_rpe = true;
    } else {
      ev.rpe_status = rpe.status();
    }
  }
  return ev;
}

}  // namespace asv::datasets
