// A simulated IMU for rendered sequences (test helper): the body's default
// flight (render::DefaultFlight, the path `asv render` flies) sampled at the
// IMU rate and differentiated, plus seeded white noise, bias random walk and an
// initial bias with the densities of asv::ImuNoise. A reading is the mean
// motion over the interval that ends at its time stamp (what the inertial
// filter's propagation holds): rate Log(R_{k-1}^T R_k) / dt, specific force
// R_k^T (a_k - g) with a_k the second difference of the positions.
#pragma once

#include <cmath>
#include <vector>

#include "asv/core/imu.h"
#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/render/default_flight.h"
#include "asv/vision/kalman_filter.h"

namespace asv::testing {

struct SimulatedImuOptions {
  ImuNoise noise;
  bool noisy = true;
  std::uint64_t seed = 1;
  Eigen::Vector3d gyro_bias0 = Eigen::Vector3d(0.002, -0.0015, 0.001);  // rad/s
  Eigen::Vector3d accel_bias0 = Eigen::Vector3d(0.03, -0.02, 0.04);     // m/s^2
};

inline Result<std::vector<ImuSample>> ImuFromDefaultFlight(const Scenario& sc, double duration_s,
                                                          const SimulatedImuOptions& o) {
  render::FlightOptions fo;
  fo.duration_s = duration_s;
  fo.rate_hz = o.noise.rate_hz;
  auto flight = render::DefaultFlight(sc, fo);
  if (!flight.ok()) return flight.status();
  const auto& f = *flight;
  RandomStream rng(DeriveSeed(o.seed, "test.imu"));
  const auto normal = [&rng](double s) { return Eigen::Vector3d(rng.Normal(0, s), rng.Normal(0, s), rng.Normal(0, s)); };
  const Eigen::Vector3d g(0, 0, -kGravityMps2);
  Eigen::Vector3d bg = o.gyro_bias0, ba = o.accel_bias0;
  std::vector<ImuSample> out;
  for (std::size_t k = 1; k + 1 < f.size(); ++k) {
    const double dt = NsToSeconds(f[k].t - f[k - 1].t);
    const double dt_next = NsToSeconds(f[k + 1].t - f[k].t);
    const Eigen::Vector3d p0 = f[k - 1].T_W_B.translation(), p1 = f[k].T_W_B.translation(),
                          p2 = f[k + 1].T_W_B.translation();
    const Eigen::Vector3d a_W = ((p2 - p1) / dt_next - (p1 - p0) / dt) / (0.5 * (dt + dt_next));
    const Eigen::Matrix3d R0 = f[k - 1].T_W_B.linear(), R1 = f[k].T_W_B.linear();
    ImuSample s;
    s.t = f[k].t;
    s.gyro_B = vision::QuatLog(Eigen::Quaterniond(R0.transpose() * R1)) / dt;
    s.accel_B = R1.transpose() * (a_W - g);
    if (o.noisy) {
      bg += normal(o.noise.gyro_bias_walk * std::sqrt(dt));
      ba += normal(o.noise.accel_bias_walk * std::sqrt(dt));
      s.gyro_B += bg + normal(o.noise.gyro_noise / std::sqrt(dt));
      s.accel_B += ba + normal(o.noise.accel_noise / std::sqrt(dt));
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace asv::testing
