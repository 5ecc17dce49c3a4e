// Stereo visual odometry, keyframe-based (the paper's libviso2 [6] stage,
// sec. 1.3). Per frame: features of the rectified pair (extracted once),
// circular matching against the current keyframe, egomotion (egomotion.h), and,
// when circular tracking fails, relocalisation by whole-image descriptor
// matching against the keyframe.
//
// Keyframes: the reference of the motion estimate is the last keyframe, not the
// previous frame, so a hovering vehicle accumulates no drift. The current frame
// becomes the new keyframe when its inliers against the keyframe fall below
// `keyframe_min_inliers`, when it has turned more than
// `keyframe_max_rotation_deg` from the keyframe, when it has moved more than
// `keyframe_max_scale_change` times the median depth of its inliers' keyframe
// points, when it was relocalised, or
// when the keyframe is older than `keyframe_max_frames`. Only the motions of
// the frames that become keyframes are chained, so the drift is the sum of
// those links' errors. The world pose of a keyframe is kept by the caller
// (VoPoseSource, which fuses the motion in a filter); this class is only
// relative geometry.
//
// Frames: C is the rectified left camera (x right, y down, z forward).
// Deterministic: the only random component is the egomotion's RANSAC, seeded
// by `egomotion.seed`.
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
  // FeatureOptions), for low-contrast surfaces; 6 features per bucket in the
  // left image, where each one starts a circular match, 7 in the right image,
  // where they are the stereo legs' candidates (FeatureOptions::
  // right_max_per_bucket; bench/RESULTS.md, "VO speed and inliers").
  FeatureOptions features = [] {
    FeatureOptions f;
    f.fallback_fast_threshold = 6;
    f.right_max_per_bucket = 7;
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
  // Keyframe policy (see the file comment). keyframe_max_rotation_deg bounds
  // the turn (degrees) a link may span: the rotation error of a link grows
  // faster than its rotation, because a window tracked across a large turn
  // sees the texture foreshortened.
  int keyframe_min_inliers = 80;
  int keyframe_max_frames = 1000000;
  double keyframe_max_rotation_deg = 7.0;
  // keyframe_max_scale_change bounds the translation of a link relative to
  // the median depth of the inliers' keyframe points (a ratio): moving d
  // towards a surface at depth Z magnifies its texture by about d / Z, and at
  // 5 % the outermost samples of an 11 px window (descriptor, LK) are a
  // quarter pixel off a pure translation. A hovering or slow vehicle keeps its
  // keyframe; a car at 1 m per frame on a street tens of metres deep changes
  // it about every frame. 0 disables.
  double keyframe_max_scale_change = 0.05;
  // Relocalisation needs at least this many inliers (more than tracking: the
  // whole-image matching admits more outliers).
  int reloc_min_inliers = 15;
  bool enable_relocalisation = true;
  // Motion prediction for the circular matching: the keyframe's stereo points
  // projected with the constant-velocity extrapolation of the last frame-to-
  // frame motion; the temporal legs then search predicted_radius_px (pixels)
  // around the prediction (FlowPrediction). When the predicted search gives no
  // usable estimate, the wide window of `circular` is tried.
  bool predict_flow = true;
  int predicted_radius_px = 24;
  // After lost frames the prediction is extrapolated over the gap (at most 30
  // frames) and its window grows by this per lost frame (pixels); it should
  // stay below the period of a repeated texture.
  int predicted_radius_growth_px = 4;
  // When the frame-to-frame velocity is known, a motion estimate (tracked or
  // relocalised) further than n times these (metres, degrees) plus three of
  // its own standard deviations from the constant-velocity prediction over
  // the n frames since the last usable one is rejected: a repeated texture can
  // give a consistent wrong solution, and followed by the prediction it would
  // lock in. Sized for a vehicle at up to 0.5 m/s and 30 deg/s at 15 Hz
  // (0.033 m and 2 deg per frame of velocity change).
  double gate_m_per_frame = 0.05;
  double gate_deg_per_frame = 3.0;
  // Lucas-Kanade refinement of the circular matches on image intensity
  // (src/lk_refinement.h) before the egomotion.
  bool refine_lk = true;
  // A new keyframe's stereo points: from the inlier tracks of the frame (no
  // extra stereo pass) or, when false, from a whole-image stereo matching of
  // the frame (a point for every matched feature). Relocalisation completes a
  // tracks-only keyframe with a whole-image pass, once per keyframe.
  bool keyframe_points_from_tracks = true;
  // Sliding-window refinement (window_refinement.h) when a tracked frame
  // becomes a keyframe: the last `window_keyframes` keyframes (the oldest
  // fixed) and the inlier tracks linking consecutive ones. The new keyframe's
  // refined pose replaces its motion estimate (relative to the previous
  // keyframe as it was passed on); a correction larger than
  // window_max_correction_m (metres) / _deg (degrees), or one that does not
  // lower the RMS, is discarded. Off by default (bench/RESULTS.md, VO).
  // Cost: one Ceres problem over the window per keyframe.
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

// The result of one frame: its status (mode) and what was measured.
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
  // frame without texture is not an error: it returns mode kLost. Cost: one
  // feature extraction, one or two circular matchings and egomotions; a
  // relocalisation or a keyframe without track points adds a whole-image
  // stereo matching, a keyframe with window_refinement one Ceres problem.
  // The images are not kept beyond the call (a keyframe keeps copies).
  // `R_Ccur_Cprev`: the left camera's rotation since the previous call
  // (p_Ccur = R p_Cprev), e.g. integrated from a gyroscope. When every call
  // since the last usable frame gave one, this frame's prediction (the flow
  // prediction, the egomotion's starting point and the gate) takes its
  // rotation from them instead of the constant-velocity model, whose
  // translation it keeps: a brake or a gust pitches the camera faster than
  // the model predicts. Without it the prediction is the model's alone.
  Result<OdometryStep> Process(const cv::Mat& left, const cv::Mat& right,
                               const std::optional<Eigen::Matrix3d>& R_Ccur_Cprev = std::nullopt);

  const StereoRig& rig() const { return rig_; }
  bool has_keyframe() const;

  // Forgets the keyframe and the motion model: the next textured frame starts
  // a new keyframe (mode kInitialised), as the first frame did. For a caller
  // that no longer trusts the keyframe (VoPoseSource: its measurements keep
  // failing the motion gate, the keyframe's points or anchor are wrong).
  void DropKeyframe();

 private:
  struct Keyframe;
  struct Window;
  struct Frame;  // the working state of one Process call (odometry.cc)
  // The steps of Process, each documented at its definition.
  void ComputeStereoPoints(Frame& f) const;
  void MakeKeyframe(Frame& f);
  bool StartKeyframe(Frame& f);
  void PredictFromVelocity(Frame& f) const;
  void RestartRotation();
  bool MovedTooFar(const Frame& f) const;
  void Gate(const Frame& f, EgomotionSummary* e) const;
  void MatchAndEstimate(Frame& f, const FlowPrediction* pred) const;
  void Track(Frame& f) const;
  void AcceptTracked(Frame& f) const;
  void CompleteKeyframePoints();
  void Relocalise(Frame& f);
  void UpdateMotionModel(const Frame& f);
  bool KeyframeDue(const Frame& f) const;
  void PointsFromTracks(Frame& f) const;
  void SwitchKeyframe(Frame& f);
  void ReinitialiseIfLost(Frame& f);
  // Appends the new keyframe (this tracked frame) to the window, refines the
  // window and applies the correction to step->egomotion.T_C_Cref.
  void RefineOverWindow(const std::vector<QuadMatch>& quads, const std::vector<int>& corr_quad,
                        OdometryStep* step);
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
  // The camera's rotation since the last usable frame from the callers'
  // R_Ccur_Cprev, and whether every call since then gave one.
  Eigen::Matrix3d rotation_since_usable_ = Eigen::Matrix3d::Identity();
  bool rotation_complete_ = true;
  bool have_velocity_ = false;  // delta_T_Ccur_Cprev_ was measured
  bool reinitialised_last_frame_ = false;
};

}  // namespace asv::vision
