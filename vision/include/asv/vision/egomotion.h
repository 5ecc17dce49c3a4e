// Stereo egomotion: the camera motion between a reference stereo frame (points
// triangulated there) and the current rectified stereo frame (observations in
// both images): seeded RANSAC on minimal 3-point sets
// (P3P in the left image, scored in both images), then refinement of the motion
// over the inliers by Levenberg-Marquardt (Ceres's trust-region strategy, on the
// 6 x 6 normal equations: O(inliers) per iteration) with a robust (Huber) loss
// minimising the reprojection error in the left and the right image at the
// current frame; the covariance of the estimate comes from the Gauss-Newton
// normal equations at the solution. The paper runs libviso2 [6] for this step; the structure (minimal
// sets, RANSAC, refinement over inliers in both images) is libviso2's, with P3P
// instead of its Gauss-Newton-from-zero minimal solver so that large motions
// (relocalisation) go through the same code.
//
// Frames: C_ref is the left camera of the reference frame, C the left camera of
// the current frame (x right, y down, z forward). The right camera sits at
// +baseline along x (rectified rig, asv::StereoRig).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"

namespace asv::vision {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// One 3D-2D correspondence: a point known in the reference left-camera frame and
// where it is seen now in both rectified images.
struct MotionCorrespondence {
  Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();      // metres, frame C_ref
  Eigen::Vector2d left_cur = Eigen::Vector2d::Zero();   // pixels, current left image
  Eigen::Vector2d right_cur = Eigen::Vector2d::Zero();  // pixels, current right image
};

struct EgomotionOptions {
  std::uint64_t seed = 1;             // RANSAC sample stream
  int max_ransac_iterations = 300;    // upper bound; adaptive stop by `confidence`
  double confidence = 0.999;          // probability that one sample is all inliers
  // A correspondence is an inlier when its reprojection error is below this in
  // BOTH images (pixels). 2 px covers sub-pixel feature noise plus rectification
  // residuals of a calibrated rig.
  double inlier_threshold_px = 2.0;
  int min_inliers = 10;               // fewer: the estimate is not usable
  double min_inlier_ratio = 0.0;      // fraction of correspondences; 0 disables
  double huber_px = 1.0;              // robust loss scale of the refinement
  double pixel_sigma_px = 0.5;        // measurement noise for the covariance
  int max_refine_iterations = 15;     // Levenberg-Marquardt iterations (steps tried)
  // Points with depth beyond this (metres, reference frame) are ignored: their
  // stereo depth is too uncertain to constrain translation.
  double max_depth_m = 40.0;

  Status Validate() const;
};

enum class EgomotionTermination {
  kConverged,                 // refinement met its tolerances (RefineEgomotion)
  kMaxIterations,             // refinement hit its iteration bound; result usable
  kTooFewCorrespondences,     // fewer than 3 valid correspondences
  kTooFewInliers,             // best RANSAC hypothesis below min_inliers
  kRefinementFailed,          // a non-finite cost or step, or singular normal equations
};
const char* ToString(EgomotionTermination t);

// Ceres-Summary-like account of one egomotion estimate.
struct EgomotionSummary {
  // Maps points of the reference left camera into the current left camera:
  // p_C = T_C_Cref * p_Cref.
  Transform T_C_Cref = Transform::Identity();
  // Covariance of a left perturbation xi = [rotation (rad); translation (m)] of
  // T_C_Cref (T = Exp(xi) * T_hat), expressed in frame C.
  Matrix6d covariance = Matrix6d::Identity();
  int num_correspondences = 0;
  int num_inliers = 0;
  int ransac_iterations = 0;
  int refine_iterations = 0;   // Levenberg-Marquardt steps tried (last refinement)
  double initial_rms_px = 0.0;  // over the inliers, before refinement
  double final_rms_px = 0.0;    // after refinement
  std::vector<int> inliers;     // indices into the correspondence list
  EgomotionTermination termination = EgomotionTermination::kTooFewCorrespondences;
  std::string message;

  bool IsUsable() const {
    return termination == EgomotionTermination::kConverged ||
           termination == EgomotionTermination::kMaxIterations;
  }
};

// RANSAC + refinement. `prior_T_C_Cref`, when given, is scored as one extra
// hypothesis before the random samples (a motion prediction). The inliers
// returned are the correspondences within inlier_threshold_px of the returned
// motion in both images: after RANSAC the set is re-collected at the refined
// motion and refined on again until it no longer changes (at most 8 times;
// each refinement O(inliers) per iteration).
// Precondition: rig.Validate() is ok and options.Validate() is ok.
EgomotionSummary EstimateEgomotion(const std::vector<MotionCorrespondence>& correspondences,
                                   const StereoRig& rig, const EgomotionOptions& options,
                                   const Transform* prior_T_C_Cref = nullptr);

// Refinement alone: Levenberg-Marquardt over the given correspondences (all treated as inliers)
// from `initial_T_C_Cref`. Fills T_C_Cref, covariance, refine_iterations, rms
// figures and termination of `summary`.
void RefineEgomotion(const std::vector<MotionCorrespondence>& correspondences,
                     const std::vector<int>& inliers, const StereoRig& rig,
                     const EgomotionOptions& options, const Transform& initial_T_C_Cref,
                     EgomotionSummary* summary);

// Reprojection errors (pixels) of one correspondence under T_C_Cref, in the left
// and the right image; +infinity when the point is behind either camera.
Eigen::Vector2d ReprojectionErrors(const MotionCorrespondence& c, const StereoRig& rig,
                                   const Transform& T_C_Cref);

// Maps the covariance of a left perturbation of T_C_Cref (EgomotionSummary) to
// the covariance of a right perturbation [rotation; translation] of the body pose
// T_W_B = T_W_Bref * T_B_C * T_C_Cref^-1 * T_C_B, in body axes.
Matrix6d CameraMotionCovarianceToBody(const Matrix6d& cov_C, const Transform& T_B_C);

}  // namespace asv::vision
