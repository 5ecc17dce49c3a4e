// `asv replay DATASET [--format euroc|kitti] [--out DIR] [--max-frames N]
// [--no-imu] [--resolution R] [--max-range M] [--quiet] ...`: the replay pipeline (replay_pipeline.h) over a recorded
// sequence; this file only parses the flags. Exit code 2 for bad input
// (missing or malformed calibration, dataset or IMU files), 1 when no frame
// could be read; the metrics are printed as one JSON line.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "asv/core/io.h"
#include "command.h"
#include "json_text.h"
#include "replay_pipeline.h"

namespace asv::app {

namespace fs = std::filesystem;

void AddReplayCommand(CLI::App& root, CommandTable& table) {
  auto args = std::make_shared<ReplayOptions>();
  auto no_imu_flag = std::make_shared<bool>(false);
  bool& no_imu = *no_imu_flag;
  CLI::App* sub = root.add_subcommand("replay", "Stereo VO (fused with mav0/imu0 when present) over a recorded EuRoC or KITTI sequence");
  sub->add_option("dataset", args->dataset, "Sequence folder (EuRoC: holding mav0/; KITTI: sequences/NN)")->required();
  sub->add_option("--format", args->format, "euroc or kitti")->capture_default_str();
  sub->add_option("--out", args->out, "Output folder (default out/replay-<dataset name>)");
  sub->add_flag("--force", args->force, "Replace an existing output folder");
  sub->add_option("--max-frames", args->max_frames, "Process at most N frames (0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", args->seed, "Master seed (RANSAC streams derive from it)")->capture_default_str();
  sub->add_option("--window-keyframes", args->window_keyframes,
                  "Keyframes of the VO's sliding-window refinement (>= 2: on; 0: off; -1: the default, off)")
      ->capture_default_str();
  sub->add_option("--keyframe-max-rotation-deg", args->keyframe_max_rotation_deg,
                  "A tracked frame turned more than this from the VO keyframe becomes the keyframe (< 0: the default)")
      ->capture_default_str();
  sub->add_option("--keyframe-min-inliers", args->keyframe_min_inliers,
                  "A tracked frame with fewer inliers becomes the VO keyframe (< 0: the default)")
      ->capture_default_str();
  sub->add_option("--keyframe-points-from-tracks", args->keyframe_points_from_tracks,
                  "New VO keyframes take their stereo points from the inlier tracks (1) or a whole-image stereo "
                  "pass (0); -1: the default")
      ->capture_default_str();
  sub->add_flag("--no-imu", no_imu,
                "Ignore mav0/imu0 (constant-velocity filter instead of the visual-inertial one)");
  sub->add_option("--max-disparity", args->max_disparity_px,
                  "Largest disparity the VO's stereo and circular matching search, px (< 0: the default, 128; "
                  "f b / d is the nearest depth it sees)")
      ->capture_default_str();
  sub->add_option("--resolution", args->map_resolution_m, "Voxel map cube size, m")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 100.0));
  sub->add_option("--max-range", args->map_max_range_m,
                  "Triangulated points farther than this from their camera are left out of the map, m")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e5));
  sub->add_flag("--quiet", args->quiet, "No progress on standard error");
  table.Add(sub, [args, no_imu_flag] {
    ReplayOptions a = *args;
    a.use_imu = !*no_imu_flag;
    if (a.out.empty()) {
      fs::path p = fs::path(a.dataset).lexically_normal();
      if (!p.has_filename()) p = p.parent_path();
      a.out = (fs::path("out") / ("replay-" + SafeFileName(p.filename().string()))).string();
    }
    const ReplaySummary r = RunReplayPipeline(a);
    if (r.status != ReplayStatus::kCompleted) return ReportStatus("replay", r.error);
    std::printf("%s\n", JsonText(r.metrics).c_str());
    return 0;
  });
}

}  // namespace asv::app
