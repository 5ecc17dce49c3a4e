// A simulated 6-axis IMU rigidly mounted at the body frame B (the IMU frame of
// core/imu.h): samples at a fixed rate from the vehicle's TRUE motion, with the
// sensor model of Kalibr's IMU noise model (and EuRoC's imu0/sensor.yaml):
//
//   gyro_B  = omega_B + b_g + n_g,      accel_B = R_W_B^T (a_W - g_W) + b_a + n_a
//   b_g, b_a: random walks, db = sigma_bw * sqrt(dt) * N(0, 1) per sample,
//             started at a seeded initial bias N(0, initial_*_bias_sigma^2) per axis
//   n_g, n_a: discrete white noise, sigma_d = sigma_c * sqrt(rate) per axis
//
// with the continuous densities sigma_c, sigma_bw of asv::ImuNoise and
// g_W = (0, 0, -kGravityMps2): at rest and level the accelerometer reads
// +kGravityMps2 on z.
//
// A reading is the mean motion over the sample interval (t - dt, t] that ends
// at its time stamp (what the inertial filter's propagation holds): rate
// Log(R_{k-1}^T R_k) / dt, acceleration (v_k - v_{k-1}) / dt rotated into B by
// the interval's mid attitude R_{k-1} Exp(Log(R_{k-1}^T R_k) / 2). The caller
// feeds the true state at every sample time (sim::World does, stepping the
// vehicle to each), so the readings integrate back to the true motion up to
// the noise.
//
// Deterministic: one RandomStream seeded by ImuModelOptions::seed (a run derives
// it with DeriveSeed(seed, "imu")), drawn in a fixed order (initial biases at
// construction; per sample gyro noise, accel noise, gyro walk, accel walk, each
// x y z), so no other component's draws change when the IMU is on or off.
// Cost: O(1) per sample. Not thread-safe.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "asv/core/imu.h"
#include "asv/core/random.h"
#include "asv/core/status.h"
#include "asv/core/time.h"
#include "asv/core/vehicle_interface.h"

namespace asv::sim {

struct ImuModelOptions {
  ImuNoise noise;  // rate and continuous densities (EuRoC ADIS16448 defaults)
  // Standard deviation per axis of the turn-on bias: 1e-3 rad/s (0.06 deg/s)
  // and 2e-2 m/s^2 (2 mg), the order of a calibrated MEMS IMU's turn-on bias.
  // The visual-inertial filter starts its bias states at zero and must
  // estimate them.
  double initial_gyro_bias_sigma_rad_s = 1e-3;
  double initial_accel_bias_sigma_mps2 = 2e-2;
  bool noisy = true;  // false: exact readings, zero biases (tests)
  std::uint64_t seed = 1;
  Status Validate() const;
};

class ImuModel {
 public:
  // `start` is the true state at the first sample interval's beginning.
  ImuModel(const ImuModelOptions& options, const VehicleState& start);

  // The reading for the interval from the previous state to `truth` (truth.t
  // must be later than the previous state's time; the interval is their
  // difference, normally 1 / rate). Advances the biases by one sample.
  ImuSample Sample(const VehicleState& truth);

  // Time between samples, ns (rounded 1e9 / rate).
  SimTimeNs period_ns() const { return period_ns_; }
  const Eigen::Vector3d& gyro_bias() const { return b_g_; }
  const Eigen::Vector3d& accel_bias() const { return b_a_; }
  const ImuModelOptions& options() const { return options_; }

 private:
  Eigen::Vector3d Draw(double sigma);

  ImuModelOptions options_;
  SimTimeNs period_ns_ = 5'000'000;
  RandomStream rng_;
  VehicleState prev_;
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a_ = Eigen::Vector3d::Zero();
};

}  // namespace asv::sim
