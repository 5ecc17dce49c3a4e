#include "asv/sim/imu_model.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "asv/core/pose.h"

namespace asv::sim {
namespace {

VehicleState AtRest(SimTimeNs t, double yaw = 0.0) {
  VehicleState s;
  s.t = t;
  s.T_W_B = PoseFromYaw(Eigen::Vector3d(1, 2, 1), yaw);
  return s;
}

// n samples of a level body at rest.
std::vector<ImuSample> RestSamples(const ImuModelOptions& o, int n) {
  ImuModel imu(o, AtRest(0));
  std::vector<ImuSample> out;
  for (int k = 1; k <= n; ++k) out.push_back(imu.Sample(AtRest(k * imu.period_ns())));
  return out;
}

// Allan deviation at the sample period: sqrt(E[(x_{k+1} - x_k)^2] / 2), which
// for white noise is its per-sample std (the bias walk adds sigma_bw^2 dt / 2,
// below 1e-4 of it with the defaults).
double AllanAtOneSample(const std::vector<double>& x) {
  double s = 0.0;
  for (size_t k = 0; k + 1 < x.size(); ++k) s += (x[k + 1] - x[k]) * (x[k + 1] - x[k]);
  return std::sqrt(0.5 * s / static_cast<double>(x.size() - 1));
}

TEST(ImuModel, ExactReadingsAtRestAreGravityOnZ) {
  ImuModelOptions o;
  o.noisy = false;
  for (const ImuSample& s : RestSamples(o, 10)) {
    EXPECT_NEAR((s.accel_B - Eigen::Vector3d(0, 0, kGravityMps2)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(s.gyro_B.norm(), 0.0, 1e-12);
  }
}

TEST(ImuModel, NoisyReadingsAtRestAverageToGravityWithinTheBias) {
  ImuModelOptions o;
  o.seed = 7;
  const std::vector<ImuSample> samples = RestSamples(o, 2000);  // 10 s
  Eigen::Vector3d acc = Eigen::Vector3d::Zero(), gyr = Eigen::Vector3d::Zero();
  for (const ImuSample& s : samples) {
    acc += s.accel_B;
    gyr += s.gyro_B;
  }
  acc /= samples.size();
  gyr /= samples.size();
  // Mean = bias (initial sigma 2e-2 m/s^2, 1e-3 rad/s per axis, plus a walk of
  // at most 3e-3 * sqrt(10) ~ 1e-2 m/s^2) + noise / sqrt(2000) (~6e-4): 5 sigma.
  for (int a = 0; a < 3; ++a) {
    const double expected = a == 2 ? kGravityMps2 : 0.0;
    EXPECT_NEAR(acc[a], expected, 5 * std::hypot(o.initial_accel_bias_sigma_mps2, 1e-2)) << a;
    EXPECT_NEAR(gyr[a], 0.0, 5 * std::hypot(o.initial_gyro_bias_sigma_rad_s, 1.9e-5 * std::sqrt(10.0))) << a;
  }
}

TEST(ImuModel, PerSampleNoiseMatchesTheDensityTimesSqrtRate) {
  ImuModelOptions o;
  o.seed = 3;
  const int n = 20000;  // the std estimate's relative error is about 1 / sqrt(2 n) = 0.5 %
  const std::vector<ImuSample> samples = RestSamples(o, n);
  const double sq_rate = std::sqrt(o.noise.rate_hz);
  for (int a = 0; a < 3; ++a) {
    std::vector<double> g, f;
    for (const ImuSample& s : samples) {
      g.push_back(s.gyro_B[a]);
      f.push_back(s.accel_B[a]);
    }
    const double g_expected = o.noise.gyro_noise * sq_rate;   // 2.40e-3 rad/s
    const double f_expected = o.noise.accel_noise * sq_rate;  // 2.83e-2 m/s^2
    EXPECT_NEAR(AllanAtOneSample(g) / g_expected, 1.0, 0.10) << "gyro axis " << a;
    EXPECT_NEAR(AllanAtOneSample(f) / f_expected, 1.0, 0.10) << "accel axis " << a;
    std::printf("axis %d: gyro %.4e rad/s (expected %.4e), accel %.4e m/s^2 (expected %.4e)\n", a,
                AllanAtOneSample(g), g_expected, AllanAtOneSample(f), f_expected);
  }
}

TEST(ImuModel, BiasRandomWalkGrowsWithTheWalkDensity) {
  // Without white noise and initial bias, the bias after T seconds is
  // N(0, sigma_bw^2 T) per axis: 100 seeds x 3 axes give the std within ~4 %.
  ImuModelOptions o;
  o.noise.gyro_noise = 0.0;
  o.noise.accel_noise = 0.0;
  o.initial_gyro_bias_sigma_rad_s = 0.0;
  o.initial_accel_bias_sigma_mps2 = 0.0;
  const int n = 2000;  // 10 s
  double sg = 0.0, sa = 0.0;
  int m = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    o.seed = seed;
    ImuModel imu(o, AtRest(0));
    for (int k = 1; k <= n; ++k) imu.Sample(AtRest(k * imu.period_ns()));
    sg += imu.gyro_bias().squaredNorm();
    sa += imu.accel_bias().squaredNorm();
    m += 3;
  }
  const double T = n / o.noise.rate_hz;
  EXPECT_NEAR(std::sqrt(sg / m) / (o.noise.gyro_bias_walk * std::sqrt(T)), 1.0, 0.15);
  EXPECT_NEAR(std::sqrt(sa / m) / (o.noise.accel_bias_walk * std::sqrt(T)), 1.0, 0.15);
}

TEST(ImuModel, SameSeedSameSamplesOtherSeedOtherSamples) {
  ImuModelOptions o;
  o.seed = 11;
  const auto a = RestSamples(o, 50);
  const auto b = RestSamples(o, 50);
  o.seed = 12;
  const auto c = RestSamples(o, 50);
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t, b[k].t);
    EXPECT_EQ(a[k].gyro_B, b[k].gyro_B);
    EXPECT_EQ(a[k].accel_B, b[k].accel_B);
  }
  EXPECT_NE(a[0].accel_B, c[0].accel_B);
}

TEST(ImuModel, ExactReadingsOfAYawingAcceleratingBody) {
  // Yaw rate 0.5 rad/s and a_W = (0.2, 0, 0.1): the gyro reads the rate on z,
  // the accelerometer the specific force in the body's mid-interval axes.
  ImuModelOptions o;
  o.noisy = false;
  const double w = 0.5, dt = 0.005;
  const Eigen::Vector3d a_W(0.2, 0.0, 0.1);
  auto state = [&](int k) {
    VehicleState s;
    s.t = k * 5'000'000;
    const double tk = k * dt;
    s.T_W_B = PoseFromYaw(0.5 * a_W * tk * tk, w * tk);
    s.v_W = a_W * tk;
    return s;
  };
  ImuModel imu(o, state(0));
  for (int k = 1; k <= 400; ++k) {
    const ImuSample s = imu.Sample(state(k));
    EXPECT_NEAR((s.gyro_B - Eigen::Vector3d(0, 0, w)).norm(), 0.0, 1e-9);
    const Eigen::Matrix3d R_mid = PoseFromYaw(Eigen::Vector3d::Zero(), w * (k - 0.5) * dt).rotation();
    const Eigen::Vector3d f = R_mid.transpose() * (a_W + Eigen::Vector3d(0, 0, kGravityMps2));
    EXPECT_NEAR((s.accel_B - f).norm(), 0.0, 1e-9);
  }
}

TEST(ImuModel, OptionsValidate) {
  ImuModelOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.initial_accel_bias_sigma_mps2 = -1;
  EXPECT_FALSE(o.Validate().ok());
  o = ImuModelOptions();
  o.noise.rate_hz = 0;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace asv::sim
