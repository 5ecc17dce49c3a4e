// Pose Kalman filter with a constant-velocity model (the paper couples libviso2
// with a Kalman filter, section 1.3); the pose source's filter without an IMU
// (inertial_filter.h is the one with).
//
// Nominal state: position p_W (m), velocity v_W (m/s), orientation q_W_B (unit
// quaternion), angular rate w_B (rad/s, body axes). Error state (12):
// [dp_W, dv_W, dtheta_B, dw_B], where the orientation error is a right
// perturbation q = q_hat * Exp(dtheta_B) (error-state / multiplicative filter).
// Process model: white acceleration and white angular acceleration noise.
// Measurement: a full pose T_W_B with the covariance of a right perturbation
// [rotation; translation] in body axes (the convention of
// CameraMotionCovarianceToBody).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "asv/core/pose.h"
#include "asv/core/status.h"

namespace asv::vision {

struct KalmanFilterOptions {
  // Spectral densities of the driving white noise: sigma^2 per second.
  double accel_noise_m_s2 = 0.5;        // sqrt of (m/s^2)^2 / Hz
  double angular_accel_noise_rad_s2 = 0.5;  // sqrt of (rad/s^2)^2 / Hz
  // Initial standard deviations of the velocity and angular rate (the filter
  // starts at rest with these uncertainties).
  double initial_velocity_sigma_m_s = 1.0;
  double initial_rate_sigma_rad_s = 1.0;
  double initial_position_sigma_m = 1e-3;
  double initial_orientation_sigma_rad = 1e-3;

  Status Validate() const;
};

using Matrix12d = Eigen::Matrix<double, 12, 12>;

class PoseKalmanFilter {
 public:
  explicit PoseKalmanFilter(const KalmanFilterOptions& options);

  // Sets the state to the pose T_W_B at rest with the initial uncertainties.
  void Reset(const Transform& T_W_B);

  // Constant-velocity prediction over dt seconds (dt >= 0).
  void Predict(double dt_s);

  // A frame without a measurement while the vehicle is brought to a hover (a
  // degraded pose must not be integrated into motion): the pose
  // stays at the current estimate; velocity and rate become zero with their
  // initial uncertainties; the pose covariance grows by the motion the old
  // velocity would have made over dt (|v| dt, |w| dt, per axis) plus the
  // process noise. dt >= 0, seconds.
  void HoldStill(double dt_s);

  // Pose measurement with covariance `cov` of a right perturbation
  // [rotation (rad); translation (m)] in body axes. Returns the normalised
  // innovation squared (chi-square with 6 dof when the filter is consistent).
  double Update(const Transform& T_W_B_measured, const Eigen::Matrix<double, 6, 6>& cov);

  Transform Pose() const;
  const Eigen::Vector3d& position() const { return p_; }
  const Eigen::Vector3d& velocity() const { return v_; }
  const Eigen::Quaterniond& orientation() const { return q_; }
  const Eigen::Vector3d& angular_rate() const { return w_; }
  const Matrix12d& covariance() const { return P_; }
  // Covariance of the pose part as [rotation (body); translation (world)], 6 x 6.
  Eigen::Matrix<double, 6, 6> PoseCovariance() const;
  bool initialised() const { return initialised_; }

 private:
  KalmanFilterOptions options_;
  bool initialised_ = false;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_ = Eigen::Vector3d::Zero();
  Matrix12d P_ = Matrix12d::Identity();
};

// SO(3) exponential and logarithm (rotation vector, radians).
Eigen::Quaterniond QuatExp(const Eigen::Vector3d& theta);
Eigen::Vector3d QuatLog(const Eigen::Quaterniond& q);

}  // namespace asv::vision
