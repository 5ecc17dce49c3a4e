// InertialFilter on synthetic motion: a seeded simulated IMU (white noise,
// bias random walk and an initial bias, EuRoC densities) and noisy pose
// measurements at the camera rate.
#include "asv/vision/inertial_filter.h"

#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "asv/core/random.h"
#include "asv/vision/kalman_filter.h"

namespace asv::vision {
namespace {

struct TrueState {
  Eigen::Vector3d p_W, v_W, a_W;
  Eigen::Matrix3d R_W_B;
  Eigen::Vector3d w_B;
};
using Motion = std::function<TrueState(double t_s)>;

Motion Static() {
  return [](double) {
    TrueState s;
    s.p_W = Eigen::Vector3d(1.0, 2.0, 1.5);
    s.v_W.setZero();
    s.a_W.setZero();
    s.R_W_B = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.w_B.setZero();
    return s;
  };
}

Motion ConstantVelocity() {
  return [](double t) {
    TrueState s;
    s.v_W = Eigen::Vector3d(0.4, -0.2, 0.05);
    s.p_W = Eigen::Vector3d(0.0, 0.0, 1.0) + s.v_W * t;
    s.a_W.setZero();
    s.R_W_B = Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.w_B.setZero();
    return s;
  };
}

// A circle of radius 1 m at 0.5 rad/s, the body looking along the direction of
// travel, with a slow roll oscillation so that all three gyro axes move.
Motion Rotating() {
  return [](double t) {
    const double r = 1.0, w = 0.5;
    TrueState s;
    s.p_W = Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 1.2);
    s.v_W = Eigen::Vector3d(-r * w * std::sin(w * t), r * w * std::cos(w * t), 0.0);
    s.a_W = Eigen::Vector3d(-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t), 0.0);
    const double roll_amp = 0.1, roll_w = 1.3;
    const double roll = roll_amp * std::sin(roll_w * t);
    const double roll_rate = roll_amp * roll_w * std::cos(roll_w * t);
    // R = Rz(yaw) Rx(roll): w_B = Rx^T (0, 0, yaw rate) + (roll rate, 0, 0).
    const Eigen::Matrix3d Rx = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
    s.R_W_B = Eigen::AngleAxisd(w * t + M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix() * Rx;
    s.w_B = Rx.transpose() * Eigen::Vector3d(0, 0, w) + Eigen::Vector3d(roll_rate, 0, 0);
    return s;
  };
}

Transform ToTransform(const TrueState& s) { return MakeTransform(s.R_W_B, s.p_W); }

Eigen::Vector3d NormalVec(RandomStream& rng, double sigma) {
  return Eigen::Vector3d(rng.Normal(0, sigma), rng.Normal(0, sigma), rng.Normal(0, sigma));
}

struct RunConfig {
  double duration_s = 20.0;
  double camera_hz = 15.0;
  // Pose measurements are withheld in [gap_begin_s, gap_end_s).
  double gap_begin_s = -1.0, gap_end_s = -1.0;
  double meas_pos_sigma_m = 2e-3, meas_rot_sigma_rad = 2e-3;
  Eigen::Vector3d gyro_bias0 = Eigen::Vector3d(0.004, -0.003, 0.002);
  Eigen::Vector3d accel_bias0 = Eigen::Vector3d(0.05, -0.04, 0.06);
  std::uint64_t seed = 1;
};

struct RunResult {
  Transform T_est, T_true;
  Eigen::Vector3d bg_err, ba_err;
  double pos_err_at_gap_end_m = -1.0;
  double nees_pose_at_gap_end = -1.0;  // 6-dof NEES at the end of the gap
  double mean_nis = 0.0;
  double max_pos_err_m = 0.0;  // over the last half, outside the gap
};

// Pose error as the filter's right perturbation [dtheta_B; dp_W].
Eigen::Matrix<double, 6, 1> PoseError(const InertialFilter& f, const TrueState& s) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = QuatLog(f.orientation().conjugate() * Eigen::Quaterniond(s.R_W_B));
  e.tail<3>() = s.p_W - f.position();
  return e;
}

RunResult Simulate(const Motion& motion, const RunConfig& cfg) {
  InertialFilterOptions opt;
  const ImuNoise& n = opt.imu;
  const double dt = 1.0 / n.rate_hz;
  RandomStream rng(DeriveSeed(cfg.seed, "test.imu"));
  InertialFilter f(opt);
  TrueState s0 = motion(0.0);
  f.Reset(0, ToTransform(s0), s0.v_W);
  Eigen::Vector3d bg = cfg.gyro_bias0, ba = cfg.accel_bias0;
  const Eigen::Vector3d g(0, 0, -kGravityMps2);
  const int n_steps = static_cast<int>(std::lround(cfg.duration_s * n.rate_hz));
  const int imu_per_frame = static_cast<int>(std::lround(n.rate_hz / cfg.camera_hz));
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  cov.diagonal().head<3>().setConstant(cfg.meas_rot_sigma_rad * cfg.meas_rot_sigma_rad);
  cov.diagonal().tail<3>().setConstant(cfg.meas_pos_sigma_m * cfg.meas_pos_sigma_m);
  RunResult out;
  double nis_sum = 0.0;
  int nis_n = 0;
  for (int k = 1; k <= n_steps; ++k) {
    const double t = k * dt;
    const TrueState s = motion(t);
    bg += NormalVec(rng, n.gyro_bias_walk * std::sqrt(dt));
    ba += NormalVec(rng, n.accel_bias_walk * std::sqrt(dt));
    ImuSample imu;
    imu.t = SecondsToNs(t);
    imu.gyro_B = s.w_B + bg + NormalVec(rng, n.gyro_noise / std::sqrt(dt));
    imu.accel_B = s.R_W_B.transpose() * (s.a_W - g) + ba + NormalVec(rng, n.accel_noise / std::sqrt(dt));
    f.Propagate(imu);
    const bool in_gap = t >= cfg.gap_begin_s && t < cfg.gap_end_s;
    if (std::abs(t - cfg.gap_end_s) < 0.5 * dt) {
      const Eigen::Matrix<double, 6, 1> e = PoseError(f, s);
      out.pos_err_at_gap_end_m = e.tail<3>().norm();
      out.nees_pose_at_gap_end = e.dot(f.PoseCovariance().ldlt().solve(e));
    }
    if (k % imu_per_frame == 0 && !in_gap) {
      const Eigen::Vector3d dth = NormalVec(rng, cfg.meas_rot_sigma_rad);
      const Eigen::Vector3d rho = NormalVec(rng, cfg.meas_pos_sigma_m);
      const Eigen::Matrix3d R_m = s.R_W_B * QuatExp(dth).toRotationMatrix();
      const Transform T_m = MakeTransform(R_m, s.p_W + R_m * rho);
      nis_sum += f.Update(T_m, cov);
      ++nis_n;
    }
    if (t > 0.5 * cfg.duration_s && !in_gap) {
      out.max_pos_err_m = std::max(out.max_pos_err_m, (f.position() - s.p_W).norm());
    }
  }
  const TrueState s_end = motion(n_steps * dt);
  out.T_est = f.Pose();
  out.T_true = ToTransform(s_end);
  out.bg_err = f.gyro_bias() - bg;
  out.ba_err = f.accel_bias() - ba;
  out.mean_nis = nis_n > 0 ? nis_sum / nis_n : 0.0;
  return out;
}

TEST(InertialFilter, OptionsValidate) {
  InertialFilterOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.initial_velocity_sigma_m_s = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.imu.accel_noise = -1;
  EXPECT_FALSE(o.Validate().ok());
}

TEST(InertialFilter, PropagationWithoutNoiseFollowsTheMotionExactlyAtRest) {
  InertialFilter f({});
  const Transform T = PoseFromYaw(Eigen::Vector3d(1, 2, 3), 0.4);
  f.Reset(0, T);
  ImuSample s;
  s.accel_B = T.linear().transpose() * Eigen::Vector3d(0, 0, kGravityMps2);
  for (int k = 1; k <= 200; ++k) {
    s.t = k * 5'000'000;
    f.Propagate(s);
  }
  EXPECT_LT((f.position() - T.translation()).norm(), 1e-9);
  EXPECT_LT(f.velocity().norm(), 1e-9);
  EXPECT_EQ(f.time(), 1'000'000'000);
  // Uncertainty grows without measurements.
  EXPECT_GT(f.PositionSigmaM(), 1e-3);
}

TEST(InertialFilter, StaticBiasEstimatesConverge) {
  RunConfig cfg;
  cfg.duration_s = 60.0;
  const RunResult r = Simulate(Static(), cfg);
  // At rest with pose fixes, the gyro bias is seen through the orientation
  // drift and the accelerometer bias through the position: 60 s of 15 Hz
  // fixes leave errors well below the initial biases (4 mrad/s, 0.06 m/s^2).
  EXPECT_LT(r.bg_err.norm(), 5e-4) << r.bg_err.transpose();
  EXPECT_LT(r.ba_err.norm(), 0.02) << r.ba_err.transpose();
  EXPECT_LT((r.T_est.translation() - r.T_true.translation()).norm(), 5e-3);
}

TEST(InertialFilter, ConstantVelocityIsTracked) {
  RunConfig cfg;
  const RunResult r = Simulate(ConstantVelocity(), cfg);
  EXPECT_LT(r.max_pos_err_m, 5e-3);
  EXPECT_LT(RotationAngle(r.T_est.inverse() * r.T_true), 3e-3);
}

TEST(InertialFilter, RotatingMotionIsTrackedAndBiasesConverge) {
  RunConfig cfg;
  cfg.duration_s = 40.0;
  const RunResult r = Simulate(Rotating(), cfg);
  EXPECT_LT(r.max_pos_err_m, 5e-3);
  EXPECT_LT(RotationAngle(r.T_est.inverse() * r.T_true), 3e-3);
  EXPECT_LT(r.bg_err.norm(), 5e-4) << r.bg_err.transpose();
  EXPECT_LT(r.ba_err.norm(), 0.02) << r.ba_err.transpose();
}

TEST(InertialFilter, BridgesOneSecondWithoutMeasurementsWithinCentimetres) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    RunConfig cfg;
    cfg.seed = seed;
    cfg.duration_s = 22.0;
    cfg.gap_begin_s = 20.0;
    cfg.gap_end_s = 21.0;
    const RunResult r = Simulate(Rotating(), cfg);
    // After 20 s of fixes the biases are known to a few mrad/s and 0.01 m/s^2
    // and the velocity to a few mm/s: one second of pure inertial propagation
    // drifts by millimetres; 3 cm is "a few cm" with margin.
    EXPECT_GE(r.pos_err_at_gap_end_m, 0.0);
    EXPECT_LT(r.pos_err_at_gap_end_m, 0.03) << "seed " << seed;
  }
}

TEST(InertialFilter, CovarianceIsConsistent) {
  // Monte Carlo over seeds: the average NEES of the pose at the end of a 1 s
  // gap and the average NIS of the updates are chi-square with 6 dof (mean 6)
  // when the filter is consistent. 40 runs: the average of 40 chi2(6) has
  // sigma 0.55; [4, 8.5] allows for the linearisation and the model's
  // first-order discretisation.
  double nees = 0.0, nis = 0.0;
  const int runs = 40;
  for (int i = 0; i < runs; ++i) {
    RunConfig cfg;
    cfg.seed = 100 + i;
    cfg.duration_s = 12.0;
    cfg.gap_begin_s = 10.0;
    cfg.gap_end_s = 11.0;
    const RunResult r = Simulate(Rotating(), cfg);
    nees += r.nees_pose_at_gap_end / runs;
    nis += r.mean_nis / runs;
  }
  EXPECT_GT(nees, 4.0);
  EXPECT_LT(nees, 8.5);
  EXPECT_GT(nis, 5.0);
  EXPECT_LT(nis, 7.0);
}

}  // namespace
}  // namespace asv::vision
