// EuRoC IMU reader / writer: round trip, the data set's own sensor.yaml, the
// T_BS extrinsic with a lever arm, malformed files naming file and line.
#include "asv/datasets/euroc_imu.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_util.h"

namespace asv::datasets {
namespace {

using testing::TempDir;
using testing::WriteText;

// EuRoC V1_01_easy mav0/imu0/sensor.yaml, verbatim (ADIS16448, T_BS identity).
constexpr const char* kEurocImuYaml = R"(#Default imu sensor yaml file
sensor_type: imu
comment: VI-Sensor IMU (ADIS16448)

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.0,
         0.0, 1.0, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 200

# inertial sensor noise model parameters (static)
gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]   ( gyro "white noise" )
gyroscope_random_walk: 1.9393e-05       # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )
accelerometer_noise_density: 2.0000e-3  # [ m / s^2 / sqrt(Hz) ]   ( accel "white noise" )
accelerometer_random_walk: 3.0000e-3    # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )
)";

constexpr const char* kHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

std::vector<ImuSample> Samples(int n) {
  std::vector<ImuSample> s(n);
  for (int i = 0; i < n; ++i) {
    const double t = i * 0.005;
    s[i].t = 1403715273262142976 + static_cast<SimTimeNs>(i) * 5'000'000;
    s[i].gyro_B = Eigen::Vector3d(0.1 * std::sin(t), -0.2, 0.3 * std::cos(2 * t));
    s[i].accel_B = Eigen::Vector3d(0.5 * t, -0.1, 9.81 + 0.01 * i);
  }
  return s;
}

TEST(EurocImu, RoundTripKeepsSamplesAndNoise) {
  TempDir tmp;
  ImuNoise noise;
  noise.rate_hz = 200;
  noise.gyro_noise = 1.5e-4;
  const auto in = Samples(50);
  ASSERT_TRUE(WriteEurocImu(tmp.path(), in, noise).ok());
  auto r = ReadEurocImu(tmp.path());
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->samples.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(r->samples[i].t, in[i].t);
    EXPECT_EQ(r->samples[i].gyro_B, in[i].gyro_B);  // shortest round-trip text
    EXPECT_EQ(r->samples[i].accel_B, in[i].accel_B);
  }
  EXPECT_EQ(r->noise.gyro_noise, 1.5e-4);
  EXPECT_EQ(r->noise.accel_bias_walk, noise.accel_bias_walk);
  // mav0 itself is accepted too.
  EXPECT_TRUE(ReadEurocImu(tmp.path() / "mav0").ok());
}

TEST(EurocImu, ReadsTheDataSetsSensorYaml) {
  TempDir tmp;
  WriteText(tmp.path() / "mav0/imu0/sensor.yaml", kEurocImuYaml);
  // Two lines in the data set's number format (17 significant digits).
  WriteText(tmp.path() / "mav0/imu0/data.csv",
            std::string(kHeader) +
                "1403715271627143168,-0.0013962634015954637,0.087964594300514215,0.067020643276582257,"
                "9.2097496666666651,-0.0081725,-3.2688999999999999\n"
                "1403715271632143104,-0.0020943951023931952,0.087266462599716474,0.068417002678177952,"
                "9.1997416666666654,0.0081725,-3.2934166666666664\n");
  auto r = ReadEurocImu(tmp.path());
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->samples.size(), 2u);
  EXPECT_EQ(r->samples[1].t, 1403715271632143104);
  EXPECT_DOUBLE_EQ(r->samples[0].accel_B.x(), 9.2097496666666651);
  EXPECT_DOUBLE_EQ(r->noise.rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(r->noise.gyro_noise, 1.6968e-04);
  EXPECT_DOUBLE_EQ(r->noise.gyro_bias_walk, 1.9393e-05);
  EXPECT_DOUBLE_EQ(r->noise.accel_noise, 2.0e-3);
  EXPECT_DOUBLE_EQ(r->noise.accel_bias_walk, 3.0e-3);
  EXPECT_TRUE(r->T_B_S.isApprox(Transform::Identity()));
}

TEST(EurocImu, ExtrinsicRotatesAndRemovesTheLeverArm) {
  // A body at rest spinning about z at w: the body-origin specific force is
  // gravity only; an IMU 0.1 m along body x, turned 90 deg about z, also feels
  // the centripetal -w^2 r, and reads both in its own axes.
  const double w = 2.0;
  Transform T_B_S = MakeTransform(Eigen::Matrix3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())),
                                  Eigen::Vector3d(0.1, 0.0, 0.0));
  std::vector<ImuSample> body(20);
  for (int i = 0; i < 20; ++i) {
    body[i].t = i * 5'000'000;
    body[i].gyro_B = Eigen::Vector3d(0, 0, w);
    body[i].accel_B = Eigen::Vector3d(0, 0, 9.81);
  }
  TempDir tmp;
  ASSERT_TRUE(WriteEurocImu(tmp.path(), body, ImuNoise{}, T_B_S).ok());
  // What the file holds: the sensor's own reading.
  Transform T_identity = Transform::Identity();
  WriteText(tmp.path() / "raw/mav0/imu0/sensor.yaml", kEurocImuYaml);
  std::filesystem::create_directories(tmp.path() / "raw/mav0/imu0");
  std::filesystem::copy_file(tmp.path() / "mav0/imu0/data.csv", tmp.path() / "raw/mav0/imu0/data.csv");
  auto raw = ReadEurocImu(tmp.path() / "raw");
  ASSERT_TRUE(raw.ok()) << raw.status().message();
  const Eigen::Vector3d f_S_expected =
      T_B_S.linear().transpose() * (Eigen::Vector3d(0, 0, 9.81) - w * w * Eigen::Vector3d(0.1, 0, 0));
  EXPECT_LT((raw->samples[5].accel_B - f_S_expected).norm(), 1e-9) << raw->samples[5].accel_B.transpose();
  EXPECT_TRUE(raw->T_B_S.isApprox(T_identity));
  // Reading with the extrinsic gives the body samples back.
  auto r = ReadEurocImu(tmp.path());
  ASSERT_TRUE(r.ok()) << r.status().message();
  for (int i = 0; i < 20; ++i) {
    EXPECT_LT((r->samples[i].gyro_B - body[i].gyro_B).norm(), 1e-9);
    EXPECT_LT((r->samples[i].accel_B - body[i].accel_B).norm(), 1e-9) << i;
  }
}

void ExpectError(const std::string& csv_body, const std::string& where) {
  TempDir tmp;
  WriteText(tmp.path() / "mav0/imu0/sensor.yaml", kEurocImuYaml);
  WriteText(tmp.path() / "mav0/imu0/data.csv", std::string(kHeader) + csv_body);
  auto r = ReadEurocImu(tmp.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(r.status().message().find(where), std::string::npos) << r.status().message();
}

TEST(EurocImu, MalformedCsvNamesFileAndLine) {
  ExpectError("100,0,0,0,0,0,9.81\n200,0,0,0,0,9.81\n", "imu0/data.csv:3:");
  ExpectError("100,0,0,0,0,0,9.81\n200,0,0,x,0,0,9.81\n", "imu0/data.csv:3:");
  ExpectError("100,0,0,0,0,0,9.81\n100,0,0,0,0,0,9.81\n", "imu0/data.csv:3: time stamps must increase");
  ExpectError("-5,0,0,0,0,0,9.81\n", "imu0/data.csv:2:");
}

TEST(EurocImu, MalformedYamlNamesFileAndKey) {
  TempDir tmp;
  std::string yaml = kEurocImuYaml;
  yaml.replace(yaml.find("gyroscope_random_walk"), 21, "gyroscope_randomwalk");
  WriteText(tmp.path() / "mav0/imu0/sensor.yaml", yaml);
  WriteText(tmp.path() / "mav0/imu0/data.csv", std::string(kHeader) + "100,0,0,0,0,0,9.81\n");
  auto r = ReadEurocImu(tmp.path());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("sensor.yaml"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("gyroscope_random_walk"), std::string::npos) << r.status().message();
}

TEST(EurocImu, MissingImuIsNotFound) {
  TempDir tmp;
  auto r = ReadEurocImu(tmp.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace asv::datasets
