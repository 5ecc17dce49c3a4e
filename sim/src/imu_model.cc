#include "asv/sim/imu_model.h"

#include <cmath>

#include <Eigen/Geometry>

namespace asv::sim {
namespace {

// Rotation vector of R (the SO(3) logarithm), accurate for small angles.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  if (n < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(n, q.w()) / n) * v;
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

}  // namespace

Status ImuModelOptions::Validate() const {
  ASV_RETURN_IF_ERROR(noise.Validate());
  if (!(initial_gyro_bias_sigma_rad_s >= 0) || !(initial_accel_bias_sigma_mps2 >= 0)) {
    return Status::InvalidInput("sim: IMU initial bias sigmas must be finite and >= 0");
  }
  return Status::Ok();
}

ImuModel::ImuModel(const ImuModelOptions& options, const VehicleState& start)
    : options_(options), rng_(options.seed), prev_(start) {
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
  period_ns_ = static_cast<SimTimeNs>(std::llround(1e9 / options_.noise.rate_hz));
  if (options_.noisy) {
    b_g_ = Draw(options_.initial_gyro_bias_sigma_rad_s);
    b_a_ = Draw(options_.initial_accel_bias_sigma_mps2);
  }
}

Eigen::Vector3d ImuModel::Draw(double sigma) {
  const double x = rng_.Normal(0.0, sigma);
  const double y = rng_.Normal(0.0, sigma);
  const double z = rng_.Normal(0.0, sigma);
  return {x, y, z};
}

ImuSample ImuModel::Sample(const VehicleState& truth) {
  ASV_CHECK(truth.t > prev_.t, "ImuModel::Sample needs a later state");
  const double dt = NsToSeconds(truth.t - prev_.t);
  const Eigen::Matrix3d R0 = prev_.T_W_B.rotation();
  const Eigen::Matrix3d R1 = truth.T_W_B.rotation();
  const Eigen::Vector3d rot = LogSO3(R0.transpose() * R1);
  const Eigen::Matrix3d R_mid = R0 * ExpSO3(0.5 * rot);
  const Eigen::Vector3d a_W = (truth.v_W - prev_.v_W) / dt;
  const Eigen::Vector3d g_W(0.0, 0.0, -kGravityMps2);

  ImuSample s;
  s.t = truth.t;
  s.gyro_B = rot / dt;
  s.accel_B = R_mid.transpose() * (a_W - g_W);
  if (options_.noisy) {
    const ImuNoise& n = options_.noise;
    const double sq_rate = std::sqrt(1.0 / dt);
    const double sq_dt = std::sqrt(dt);
    s.gyro_B += b_g_ + Draw(n.gyro_noise * sq_rate);
    s.accel_B += b_a_ + Draw(n.accel_noise * sq_rate);
    b_g_ += Draw(n.gyro_bias_walk * sq_dt);
    b_a_ += Draw(n.accel_bias_walk * sq_dt);
  }
  prev_ = truth;
  return s;
}

}  // namespace asv::sim
