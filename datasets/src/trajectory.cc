#include "asv/datasets/trajectory.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "asv/core/io.h"
#include "asv/datasets/euroc.h"
#include "text_util.h"

namespace asv::datasets {

namespace fs = std::filesystem;
using internal::LineError;
using internal::Num;
using internal::ParseDoubles;
using internal::ReadText;
using internal::SplitFields;
using internal::SplitLines;

double Trajectory::PathLengthM() const {
  double len = 0.0;
  for (std::size_t i = 1; i < T_W_B.size(); ++i) {
    len += (T_W_B[i].translation() - T_W_B[i - 1].translation()).norm();
  }
  return len;
}

Result<TrajectoryFormat> ParseTrajectoryFormat(const std::string& name) {
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  return Status::InvalidInput(fmt::format("unknown trajectory format '{}' (expected tum, kitti or euroc)", name));
}

const char* TrajectoryFormatName(TrajectoryFormat f) {
  switch (f) {
    case TrajectoryFormat::kTum:
      return "tum";
    case TrajectoryFormat::kKitti:
      return "kitti";
    case TrajectoryFormat::kEuroc:
      return "euroc";
  }
  return "?";
}

namespace {

Status EmptyError(const fs::path& path) {
  return Status::InvalidInput(fmt::format("{}: no poses in the file", path.string()));
}

// Quaternions in text files are printed with a few digits; more than 1e-3 off
// unit norm is not rounding but a wrong column or a corrupt line.
constexpr double kQuatNormTolerance = 1e-3;

}  // namespace

Result<Trajectory> ReadTumTrajectory(const fs::path& path) {
  auto text = ReadText(path);
  if (!text.ok()) return text.status();
  Trajectory traj;
  std::vector<double> v;
  for (const auto& line : SplitLines(*text, '#')) {
    const auto f = SplitFields(line.text, ' ');
    if (f.size() != 8) {
      return LineError(path, line.number,
                       fmt::format("expected 8 values 't x y z qx qy qz qw', got {}", f.size()));
    }
    ASV_RETURN_IF_ERROR(ParseDoubles(path, line.number, f, &v));
    if (!FitsSimTime(v[0])) {
      return LineError(path, line.number, fmt::format("time {} s is beyond the nanosecond clock's range", v[0]));
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > kQuatNormTolerance) {
      return LineError(path, line.number, fmt::format("quaternion norm {} is not 1", q.norm()));
    }
    if (!traj.empty() && v[0] == traj.t_s.back()) {
      // A repeated stamp (estimators write one after a reset or a relocalisation):
      // as evo, the first pose of a stamp is the one associated.
      ++traj.duplicate_stamps_dropped;
      continue;
    }
    if (!traj.empty() && !(v[0] > traj.t_s.back())) {
      return LineError(path, line.number, "time stamps must not decrease");
    }
    traj.Add(v[0], MakeTransform(q, Eigen::Vector3d(v[1], v[2], v[3])));
  }
  if (traj.empty()) return EmptyError(path);
  return traj;
}

std::string FormatTumTrajectory(const Trajectory& traj) {
  std::string s = "# t x y z qx qy qz qw\n";
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const Eigen::Vector3d p = traj.T_W_B[i].translation();
    Eigen::Quaterniond q(traj.T_W_B[i].linear());
    q.normalize();
    s += fmt::format("{} {} {} {} {} {} {} {}\n", Num(traj.t_s[i]), Num(p.x()), Num(p.y()), Num(p.z()),
                     Num(q.x()), Num(q.y()), Num(q.z()), Num(q.w()));
  }
  return s;
}

Status WriteTumTrajectory(const fs::path& path, const Trajectory& traj) {
  return WriteFileAtomic(path, FormatTumTrajectory(traj));
}

Result<Trajectory> ReadKittiPoses(const fs::path& path) {
  auto text = ReadText(path);
  if (!text.ok()) return text.status();
  Trajectory traj;
  traj.has_timestamps = false;
  std::vector<double> v;
  for (const auto& line : SplitLines(*text, '#')) {
    const auto f = SplitFields(line.text, ' ');
    if (f.size() != 12) {
      return LineError(path, line.number,
                       fmt::format("expected 12 values (3 x 4 pose matrix, row-major), got {}", f.size()));
    }
    ASV_RETURN_IF_ERROR(ParseDoubles(path, line.number, f, &v));
    Transform T = Transform::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) T.matrix()(r, c) = v[4 * r + c];
    // 9 printed digits give R^T R = I to ~1e-8; 1e-4 catches corrupt lines only.
    if (!IsValidTransform(T, 1e-4) || T.linear().determinant() < 0) {
      return LineError(path, line.number, "the 3 x 3 part is not a rotation matrix");
    }
    traj.Add(static_cast<double>(traj.size()), T);
  }
  if (traj.empty()) return EmptyError(path);
  return traj;
}

std::string FormatKittiPoses(const Trajectory& traj) {
  std::string s;
  for (const Transform& T : traj.T_W_B) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) s += fmt::format("{}{}", (r || c) ? " " : "", Num(T.matrix()(r, c)));
    s += "\n";
  }
  return s;
}

Status WriteKittiPoses(const fs::path& path, const Trajectory& traj) {
  return WriteFileAtomic(path, FormatKittiPoses(traj));
}

std::optional<Transform> InterpolatePose(const std::vector<PoseStamped>& poses, SimTimeNs t, SimTimeNs tolerance_ns,
                                         SimTimeNs max_gap_ns) {
  if (poses.empty()) return std::nullopt;
  auto it = std::lower_bound(poses.begin(), poses.end(), t,
                             [](const PoseStamped& p, SimTimeNs x) { return p.t_ns < x; });
  if (it == poses.end()) {
    if (t - poses.back().t_ns <= tolerance_ns) return poses.back().T_W_B;
    return std::nullopt;
  }
  if (it->t_ns == t) return it->T_W_B;
  if (it == poses.begin()) {
    if (it->t_ns - t <= tolerance_ns) return it->T_W_B;
    return std::nullopt;
  }
  const PoseStamped& a = *(it - 1);
  const PoseStamped& b = *it;
  if (b.t_ns - a.t_ns > max_gap_ns) return std::nullopt;
  const double s = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const Eigen::Quaterniond qa(Eigen::Matrix3d(a.T_W_B.linear())), qb(Eigen::Matrix3d(b.T_W_B.linear()));
  return MakeTransform(qa.slerp(s, qb), (1 - s) * a.T_W_B.translation() + s * b.T_W_B.translation());
}

Trajectory TrajectoryFromPoses(const std::vector<PoseStamped>& poses) {
  Trajectory traj;
  for (const auto& p : poses) traj.Add(NsToSeconds(p.t_ns), p.T_W_B);
  return traj;
}

Result<Trajectory> ReadEurocTrajectory(const fs::path& csv) {
  auto poses = ReadEurocGroundTruth(csv);
  if (!poses.ok()) return poses.status();
  if (poses->empty()) return EmptyError(csv);
  return TrajectoryFromPoses(*poses);
}

Result<Trajectory> ReadTrajectory(const fs::path& path, TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kTum:
      return ReadTumTrajectory(path);
    case TrajectoryFormat::kKitti:
      return ReadKittiPoses(path);
    case TrajectoryFormat::kEuroc:
      return ReadEurocTrajectory(path);
  }
  return Status::InvalidInput("unknown trajectory format");
}

}  // namespace asv::datasets
