// Google Benchmark of the pose filters' steps: the inertial filter's
// propagation per IMU sample (budget 50 us) and pose update, and the
// constant-velocity filter's prediction and update for comparison.
// Results: bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include "asv/core/imu.h"
#include "asv/vision/inertial_filter.h"
#include "asv/vision/kalman_filter.h"

namespace {

using asv::vision::InertialFilter;

asv::ImuSample Sample(asv::SimTimeNs t) {
  asv::ImuSample s;
  s.t = t;
  s.gyro_B = Eigen::Vector3d(0.01, -0.02, 0.3);
  s.accel_B = Eigen::Vector3d(0.1, 0.05, asv::kGravityMps2);
  return s;
}

void BM_InertialPropagate(benchmark::State& state) {
  InertialFilter f({});
  f.Reset(0, asv::Transform::Identity());
  asv::SimTimeNs t = 0;
  for (auto _ : state) {
    t += 5'000'000;
    f.Propagate(Sample(t));
    benchmark::DoNotOptimize(f.covariance().data());
  }
}
BENCHMARK(BM_InertialPropagate)->Unit(benchmark::kMicrosecond);

void BM_InertialUpdate(benchmark::State& state) {
  InertialFilter f({});
  f.Reset(0, asv::Transform::Identity());
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Identity() * 1e-6;
  const asv::Transform T = asv::PoseFromYaw(Eigen::Vector3d(0.001, 0.0, 0.0), 0.001);
  asv::SimTimeNs t = 0;
  for (auto _ : state) {
    t += 5'000'000;
    f.Propagate(Sample(t));  // keeps the covariance from collapsing
    benchmark::DoNotOptimize(f.Update(T, cov));
  }
}
BENCHMARK(BM_InertialUpdate)->Unit(benchmark::kMicrosecond);

void BM_ConstantVelocityPredictUpdate(benchmark::State& state) {
  asv::vision::PoseKalmanFilter f({});
  f.Reset(asv::Transform::Identity());
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Identity() * 1e-6;
  const asv::Transform T = asv::PoseFromYaw(Eigen::Vector3d(0.001, 0.0, 0.0), 0.001);
  for (auto _ : state) {
    f.Predict(1.0 / 15.0);
    benchmark::DoNotOptimize(f.Update(T, cov));
  }
}
BENCHMARK(BM_ConstantVelocityPredictUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
