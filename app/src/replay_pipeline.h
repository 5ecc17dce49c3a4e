// The replay pipeline behind `asv replay`: stereo VO fused with the IMU when the
// recording has one (the `vo` pose source, vision/pose_source.h) over a
// recorded EuRoC or KITTI sequence. Writes into options.out (all or nothing,
// through a StagedDirectory):
//   trajectory.tum  estimated body poses; the first is the ground truth's at
//                   that time when the dataset has ground truth, else identity
//   metrics.json    frames, vo_failures (frames without an accepted VO
//                   measurement), degraded_frames, skipped_frames, imu,
//                   status_counts, matches / inliers / vo_ms figures; with
//                   ground truth ATE / RPE and the end-point drift (unaligned,
//                   from the known start)
//   frames.csv      per frame: time, mode, degraded, features, matches,
//                   inliers, ms, status (FrameStatusName)
//   cloud.pcd       triangulated inlier points, world frame (ASCII PCD)
// A single unreadable frame is skipped with a warning and counted. EuRoC's
// mav0/imu0 is used when present and options.use_imu; each frame gets the
// samples with t in (previous frame, this frame].
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "asv/core/status.h"
#include "asv/datasets/trajectory.h"
#include "asv/vision/pose_source.h"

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
  bool used_imu = false;
  int frames = 0;             // frames considered (after max_frames)
  int skipped_frames = 0;
};

// The frames.csv status of a pose: "inertial" when the pose is the IMU
// propagation alone, else the pose source's status (tracked, relocalised,
// reinitialised, lost, rejected, initialised).
const char* FrameStatusName(const vision::PoseEstimate& e);

// Runs the pipeline (see the file comment). O(frames) VO steps.
ReplaySummary RunReplayPipeline(const ReplayOptions& options);

}  // namespace asv::app
