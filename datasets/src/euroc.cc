// EuRoC ASL writer and reader; layout in euroc.h.
#include "asv/datasets/euroc.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <system_error>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/io.h"
#include "euroc_yaml.h"
#include "text_util.h"

namespace asv::datasets {

namespace fs = std::filesystem;
using internal::LineError;
using internal::Num;
using internal::ParseDoubles;
using internal::SplitFields;
using internal::SplitLines;

namespace {

std::string JoinNums(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + Num(v[i]);
  return s;
}

std::string CameraYaml(const CameraCalibration& cam) {
  const double intr[4] = {cam.camera.fx, cam.camera.fy, cam.camera.cx, cam.camera.cy};
  return fmt::format(
      "%YAML:1.0\n"
      "# General sensor definitions.\n"
      "sensor_type: {}\n"
      "comment: {}\n"
      "\n"
      "{}"
      "\n"
      "# Camera specific definitions.\n"
      "rate_hz: {}\n"
      "resolution: [{}, {}]\n"
      "camera_model: pinhole\n"
      "intrinsics: [{}] #fu, fv, cu, cv\n"
      "distortion_model: {}\n"
      "distortion_coefficients: [{}]\n",
      cam.sensor_type, cam.comment.empty() ? "\"\"" : cam.comment, internal::TbsBlock(cam.T_B_S), Num(cam.rate_hz),
      cam.camera.width, cam.camera.height, JoinNums(intr, 4), cam.distortion_model,
      JoinNums(cam.distortion.data(), static_cast<int>(cam.distortion.size())));
}

Status CreateDirs(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) return Status::IoError(fmt::format("{}: cannot create folder: {}", p.string(), ec.message()));
  return Status::Ok();
}

Status WritePng(const fs::path& path, const cv::Mat& img) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), img);
  } catch (const cv::Exception& e) {
    return Status::IoError(fmt::format("{}: cannot write image: {}", path.string(), e.what()));
  }
  if (!ok) return Status::IoError(fmt::format("{}: cannot write image", path.string()));
  return Status::Ok();
}

std::string ImageCsv(const std::vector<SimTimeNs>& times) {
  std::string s = "#timestamp [ns],filename\n";
  for (SimTimeNs t : times) s += fmt::format("{},{}.png\n", t, t);
  return s;
}

}  // namespace

// ---------------------------------------------------------------- writer

struct EurocWriter::State {
  fs::path mav0;
  StereoRig rig;
  double rate_hz = 0.0;
  std::vector<SimTimeNs> times;
  std::vector<Transform> poses;
  bool has_depth = false;
  bool finished = false;
};

EurocWriter::EurocWriter(std::unique_ptr<State> s) : s_(std::move(s)) {}
EurocWriter::EurocWriter(EurocWriter&&) noexcept = default;
EurocWriter& EurocWriter::operator=(EurocWriter&&) noexcept = default;
EurocWriter::~EurocWriter() = default;

int EurocWriter::frames() const { return static_cast<int>(s_->times.size()); }

Status WriteEurocCameraYaml(const fs::path& path, const CameraCalibration& cam) {
  return WriteFileAtomic(path, CameraYaml(cam));
}

Result<EurocWriter> EurocWriter::Create(const fs::path& dir, const StereoRig& rig, double rate_hz) {
  ASV_RETURN_IF_ERROR(rig.Validate());
  if (!(rate_hz > 0 && std::isfinite(rate_hz))) {
    return Status::InvalidInput(fmt::format("EuRoC writer: rate must be positive, got {} Hz", rate_hz));
  }
  auto s = std::make_unique<State>();
  s->mav0 = dir / "mav0";
  s->rig = rig;
  s->rate_hz = rate_hz;
  const Transform T_B_S[2] = {rig.T_B_C0, rig.T_B_C1()};
  for (int i = 0; i < 2; ++i) {
    const fs::path cam_dir = s->mav0 / fmt::format("cam{}", i);
    ASV_RETURN_IF_ERROR(CreateDirs(cam_dir / "data"));
    CameraCalibration cam;
    cam.camera = rig.camera;
    cam.distortion_model = "radial-tangential";
    cam.distortion = {0.0, 0.0, 0.0, 0.0};
    cam.T_B_S = T_B_S[i];
    cam.rate_hz = rate_hz;
    cam.comment = fmt::format("ASV Inspect rendered cam{} ({})", i, i == 0 ? "left" : "right");
    ASV_RETURN_IF_ERROR(WriteEurocCameraYaml(cam_dir / "sensor.yaml", cam));
  }
  return EurocWriter(std::move(s));
}

Status EurocWriter::Add(SimTimeNs t, const cv::Mat& left, const cv::Mat& right, const cv::Mat& depth,
                        const Transform& T_W_B) {
  State& s = *s_;
  if (s.finished) return Status::InvalidInput("EuRoC writer: Add() after Finish()");
  if (!s.times.empty() && t <= s.times.back()) {
    return Status::InvalidInput(
        fmt::format("EuRoC writer: time stamps must increase ({} ns after {} ns)", t, s.times.back()));
  }
  if (t < 0) return Status::InvalidInput(fmt::format("EuRoC writer: negative time stamp {} ns", t));
  const cv::Size size(s.rig.camera.width, s.rig.camera.height);
  for (const cv::Mat* img : {&left, &right}) {
    if (img->type() != CV_8UC1 || img->size() != size) {
      return Status::InvalidInput(fmt::format("EuRoC writer: images must be CV_8UC1 {} x {}",
                                              size.width, size.height));
    }
  }
  if (s.times.empty()) s.has_depth = !depth.empty();
  if (s.has_depth != !depth.empty()) {
    return Status::InvalidInput("EuRoC writer: every frame or none must carry depth");
  }
  if (!IsValidTransform(T_W_B)) return Status::InvalidInput("EuRoC writer: T_W_B is not a rigid transform");
  const std::string name = fmt::format("{}.png", t);
  ASV_RETURN_IF_ERROR(WritePng(s.mav0 / "cam0" / "data" / name, left));
  ASV_RETURN_IF_ERROR(WritePng(s.mav0 / "cam1" / "data" / name, right));
  if (s.has_depth) {
    if (depth.type() != CV_32FC1 || depth.size() != size) {
      return Status::InvalidInput(fmt::format("EuRoC writer: depth must be CV_32FC1 {} x {}",
                                              size.width, size.height));
    }
    if (s.times.empty()) {
      ASV_RETURN_IF_ERROR(CreateDirs(s.mav0 / "depth0" / "data"));
      CameraCalibration cam;
      cam.camera = s.rig.camera;
      cam.distortion_model = "radial-tangential";
      cam.distortion = {0.0, 0.0, 0.0, 0.0};
      cam.T_B_S = s.rig.T_B_C0;
      cam.rate_hz = s.rate_hz;
      cam.sensor_type = "depth";
      cam.comment = "ASV Inspect rendered depth of cam0, 16-bit millimetres";
      ASV_RETURN_IF_ERROR(WriteEurocCameraYaml(s.mav0 / "depth0" / "sensor.yaml", cam));
    }
    cv::Mat mm(size, CV_16UC1);
    for (int r = 0; r < size.height; ++r) {
      const float* in = depth.ptr<float>(r);
      auto* out = mm.ptr<std::uint16_t>(r);
      for (int c = 0; c < size.width; ++c) {
        const double z = in[c];
        out[c] = (std::isfinite(z) && z > 0)
                     ? static_cast<std::uint16_t>(std::min(65535.0, std::round(1000.0 * z)))
                     : 0;
      }
    }
    ASV_RETURN_IF_ERROR(WritePng(s.mav0 / "depth0" / "data" / name, mm));
  }
  s.times.push_back(t);
  s.poses.push_back(T_W_B);
  return Status::Ok();
}

Status EurocWriter::Finish() {
  State& s = *s_;
  if (s.finished) return Status::Ok();
  const std::string csv = ImageCsv(s.times);
  ASV_RETURN_IF_ERROR(WriteFileAtomic(s.mav0 / "cam0" / "data.csv", csv));
  ASV_RETURN_IF_ERROR(WriteFileAtomic(s.mav0 / "cam1" / "data.csv", csv));
  if (s.has_depth) ASV_RETURN_IF_ERROR(WriteFileAtomic(s.mav0 / "depth0" / "data.csv", csv));
  std::string gt =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
      "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
      "b_a_RS_S_z [m s^-2]\n";
  const std::size_t n = s.times.size();
  for (std::size_t i = 0; i < n; ++i) {
    // Velocity in the world frame: central difference, one-sided at the ends.
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (n > 1) {
      const std::size_t a = i == 0 ? 0 : i - 1;
      const std::size_t b = i + 1 == n ? n - 1 : i + 1;
      v = (s.poses[b].translation() - s.poses[a].translation()) /
          NsToSeconds(s.times[b] - s.times[a]);
    }
    const Eigen::Vector3d p = s.poses[i].translation();
    Eigen::Quaterniond q(s.poses[i].linear());
    q.normalize();
    gt += fmt::format("{},{},{},{},{},{},{},{},{},{},{},0,0,0,0,0,0\n", s.times[i], Num(p.x()),
                      Num(p.y()), Num(p.z()), Num(q.w()), Num(q.x()), Num(q.y()), Num(q.z()),
                      Num(v.x()), Num(v.y()), Num(v.z()));
  }
  ASV_RETURN_IF_ERROR(CreateDirs(s.mav0 / "state_groundtruth_estimate0"));
  ASV_RETURN_IF_ERROR(WriteFileAtomic(s.mav0 / "state_groundtruth_estimate0" / "data.csv", gt));
  s.finished = true;
  return Status::Ok();
}

// ---------------------------------------------------------------- reader

namespace internal {

Status YamlError(const fs::path& file, const YAML::Mark& mark, const std::string& message) {
  if (mark.line >= 0) return LineError(file, mark.line + 1, message);
  return Status::InvalidInput(fmt::format("{}: {}", file.string(), message));
}

// A numeric list of `n` entries (n < 0: any length >= 1) under `key`.
Status ReadList(const fs::path& file, const YAML::Node& parent, const std::string& key_in, int n,
                std::vector<double>* out, const std::string& label = "") {
  const YAML::Node node = parent[key_in];
  const std::string& key = label.empty() ? key_in : label;
  if (!node) return YamlError(file, parent.Mark(), fmt::format("missing key '{}'", key));
  if (!node.IsSequence() || (n >= 0 && static_cast<int>(node.size()) != n) || node.size() == 0) {
    return YamlError(file, node.Mark(),
                     n >= 0 ? fmt::format("'{}' must be a list of {} numbers", key, n)
                            : fmt::format("'{}' must be a non-empty list of numbers", key));
  }
  out->clear();
  for (const YAML::Node& item : node) {
    double v = 0.0;
    if (!item.IsScalar() || !internal::ParseDouble(item.Scalar(), &v)) {
      return YamlError(file, item.Mark(), fmt::format("'{}' holds a value that is not a finite number", key));
    }
    out->push_back(v);
  }
  return Status::Ok();
}

Status ReadScalar(const fs::path& file, const YAML::Node& parent, const std::string& key,
                  std::string* out) {
  const YAML::Node node = parent[key];
  if (!node) return YamlError(file, parent.Mark(), fmt::format("missing key '{}'", key));
  if (!node.IsScalar()) return YamlError(file, node.Mark(), fmt::format("'{}' must be a scalar", key));
  *out = node.Scalar();
  return Status::Ok();
}

Result<Transform> ReadTbs(const fs::path& file, const YAML::Node& root) {
  const YAML::Node tbs = root["T_BS"];
  if (!tbs) return YamlError(file, root.Mark(), "missing key 'T_BS'");
  if (!tbs.IsMap()) return YamlError(file, tbs.Mark(), "'T_BS' must be a map with rows, cols, data");
  std::string rows, cols;
  ASV_RETURN_IF_ERROR(ReadScalar(file, tbs, "rows", &rows));
  ASV_RETURN_IF_ERROR(ReadScalar(file, tbs, "cols", &cols));
  if (rows != "4" || cols != "4") return YamlError(file, tbs.Mark(), "'T_BS' must be 4 x 4");
  std::vector<double> d;
  ASV_RETURN_IF_ERROR(ReadList(file, tbs, "data", 16, &d, "T_BS.data"));
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = d[4 * r + c];
  Transform T;
  T.matrix() = M;
  // EuRoC's rotations are orthonormal to about 1e-6 (printed with 12 digits).
  if (!(M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).isZero(1e-9) || !IsValidTransform(T, 1e-5)) {
    return YamlError(file, tbs["data"].Mark(), "'T_BS' is not a rigid transform");
  }
  return T;
}

std::string TbsBlock(const Transform& T_B_S) {
  const Eigen::Matrix4d M = T_B_S.matrix();
  std::string data;
  for (int r = 0; r < 4; ++r) {
    data += fmt::format("{}{}, {}, {}, {}", r ? ",\n         " : "", Num(M(r, 0)), Num(M(r, 1)), Num(M(r, 2)),
                        Num(M(r, 3)));
  }
  return fmt::format(
      "# Sensor extrinsics wrt. the body-frame.\n"
      "T_BS:\n"
      "  cols: 4\n"
      "  rows: 4\n"
      "  data: [{}]\n",
      data);
}

// An image list data.csv: "#timestamp [ns],filename".
Result<std::vector<EurocImageEntry>> ReadImageCsv(const fs::path& csv) {
  auto text = ReadText(csv);
  if (!text.ok()) return text.status();
  return ParseEurocImageCsv(*text, csv);
}

}  // namespace internal

using internal::ReadImageCsv;
using internal::ReadList;
using internal::ReadScalar;
using internal::ReadTbs;
using internal::ReadText;
using internal::YamlError;

Result<std::vector<EurocImageEntry>> ParseEurocImageCsv(std::string_view text, const fs::path& csv) {
  std::vector<EurocImageEntry> out;
  for (const auto& line : SplitLines(text, '#')) {
    const auto f = SplitFields(line.text, ',');
    std::int64_t t = 0;
    if (f.size() < 2) return LineError(csv, line.number, "expected 'timestamp,filename'");
    if (!internal::ParseInt64(f[0], &t) || t < 0) {
      return LineError(csv, line.number, fmt::format("'{}' is not a time stamp in nanoseconds", f[0]));
    }
    if (f[1].empty()) return LineError(csv, line.number, "empty file name");
    // A bare file name in the list's data/ folder: never a path out of it.
    if (f[1].find_first_of("/\\") != std::string_view::npos || f[1] == "." || f[1] == "..") {
      return LineError(csv, line.number,
                       fmt::format("'{}' is not a file name in data/ (no folders)", f[1].substr(0, 80)));
    }
    if (!out.empty() && t <= out.back().t_ns) {
      return LineError(csv, line.number, "time stamps must increase");
    }
    out.push_back({t, std::string(f[1]), line.number});
  }
  return out;
}

Result<CameraCalibration> ReadEurocCameraYaml(const fs::path& path) {
  auto text = ReadText(path);
  if (!text.ok()) return text.status();
  return ParseEurocCameraYaml(*text, path);
}

Result<CameraCalibration> ParseEurocCameraYaml(std::string_view text, const fs::path& path) {
  // yaml-cpp rejects OpenCV's "%YAML:1.0" directive: comment it out, keeping the
  // line count so yaml-cpp's line numbers stay those of the file.
  std::string yaml(text);
  if (yaml.rfind("%YAML", 0) == 0) yaml.insert(0, "#");
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    return YamlError(path, e.mark, e.msg);
  }
  if (!root.IsMap()) return Status::InvalidInput(fmt::format("{}: not a YAML map", path.string()));
  CameraCalibration cam;
  try {
    if (root["sensor_type"]) ASV_RETURN_IF_ERROR(ReadScalar(path, root, "sensor_type", &cam.sensor_type));
    if (root["comment"]) ASV_RETURN_IF_ERROR(ReadScalar(path, root, "comment", &cam.comment));
    auto T = ReadTbs(path, root);
    if (!T.ok()) return T.status();
    cam.T_B_S = *T;
    std::string rate;
    ASV_RETURN_IF_ERROR(ReadScalar(path, root, "rate_hz", &rate));
    if (!internal::ParseDouble(rate, &cam.rate_hz) || cam.rate_hz <= 0) {
      return YamlError(path, root["rate_hz"].Mark(), "'rate_hz' must be a positive number");
    }
    std::vector<double> v;
    ASV_RETURN_IF_ERROR(ReadList(path, root, "resolution", 2, &v));
    if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || v[0] < 1 || v[1] < 1) {
      return YamlError(path, root["resolution"].Mark(), "'resolution' must be two positive integers");
    }
    cam.camera.width = static_cast<int>(v[0]);
    cam.camera.height = static_cast<int>(v[1]);
    std::string model;
    ASV_RETURN_IF_ERROR(ReadScalar(path, root, "camera_model", &model));
    if (model != "pinhole") {
      return YamlError(path, root["camera_model"].Mark(),
                       fmt::format("camera_model '{}' is not supported (only pinhole)", model));
    }
    ASV_RETURN_IF_ERROR(ReadList(path, root, "intrinsics", 4, &v));
    cam.camera.fx = v[0];
    cam.camera.fy = v[1];
    cam.camera.cx = v[2];
    cam.camera.cy = v[3];
    if (Status s = cam.camera.Validate(); !s.ok()) {
      return YamlError(path, root["intrinsics"].Mark(), s.message());
    }
    ASV_RETURN_IF_ERROR(ReadScalar(path, root, "distortion_model", &cam.distortion_model));
    std::size_t expected = 0;
    if (cam.distortion_model == "radial-tangential") {
      expected = 4;  // k1 k2 p1 p2, optionally k3
    } else if (cam.distortion_model == "equidistant") {
      expected = 4;
    } else if (cam.distortion_model != "none") {
      return YamlError(path, root["distortion_model"].Mark(),
                       fmt::format("distortion_model '{}' is not supported", cam.distortion_model));
    }
    if (expected > 0) {
      ASV_RETURN_IF_ERROR(ReadList(path, root, "distortion_coefficients", -1, &cam.distortion));
      const bool ok = cam.distortion.size() == expected ||
                      (cam.distortion_model == "radial-tangential" && cam.distortion.size() == 5);
      if (!ok) {
        return YamlError(path, root["distortion_coefficients"].Mark(),
                         fmt::format("{} distortion needs {} coefficients, got {}", cam.distortion_model,
                                     expected, cam.distortion.size()));
      }
    }
  } catch (const YAML::Exception& e) {
    return YamlError(path, e.mark, e.msg);
  }
  return cam;
}

Result<std::vector<PoseStamped>> ReadEurocGroundTruth(const fs::path& csv) {
  auto text = ReadText(csv);
  if (!text.ok()) return text.status();
  std::vector<PoseStamped> out;
  std::vector<double> v;
  for (const auto& line : SplitLines(*text, '#')) {
    const auto f = SplitFields(line.text, ',');
    if (f.size() < 8) {
      return LineError(csv, line.number,
                       fmt::format("expected at least 8 columns (timestamp, p xyz, q wxyz), got {}", f.size()));
    }
    std::int64_t t = 0;
    if (!internal::ParseInt64(f[0], &t)) {
      return LineError(csv, line.number, fmt::format("'{}' is not a time stamp in nanoseconds", f[0]));
    }
    ASV_RETURN_IF_ERROR(ParseDoubles(csv, line.number, {f.begin() + 1, f.begin() + 8}, &v));
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      return LineError(csv, line.number, fmt::format("quaternion norm {} is not 1", q.norm()));
    }
    if (!out.empty() && t <= out.back().t_ns) return LineError(csv, line.number, "time stamps must increase");
    out.push_back({t, MakeTransform(q, Eigen::Vector3d(v[0], v[1], v[2]))});
  }
  return out;
}

Result<StereoSequence> ReadEuroc(const fs::path& dir) {
  std::error_code ec;
  fs::path mav0 = dir;
  if (fs::is_directory(dir / "mav0", ec)) mav0 = dir / "mav0";
  if (!fs::is_directory(mav0 / "cam0", ec) || !fs::is_directory(mav0 / "cam1", ec)) {
    return Status::NotFound(
        fmt::format("{}: not a EuRoC sequence (no mav0/cam0 and mav0/cam1 folders)", dir.string()));
  }
  StereoSequence seq;
  seq.format = "euroc";
  seq.root = dir;
  seq.rectified = false;
  auto cam0 = ReadEurocCameraYaml(mav0 / "cam0" / "sensor.yaml");
  if (!cam0.ok()) return cam0.status();
  auto cam1 = ReadEurocCameraYaml(mav0 / "cam1" / "sensor.yaml");
  if (!cam1.ok()) return cam1.status();
  seq.cam0 = *cam0;
  seq.cam1 = *cam1;
  auto left = ReadImageCsv(mav0 / "cam0" / "data.csv");
  if (!left.ok()) return left.status();
  auto right = ReadImageCsv(mav0 / "cam1" / "data.csv");
  if (!right.ok()) return right.status();
  std::map<SimTimeNs, const EurocImageEntry*> right_by_t;
  for (const auto& r : *right) right_by_t[r.t_ns] = &r;
  for (const auto& l : *left) {
    auto it = right_by_t.find(l.t_ns);
    if (it == right_by_t.end()) {
      ++seq.unmatched_left;
      continue;
    }
    seq.frames.push_back({l.t_ns, mav0 / "cam0" / "data" / l.file_name, mav0 / "cam1" / "data" / it->second->file_name});
  }
  seq.unmatched_right = static_cast<int>(right->size()) - static_cast<int>(seq.frames.size());

  const fs::path gt_csv = mav0 / "state_groundtruth_estimate0" / "data.csv";
  // Motion capture: EuRoC's vicon0, or TUM-VI's mocap0 (its EuRoC-like export).
  fs::path mocap_dir = mav0 / "vicon0";
  if (!fs::is_regular_file(mocap_dir / "data.csv", ec)) mocap_dir = mav0 / "mocap0";
  const fs::path vicon_csv = mocap_dir / "data.csv";
  if (fs::is_regular_file(gt_csv, ec)) {
    auto gt = ReadEurocGroundTruth(gt_csv);
    if (!gt.ok()) return gt.status();
    seq.ground_truth = std::move(*gt);
  } else if (fs::is_regular_file(vicon_csv, ec)) {
    auto gt = ReadEurocGroundTruth(vicon_csv);
    if (!gt.ok()) return gt.status();
    // sensor.yaml (when present): T_BS places the marker frame S on the body.
    Transform T_B_S = Transform::Identity();
    const fs::path vicon_yaml = mocap_dir / "sensor.yaml";
    if (fs::is_regular_file(vicon_yaml, ec)) {
      auto yaml_text = ReadText(vicon_yaml);
      if (!yaml_text.ok()) return yaml_text.status();
      std::string yaml = *yaml_text;
      if (yaml.rfind("%YAML", 0) == 0) yaml.insert(0, "#");
      try {
        auto T = ReadTbs(vicon_yaml, YAML::Load(yaml));
        if (!T.ok()) return T.status();
        T_B_S = *T;
      } catch (const YAML::Exception& e) {
        return YamlError(vicon_yaml, e.mark, e.msg);
      }
    }
    for (auto& p : *gt) p.T_W_B = p.T_W_B * T_B_S.inverse();
    seq.ground_truth = std::move(*gt);
  }

  if (fs::is_directory(mav0 / "depth0", ec)) {
    auto depth = ReadImageCsv(mav0 / "depth0" / "data.csv");
    if (!depth.ok()) return depth.status();
    for (const auto& d : *depth) seq.depth.push_back({d.t_ns, mav0 / "depth0" / "data" / d.file_name});
  }
  return seq;
}

}  // namespace asv::datasets
