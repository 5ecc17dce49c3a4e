#include "asv/datasets/kitti.h"

#include <cmath>
#include <system_error>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "asv/core/io.h"
#include "asv/datasets/trajectory.h"
#include "text_util.h"

namespace asv::datasets {

namespace fs = std::filesystem;
using internal::LineError;
using internal::SplitFields;
using internal::SplitLines;

Result<KittiCalibration> ReadKittiCalibration(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::NotFound(fmt::format("{}: file not found", path.string()));
  auto text = internal::ReadText(path);
  if (!text.ok()) return text.status();
  KittiCalibration calib;
  bool seen[4] = {false, false, false, false};
  std::vector<double> v;
  int labelled = 0, unlabelled = 0;
  for (const auto& line : SplitLines(*text, '#')) {
    const std::size_t colon = line.text.find(':');
    int k = 0;
    std::string_view values;
    if (colon == std::string_view::npos) {
      // An unlabelled row: the next of P0..P3.
      if (SplitFields(line.text, ' ').size() != 12) {
        return LineError(path, line.number, "expected 'NAME: values' or a row of 12 numbers (P0..P3 in order)");
      }
      if (labelled > 0 || unlabelled == 4) {
        return LineError(path, line.number,
                         labelled > 0 ? "a row without a label after labelled rows (P0: ...)"
                                      : "more than four unlabelled rows (P0..P3)");
      }
      k = unlabelled++;
      values = line.text;
    } else {
      const std::string_view key = line.text.substr(0, colon);
      if (key.size() != 2 || key[0] != 'P' || key[1] < '0' || key[1] > '3') continue;  // Tr:, R_rect, ...
      if (unlabelled > 0) return LineError(path, line.number, "a labelled row after unlabelled rows");
      ++labelled;
      k = key[1] - '0';
      values = line.text.substr(colon + 1);
    }
    const auto f = SplitFields(values, ' ');
    if (f.size() != 12) {
      return LineError(path, line.number, fmt::format("P{} needs 12 values (3 x 4), got {}", k, f.size()));
    }
    ASV_RETURN_IF_ERROR(internal::ParseDoubles(path, line.number, f, &v));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) calib.P[k](r, c) = v[4 * r + c];
    if (!(calib.P[k](0, 0) > 0 && calib.P[k](1, 1) > 0)) {
      return LineError(path, line.number, fmt::format("P{} has non-positive focal lengths", k));
    }
    if (!seen[k]) ++calib.count;
    seen[k] = true;
  }
  if (!seen[0] || !seen[1]) {
    return Status::InvalidInput(fmt::format("{}: needs P0 and P1 (left and right projection)", path.string()));
  }
  return calib;
}

Result<StereoSequence> ReadKittiOdometry(const fs::path& sequence_dir, const fs::path& poses_file) {
  std::error_code ec;
  if (!fs::is_directory(sequence_dir / "image_0", ec) || !fs::is_directory(sequence_dir / "image_1", ec)) {
    return Status::NotFound(fmt::format("{}: not a KITTI odometry sequence (no image_0 and image_1 folders)",
                                        sequence_dir.string()));
  }
  auto calib = ReadKittiCalibration(sequence_dir / "calib.txt");
  if (!calib.ok()) return calib.status();
  const Eigen::Matrix<double, 3, 4>& P0 = calib->P[0];
  const Eigen::Matrix<double, 3, 4>& P1 = calib->P[1];
  const double baseline = -(P1(0, 3) - P0(0, 3)) / P1(0, 0);
  if (!(baseline > 0)) {
    return Status::InvalidInput(fmt::format(
        "{}: P1 gives a non-positive baseline {} m (right camera must be at +x)",
        (sequence_dir / "calib.txt").string(), baseline));
  }

  const fs::path times_path = sequence_dir / "times.txt";
  StereoSequence seq;
  seq.format = "kitti";
  seq.root = sequence_dir;
  seq.rectified = true;
  if (!fs::exists(times_path, ec)) {
    // No time stamps: the consecutive left images from 000000.png at 10 Hz.
    seq.times_assumed = true;
    for (std::size_t i = 0;; ++i) {
      const std::string name = fmt::format("{:06d}.png", i);
      if (!fs::is_regular_file(sequence_dir / "image_0" / name, ec)) break;
      seq.frames.push_back({static_cast<SimTimeNs>(i) * 100'000'000, sequence_dir / "image_0" / name,
                            sequence_dir / "image_1" / name});
    }
    if (seq.frames.empty()) {
      return Status::NotFound(fmt::format("{}: no times.txt and no image_0/000000.png", sequence_dir.string()));
    }
  }
  std::string times_text;
  if (!seq.times_assumed) {
    auto t = internal::ReadText(times_path);
    if (!t.ok()) return t.status();
    times_text = std::move(t).value();
  }
  for (const auto& line : SplitLines(times_text, '#')) {
    double t = 0.0;
    if (!internal::ParseDouble(line.text, &t) || t < 0 || !FitsSimTime(t)) {
      return LineError(times_path, line.number,
                       fmt::format("'{}' is not a time in seconds (>= 0, within the nanosecond clock's range)",
                                   line.text.substr(0, 40)));
    }
    const SimTimeNs t_ns = SecondsToNs(t);
    if (!seq.frames.empty() && t_ns <= seq.frames.back().t_ns) {
      return LineError(times_path, line.number, "time stamps must increase");
    }
    const std::string name = fmt::format("{:06d}.png", seq.frames.size());
    seq.frames.push_back({t_ns, sequence_dir / "image_0" / name, sequence_dir / "image_1" / name});
  }
  if (seq.frames.empty()) return Status::InvalidInput(fmt::format("{}: no time stamps", times_path.string()));

  // Image size from the first readable left image.
  cv::Mat first;
  Status image_status = Status::NotFound("no frames");
  for (const auto& f : seq.frames) {
    image_status = LoadGrayImage(f.left, &first);
    if (image_status.ok()) break;
  }
  if (!image_status.ok()) {
    return Status::NotFound(fmt::format("{}: no readable left image ({})", sequence_dir.string(),
                                        image_status.message()));
  }
  const double duration_s = NsToSeconds(seq.frames.back().t_ns - seq.frames.front().t_ns);
  for (int i = 0; i < 2; ++i) {
    CameraCalibration& cam = i == 0 ? seq.cam0 : seq.cam1;
    const Eigen::Matrix<double, 3, 4>& P = calib->P[i];
    cam.camera.fx = P(0, 0);
    cam.camera.fy = P(1, 1);
    cam.camera.cx = P(0, 2);
    cam.camera.cy = P(1, 2);
    cam.camera.width = first.cols;
    cam.camera.height = first.rows;
    cam.distortion_model = "none";
    cam.rate_hz = seq.frames.size() > 1 && duration_s > 0 ? (seq.frames.size() - 1) / duration_s : 10.0;
    cam.comment = fmt::format("KITTI odometry image_{}", i);
    cam.T_B_S = Transform::Identity();
    if (i == 1) cam.T_B_S.translation() = Eigen::Vector3d(baseline, 0, 0);
  }

  fs::path gt_path = poses_file;
  if (gt_path.empty()) {
    const fs::path seq_abs = fs::absolute(sequence_dir, ec).lexically_normal();
    const fs::path name = seq_abs.has_filename() ? seq_abs.filename() : seq_abs.parent_path().filename();
    const fs::path seq_clean = seq_abs.has_filename() ? seq_abs : seq_abs.parent_path();
    const fs::path candidate = seq_clean.parent_path().parent_path() / "poses" / (name.string() + ".txt");
    if (fs::is_regular_file(candidate, ec)) gt_path = candidate;
  }
  if (!gt_path.empty()) {
    auto poses = ReadKittiPoses(gt_path);
    if (!poses.ok()) return poses.status();
    if (poses->size() != seq.frames.size()) {
      return Status::InvalidInput(fmt::format("{}: {} poses for {} frames in {}", gt_path.string(),
                                              poses->size(), seq.frames.size(), times_path.string()));
    }
    for (std::size_t i = 0; i < poses->size(); ++i) {
      seq.ground_truth.push_back({seq.frames[i].t_ns, poses->T_W_B[i]});
    }
  }
  return seq;
}

}  // namespace asv::datasets
