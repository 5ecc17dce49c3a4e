// Pose sources (the paper's two modes, sec. 1.3: libviso2 coupled with a
// Kalman filter, or an optitrack motion-capture system). A small pure virtual
// interface (OMPL style) with two implementations:
//   VoPoseSource     stereo VO (odometry.h) fused with the IMU in an
//                    error-state filter (inertial_filter.h), or without IMU
//                    samples in the constant-velocity PoseKalmanFilter
//   MocapPoseSource  ground truth plus seeded Gaussian noise
// Frames: world W (z up), body B (= the IMU frame), rectified left camera C;
// T_A_B maps B into A.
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
#include "asv/vision/inertial_filter.h"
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

// What a pose source did with a frame.
enum class PoseStatus {
  kInitialised,    // first frame: the pose is the initial one
  kTracked,        // VO measured the motion against the keyframe (circular matching)
  kRelocalised,    // VO measured it by descriptor matching after tracking failed
  kReinitialised,  // tracking and relocalisation failed; the frame started a new keyframe
  kLost,           // no VO result (blank or textureless frame, or no image)
  kRejected,       // a VO result the motion gate refused
  kMocap,          // motion capture
};
const char* ToString(PoseStatus s);
// A frame the VO did not measure (re-initialised, lost or rejected): a VO
// failure in metrics.json, frames.csv and report.json.
bool IsVoFailure(PoseStatus s);

// Per-frame output (what mapping and the executive consume).
struct PoseEstimate {
  SimTimeNs t_ns = 0;
  Transform T_W_B = Transform::Identity();
  // Covariance of a right perturbation [rotation (rad, body); translation (m,
  // world)] of T_W_B.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  // True when this pose is a prediction without a measurement (VO failed);
  // the executive holds on a degraded pose.
  bool degraded = false;
  // True when the pose is the IMU propagation alone (a degraded frame with IMU).
  bool inertial_only = false;
  // True when the pose may drive the vehicle's controller: a measured pose, or
  // an inertial propagation whose position sigma is below
  // VoPoseSourceOptions::max_inertial_position_sigma_m.
  bool usable_for_control = true;
  PoseStatus status = PoseStatus::kInitialised;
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
  KalmanFilterOptions filter;  // the constant-velocity filter (no IMU)
  // With IMU samples in the input (and use_imu), the error-state inertial
  // filter replaces the constant-velocity one from the first frame that
  // carries samples on; `imu` holds the sensor's noise densities.
  bool use_imu = true;
  ImuNoise imu;
  // A frame without a measurement under the inertial filter stays usable for
  // control while the propagated position sigma (worst axis) is below this, m.
  double max_inertial_position_sigma_m = 0.05;
  // The body pose at the first frame (the first ground-truth pose in replay,
  // identity without ground truth).
  Transform T_W_B_initial = Transform::Identity();
  // Added to the diagonal of the VO measurement covariance: floors for
  // unmodelled errors (rectification, rolling shutter), rad^2 and m^2.
  double min_rotation_var_rad2 = 1e-8;
  double min_translation_var_m2 = 1e-7;
  // Frames without a measurement (lost, re-initialised, rejected) under the
  // constant-velocity filter: false extrapolates the motion model (replay of a
  // recorded flight, where nothing reacts to the loss); true holds the pose at
  // the last estimate and stops the filter's motion
  // (PoseKalmanFilter::HoldStill), for a closed loop whose executive brakes
  // and hovers on a degraded pose. The inertial filter ignores it: its
  // propagation is the pose.
  bool hold_when_lost = false;
  // Motion gate (0: off): a tracked or relocalised measurement is rejected
  // (status kRejected, degraded, as a lost frame) when it puts the body
  // farther from the prediction than a bound. Under the constant-velocity
  // filter the prediction is the last estimate and the bound max_speed_mps *
  // dt + gate_margin_m (max_rate_rad_s * dt + gate_margin_rad in rotation);
  // under the inertial filter the prediction is the IMU propagation and the
  // bound gate_margin_m + 3 sigma of its position (gate_margin_rad + 3 sigma
  // of its orientation). For a vehicle whose speed is bounded: a consistent
  // wrong solution on a repeated texture would otherwise be fused and followed.
  // Replay leaves it off (recorded motion may be faster).
  double max_speed_mps = 0.0;
  double max_rate_rad_s = 0.0;
  double gate_margin_m = 0.05;
  double gate_margin_rad = 0.05;
  // After this many rejected frames without an accepted one between them (0:
  // never; only with the gate on) the odometry's keyframe is dropped, and the
  // next frame starts a new one at the current estimate: a keyframe whose
  // stereo points or anchor are wrong gives consistent measurements against
  // itself that the gate rejects all, and on a hovering vehicle no keyframe
  // rule would replace it.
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
  // Frames after the first on which the VO gave no accepted measurement: lost,
  // re-initialised (tracking and relocalisation failed, a new keyframe) or
  // rejected by the motion gate.
  int vo_failures() const { return vo_failures_; }
  // True once the inertial filter is in use.
  bool inertial() const { return inertial_active_; }

 private:
  // Brings the active filter to the frame's time (IMU propagation or
  // constant-velocity prediction).
  void Predict(const PoseSourceInput& in, bool first, double dt_s);
  // Whether the motion gate refuses the measurement (see the options).
  bool GateRejects(const Transform& T_W_B_meas, double dt_s) const;
  // A frame without a measurement: hold or extrapolate (no IMU), or keep the
  // inertial propagation; sets the flags of `out`.
  void NoMeasurement(bool first, double dt_s, PoseEstimate* out);

  // The camera's rotation since the last frame from the inertial propagation
  // (the odometry's rotation prediction); nullopt without IMU samples.
  std::optional<Eigen::Matrix3d> rotation_prior_;
  StereoRig rig_;
  VoPoseSourceOptions options_;
  StereoOdometry odometry_;
  PoseKalmanFilter filter_;
  PoseKalmanFilter filter_before_predict_;
  InertialFilter inertial_;
  bool inertial_active_ = false;
  bool started_ = false;
  SimTimeNs last_t_ns_ = 0;
  // World pose of the left camera at the current keyframe: under the inertial
  // filter a keyframe with a VO measurement is anchored at that measurement
  // (the VO chain stays its own), one without at the propagated estimate;
  // under the constant-velocity filter always at the filtered estimate.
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
