// Stereo visual odometry front-to-back: per frame, features of the rectified
// pair (extracted once), circular matching against the current keyframe,
// egomotion (egomotion.h), and relocalisation by whole-image descriptor
// matching against the keyframe when circular tracking fails (issue 3,
// "Egomotion" and "Relocalisation"; the paper's libviso2 [6] stage, sec. 1.3).
//
// Keyframes: the reference of the motion estimate is the last keyframe, not the
// previous frame, so a hovering vehicle accumulates no drift; the current frame
// becomes the new keyframe when its inliers against the keyframe fall below
// `keyframe_min_inliers`, when it has turned more than
// `keyframe_max_rotation_deg` from the keyframe, or when the keyframe is older
// than keyframe_max_frames. Only the motion of the frames that become
// keyframes is chained, so the drift is the sum of those links' errors.
// The world pose of a keyframe is kept by the caller (VoPoseSource), which fuses
// the motion in a Kalman filter; this class is only relative geometry.
//
// Frames: C is the rectified left camera (x right, y down, z forward).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/vision/circular_matcher.h"
#include "asv/vision/egomotion.h"
#include "asv/vision/features.h"
#include "asv/vision/stereo_matcher.h"
#include "asv/vision/window_refinement.h"

namespace asv::vision {

struct OdometryOptions {
  // FAST 12 with a fallback to 6 in buckets without a strong corner (see
  // FeatureOptions): the plant's low-contrast ground gives about 50 features
  // at 12 alone and VO fails on 87 % of a 60 s plant-HH flight.
  FeatureOptions features = [] {
    FeatureOptions f;
    f.fallback_fast_threshold = 6;
    return f;
  }();
  StereoMatchOptions stereo;
  CircularMatchOptions circular;
  DescriptorMatchOptions reloc_matching;
  EgomotionOptions egomotion;
  // Disparity noise for the per-point depth sigma (pixels) and the smallest
  // disparity a point may have to be used (pixels; smaller is too far to help).
  double disparity_sigma_px = 0.5;
  double min_disparity_px = 1.0;
  // Keyframe policy (see the file comment). 80 inliers: plant-HH's far,
  // low-contrast ground gives 76-82 inliers per frame (median), so the former
  // 120 made 670 of its 900 frames keyframes, a link per frame; with 80 the
  // 60 s flight's rotation drift fell from 0.0105 to 0.0079 deg/m.
  int keyframe_min_inliers = 80;
  int keyframe_max_frames = 1000000;
  // A tracked frame that has turned more than this (degrees) from the keyframe
  // becomes the keyframe. The rotation error of a link grows faster than the
  // link's rotation: on the rendered indoor-test1 flight (with depth and truth)
  // the yaw error of the estimate against the keyframe was 0.018-0.020 deg rms
  // up to 8 deg of turn, 0.034 deg at 12-16 deg, 0.060 at 20-25 and 0.12-0.13
  // beyond 25 deg, and it comes from the current frame's observations (true
  // keyframe points with the measured observations keep it; measured points
  // with the true observations give 0.012-0.026 deg): a window tracked from
  // the keyframe across a large turn sees the brick texture foreshortened, and
  // its translation-only alignment is off by a spatially smooth, hence
  // correlated, fraction of a pixel. The flight turns on the spot at about
  // 1.3 deg per frame facing single walls, so its 54 links were mostly over
  // 20 deg; 7 deg gives 160 links of 0.02 deg each, and the end rotation drift
  // fell from 0.67 to 0.14-0.15 deg (5 deg: 0.18, 10 deg: 0.20 deg).
  double keyframe_max_rotation_deg = 7.0;
  // Relocalisation needs at least this many inliers (more than tracking: the
  // whole-image matching admits more outliers).
  int reloc_min_inliers = 15;
  bool enable_relocalisation = true;
  // Motion prediction for the circular matching: the keyframe's stereo points
  // projected with the constant-velocity extrapolation of the last frame-to-
  // frame motion; the temporal legs then search predicted_radius_px around
  // the prediction (FlowPrediction). When the predicted search fails (fewer
  // than keyframe_min_inliers inliers), the wide window of `circular` is tried.
  bool predict_flow = true;
  int predicted_radius_px = 24;
  // After lost frames the prediction is extrapolated over the gap and its
  // window grows by this per lost frame (pixels): 84 px after a 1 s gap at
  // 15 Hz, still below the 100 px period of the brick texture.
  int predicted_radius_growth_px = 4;
  // When the frame-to-frame velocity is known, a motion estimate (tracked or
  // relocalised) further than n times these from the constant-velocity
  // prediction over the n frames since the last usable one is rejected: a
  // repeated texture (the brick walls) can give a consistent wrong solution,
  // and followed by the prediction it would lock in. The vehicles fly at most
  // 0.5 m/s and 30 deg/s: at 15 Hz a velocity change of that size moves the
  // camera 0.033 m and 2 deg per frame from the prediction.
  double gate_m_per_frame = 0.05;
  double gate_deg_per_frame = 3.0;
  // Lucas-Kanade refinement of the circular matches on image intensity
  // (src/lk_refinement.h) before the egomotion; window and tolerances there.
  bool refine_lk = true;
  // A new keyframe's stereo points: from the inlier tracks of the frame (no
  // extra stereo pass, 10-15 ms less on a keyframe frame) or, when false, from
  // a whole-image stereo matching of the frame (a point for every matched
  // feature for the flow prediction and relocalisation). With the former
  // policy (keyframes only on 120 inliers, links over 20 deg) the tracks'
  // points gave 1.84 deg of end rotation drift on indoor-test1 against
  // 0.67-1.22 deg; with the rotation rule above both give the same drift
  // (indoor-test1 0.137 vs 0.133 deg, plant-HH 1.30 vs 1.42 deg), and a
  // keyframe on 18 % of indoor frames makes the whole-image pass the p95 frame
  // (CPU p95 16.5 ms instead of 8 ms on `asv bench vo`).
  bool keyframe_points_from_tracks = true;
  // Sliding-window refinement (window_refinement.h) when a tracked frame
  // becomes a keyframe: the last `window_keyframes` keyframes (the oldest
  // fixed) and the inlier tracks linking consecutive ones. The new keyframe's
  // refined pose replaces its motion estimate (relative to the previous
  // keyframe as it was passed on); a correction larger than
  // window_max_correction_m / _deg, or one that does not lower the RMS, is
  // discarded. Off by default: on the rendered 60 s flights (5 keyframes,
  // 10 iterations) it lowers the rotation drift (indoor-test1 0.0375 ->
  // 0.0289 deg/m, plant-HH 0.0105 -> 0.0086 deg/m) but not the translation
  // drift (0.13 -> 0.16 %, 0.86 -> 0.88 %), and its 11.5 ms median per keyframe
  // lifts `asv bench vo` p95 to 24 ms (target 15); with 4 iterations or 3
  // keyframes it fits the budget (p95 13.6-15.1 ms) but plant-HH drifts
  // 1.0-1.6 %. Those figures predate the rotation keyframe rule; with it (a
  // keyframe every few frames) the window raises the drift instead
  // (indoor-test1 18.7 deg at the end, plant-HH 4.9 deg), cause not found.
  // See bench/RESULTS.md (VO section).
  bool window_refinement = false;
  int window_keyframes = 5;
  WindowRefinementOptions window;
  double window_max_correction_m = 0.05;
  double window_max_correction_deg = 1.0;

  Status Validate() const;
};

// What Process made of one frame. kInitialised and kReinitialised both start
// a new keyframe without a motion estimate; only kReinitialised is a failure.
enum class OdometryMode {
  kInitialised,    // the first usable frame (at construction or after
                   // DropKeyframe): it became the keyframe, no motion
  kTracked,        // circular matching against the keyframe gave the motion
  kRelocalised,    // descriptor matching against the keyframe gave the motion
                   // after tracking failed
  kReinitialised,  // a textured frame that neither tracking nor relocalisation
                   // related to the keyframe: it became the new keyframe, no
                   // motion. A VO failure (the chain of motions is broken).
  kLost,           // no motion and no new keyframe (blank, textureless frame)
};
const char* ToString(OdometryMode m);

struct OdometryTimings {
  double features_ms = 0.0;
  double matching_ms = 0.0;       // circular + stereo + reloc descriptor matching
  double egomotion_ms = 0.0;
  double window_ms = 0.0;         // sliding-window refinement (keyframe frames only)
  double total_ms = 0.0;
};

struct OdometryStep {
  OdometryMode mode = OdometryMode::kLost;
  // Keyframe this frame was measured against, and the motion estimate:
  // p_C = T_C_Ckf * p_Ckf. Valid for kTracked / kRelocalised.
  int keyframe_id = -1;
  EgomotionSummary egomotion;
  // The sliding-window refinement on this frame (ran only on a keyframe frame)
  // and whether its correction was applied to `egomotion.T_C_Cref`.
  WindowRefinementSummary window;
  bool window_applied = false;
  // True when this frame became the new keyframe (id = new_keyframe_id).
  bool new_keyframe = false;
  int new_keyframe_id = -1;
  int num_features_left = 0;
  int num_circular_matches = 0;
  int num_reloc_matches = 0;
  // Inlier points of this frame triangulated from its own stereo pair (frame C).
  std::vector<Eigen::Vector3d> inlier_points_C;
  OdometryTimings timings;
};

class StereoOdometry {
 public:
  // Precondition: rig.Validate() and options.Validate() are ok.
  StereoOdometry(const StereoRig& rig, const OdometryOptions& options);
  ~StereoOdometry();
  StereoOdometry(StereoOdometry&&) noexcept;
  StereoOdometry& operator=(StereoOdometry&&) noexcept;

  // One rectified pair (CV_8UC1, rig size). InvalidInput on a wrong image; a
  // frame without texture is not an error: it returns mode kLost.
  Result<OdometryStep> Process(const cv::Mat& left, const cv::Mat& right);

  const StereoRig& rig() const { return rig_; }
  bool has_keyframe() const;

  // Forgets the keyframe and the motion model: the next textured frame starts
  // a new keyframe (mode kInitialised), as the first frame did. For a caller
  // that no longer trusts the keyframe (VoPoseSource: its measurements keep
  // failing the motion gate, the keyframe's points or anchor are wrong).
  void DropKeyframe();

 private:
  // Appends the new keyframe (this tracked frame) to the window, refines the
  // window and applies the correction to step->egomotion.T_C_Cref.
  void RefineOverWindow(const std::vector<QuadMatch>& quads, const std::vector<int>& corr_quad,
                        OdometryStep* step);
  struct Keyframe;
  struct Window;
  StereoRig rig_;
  OdometryOptions options_;
  std::unique_ptr<Keyframe> keyframe_;
  std::unique_ptr<Window> window_;  // keyframes of the sliding-window refinement
  int next_keyframe_id_ = 0;
  int frames_since_keyframe_ = 0;
  std::optional<Transform> last_T_C_Ckf_;  // last usable frame relative to the keyframe
  // Last frame-to-frame motion p_Ccur = T_Ccur_Cprev * p_Cprev (constant-velocity
  // model of the prediction) and the frames since the last usable one.
  Transform delta_T_Ccur_Cprev_ = Transform::Identity();
  int frames_since_usable_ = 0;
  bool have_velocity_ = false;  // delta_T_Ccur_Cprev_ was measured
  bool reinitialised_last_frame_ = false;
};

}  // namespace asv::vision
