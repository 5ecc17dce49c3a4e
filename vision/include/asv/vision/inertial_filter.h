// Error-state Kalman filter for loosely coupled visual-inertial odometry: the
// IMU propagates the state, stereo VO poses correct it (the paper couples its
// VO with a Kalman filter, sec. 1.3; the model follows the error-state
// formulation of Sola, "Quaternion kinematics for the error-state Kalman
// filter", and the loosely coupled filters MSF and OpenVINS document).
//
// Frames and units: world W (z up, g_W = (0, 0, -kGravityMps2)), body B = the
// IMU frame (asv::ImuSample, core/imu.h). Seconds, metres, radians.
//
// Nominal state: position p_W, velocity v_W, orientation q_W_B, gyroscope bias
// b_g (rad/s, B) and accelerometer bias b_a (m/s^2, B). Error state (15):
//   [dp_W (0..2), dv_W (3..5), dtheta_B (6..8), db_g (9..11), db_a (12..14)]
// with the orientation error a right perturbation q = q_hat * Exp(dtheta_B).
//
// Propagation per IMU sample (omega = gyro - b_g, a = accel - b_a, R = R(q)):
//   p += v dt + (R a + g) dt^2 / 2,  v += (R a + g) dt,  q = q Exp(omega dt)
// with the transition matrix of the linearised error dynamics and the
// continuous noise densities of asv::ImuNoise discretised over dt (white
// noise sigma^2 dt on dv and dtheta; random walk sigma^2 dt on the biases).
// A sample's reading is held over the interval that ends at its time stamp.
//
// Measurement: an absolute body pose T_W_B with the covariance of a right
// perturbation [rotation; translation] in body axes (the convention of
// CameraMotionCovarianceToBody and PoseKalmanFilter::Update). Absolute rather
// than keyframe-relative: VoPoseSource composes the VO motion with the world
// pose of the keyframe (the VO's own chain of keyframe measurements, or the
// filter's propagation for a keyframe started after a loss); the anchor's
// error is the VO's accumulated drift, which neither the IMU nor the VO
// observes, so a relative update with a cloned keyframe pose would not move
// the estimate but only grow the reported position covariance with that drift. The absolute update keeps one
// measurement model for the inertial and the constant-velocity filters, and
// the 15-dim state (no clone). Consequence: the covariance is the uncertainty
// relative to the keyframe chain, not the absolute drift.
//
// Cost: fixed-size Eigen; one propagation is a 15 x 15 F P F^T (microseconds,
// bench/filter_bench.cc), an update a 6 x 6 solve.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "asv/core/imu.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/core/time.h"

namespace asv::vision {

struct InertialFilterOptions {
  ImuNoise imu;  // continuous noise densities of the IMU (EuRoC defaults)
  // Initial standard deviations (Reset).
  double initial_position_sigma_m = 1e-3;
  double initial_orientation_sigma_rad = 1e-3;
  double initial_velocity_sigma_m_s = 1.0;
  double initial_gyro_bias_sigma_rad_s = 0.01;
  double initial_accel_bias_sigma_m_s2 = 0.1;

  Status Validate() const;
};

using Matrix15d = Eigen::Matrix<double, 15, 15>;

class InertialFilter {
 public:
  explicit InertialFilter(const InertialFilterOptions& options);

  // Sets the state at time t_ns to the pose T_W_B with velocity v_W, zero biases
  // and the initial uncertainties. Forgets the last IMU reading.
  void Reset(SimTimeNs t_ns, const Transform& T_W_B, const Eigen::Vector3d& v_W = Eigen::Vector3d::Zero());

  // Propagates from time() to sample.t holding the sample's reading over that
  // interval. A sample at or before time() only becomes the held reading.
  void Propagate(const ImuSample& sample);

  // Propagates from time() to t_ns (no-op when t_ns <= time()) holding the last
  // reading; before any reading, that of a body at rest (zero rate, specific
  // force -R^T g, both biases applied).
  void PropagateTo(SimTimeNs t_ns);

  // Pose measurement (see the file comment). Returns the normalised innovation
  // squared (chi-square with 6 dof when the filter is consistent).
  double Update(const Transform& T_W_B_measured, const Eigen::Matrix<double, 6, 6>& cov);

  // Normalised innovation squared the measurement would have, without updating.
  double InnovationNis(const Transform& T_W_B_measured, const Eigen::Matrix<double, 6, 6>& cov) const;

  Transform Pose() const;
  SimTimeNs time() const { return t_ns_; }
  const Eigen::Vector3d& position() const { return p_; }
  const Eigen::Vector3d& velocity() const { return v_; }
  const Eigen::Quaterniond& orientation() const { return q_; }
  const Eigen::Vector3d& gyro_bias() const { return bg_; }
  const Eigen::Vector3d& accel_bias() const { return ba_; }
  const Matrix15d& covariance() const { return P_; }
  // Covariance of the pose part as [rotation (body); translation (world)], 6 x 6.
  Eigen::Matrix<double, 6, 6> PoseCovariance() const;
  // Standard deviation of the position along its worst axis (sqrt of the largest
  // eigenvalue of the position covariance), metres.
  double PositionSigmaM() const;
  // Same for the orientation, radians.
  double OrientationSigmaRad() const;
  bool initialised() const { return initialised_; }

 private:
  void Step(const Eigen::Vector3d& gyro_B, const Eigen::Vector3d& accel_B, double dt_s);
  void Residual(const Transform& T_W_B_measured, const Eigen::Matrix<double, 6, 6>& cov,
                Eigen::Matrix<double, 6, 1>* r, Eigen::Matrix<double, 6, 6>* Rm) const;

  InertialFilterOptions options_;
  bool initialised_ = false;
  SimTimeNs t_ns_ = 0;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d bg_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d ba_ = Eigen::Vector3d::Zero();
  Matrix15d P_ = Matrix15d::Identity();
  bool have_reading_ = false;
  Eigen::Vector3d last_gyro_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_accel_B_ = Eigen::Vector3d::Zero();
};

}  // namespace asv::vision
