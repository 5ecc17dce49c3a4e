// Trajectories and their file formats (read by the dataset readers and `asv eval traj`):
//   TUM:   one pose a line, "t x y z qx qy qz qw" (seconds, metres, unit quaternion
//          of T_W_B with w last); '#' starts a comment line.
//   KITTI: one pose a line, the 12 entries of the 3 x 4 matrix [R | t] row-major;
//          no time stamps (poses are associated by index).
//   EuRoC: state_groundtruth_estimate0/data.csv style, "timestamp_ns, px, py, pz,
//          qw, qx, qy, qz[, ...]".
// Readers report a malformed line as InvalidInput "<file>:<line>: <problem>".
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/datasets/sequence.h"

namespace asv::datasets {

// A body trajectory: pose T_W_B[i] at time t_s[i] (seconds, strictly increasing).
// KITTI pose files carry no time: then has_timestamps is false and t_s holds the
// pose index (0, 1, 2, ...), so association is by index.
// Rotations are kept as read (KITTI files print them with 9 digits, so R^T R = I
// only to about 1e-7); inverses use R^T, as the evo tool does.
struct Trajectory {
  std::vector<double> t_s;
  std::vector<Transform> T_W_B;
  bool has_timestamps = true;
  // Poses a reader left out because their time stamp repeated the previous
  // one (the first pose of a stamp is kept, as evo keeps it).
  std::size_t duplicate_stamps_dropped = 0;

  std::size_t size() const { return T_W_B.size(); }
  bool empty() const { return T_W_B.empty(); }
  void Add(double t, const Transform& T) {
    t_s.push_back(t);
    T_W_B.push_back(T);
  }
  // Length of the polyline through the positions, metres.
  double PathLengthM() const;
};

enum class TrajectoryFormat { kTum, kKitti, kEuroc };

// "tum", "kitti" or "euroc"; InvalidInput otherwise.
Result<TrajectoryFormat> ParseTrajectoryFormat(const std::string& name);
const char* TrajectoryFormatName(TrajectoryFormat f);

Result<Trajectory> ReadTumTrajectory(const std::filesystem::path& path);
// TUM text; numbers printed so that they read back as the same doubles.
std::string FormatTumTrajectory(const Trajectory& traj);
Status WriteTumTrajectory(const std::filesystem::path& path, const Trajectory& traj);

Result<Trajectory> ReadKittiPoses(const std::filesystem::path& path);
std::string FormatKittiPoses(const Trajectory& traj);
Status WriteKittiPoses(const std::filesystem::path& path, const Trajectory& traj);

// EuRoC ground truth csv (ns time stamps become seconds).
Result<Trajectory> ReadEurocTrajectory(const std::filesystem::path& csv);

Result<Trajectory> ReadTrajectory(const std::filesystem::path& path, TrajectoryFormat format);

// The pose at t_ns interpolated between the neighbouring samples of `poses`
// (time order): linear in position, slerp in rotation. The nearest end sample
// when t is at most `tolerance_ns` outside the samples; nullopt when t is
// farther outside, or when the neighbours are more than `max_gap_ns` apart.
// O(log n).
std::optional<Transform> InterpolatePose(const std::vector<PoseStamped>& poses, SimTimeNs t_ns,
                                         SimTimeNs tolerance_ns = 20'000'000, SimTimeNs max_gap_ns = 500'000'000);

// Converts stamped poses (ns) to a trajectory (seconds).
Trajectory TrajectoryFromPoses(const std::vector<PoseStamped>& poses);

}  // namespace asv::datasets
