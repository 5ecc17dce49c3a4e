// Pose sources (issue 3, "pose source interface"; the paper's two modes, sec.
// 1.3: libviso2 coupled with a Kalman filter, or an optitrack motion-capture
// system). A small pure virtual interface (OMPL style) with two implementations:
//   VoPoseSource     stereo VO (odometry.h) fused in PoseKalmanFilter
//   MocapPoseSource  ground truth plus seeded Gaussian noise
// Frames: world W (z up), body B, rectified left camera C; T_A_B maps B into A.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "asv/core/camera.h"
#include "asv/core/imu.h"
#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "asv/core/status.h"
#include "asv/core/time.h"
#include "asv/vision/kalman_filter.h"
#include "asv/vision/odometry.h"

namespace asv::vision {

// What a pose source may use at one frame. Images are rectified CV_8UC1 of the
// rig's size; an empty image means the frame is missing (the VO source predicts).
struct PoseSourceInput {
  SimTimeNs t_ns = 0;
  cv::Mat left, right;
  std::optional<Transform> T_W_B_true;  // needed by the mocap source
  // IMU samples with t in (previous frame's t_ns, t_ns], oldest first; empty
  // without an IMU. A visual-inertial source propagates its filter with them.
  std::vector<ImuSample> imu;
};

struct MatchStatistics {
  int features_left = 0;
  int circular_matches = 0;
  int reloc_matches = 0;
  int inliers = 0;
  int ransac_iterations = 0;
  double final_rms_px = 0.0;
};

struct PoseSourceTimings {
  double features_ms = 0.0;
  double matching_ms = 0.0;
  double egomotion_ms = 0.0;
  double window_ms = 0.0;  // sliding-window refinement (keyframe frames)
  double filter_ms = 0.0;
  double total_ms = 0.0;  // the whole step
};

// Per-frame output (what mapping and the executive consume).
struct PoseEstimate {
  SimTimeNs t_ns = 0;
  Transform T_W_B = Transform::Identity();
  // Covariance of a right perturbation [rotation (rad, body); translation (m,
  // world)] of T_W_B.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  // True when this pose is a prediction without a measurement (VO failed).
  bool degraded = false;
  std::string mode;  // "initialised", "tracked", "relocalised", "lost", "rejected", "mocap"
  // Inlier points triangulated at this frame, world frame (metres), and the
  // camera origin they were seen from (mapping's insert takes both).
  std::vector<Eigen::Vector3d> points_W;
  Eigen::Vector3d camera_origin_W = Eigen::Vector3d::Zero();
  MatchStatistics stats;
  PoseSourceTimings timings;
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // Frames must come in non-decreasing time. InvalidInput when the input lacks
  // what this source needs (a malformed image, no ground truth for mocap).
  virtual Result<PoseEstimate> Update(const PoseSourceInput& input) = 0;
  virtual std::string_view name() const = 0;
};

struct VoPoseSourceOptions {
  OdometryOptions odometry;
  KalmanFilterOptions filter;
  // The body pose at the first frame (the first ground-truth pose in replay,
  // identity without ground truth).
  Transform T_W_B_initial = Transform::Identity();
  // Added to the diagonal of the VO measurement covariance: floors for
  // unmodelled errors (rectification, rolling shutter), rad^2 and m^2.
  double min_rotation_var_rad2 = 1e-8;
  double min_translation_var_m2 = 1e-7;
  // Frames without a measurement (lost, or re-initialised after a loss): false
  // extrapolates the constant-velocity model (replay of a recorded flight,
  // where nothing reacts to the loss); true holds the pose at the last
  // estimate and stops the filter's motion (PoseKalmanFilter::HoldStill), for
  // the closed loop, whose executive brakes and hovers on a degraded pose
  // (issue 7): integrating the old velocity there only drifts away from where
  // the vehicle stopped, and a keyframe re-initialised during the loss would
  // be anchored at the drifted pose.
  bool hold_when_lost = false;
  // Motion gate (0: off): a tracked or relocalised measurement that puts the
  // body farther from the last estimate than max_speed_mps * dt +
  // gate_margin_m, or turned by more than max_rate_rad_s * dt +
  // gate_margin_rad, is rejected (mode "rejected", degraded, as a lost frame).
  // For a vehicle whose speed is bounded (the closed loop's 0.5 m/s missions):
  // a consistent wrong solution on a repeated texture, or a keyframe pair
  // related wrongly after a re-initialisation, would otherwise be fused and
  // followed (indoor-test2 seed 2: three frames of +0.16 m each while the
  // vehicle hovered). Replay leaves it off (recorded motion may be faster).
  double max_speed_mps = 0.0;
  double max_rate_rad_s = 0.0;
  double gate_margin_m = 0.05;
  double gate_margin_rad = 0.05;
  // After this many rejected frames without an accepted one between them (0:
  // never; only with the gate on) the odometry's keyframe is dropped, and the
  // next frame starts a new one at the held estimate. A keyframe whose stereo
  // points are wrong (a repeated texture matched one period off) or whose
  // anchor is wrong gives consistent measurements against itself; the gate
  // rejects them all, and on a hovering vehicle no keyframe rule replaces it
  // (indoor-test1 seeds 2 and 3 with a 256 px disparity range: rejected from
  // 30.0 s and 32.8 s to the end of the run).
  int max_consecutive_rejections = 3;

  Status Validate() const;
};

class VoPoseSource final : public PoseSource {
 public:
  // Precondition: rig.Validate() and options.Validate() are ok. rig is the
  // rectified rig (rig.T_B_C0 places the rectified left camera on the body).
  VoPoseSource(const StereoRig& rig, const VoPoseSourceOptions& options);
  Result<PoseEstimate> Update(const PoseSourceInput& input) override;
  std::string_view name() const override { return "vo"; }
  int vo_failures() const { return vo_failures_; }

 private:
  StereoRig rig_;
  VoPoseSourceOptions options_;
  StereoOdometry odometry_;
  PoseKalmanFilter filter_;
  bool started_ = false;
  SimTimeNs last_t_ns_ = 0;
  // World pose of the left camera at the current keyframe.
  std::optional<Transform> T_W_Ckf_;
  int vo_failures_ = 0;
  int consecutive_rejections_ = 0;
};

struct MocapPoseSourceOptions {
  std::uint64_t seed = 1;
  // Per-axis white Gaussian noise: position (m, world) and orientation (rad,
  // right perturbation in body axes). Optitrack-class systems are sub-mm and
  // sub-0.1 deg; defaults are deliberately a little worse.
  double position_sigma_m = 0.002;
  double rotation_sigma_rad = 0.002;

  Status Validate() const;
};

class MocapPoseSource final : public PoseSource {
 public:
  explicit MocapPoseSource(const MocapPoseSourceOptions& options);
  Result<PoseEstimate> Update(const PoseSourceInput& input) override;
  std::string_view name() const override { return "mocap"; }

 private:
  MocapPoseSourceOptions options_;
  RandomStream rng_;
};

// Builds a pose source by name ("vo" or "mocap"); InvalidInput for another name.
Result<std::unique_ptr<PoseSource>> MakePoseSource(std::string_view name, const StereoRig& rig,
                                                   const VoPoseSourceOptions& vo_options,
                                                   const MocapPoseSourceOptions& mocap_options);

}  // namespace asv::vision
