// Sliding-window bundle adjustment over keyframes (see window_refinement.h).
#include "asv/vision/window_refinement.h"

#include <array>
#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Geometry>

namespace asv::vision {
namespace {

// Reprojection of a point of W into keyframe k: pose block [angle-axis (3),
// translation (3)] of T_Ck_W; residuals (pixels) of the left image and, for
// kStereo, of the right image (camera at +baseline along x of C_k). One block
// per observation keeps the problem small (a stereo observation is one block
// of 4 residuals; its robust loss acts on the pair, a wrong match being wrong
// in both images).
template <bool kStereo>
struct WindowReprojectionCost {
  WindowReprojectionCost(const WindowObservation& o, const StereoRig& rig)
      : l_(o.left), r_(o.right), fx_(rig.camera.fx), fy_(rig.camera.fy), cx_(rig.camera.cx),
        cy_(rig.camera.cy), b_(rig.baseline_m) {}

  template <typename T>
  bool operator()(const T* pose, const T* p_W, T* residual) const {
    T q[3];
    ceres::AngleAxisRotatePoint(pose, p_W, q);
    q[0] += pose[3];
    q[1] += pose[4];
    q[2] += pose[5];
    if (q[2] < T(1e-6)) q[2] = T(1e-6);  // behind the camera: huge residual, not NaN
    const T iz = T(1.0) / q[2];
    residual[0] = T(fx_) * q[0] * iz + T(cx_) - T(l_.x());
    residual[1] = T(fy_) * q[1] * iz + T(cy_) - T(l_.y());
    if constexpr (kStereo) {
      residual[2] = T(fx_) * (q[0] - T(b_)) * iz + T(cx_) - T(r_.x());
      residual[3] = T(fy_) * q[1] * iz + T(cy_) - T(r_.y());
    }
    return true;
  }

  Eigen::Vector2d l_, r_;
  double fx_, fy_, cx_, cy_, b_;
};

using PoseBlock = std::array<double, 6>;

PoseBlock ToBlock(const Transform& T) {
  const Eigen::AngleAxisd aa(T.linear());
  const Eigen::Vector3d r = aa.angle() * aa.axis();
  return {r.x(), r.y(), r.z(), T.translation().x(), T.translation().y(), T.translation().z()};
}

Transform FromBlock(const PoseBlock& b) {
  const Eigen::Vector3d r(b[0], b[1], b[2]);
  const double angle = r.norm();
  Transform T = Transform::Identity();
  if (angle > 0) T.linear() = Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
  T.translation() = Eigen::Vector3d(b[3], b[4], b[5]);
  return T;
}

double Rms(ceres::Problem& problem, std::vector<double>* scratch) {
  double cost = 0.0;
  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = false;
  eo.num_threads = 1;
  problem.Evaluate(eo, &cost, scratch, nullptr, nullptr);
  return scratch->empty() ? 0.0 : std::sqrt(2.0 * cost / static_cast<double>(scratch->size()));
}

}  // namespace

const char* ToString(WindowRefinementStatus s) {
  switch (s) {
    case WindowRefinementStatus::kTooFewKeyframes: return "too_few_keyframes";
    case WindowRefinementStatus::kNoSharedPoint: return "no_shared_point";
    case WindowRefinementStatus::kConverged: return "converged";
    case WindowRefinementStatus::kNoConvergence: return "no_convergence";
    case WindowRefinementStatus::kFailed: return "failed";
  }
  return "unknown";
}

Status WindowRefinementOptions::Validate() const {
  if (!(huber_px > 0)) return Status::InvalidInput("window refinement: huber_px must be > 0");
  if (max_iterations < 1) return Status::InvalidInput("window refinement: max_iterations must be >= 1");
  if (min_observations < 2) return Status::InvalidInput("window refinement: min_observations must be >= 2");
  return Status::Ok();
}

WindowRefinementSummary RefineWindow(const StereoRig& rig, const WindowRefinementOptions& options,
                                     WindowProblem* problem) {
  WindowRefinementSummary summary;
  const int num_kf = static_cast<int>(problem->T_Ck_W.size());
  if (num_kf < 2) return summary;
  // Points seen by enough distinct keyframes.
  std::vector<int> seen(problem->points_W.size(), 0), last_kf(problem->points_W.size(), -1);
  for (const WindowObservation& o : problem->observations) {
    if (last_kf[o.point] != o.keyframe) ++seen[o.point];
    last_kf[o.point] = o.keyframe;
  }
  std::vector<PoseBlock> poses(num_kf);
  for (int k = 0; k < num_kf; ++k) poses[k] = ToBlock(problem->T_Ck_W[k]);

  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(po);
  std::vector<bool> used(problem->points_W.size(), false);
  for (const WindowObservation& o : problem->observations) {
    if (seen[o.point] < options.min_observations) continue;
    double* pose = poses[o.keyframe].data();
    double* p = problem->points_W[o.point].data();
    used[o.point] = true;
    ceres::CostFunction* cost =
        o.has_right ? static_cast<ceres::CostFunction*>(
                          new ceres::AutoDiffCostFunction<WindowReprojectionCost<true>, 4, 6, 3>(
                              new WindowReprojectionCost<true>(o, rig)))
                    : new ceres::AutoDiffCostFunction<WindowReprojectionCost<false>, 2, 6, 3>(
                          new WindowReprojectionCost<false>(o, rig));
    // The stereo pair shares one loss: its scale grows by sqrt(2) with the 4 residuals.
    const double scale = options.huber_px * (o.has_right ? std::sqrt(2.0) : 1.0);
    ceres_problem.AddResidualBlock(cost, new ceres::HuberLoss(scale), pose, p);
    summary.num_residuals += o.has_right ? 2 : 1;
  }
  for (bool u : used) summary.num_points += u ? 1 : 0;
  if (summary.num_points == 0 || !ceres_problem.HasParameterBlock(poses[0].data())) {
    // No shared point, or none seen from the fixed keyframe: the gauge is free.
    summary.status = WindowRefinementStatus::kNoSharedPoint;
    return summary;
  }
  ceres_problem.SetParameterBlockConstant(poses[0].data());
  std::vector<double> scratch;
  summary.initial_rms_px = Rms(ceres_problem, &scratch);

  ceres::Solver::Options so;
  // Points eliminated first (Schur complement): the reduced system is only
  // 6 (N - 1) wide.
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary cs;
  ceres::Solve(so, &ceres_problem, &cs);
  summary.iterations = static_cast<int>(cs.iterations.size()) - 1;
  summary.final_rms_px = Rms(ceres_problem, &scratch);
  summary.status = cs.termination_type == ceres::CONVERGENCE      ? WindowRefinementStatus::kConverged
                   : cs.termination_type == ceres::NO_CONVERGENCE ? WindowRefinementStatus::kNoConvergence
                                                                  : WindowRefinementStatus::kFailed;
  for (int k = 1; k < num_kf; ++k) problem->T_Ck_W[k] = FromBlock(poses[k]);
  return summary;
}

}  // namespace asv::vision
