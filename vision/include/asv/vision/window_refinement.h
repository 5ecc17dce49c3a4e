// Sliding-window refinement over the last keyframes: a small bundle
// adjustment with Ceres over the poses of the last keyframes and the points
// they share, minimising the reprojection error of every observation in the
// left and the right rectified image with a robust (Huber) loss. The first
// keyframe of the window is held fixed (it fixes the gauge; its pose has
// already been passed on). The paper's VO (libviso2 [6], sec. 1.3) is
// frame-to-frame only; this refinement is an addition on top of it.
//
// Frames: W is the left camera of the window's first keyframe; C_k the left
// camera of keyframe k; the right camera sits at +baseline along x of C_k.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"

namespace asv::vision {

struct WindowRefinementOptions {
  double huber_px = 1.0;          // robust loss scale (pixels), as the egomotion's
  int max_iterations = 10;        // Levenberg-Marquardt iterations
  // A point is added only when it is seen in at least this many keyframes: a
  // point of one keyframe does not relate the poses.
  int min_observations = 2;

  Status Validate() const;
};

// One point seen in keyframe `keyframe` at `left` (pixels, left image) and, if
// has_right, at `right` (pixels, right image; same row for a rectified rig).
struct WindowObservation {
  int keyframe = 0;
  int point = 0;
  Eigen::Vector2d left = Eigen::Vector2d::Zero();
  Eigen::Vector2d right = Eigen::Vector2d::Zero();
  bool has_right = false;
};

struct WindowProblem {
  // T_Ck_W for each keyframe k (maps W into C_k); T_Ck_W[0] is held fixed and
  // should be the identity (W is its camera). Refined in place.
  std::vector<Transform> T_Ck_W;
  // Points in W (metres). Refined in place.
  std::vector<Eigen::Vector3d> points_W;
  std::vector<WindowObservation> observations;
};

enum class WindowRefinementStatus {
  kTooFewKeyframes,  // fewer than 2 poses: nothing was refined
  kNoSharedPoint,    // no point seen in enough keyframes, or none from the
                     // fixed first keyframe (the gauge would be free): nothing refined
  kConverged,        // the solver met its tolerances; the problem was updated
  kNoConvergence,    // the solver hit max_iterations; the problem was updated
  kFailed,           // the solver reported a failure; the problem was updated
                     // with its last iterate
};
const char* ToString(WindowRefinementStatus s);

// Ceres-Summary-like account of one refinement.
struct WindowRefinementSummary {
  WindowRefinementStatus status = WindowRefinementStatus::kTooFewKeyframes;
  // The solver ran (and the problem's poses and points were written back).
  bool ran() const {
    return status == WindowRefinementStatus::kConverged || status == WindowRefinementStatus::kNoConvergence ||
           status == WindowRefinementStatus::kFailed;
  }
  int num_points = 0;        // points used (seen in >= min_observations keyframes)
  int num_residuals = 0;     // 2-vectors (left and right images count separately)
  int iterations = 0;
  double initial_rms_px = 0.0;
  double final_rms_px = 0.0;
};

// Precondition: rig.Validate() and options.Validate() are ok; observation
// indices lie inside T_Ck_W and points_W; points are in front of the cameras
// that see them.
WindowRefinementSummary RefineWindow(const StereoRig& rig, const WindowRefinementOptions& options,
                                     WindowProblem* problem);

}  // namespace asv::vision
