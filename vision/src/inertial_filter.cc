// Error-state IMU + pose filter (see inertial_filter.h).
#include "asv/vision/inertial_filter.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "asv/vision/kalman_filter.h"
#include "pose_filter_internal.h"

namespace asv::vision {
namespace {

using internal::Skew;

double Sq(double x) { return x * x; }

double MaxSigma(const Eigen::Matrix3d& C) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

}  // namespace

Status InertialFilterOptions::Validate() const {
  ASV_RETURN_IF_ERROR(imu.Validate());
  if (!(initial_position_sigma_m > 0) || !(initial_orientation_sigma_rad > 0) ||
      !(initial_velocity_sigma_m_s > 0) || !(initial_gyro_bias_sigma_rad_s > 0) ||
      !(initial_accel_bias_sigma_m_s2 > 0)) {
    return Status::InvalidInput("inertial filter: initial sigmas must be > 0");
  }
  return Status::Ok();
}

InertialFilter::InertialFilter(const InertialFilterOptions& options) : options_(options) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
}

void InertialFilter::Reset(SimTimeNs t_ns, const Transform& T_W_B, const Eigen::Vector3d& v_W) {
  t_ns_ = t_ns;
  p_ = T_W_B.translation();
  q_ = Eigen::Quaterniond(Eigen::Matrix3d(T_W_B.linear())).normalized();
  v_ = v_W;
  bg_.setZero();
  ba_.setZero();
  P_.setZero();
  P_.block<3, 3>(0, 0).diagonal().setConstant(Sq(options_.initial_position_sigma_m));
  P_.block<3, 3>(3, 3).diagonal().setConstant(Sq(options_.initial_velocity_sigma_m_s));
  P_.block<3, 3>(6, 6).diagonal().setConstant(Sq(options_.initial_orientation_sigma_rad));
  P_.block<3, 3>(9, 9).diagonal().setConstant(Sq(options_.initial_gyro_bias_sigma_rad_s));
  P_.block<3, 3>(12, 12).diagonal().setConstant(Sq(options_.initial_accel_bias_sigma_m_s2));
  have_reading_ = false;
  initialised_ = true;
}

void InertialFilter::Step(const Eigen::Vector3d& gyro_B, const Eigen::Vector3d& accel_B, double dt) {
  if (!(dt > 0)) return;
  const Eigen::Vector3d w = gyro_B - bg_;
  const Eigen::Vector3d a = accel_B - ba_;
  const Eigen::Matrix3d R = q_.toRotationMatrix();
  const Eigen::Vector3d g(0.0, 0.0, -kGravityMps2);
  const Eigen::Vector3d a_W = R * a + g;
  const Eigen::Quaterniond dq = QuatExp(w * dt);
  const double dt2 = dt * dt;

  p_ += v_ * dt + 0.5 * a_W * dt2;
  v_ += a_W * dt;
  q_ = (q_ * dq).normalized();

  // Transition of the error state over dt (second order in dt on dp).
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d RA = R * Skew(a);
  Matrix15d F = Matrix15d::Identity();
  F.block<3, 3>(0, 3) = I * dt;
  F.block<3, 3>(0, 6) = -0.5 * RA * dt2;
  F.block<3, 3>(0, 12) = -0.5 * R * dt2;
  F.block<3, 3>(3, 6) = -RA * dt;
  F.block<3, 3>(3, 12) = -R * dt;
  F.block<3, 3>(6, 6) = dq.toRotationMatrix().transpose();
  F.block<3, 3>(6, 9) = -I * dt;

  // Discretised noise: accelerometer white noise drives dv (and dp through it),
  // gyroscope white noise dtheta, the random walks the biases.
  const ImuNoise& n = options_.imu;
  const double qa = Sq(n.accel_noise), qg = Sq(n.gyro_noise);
  P_ = F * P_ * F.transpose();
  P_.block<3, 3>(0, 0).diagonal().array() += qa * dt2 * dt / 3.0;
  P_.block<3, 3>(0, 3).diagonal().array() += qa * dt2 / 2.0;
  P_.block<3, 3>(3, 0).diagonal().array() += qa * dt2 / 2.0;
  P_.block<3, 3>(3, 3).diagonal().array() += qa * dt;
  P_.block<3, 3>(6, 6).diagonal().array() += qg * dt;
  P_.block<3, 3>(9, 9).diagonal().array() += Sq(n.gyro_bias_walk) * dt;
  P_.block<3, 3>(12, 12).diagonal().array() += Sq(n.accel_bias_walk) * dt;
  P_ = 0.5 * (P_ + P_.transpose());
}

void InertialFilter::Propagate(const ImuSample& s) {
  ASV_CHECK(initialised_, "InertialFilter::Propagate before Reset");
  if (s.t > t_ns_) {
    Step(s.gyro_B, s.accel_B, NsToSeconds(s.t - t_ns_));
    t_ns_ = s.t;
  }
  last_gyro_B_ = s.gyro_B;
  last_accel_B_ = s.accel_B;
  have_reading_ = true;
}

void InertialFilter::PropagateTo(SimTimeNs t_ns) {
  ASV_CHECK(initialised_, "InertialFilter::PropagateTo before Reset");
  if (t_ns <= t_ns_) return;
  if (have_reading_) {
    Step(last_gyro_B_, last_accel_B_, NsToSeconds(t_ns - t_ns_));
  } else {
    const Eigen::Vector3d f_rest = q_.conjugate() * Eigen::Vector3d(0.0, 0.0, kGravityMps2);
    Step(bg_, f_rest + ba_, NsToSeconds(t_ns - t_ns_));
  }
  t_ns_ = t_ns;
}

void InertialFilter::Residual(const Transform& T_W_B_measured, const Eigen::Matrix<double, 6, 6>& cov,
                              Eigen::Matrix<double, 6, 1>* r, Eigen::Matrix<double, 6, 6>* Rm) const {
  // Measurement covariance of [dtheta_B; dp_W]: the body translation
  // perturbation rho maps to dp_W = R rho.
  Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Identity();
  G.bottomRightCorner<3, 3>() = q_.toRotationMatrix();
  *Rm = G * cov * G.transpose();
  const Eigen::Quaterniond q_m(Eigen::Matrix3d(T_W_B_measured.linear()));
  r->head<3>() = QuatLog(q_.conjugate() * q_m);
  r->tail<3>() = T_W_B_measured.translation() - p_;
}

double InertialFilter::InnovationNis(const Transform& T_W_B_measured,
                                     const Eigen::Matrix<double, 6, 6>& cov) const {
  ASV_CHECK(initialised_, "InertialFilter::InnovationNis before Reset");
  Eigen::Matrix<double, 6, 1> r;
  Eigen::Matrix<double, 6, 6> S;
  Residual(T_W_B_measured, cov, &r, &S);
  S.topLeftCorner<3, 3>() += P_.block<3, 3>(6, 6);
  S.topRightCorner<3, 3>() += P_.block<3, 3>(6, 0);
  S.bottomLeftCorner<3, 3>() += P_.block<3, 3>(0, 6);
  S.bottomRightCorner<3, 3>() += P_.block<3, 3>(0, 0);
  return r.dot(S.ldlt().solve(r));
}

double InertialFilter::Update(const Transform& T_W_B_measured, const Eigen::Matrix<double, 6, 6>& cov) {
  ASV_CHECK(initialised_, "InertialFilter::Update before Reset");
  Eigen::Matrix<double, 6, 1> r;
  Eigen::Matrix<double, 6, 6> Rm;
  Residual(T_W_B_measured, cov, &r, &Rm);
  Eigen::Matrix<double, 15, 1> dx;
  const double nis = internal::PoseUpdate<15>(r, Rm, &P_, &dx);
  p_ += dx.segment<3>(0);
  v_ += dx.segment<3>(3);
  q_ = (q_ * QuatExp(dx.segment<3>(6))).normalized();
  bg_ += dx.segment<3>(9);
  ba_ += dx.segment<3>(12);
  return nis;
}

Transform InertialFilter::Pose() const { return MakeTransform(q_, p_); }

Eigen::Matrix<double, 6, 6> InertialFilter::PoseCovariance() const { return internal::PoseCovarianceBlock<15>(P_); }

double InertialFilter::PositionSigmaM() const { return MaxSigma(P_.block<3, 3>(0, 0)); }
double InertialFilter::OrientationSigmaRad() const { return MaxSigma(P_.block<3, 3>(6, 6)); }

}  // namespace asv::vision
