// Inertial measurements: the sample a 6-axis IMU delivers and the noise model
// of its sensors (continuous-time densities, as Kalibr and the EuRoC data
// sheet state them). The IMU frame is the body frame B (x forward, y left,
// z up); the simulator (sim/imu_model.h) produces samples, the visual-inertial
// filter (vision) and the EuRoC reader / writer (datasets) consume them.
// Units: rad/s, m/s^2 (specific force: the accelerometer reads
// R_W_B^T (a_W - g_W), with g_W = (0, 0, -9.81), so +9.81 on z at rest).
#pragma once

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/core/time.h"

namespace asv {

struct ImuSample {
  SimTimeNs t = 0;
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d accel_B = Eigen::Vector3d::Zero();  // m/s^2, specific force
};

// Sensor noise densities; defaults from the EuRoC MAV's ADIS16448 data sheet
// (the values of EuRoC's imu0/sensor.yaml).
struct ImuNoise {
  double rate_hz = 200.0;
  double gyro_noise = 1.7e-4;        // rad/s/sqrt(Hz)
  double gyro_bias_walk = 1.9e-5;    // rad/s^2/sqrt(Hz)
  double accel_noise = 2.0e-3;       // m/s^2/sqrt(Hz)
  double accel_bias_walk = 3.0e-3;   // m/s^3/sqrt(Hz)
  Status Validate() const {
    if (!(rate_hz > 0 && rate_hz <= 10000)) return Status::InvalidInput("IMU rate must be in (0, 10000] Hz");
    if (!(gyro_noise >= 0 && gyro_bias_walk >= 0 && accel_noise >= 0 && accel_bias_walk >= 0)) {
      return Status::InvalidInput("IMU noise densities must be finite and >= 0");
    }
    return Status::Ok();
  }
};

inline constexpr double kGravityMps2 = 9.81;

}  // namespace asv
