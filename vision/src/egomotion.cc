// Stereo egomotion: seeded P3P RANSAC + Levenberg-Marquardt refinement (see egomotion.h).
#include "asv/vision/egomotion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "asv/core/random.h"
#include "pose_filter_internal.h"

namespace asv::vision {
namespace {

using internal::Skew;

// Jacobian (2 x 6) of the projection of p_C (left-camera frame of the current
// frame) into the camera at offset_x, for a left perturbation [rot; trans].
Eigen::Matrix<double, 2, 6> ProjectionJacobian(const Eigen::Vector3d& p_C, const PinholeCamera& cam,
                                               double offset_x) {
  const Eigen::Vector3d q = p_C - Eigen::Vector3d(offset_x, 0, 0);
  const double iz = 1.0 / q.z();
  Eigen::Matrix<double, 2, 3> dproj;
  dproj << cam.fx * iz, 0, -cam.fx * q.x() * iz * iz, 0, cam.fy * iz, -cam.fy * q.y() * iz * iz;
  Eigen::Matrix<double, 3, 6> dp;
  dp.leftCols<3>() = -Skew(p_C);
  dp.rightCols<3>() = Eigen::Matrix3d::Identity();
  return dproj * dp;
}

double RmsOver(const std::vector<MotionCorrespondence>& c, const std::vector<int>& idx,
               const StereoRig& rig, const Transform& T) {
  if (idx.empty()) return 0.0;
  double s = 0.0;
  for (int i : idx) {
    const Eigen::Vector2d e = ReprojectionErrors(c[i], rig, T);
    s += e.squaredNorm();
  }
  return std::sqrt(s / (2.0 * static_cast<double>(idx.size())));
}

void CollectInliers(const std::vector<MotionCorrespondence>& c, const std::vector<int>& valid,
                    const StereoRig& rig, const Transform& T, double thr,
                    std::vector<int>* inliers, double* cost) {
  inliers->clear();
  *cost = 0.0;
  for (int i : valid) {
    const Eigen::Vector2d e = ReprojectionErrors(c[i], rig, T);
    const double m = std::max(e.x(), e.y());
    if (m < thr) {
      inliers->push_back(i);
      *cost += m;
    } else {
      *cost += thr;
    }
  }
}

}  // namespace

Status EgomotionOptions::Validate() const {
  if (max_ransac_iterations < 1) return Status::InvalidInput("egomotion: max_ransac_iterations must be >= 1");
  if (!(confidence > 0.0 && confidence < 1.0)) return Status::InvalidInput("egomotion: confidence must be in (0, 1)");
  if (!(inlier_threshold_px > 0.0)) return Status::InvalidInput("egomotion: inlier_threshold_px must be > 0");
  if (min_inliers < 3) return Status::InvalidInput("egomotion: min_inliers must be >= 3");
  if (!(min_inlier_ratio >= 0.0 && min_inlier_ratio <= 1.0)) return Status::InvalidInput("egomotion: min_inlier_ratio must be in [0, 1]");
  if (!(huber_px > 0.0)) return Status::InvalidInput("egomotion: huber_px must be > 0");
  if (!(pixel_sigma_px > 0.0)) return Status::InvalidInput("egomotion: pixel_sigma_px must be > 0");
  if (max_refine_iterations < 1) return Status::InvalidInput("egomotion: max_refine_iterations must be >= 1");
  if (!(max_depth_m > 0.0)) return Status::InvalidInput("egomotion: max_depth_m must be > 0");
  return Status::Ok();
}

const char* ToString(EgomotionTermination t) {
  switch (t) {
    case EgomotionTermination::kConverged: return "converged";
    case EgomotionTermination::kMaxIterations: return "max_iterations";
    case EgomotionTermination::kTooFewCorrespondences: return "too_few_correspondences";
    case EgomotionTermination::kTooFewInliers: return "too_few_inliers";
    case EgomotionTermination::kRefinementFailed: return "refinement_failed";
  }
  return "unknown";
}

Eigen::Vector2d ReprojectionErrors(const MotionCorrespondence& c, const StereoRig& rig,
                                   const Transform& T_C_Cref) {
  const Eigen::Vector3d p = T_C_Cref * c.p_ref;
  const double inf = std::numeric_limits<double>::infinity();
  if (p.z() < 1e-6) return {inf, inf};
  const PinholeCamera& k = rig.camera;
  const Eigen::Vector2d l(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
  const Eigen::Vector2d r(k.fx * (p.x() - rig.baseline_m) / p.z() + k.cx, l.y());
  return {(l - c.left_cur).norm(), (r - c.right_cur).norm()};
}

Matrix6d CameraMotionCovarianceToBody(const Matrix6d& cov_C, const Transform& T_B_C) {
  // T_W_B = T_hat_W_B * Exp(-Ad(T_B_C) xi) for T_C_Cref = Exp(xi) T_hat (see header).
  // Adjoint for the [rotation; translation] ordering: [[R, 0], [t^ R, R]].
  Matrix6d Ad = Matrix6d::Zero();
  const Eigen::Matrix3d R = T_B_C.linear();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.bottomLeftCorner<3, 3>() = Skew(T_B_C.translation()) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  return Ad * cov_C * Ad.transpose();
}

namespace {

// The robust cost the refinement minimises, sum over the inliers and both
// images of huber(|r|^2) / 2 with Ceres's HuberLoss (huber(s) = s for
// s <= h^2, else 2 h sqrt(s) - h^2), and, when wanted, its Gauss-Newton normal
// equations in the left perturbation [rotation; translation] with each
// residual weighted by huber'(s) (the IRLS weight; Ceres's corrector reduces to
// it for the Huber loss, whose second derivative is never positive).
double RobustCost(const std::vector<MotionCorrespondence>& c, const std::vector<int>& inliers,
                  const StereoRig& rig, double huber_px, const Transform& T, Matrix6d* H,
                  Eigen::Matrix<double, 6, 1>* g) {
  const double h2 = huber_px * huber_px;
  double cost = 0.0;
  if (H != nullptr) {
    H->setZero();
    g->setZero();
  }
  const PinholeCamera& k = rig.camera;
  for (int i : inliers) {
    const Eigen::Vector3d p_C = T * c[i].p_ref;
    for (int cam = 0; cam < 2; ++cam) {
      const double off = cam == 0 ? 0.0 : rig.baseline_m;
      const Eigen::Vector2d& uv = cam == 0 ? c[i].left_cur : c[i].right_cur;
      const double z = std::max(p_C.z(), 1e-6);  // behind the camera: huge residual, not NaN
      const Eigen::Vector2d r(k.fx * (p_C.x() - off) / z + k.cx - uv.x(), k.fy * p_C.y() / z + k.cy - uv.y());
      const double sq = r.squaredNorm();
      const double w = sq <= h2 ? 1.0 : huber_px / std::sqrt(sq);
      cost += 0.5 * (sq <= h2 ? sq : 2.0 * huber_px * std::sqrt(sq) - h2);
      if (H == nullptr) continue;
      const Eigen::Matrix<double, 2, 6> J = ProjectionJacobian(p_C, k, off);
      H->noalias() += w * J.transpose() * J;
      g->noalias() += w * J.transpose() * r;
    }
  }
  return cost;
}

// Exp of a left perturbation [rotation (rad); translation (m)] applied to T:
// p -> Exp(w) (T p) + t.
Transform Perturb(const Eigen::Matrix<double, 6, 1>& xi, const Transform& T) {
  const Eigen::Vector3d w = xi.head<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d dR =
      angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  return MakeTransform(dR * T.linear(), dR * T.translation() + xi.tail<3>());
}

}  // namespace

void RefineEgomotion(const std::vector<MotionCorrespondence>& c, const std::vector<int>& inliers,
                     const StereoRig& rig, const EgomotionOptions& options,
                     const Transform& initial, EgomotionSummary* summary) {
  summary->initial_rms_px = RmsOver(c, inliers, rig, initial);
  // Levenberg-Marquardt on the 6 motion parameters (the normal equations are
  // 6 x 6: O(inliers) per iteration). Damping as Ceres's trust region:
  // lambda times the diagonal, starting at 1e-4, scaled by the gain ratio on
  // success and doubled-and-doubling on failure. Stops as Ceres's defaults do
  // with function_tolerance 1e-8 and parameter_tolerance 1e-10: a relative cost
  // decrease below 1e-8, a step below 1e-10 of the parameters, or a gradient
  // below 1e-10.
  Transform T = initial;
  Matrix6d H;
  Eigen::Matrix<double, 6, 1> g;
  double cost = RobustCost(c, inliers, rig, options.huber_px, T, &H, &g);
  double lambda = 1e-4, nu = 2.0;
  bool converged = false, failed = false;
  int it = 0;
  while (it < options.max_refine_iterations) {
    if (!std::isfinite(cost) || !H.allFinite()) {
      failed = true;
      break;
    }
    if (g.lpNorm<Eigen::Infinity>() <= 1e-10) {
      converged = true;
      break;
    }
    ++it;
    Matrix6d A = H;
    A.diagonal() += lambda * H.diagonal().cwiseMax(1e-6).cwiseMin(1e32);
    const Eigen::Matrix<double, 6, 1> step = A.ldlt().solve(-g);
    if (!step.allFinite()) {
      failed = true;
      break;
    }
    // The parameters' size: |[angle-axis; translation]|.
    const double x_norm = std::hypot(Eigen::AngleAxisd(Eigen::Matrix3d(T.linear())).angle(), T.translation().norm());
    if (step.norm() <= 1e-10 * (x_norm + 1e-10)) {
      converged = true;
      break;
    }
    const Transform T_new = Perturb(step, T);
    Matrix6d H_new;
    Eigen::Matrix<double, 6, 1> g_new;
    const double cost_new = RobustCost(c, inliers, rig, options.huber_px, T_new, &H_new, &g_new);
    const double predicted = -(g.dot(step) + 0.5 * step.dot(H * step));
    const double gain = predicted > 0.0 ? (cost - cost_new) / predicted : -1.0;
    if (std::isfinite(cost_new) && cost_new < cost && gain > 1e-3) {
      const double decrease = (cost - cost_new) / cost;
      T = T_new;
      cost = cost_new;
      H = H_new;
      g = g_new;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3));
      nu = 2.0;
      if (decrease <= 1e-8) {
        converged = true;
        break;
      }
    } else {
      lambda *= nu;
      nu *= 2.0;
    }
  }

  summary->T_C_Cref = T;
  summary->refine_iterations = it;
  summary->final_rms_px = RmsOver(c, inliers, rig, T);
  if (failed) {
    summary->termination = EgomotionTermination::kRefinementFailed;
    summary->message = "refinement: a non-finite cost or step";
    return;
  }
  summary->termination = converged ? EgomotionTermination::kConverged : EgomotionTermination::kMaxIterations;

  // The covariance: the Gauss-Newton normal equations at the solution (H is
  // the last accepted T's, each residual IRLS-weighted by the Huber loss),
  // residuals whitened by the pixel noise.
  H *= 1.0 / (options.pixel_sigma_px * options.pixel_sigma_px);
  Eigen::LDLT<Matrix6d> ldlt(H);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 1e-12).all()) {
    summary->termination = EgomotionTermination::kRefinementFailed;
    summary->message = "degenerate geometry: the normal equations are singular";
    return;
  }
  summary->covariance = ldlt.solve(Matrix6d::Identity());
}

EgomotionSummary EstimateEgomotion(const std::vector<MotionCorrespondence>& c,
                                   const StereoRig& rig, const EgomotionOptions& options,
                                   const Transform* prior) {
  EgomotionSummary s;
  s.num_correspondences = static_cast<int>(c.size());
  std::vector<int> valid;
  valid.reserve(c.size());
  for (int i = 0; i < static_cast<int>(c.size()); ++i) {
    const double z = c[i].p_ref.z();
    if (z > 1e-3 && z < options.max_depth_m && c[i].p_ref.allFinite()) valid.push_back(i);
  }
  if (valid.size() < 3) {
    s.termination = EgomotionTermination::kTooFewCorrespondences;
    s.message = fmt::format("{} valid correspondences, need at least 3", valid.size());
    return s;
  }

  RandomStream rng(options.seed);
  const cv::Matx33d K(rig.camera.fx, 0, rig.camera.cx, 0, rig.camera.fy, rig.camera.cy, 0, 0, 1);
  Transform best_T = Transform::Identity();
  std::vector<int> best_inliers, inl;
  double best_cost = std::numeric_limits<double>::infinity();
  auto consider = [&](const Transform& T) {
    double cost = 0.0;
    CollectInliers(c, valid, rig, T, options.inlier_threshold_px, &inl, &cost);
    if (inl.size() > best_inliers.size() ||
        (inl.size() == best_inliers.size() && cost < best_cost)) {
      best_inliers = inl;
      best_cost = cost;
      best_T = T;
    }
  };
  if (prior != nullptr) consider(*prior);

  const int n = static_cast<int>(valid.size());
  int needed = options.max_ransac_iterations;
  int it = 0;
  std::vector<cv::Mat> rvecs, tvecs;
  for (; it < needed && it < options.max_ransac_iterations; ++it) {
    int a = static_cast<int>(rng.UniformInt(0, n - 1));
    int b = static_cast<int>(rng.UniformInt(0, n - 2));
    if (b >= a) ++b;
    int d = static_cast<int>(rng.UniformInt(0, n - 3));
    if (d >= std::min(a, b)) ++d;
    if (d >= std::max(a, b)) ++d;
    const MotionCorrespondence* m[3] = {&c[valid[a]], &c[valid[b]], &c[valid[d]]};
    // Reject nearly collinear image triplets (area below 25 px^2): P3P is
    // ill-conditioned there.
    const Eigen::Vector2d e1 = m[1]->left_cur - m[0]->left_cur, e2 = m[2]->left_cur - m[0]->left_cur;
    if (std::abs(e1.x() * e2.y() - e1.y() * e2.x()) < 50.0) continue;
    cv::Mat obj(3, 3, CV_64F), img(3, 2, CV_64F);
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) obj.at<double>(k, j) = m[k]->p_ref[j];
      img.at<double>(k, 0) = m[k]->left_cur.x();
      img.at<double>(k, 1) = m[k]->left_cur.y();
    }
    rvecs.clear();
    tvecs.clear();
    const int ns = cv::solveP3P(obj, img, K, cv::noArray(), rvecs, tvecs, cv::SOLVEPNP_P3P);
    for (int k = 0; k < ns; ++k) {
      cv::Matx33d Rcv;
      cv::Rodrigues(rvecs[k], Rcv);
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) R(r, q) = Rcv(r, q);
      const Eigen::Vector3d tt(tvecs[k].at<double>(0), tvecs[k].at<double>(1), tvecs[k].at<double>(2));
      if (!R.allFinite() || !tt.allFinite()) continue;
      consider(MakeTransform(R, tt));
    }
    // Adaptive bound: iterations so that an all-inlier sample is drawn with
    // probability `confidence` at the best inlier ratio seen so far.
    const double w = static_cast<double>(best_inliers.size()) / n;
    if (w > 0.0) {
      const double p_good = w * w * w;
      if (p_good >= 1.0) {
        needed = it + 1;
      } else {
        const double k = std::log(1.0 - options.confidence) / std::log(1.0 - p_good);
        needed = static_cast<int>(std::min<double>(options.max_ransac_iterations, std::ceil(k)));
      }
    }
  }
  s.ransac_iterations = it;
  const int min_needed = std::max<int>(options.min_inliers,
                                       static_cast<int>(std::ceil(options.min_inlier_ratio * n)));
  if (static_cast<int>(best_inliers.size()) < min_needed) {
    s.termination = EgomotionTermination::kTooFewInliers;
    s.num_inliers = static_cast<int>(best_inliers.size());
    s.message = fmt::format("{} inliers of {} correspondences, need {}", best_inliers.size(),
                            valid.size(), min_needed);
    return s;
  }

  // Refine on the RANSAC inliers, then re-collect the inliers at the refined
  // motion and refine again until the set is the one the returned motion
  // admits (each refined motion usually admits a few more points): at most
  // kMaxRecollections times (snippet_a needs at most 3, noisy synthetic scenes
  // with 20 % outliers 5), so at most 9 refinements.
  constexpr int kMaxRecollections = 8;
  RefineEgomotion(c, best_inliers, rig, options, best_T, &s);
  const double first_initial_rms = s.initial_rms_px;
  for (int round = 0; round < kMaxRecollections && s.IsUsable(); ++round) {
    double cost = 0.0;
    CollectInliers(c, valid, rig, s.T_C_Cref, options.inlier_threshold_px, &inl, &cost);
    if (static_cast<int>(inl.size()) < min_needed || inl == best_inliers) break;
    best_inliers = inl;
    RefineEgomotion(c, best_inliers, rig, options, s.T_C_Cref, &s);
    s.initial_rms_px = first_initial_rms;
  }
  s.inliers = best_inliers;
  s.num_inliers = static_cast<int>(best_inliers.size());
  if (s.IsUsable() && s.message.empty()) {
    s.message = fmt::format("{} inliers of {}, rms {:.3f} px", s.num_inliers, valid.size(), s.final_rms_px);
  }
  return s;
}

}  // namespace asv::vision
