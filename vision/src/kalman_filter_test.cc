// Constant-velocity pose filter: prediction, update, and tracking of a known
// constant-velocity motion.
#include "asv/vision/kalman_filter.h"

#include <gtest/gtest.h>

#include "asv/core/random.h"

namespace asv::vision {
namespace {

Eigen::Matrix<double, 6, 6> MeasCov(double rot_sigma, double pos_sigma) {
  Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  c.diagonal().head<3>().setConstant(rot_sigma * rot_sigma);
  c.diagonal().tail<3>().setConstant(pos_sigma * pos_sigma);
  return c;
}

TEST(QuatExpLog, LogInvertsExpOverSeededSamples) {
  RandomStream rng(17);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d th(rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5));
    EXPECT_LT((QuatLog(QuatExp(th)) - th).norm(), 1e-12);
  }
}

TEST(PoseKalmanFilter, CovarianceGrowsWhilePredictingAndShrinksOnUpdate) {
  PoseKalmanFilter f(KalmanFilterOptions{});
  f.Reset(PoseFromYaw({1, 2, 3}, 0.3));
  double prev_pos = f.covariance().block<3, 3>(0, 0).trace();
  double prev_rot = f.covariance().block<3, 3>(6, 6).trace();
  for (int i = 0; i < 10; ++i) {
    f.Predict(1.0 / 15.0);
    const double pos = f.covariance().block<3, 3>(0, 0).trace();
    const double rot = f.covariance().block<3, 3>(6, 6).trace();
    EXPECT_GT(pos, prev_pos);
    EXPECT_GT(rot, prev_rot);
    prev_pos = pos;
    prev_rot = rot;
  }
  // Starting at rest, prediction does not move the pose.
  EXPECT_LT((f.position() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  f.Update(PoseFromYaw({1, 2, 3}, 0.3), MeasCov(1e-3, 1e-3));
  EXPECT_LT((f.covariance().block<3, 3>(0, 0).trace()), prev_pos);
  EXPECT_LT((f.covariance().block<3, 3>(6, 6).trace()), prev_rot);
  // The posterior position variance cannot exceed the measurement's.
  EXPECT_LE(f.covariance()(0, 0), 1e-6 + 1e-12);
}

TEST(PoseKalmanFilter, UpdatePullsTheStateTowardsTheMeasurementByTheGain) {
  KalmanFilterOptions o;
  o.initial_position_sigma_m = 0.1;
  PoseKalmanFilter f(o);
  f.Reset(Transform::Identity());
  // Equal prior and measurement variance: the posterior is the midpoint.
  f.Update(MakeTransform(Eigen::Quaterniond::Identity(), {0.2, 0, 0}), MeasCov(1e-3, 0.1));
  EXPECT_NEAR(f.position().x(), 0.1, 1e-9);
}

TEST(PoseKalmanFilter, TracksConstantVelocityAndTurnRate) {
  PoseKalmanFilter f(KalmanFilterOptions{});
  const Eigen::Vector3d v(0.3, -0.1, 0.05);
  const double yaw_rate = 0.2;  // rad/s about body z (= world z here)
  const double dt = 1.0 / 15.0;
  f.Reset(Transform::Identity());
  for (int k = 1; k <= 150; ++k) {
    const double t = k * dt;
    f.Predict(dt);
    // Exact measurements declared with 2 mm / 1 mrad noise: the constant-velocity
    // model is exact for this motion, so the estimate converges to the truth;
    // the filter's error time constant here is about
    // sqrt(2) (r / q)^(1/4) ~ 0.05 s, so after 10 s only numerical error remains.
    f.Update(PoseFromYaw(v * t, yaw_rate * t), MeasCov(1e-3, 2e-3));
  }
  EXPECT_LT((f.velocity() - v).norm(), 1e-3);
  EXPECT_NEAR(f.angular_rate().z(), yaw_rate, 1e-3);
  // Prediction over a 1 s gap then extrapolates the motion.
  const Eigen::Vector3d p_before = f.position();
  const double yaw_before = YawOf(f.Pose());
  for (int i = 0; i < 15; ++i) f.Predict(dt);
  EXPECT_LT((f.position() - (p_before + v * 1.0)).norm(), 2e-3);
  EXPECT_NEAR(WrapAngle(YawOf(f.Pose()) - yaw_before), yaw_rate * 1.0, 2e-3);
}

TEST(PoseKalmanFilter, HoldStillKeepsThePoseStopsTheMotionAndGrowsThePoseCovariance) {
  PoseKalmanFilter f(KalmanFilterOptions{});
  const Eigen::Vector3d v(0.3, 0.0, 0.0);
  const double dt = 1.0 / 15.0;
  f.Reset(Transform::Identity());
  for (int k = 1; k <= 60; ++k) {
    f.Predict(dt);
    f.Update(PoseFromYaw(v * k * dt, 0.0), MeasCov(1e-3, 2e-3));
  }
  ASSERT_GT(f.velocity().norm(), 0.25);
  const Transform before = f.Pose();
  const double var_before = f.covariance().block<3, 3>(0, 0).trace();
  for (int i = 0; i < 15; ++i) f.HoldStill(dt);
  // No constant-velocity motion: the pose is the last estimate, exactly.
  EXPECT_LT((f.Pose().translation() - before.translation()).norm(), 1e-12);
  EXPECT_LT(f.velocity().norm(), 1e-12);
  // The first held frame adds (|v| dt)^2 = (0.02 m)^2 per axis, the others the
  // process noise only: the trace grows by at least 3 * 0.02^2.
  const double var_after = f.covariance().block<3, 3>(0, 0).trace();
  EXPECT_GT(var_after, var_before + 3 * 0.02 * 0.02 * 0.9);
  // A measurement afterwards is taken normally.
  f.Update(PoseFromYaw(before.translation() + Eigen::Vector3d(0.01, 0, 0), 0.0), MeasCov(1e-3, 2e-3));
  EXPECT_GT(f.position().x(), before.translation().x());
}

}  // namespace
}  // namespace asv::vision
