// Error-state constant-velocity pose filter (see kalman_filter.h).
#include "asv/vision/kalman_filter.h"

#include <cmath>

#include "pose_filter_internal.h"

namespace asv::vision {

Eigen::Quaterniond QuatExp(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, theta / a));
}

Eigen::Vector3d QuatLog(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // shortest rotation
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return 2.0 * std::atan2(s, q.w()) * q.vec() / s;
}

Status KalmanFilterOptions::Validate() const {
  if (!(accel_noise_m_s2 > 0) || !(angular_accel_noise_rad_s2 > 0)) {
    return Status::InvalidInput("kalman: process noise densities must be > 0");
  }
  if (!(initial_velocity_sigma_m_s > 0) || !(initial_rate_sigma_rad_s > 0) ||
      !(initial_position_sigma_m > 0) || !(initial_orientation_sigma_rad > 0)) {
    return Status::InvalidInput("kalman: initial sigmas must be > 0");
  }
  return Status::Ok();
}

PoseKalmanFilter::PoseKalmanFilter(const KalmanFilterOptions& options) : options_(options) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
}

void PoseKalmanFilter::Reset(const Transform& T_W_B) {
  p_ = T_W_B.translation();
  q_ = Eigen::Quaterniond(Eigen::Matrix3d(T_W_B.linear())).normalized();
  v_.setZero();
  w_.setZero();
  P_.setZero();
  const auto sq = [](double x) { return x * x; };
  P_.block<3, 3>(0, 0).diagonal().setConstant(sq(options_.initial_position_sigma_m));
  P_.block<3, 3>(3, 3).diagonal().setConstant(sq(options_.initial_velocity_sigma_m_s));
  P_.block<3, 3>(6, 6).diagonal().setConstant(sq(options_.initial_orientation_sigma_rad));
  P_.block<3, 3>(9, 9).diagonal().setConstant(sq(options_.initial_rate_sigma_rad_s));
  initialised_ = true;
}

void PoseKalmanFilter::Predict(double dt) {
  ASV_CHECK(initialised_, "PoseKalmanFilter::Predict before Reset");
  ASV_CHECK(dt >= 0.0 && std::isfinite(dt), "PoseKalmanFilter::Predict: dt must be finite and >= 0");
  if (dt == 0.0) return;
  const Eigen::Quaterniond dq = QuatExp(w_ * dt);
  p_ += v_ * dt;
  q_ = (q_ * dq).normalized();

  Matrix12d F = Matrix12d::Identity();
  F.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(6, 6) = dq.toRotationMatrix().transpose();
  F.block<3, 3>(6, 9) = Eigen::Matrix3d::Identity() * dt;  // first order in w dt

  // Discretised white-acceleration noise (Bar-Shalom, continuous Wiener process).
  Matrix12d Q = Matrix12d::Zero();
  const double qa = options_.accel_noise_m_s2 * options_.accel_noise_m_s2;
  const double qw = options_.angular_accel_noise_rad_s2 * options_.angular_accel_noise_rad_s2;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Q.block<3, 3>(0, 0) = I * qa * dt3 / 3.0;
  Q.block<3, 3>(0, 3) = I * qa * dt2 / 2.0;
  Q.block<3, 3>(3, 0) = I * qa * dt2 / 2.0;
  Q.block<3, 3>(3, 3) = I * qa * dt;
  Q.block<3, 3>(6, 6) = I * qw * dt3 / 3.0;
  Q.block<3, 3>(6, 9) = I * qw * dt2 / 2.0;
  Q.block<3, 3>(9, 6) = I * qw * dt2 / 2.0;
  Q.block<3, 3>(9, 9) = I * qw * dt;
  P_ = F * P_ * F.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
}

void PoseKalmanFilter::HoldStill(double dt) {
  ASV_CHECK(initialised_, "PoseKalmanFilter::HoldStill before Reset");
  ASV_CHECK(dt >= 0.0 && std::isfinite(dt), "PoseKalmanFilter::HoldStill: dt must be finite and >= 0");
  const auto sq = [](double x) { return x * x; };
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double qa = sq(options_.accel_noise_m_s2), qw = sq(options_.angular_accel_noise_rad_s2);
  const double dt3 = dt * dt * dt;
  const Eigen::Matrix3d P_pos = P_.block<3, 3>(0, 0) + I * (sq(v_.norm() * dt) + qa * dt3 / 3.0);
  const Eigen::Matrix3d P_rot = P_.block<3, 3>(6, 6) + I * (sq(w_.norm() * dt) + qw * dt3 / 3.0);
  const Eigen::Matrix3d P_pr = P_.block<3, 3>(0, 6);
  v_.setZero();
  w_.setZero();
  P_.setZero();
  P_.block<3, 3>(0, 0) = P_pos;
  P_.block<3, 3>(6, 6) = P_rot;
  P_.block<3, 3>(0, 6) = P_pr;
  P_.block<3, 3>(6, 0) = P_pr.transpose();
  P_.block<3, 3>(3, 3) = I * sq(options_.initial_velocity_sigma_m_s);
  P_.block<3, 3>(9, 9) = I * sq(options_.initial_rate_sigma_rad_s);
}

double PoseKalmanFilter::Update(const Transform& T_W_B_measured, const Eigen::Matrix<double, 6, 6>& cov) {
  ASV_CHECK(initialised_, "PoseKalmanFilter::Update before Reset");
  const Eigen::Matrix3d R = q_.toRotationMatrix();
  // Measurement covariance of [dtheta_B; dp_W]: the body translation
  // perturbation rho maps to dp_W = R rho.
  Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Identity();
  G.bottomRightCorner<3, 3>() = R;
  const Eigen::Matrix<double, 6, 6> Rm = G * cov * G.transpose();

  const Eigen::Quaterniond q_m(Eigen::Matrix3d(T_W_B_measured.linear()));
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = QuatLog(q_.conjugate() * q_m);
  r.tail<3>() = T_W_B_measured.translation() - p_;

  Eigen::Matrix<double, 12, 1> dx;
  const double nis = internal::PoseUpdate<12>(r, Rm, &P_, &dx);
  p_ += dx.segment<3>(0);
  v_ += dx.segment<3>(3);
  q_ = (q_ * QuatExp(dx.segment<3>(6))).normalized();
  w_ += dx.segment<3>(9);
  return nis;
}

Transform PoseKalmanFilter::Pose() const { return MakeTransform(q_, p_); }

Eigen::Matrix<double, 6, 6> PoseKalmanFilter::PoseCovariance() const { return internal::PoseCovarianceBlock<12>(P_); }

}  // namespace asv::vision
