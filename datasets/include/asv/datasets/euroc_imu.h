// EuRoC ASL IMU files (mav0/imu0), reader and writer.
//
//   imu0/data.csv     "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],
//                     w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],
//                     a_RS_S_z [m s^-2]": angular rate and specific force of
//                     the sensor frame S, in S axes
//   imu0/sensor.yaml  sensor_type, comment, T_BS (the sensor in the body frame,
//                     4 x 4 rows / cols / data), rate_hz, gyroscope_noise_density
//                     [rad/s/sqrt(Hz)], gyroscope_random_walk [rad/s^2/sqrt(Hz)],
//                     accelerometer_noise_density [m/s^2/sqrt(Hz)],
//                     accelerometer_random_walk [m/s^3/sqrt(Hz)]
//
// The project's IMU frame is the body frame B (core/imu.h); EuRoC's body frame
// is its IMU (T_BS = identity in the data set), but a sequence may place the
// IMU elsewhere. The reader moves the samples to B: w_B = R_BS w_S and
// f_B = R_BS f_S - alpha_B x r - w_B x (w_B x r), r = t_BS (the lever arm;
// alpha_B by central differences of w_B); the writer applies the inverse.
#pragma once

#include <filesystem>
#include <vector>

#include "asv/core/imu.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"

namespace asv::datasets {

struct EurocImu {
  std::vector<ImuSample> samples;  // body frame B, strictly increasing time
  ImuNoise noise;                  // sensor.yaml's rate and densities
  Transform T_B_S = Transform::Identity();
};

// Reads dir/mav0/imu0 (or dir/imu0 when dir is mav0 itself). NotFound when
// there is no imu0/data.csv; InvalidInput "<file>:<line>: <problem>" for a
// malformed csv line (column count, non-number, time not increasing) or
// sensor.yaml (missing key, bad T_BS, non-positive rate, negative density).
Result<EurocImu> ReadEurocImu(const std::filesystem::path& dir);

// Writes dir/mav0/imu0/{data.csv,sensor.yaml} (dir: the folder holding mav0,
// as EurocWriter::Create). `samples_B` are body-frame samples in strictly
// increasing time; they are stored in the sensor frame placed by T_B_S.
Status WriteEurocImu(const std::filesystem::path& dir, const std::vector<ImuSample>& samples_B,
                     const ImuNoise& noise, const Transform& T_B_S = Transform::Identity());

}  // namespace asv::datasets
