// EuRoC IMU reader and writer (see euroc_imu.h).
#include "asv/datasets/euroc_imu.h"

#include <cmath>
#include <system_error>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "asv/core/io.h"
#include "euroc_yaml.h"
#include "text_util.h"

namespace asv::datasets {

namespace fs = std::filesystem;
using internal::Num;

namespace {

constexpr const char* kCsvHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

// Angular acceleration at sample i (central differences, one-sided at the ends).
Eigen::Vector3d AngularAcceleration(const std::vector<ImuSample>& s, std::size_t i,
                                    const std::vector<Eigen::Vector3d>& w) {
  if (s.size() < 2) return Eigen::Vector3d::Zero();
  const std::size_t a = i == 0 ? 0 : i - 1;
  const std::size_t b = i + 1 == s.size() ? i : i + 1;
  return (w[b] - w[a]) / NsToSeconds(s[b].t - s[a].t);
}

// Moves samples between the sensor frame S and the body frame B (to_body: S -> B).
std::vector<ImuSample> ChangeFrame(const std::vector<ImuSample>& in, const Transform& T_B_S, bool to_body) {
  const Eigen::Matrix3d R_BS = T_B_S.linear();
  const Eigen::Vector3d r = T_B_S.translation();
  std::vector<Eigen::Vector3d> w_B(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) w_B[i] = to_body ? R_BS * in[i].gyro_B : in[i].gyro_B;
  std::vector<ImuSample> out(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    Eigen::Vector3d lever = Eigen::Vector3d::Zero();
    if (!r.isZero()) lever = AngularAcceleration(in, i, w_B).cross(r) + w_B[i].cross(w_B[i].cross(r));
    out[i].t = in[i].t;
    if (to_body) {
      out[i].gyro_B = w_B[i];
      out[i].accel_B = R_BS * in[i].accel_B - lever;
    } else {
      out[i].gyro_B = R_BS.transpose() * w_B[i];
      out[i].accel_B = R_BS.transpose() * (in[i].accel_B + lever);
    }
  }
  return out;
}

Result<double> ReadNumber(const fs::path& file, const YAML::Node& root, const std::string& key) {
  std::string text;
  ASV_RETURN_IF_ERROR(internal::ReadScalar(file, root, key, &text));
  double v = 0.0;
  if (!internal::ParseDouble(text, &v) || v < 0) {
    return internal::YamlError(file, root[key].Mark(), fmt::format("'{}' must be a number >= 0", key));
  }
  return v;
}

Status ReadImuYaml(const fs::path& path, EurocImu* imu) {
  auto text = internal::ReadText(path);
  if (!text.ok()) return text.status();
  std::string yaml = *text;
  if (yaml.rfind("%YAML", 0) == 0) yaml.insert(0, "#");
  try {
    const YAML::Node root = YAML::Load(yaml);
    if (!root.IsMap()) return Status::InvalidInput(fmt::format("{}: not a YAML map", path.string()));
    auto T = internal::ReadTbs(path, root);
    if (!T.ok()) return T.status();
    imu->T_B_S = *T;
    auto rate = ReadNumber(path, root, "rate_hz");
    if (!rate.ok()) return rate.status();
    if (!(*rate > 0)) return internal::YamlError(path, root["rate_hz"].Mark(), "'rate_hz' must be positive");
    imu->noise.rate_hz = *rate;
    double* fields[4] = {&imu->noise.gyro_noise, &imu->noise.gyro_bias_walk, &imu->noise.accel_noise,
                         &imu->noise.accel_bias_walk};
    const char* keys[4] = {"gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
                           "accelerometer_random_walk"};
    for (int i = 0; i < 4; ++i) {
      auto v = ReadNumber(path, root, keys[i]);
      if (!v.ok()) return v.status();
      *fields[i] = *v;
    }
    if (Status s = imu->noise.Validate(); !s.ok()) {
      return Status::InvalidInput(fmt::format("{}: {}", path.string(), s.message()));
    }
  } catch (const YAML::Exception& e) {
    return internal::YamlError(path, e.mark, e.msg);
  }
  return Status::Ok();
}

Result<std::vector<ImuSample>> ReadImuCsv(const fs::path& csv) {
  auto text = internal::ReadText(csv);
  if (!text.ok()) return text.status();
  std::vector<ImuSample> out;
  std::vector<double> v;
  for (const auto& line : internal::SplitLines(*text, '#')) {
    const auto f = internal::SplitFields(line.text, ',');
    if (f.size() != 7) {
      return internal::LineError(csv, line.number,
                                 fmt::format("expected 7 columns (timestamp, w xyz, a xyz), got {}", f.size()));
    }
    std::int64_t t = 0;
    if (!internal::ParseInt64(f[0], &t) || t < 0) {
      return internal::LineError(csv, line.number, fmt::format("'{}' is not a time stamp in nanoseconds", f[0]));
    }
    ASV_RETURN_IF_ERROR(internal::ParseDoubles(csv, line.number, {f.begin() + 1, f.end()}, &v));
    if (!out.empty() && t <= out.back().t) return internal::LineError(csv, line.number, "time stamps must increase");
    ImuSample s;
    s.t = t;
    s.gyro_B = Eigen::Vector3d(v[0], v[1], v[2]);
    s.accel_B = Eigen::Vector3d(v[3], v[4], v[5]);
    out.push_back(s);
  }
  return out;
}


}  // namespace

Result<EurocImu> ReadEurocImu(const fs::path& dir) {
  std::error_code ec;
  const fs::path mav0 = fs::is_directory(dir / "mav0", ec) ? dir / "mav0" : dir;
  const fs::path csv = mav0 / "imu0" / "data.csv";
  if (!fs::is_regular_file(csv, ec)) return Status::NotFound(fmt::format("{}: file not found", csv.string()));
  EurocImu imu;
  ASV_RETURN_IF_ERROR(ReadImuYaml(mav0 / "imu0" / "sensor.yaml", &imu));
  auto samples = ReadImuCsv(csv);
  if (!samples.ok()) return samples.status();
  imu.samples = ChangeFrame(*samples, imu.T_B_S, /*to_body=*/true);
  return imu;
}

Status WriteEurocImu(const fs::path& dir, const std::vector<ImuSample>& samples_B, const ImuNoise& noise,
                     const Transform& T_B_S) {
  ASV_RETURN_IF_ERROR(noise.Validate());
  if (!IsValidTransform(T_B_S)) return Status::InvalidInput("EuRoC IMU writer: T_B_S is not a rigid transform");
  for (std::size_t i = 1; i < samples_B.size(); ++i) {
    if (samples_B[i].t <= samples_B[i - 1].t) {
      return Status::InvalidInput(fmt::format("EuRoC IMU writer: time stamps must increase (sample {})", i));
    }
  }
  const fs::path imu0 = dir / "mav0" / "imu0";
  std::error_code ec;
  fs::create_directories(imu0, ec);
  if (ec) return Status::IoError(fmt::format("{}: cannot create folder: {}", imu0.string(), ec.message()));
  std::string csv = kCsvHeader;
  for (const ImuSample& s : ChangeFrame(samples_B, T_B_S, /*to_body=*/false)) {
    csv += fmt::format("{},{},{},{},{},{},{}\n", s.t, Num(s.gyro_B.x()), Num(s.gyro_B.y()), Num(s.gyro_B.z()),
                       Num(s.accel_B.x()), Num(s.accel_B.y()), Num(s.accel_B.z()));
  }
  const std::string yaml = fmt::format(
      "#Default imu sensor yaml file\n"
      "sensor_type: imu\n"
      "comment: ASV Inspect IMU\n"
      "\n"
      "{}"
      "rate_hz: {}\n"
      "\n"
      "# inertial sensor noise model parameters (static)\n"
      "gyroscope_noise_density: {}     # [ rad / s / sqrt(Hz) ]   ( gyro \"white noise\" )\n"
      "gyroscope_random_walk: {}       # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )\n"
      "accelerometer_noise_density: {}  # [ m / s^2 / sqrt(Hz) ]   ( accel \"white noise\" )\n"
      "accelerometer_random_walk: {}    # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )\n",
      internal::TbsBlock(T_B_S), Num(noise.rate_hz), Num(noise.gyro_noise), Num(noise.gyro_bias_walk), Num(noise.accel_noise),
      Num(noise.accel_bias_walk));
  ASV_RETURN_IF_ERROR(WriteFileAtomic(imu0 / "data.csv", csv));
  return WriteFileAtomic(imu0 / "sensor.yaml", yaml);
}

}  // namespace asv::datasets
