// The replay pipeline behind `asv replay`: stereo VO fused with the IMU when the
// recording has one (the `vo` pose source, vision/pose_source.h) over a
// recorded EuRoC or KITTI sequence. Writes into options.out (all or nothing,
// through a StagedDirectory):
//   trajectory.tum  estimated body poses; the first is the ground truth's at
//                   that time when the dataset has ground truth, else identity
//   metrics.json    frames, vo_failures (frames after the first without an
//                   accepted VO measurement: re-initialised, lost, rejected),
//                   tracked_frames / relocalised_frames /
//                   reinitialised_frames / lost_frames, degraded_frames,
//                   skipped_frames, imu, status_counts, matches / inliers /
//                   vo_ms figures; with ground truth ATE / RPE, the end-point
//                   drift (unaligned, from the known start) and the KITTI
//                   benchmark's segment errors kitti_t_rel_pct /
//                   kitti_r_rel_deg_per_100m (datasets::ComputeKittiSegmentErrors)
//   frames.csv      per frame: time, mode, degraded, features, matches,
//                   inliers, ms, status (FrameStatusName)
//   cloud.pcd       triangulated inlier points, world frame (ASCII PCD)
//   map.bt, map.ot  the voxel grid (mapping::VoxelGrid, as `asv map build`
//                   builds it: threshold 1, unknown initial state, rays
//                   clearing free space) of every frame's triangulated inliers
//                   inserted from that frame's estimated camera origin
//   stats.json      the map's cubes by state and export counts (voxel_map_files.h)
// Progress goes to standard error (progress_line.h) unless options.quiet.
// A single unreadable frame is skipped with a warning and counted. EuRoC's
// mav0/imu0 is used when present and options.use_imu; each frame gets the
// samples with t in (previous frame, this frame].
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <nlohmann/json.hpp>

#include "asv/core/status.h"
#include "asv/datasets/trajectory.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/datasets/sequence.h"
#include "asv/vision/pose_source.h"
#include "asv/vision/rectification.h"

namespace asv::app {

struct ReplayOptions {
  std::string dataset;       // EuRoC: the folder holding mav0/ (or mav0); KITTI: sequences/NN
  std::string format = "euroc";  // "euroc" or "kitti"
  std::string out;           // output folder (required)
  bool force = false;        // replace an existing output folder
  int max_frames = 0;        // 0: all
  std::uint64_t seed = 1;    // master seed; the RANSAC stream derives from it
  bool use_imu = true;       // EuRoC imu0 when present
  int window_keyframes = -1;  // >= 2: window refinement on; 0: off; -1: OdometryOptions' default
  // Keyframe policy overrides (OdometryOptions); negative: the default.
  double keyframe_max_rotation_deg = -1.0;
  int keyframe_min_inliers = -1;
  int keyframe_points_from_tracks = -1;  // 1: from the inlier tracks; 0: whole-image stereo
  double max_disparity_px = -1.0;        // stereo and circular matching range; negative: the default
  // The voxel map: cube edge and the farthest point inserted from its camera
  // origin (metres), as `asv map build --resolution / --max-range`.
  double map_resolution_m = 0.10;
  double map_max_range_m = 10.0;
  bool quiet = false;  // no progress on standard error

  Status Validate() const;
};

enum class ReplayStatus {
  kCompleted,     // outputs written
  kInvalidInput,  // bad options, missing or malformed dataset / calibration / IMU files
  kNoFrames,      // no frame could be read
  kIoError,       // the outputs could not be written
};
const char* ToString(ReplayStatus s);

struct ReplaySummary {
  ReplayStatus status = ReplayStatus::kInvalidInput;
  Status error;               // ok when completed; else what went wrong (the command's exit code)
  nlohmann::json metrics;     // metrics.json's content
  datasets::Trajectory trajectory;  // estimated body poses (seconds)
  // Per estimated frame (as trajectory): how many points it added to cloud.pcd
  // (in frame order) and the camera origin they were triangulated from and
  // inserted into the map from (W, metres).
  std::vector<int> cloud_counts;
  std::vector<Eigen::Vector3d> camera_origins_W;
  bool used_imu = false;
  int frames = 0;             // frames considered (after max_frames)
  int skipped_frames = 0;
};

// What a replay reads before its first frame: the sequence (frames as file
// paths), its rectifier and the IMU samples (EuRoC imu0 when present and
// options.use_imu; else none).
struct ReplayInput {
  datasets::StereoSequence seq;
  vision::Rectifier rect;
  std::vector<ImuSample> imu;
};
// InvalidInput naming the file for a missing or malformed dataset,
// calibration or IMU file; the sequence has at least one frame.
Result<ReplayInput> OpenReplayDataset(const ReplayOptions& options);

// The voxel grid options of the replay's map (see the file comment).
mapping::VoxelGridOptions MapOptions(const ReplayOptions& options);

// The frames.csv status of a pose: "inertial" when the pose is the IMU
// propagation alone, else the pose source's status (tracked, relocalised,
// reinitialised, lost, rejected, initialised).
const char* FrameStatusName(const vision::PoseEstimate& e);

// Runs the pipeline (see the file comment). O(frames) VO steps.
ReplaySummary RunReplayPipeline(const ReplayOptions& options);

}  // namespace asv::app
