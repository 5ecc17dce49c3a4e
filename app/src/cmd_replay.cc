// `asv replay DATASET [--format euroc|kitti] [--out DIR] [--max-frames N]`:
// stereo VO + Kalman filter (the `vo` pose source) over a recorded sequence
// (issue 3, "Command line"; ARCHITECTURE.md, command-line contract). Writes
//   trajectory.tum  estimated body poses (EuRoC: camera poses mapped through
//                   T_BS); the first pose is the ground truth's at that time
//                   when the dataset has ground truth, else identity
//   metrics.json    frames, vo_failures, skipped_frames, matches_median,
//                   vo_ms_median, vo_ms_p95; with ground truth ATE / RPE and
//                   the end-point drift (unaligned, from the known start)
//   frames.csv      per frame: time, mode, degraded flag, matches, inliers, ms
//   cloud.pcd       triangulated inlier points, world frame (ASCII PCD)
// A single unreadable frame is skipped with a warning and counted; a missing or
// malformed calibration (or dataset) is exit code 2. Output goes through a
// StagedDirectory: nothing half-written is left behind.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "asv/core/statistics.h"
#include "asv/core/io.h"
#include "asv/core/log.h"
#include "asv/datasets/euroc.h"
#include "asv/datasets/kitti.h"
#include "asv/datasets/trajectory.h"
#include "asv/datasets/trajectory_metrics.h"
#include "asv/vision/kalman_filter.h"
#include "asv/vision/pose_source.h"
#include "asv/vision/rectification.h"
#include "command.h"

namespace asv::app {
namespace {

namespace fs = std::filesystem;

struct ReplayArgs {
  std::string dataset;
  std::string format = "euroc";
  std::string out;
  int max_frames = 0;  // 0: all
  std::uint64_t seed = 1;
  int window_keyframes = -1;  // >= 2: window refinement on; 0: off; -1: OdometryOptions' default
  // Keyframe policy overrides (OdometryOptions); negative: the default.
  double keyframe_max_rotation_deg = -1.0;
  int keyframe_min_inliers = -1;
  int keyframe_points_from_tracks = -1;  // 1: from the inlier tracks; 0: whole-image stereo
  double max_disparity_px = -1.0;        // stereo and circular matching range; negative: the default
};

// Converts the dataset reader's calibration into the vision module's.
Result<vision::CameraCalibration> ToVisionCalibration(const datasets::CameraCalibration& c,
                                                      const std::string& what) {
  vision::CameraCalibration v;
  v.fx = c.camera.fx;
  v.fy = c.camera.fy;
  v.cx = c.camera.cx;
  v.cy = c.camera.cy;
  v.width = c.camera.width;
  v.height = c.camera.height;
  v.T_B_S = c.T_B_S;
  if (c.distortion_model == "radial-tangential") {
    if (c.distortion.size() < 4 || c.distortion.size() > 5) {
      return Status::InvalidInput(fmt::format("{}: radial-tangential needs 4 coefficients, got {}", what,
                                              c.distortion.size()));
    }
    if (c.distortion.size() == 5 && c.distortion[4] != 0.0) {
      return Status::InvalidInput(fmt::format("{}: k3 distortion is not supported", what));
    }
    for (int i = 0; i < 4; ++i) v.distortion[i] = c.distortion[i];
  } else if (c.distortion_model != "none") {
    return Status::InvalidInput(fmt::format("{}: distortion model '{}' is not supported", what, c.distortion_model));
  }
  const Status s = v.Validate();
  if (!s.ok()) return Status::InvalidInput(fmt::format("{}: {}", what, s.message()));
  return v;
}

// Ground-truth body pose at t by interpolation (linear in position, slerp in
// rotation) between the neighbouring samples; nullopt when t is more than
// 20 ms outside the ground truth or between samples more than 0.5 s apart.
std::optional<Transform> GroundTruthAt(const std::vector<datasets::PoseStamped>& gt, SimTimeNs t) {
  if (gt.empty()) return std::nullopt;
  const SimTimeNs tol = 20'000'000;
  auto it = std::lower_bound(gt.begin(), gt.end(), t,
                             [](const datasets::PoseStamped& p, SimTimeNs x) { return p.t_ns < x; });
  if (it == gt.end()) {
    if (t - gt.back().t_ns <= tol) return gt.back().T_W_B;
    return std::nullopt;
  }
  if (it->t_ns == t) return it->T_W_B;
  if (it == gt.begin()) {
    if (it->t_ns - t <= tol) return it->T_W_B;
    return std::nullopt;
  }
  const auto& a = *(it - 1);
  const auto& b = *it;
  if (b.t_ns - a.t_ns > 500'000'000) return std::nullopt;
  const double s = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const Eigen::Quaterniond qa(Eigen::Matrix3d(a.T_W_B.linear())), qb(Eigen::Matrix3d(b.T_W_B.linear()));
  return MakeTransform(qa.slerp(s, qb), (1 - s) * a.T_W_B.translation() + s * b.T_W_B.translation());
}


std::string FormatPcd(const std::vector<Eigen::Vector3d>& pts) {
  std::string s = fmt::format(
      "# .PCD v0.7 - triangulated VO inliers, world frame (metres)\nVERSION 0.7\nFIELDS x y z\n"
      "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA ascii\n",
      pts.size(), pts.size());
  for (const auto& p : pts) s += fmt::format("{:.4f} {:.4f} {:.4f}\n", p.x(), p.y(), p.z());
  return s;
}

int RunReplay(const ReplayArgs& args) {
  const std::string cmd = "replay";
  if (args.format != "euroc" && args.format != "kitti") {
    return ReportStatus(cmd, Status::InvalidInput(fmt::format("--format must be euroc or kitti, got '{}'", args.format)));
  }
  if (args.max_frames < 0) return ReportStatus(cmd, Status::InvalidInput("--max-frames must be >= 0"));
  if (args.window_keyframes == 1 || args.window_keyframes < -1) {
    return ReportStatus(cmd, Status::InvalidInput("--window-keyframes must be -1, 0 or >= 2"));
  }
  auto seq_or = args.format == "euroc" ? datasets::ReadEuroc(args.dataset)
                                       : datasets::ReadKittiOdometry(args.dataset);
  if (!seq_or.ok()) {
    // Every reader failure is bad input here (missing folder, calibration, csv).
    return ReportStatus(cmd, Status::InvalidInput(seq_or.status().message()));
  }
  const datasets::StereoSequence& seq = *seq_or;
  if (seq.frames.empty()) {
    return ReportStatus(cmd, Status::InvalidInput(fmt::format("{}: the sequence has no stereo frames", args.dataset)));
  }
  const fs::path cam_dir = seq.format == "euroc" ? fs::path(args.dataset) : fs::path(args.dataset);
  auto c0 = ToVisionCalibration(seq.cam0, (cam_dir / "cam0 calibration").string());
  if (!c0.ok()) return ReportStatus(cmd, c0.status());
  auto c1 = ToVisionCalibration(seq.cam1, (cam_dir / "cam1 calibration").string());
  if (!c1.ok()) return ReportStatus(cmd, c1.status());
  vision::StereoCalibration calib{*c0, *c1};
  auto rect_or = vision::Rectifier::Create(calib);
  if (!rect_or.ok()) {
    return ReportStatus(cmd, Status::InvalidInput(fmt::format("{}: calibration: {}", args.dataset, rect_or.status().message())));
  }
  const vision::Rectifier& rect = *rect_or;
  const StereoRig& rig = rect.rig();

  const std::size_t n_frames = args.max_frames > 0 ? std::min<std::size_t>(seq.frames.size(), args.max_frames)
                                                   : seq.frames.size();
  const bool has_gt = !seq.ground_truth.empty();
  vision::VoPoseSourceOptions vo_opt;
  vo_opt.odometry.egomotion.seed = DeriveSeed(args.seed, "vo.egomotion");
  if (args.window_keyframes == 0) {
    vo_opt.odometry.window_refinement = false;
  } else if (args.window_keyframes > 0) {
    vo_opt.odometry.window_refinement = true;
    vo_opt.odometry.window_keyframes = args.window_keyframes;
  }
  if (args.keyframe_max_rotation_deg >= 0) vo_opt.odometry.keyframe_max_rotation_deg = args.keyframe_max_rotation_deg;
  if (args.keyframe_min_inliers >= 0) vo_opt.odometry.keyframe_min_inliers = args.keyframe_min_inliers;
  if (args.keyframe_points_from_tracks >= 0) {
    vo_opt.odometry.keyframe_points_from_tracks = args.keyframe_points_from_tracks == 1;
  }
  if (args.max_disparity_px >= 0) {
    vo_opt.odometry.stereo.max_disparity_px = args.max_disparity_px;
    vo_opt.odometry.circular.max_disparity_px = args.max_disparity_px;
  }
  if (const Status vs = vo_opt.Validate(); !vs.ok()) return ReportStatus(cmd, vs);
  if (has_gt) {
    const auto T0 = GroundTruthAt(seq.ground_truth, seq.frames.front().t_ns);
    if (T0) vo_opt.T_W_B_initial = *T0;
  }
  vision::VoPoseSource vo(rig, vo_opt);

  auto staged_or = StagedDirectory::Create(args.out);
  if (!staged_or.ok()) return ReportStatus(cmd, staged_or.status());
  StagedDirectory& staged = *staged_or;

  datasets::Trajectory est, gt_at_frames;
  std::vector<Eigen::Vector3d> cloud;
  std::vector<double> vo_ms, matches, inliers;
  int skipped = 0, degraded = 0;
  std::string frames_csv = "# t_s,mode,degraded,features,circular_matches,reloc_matches,inliers,vo_ms\n";
  for (std::size_t i = 0; i < n_frames; ++i) {
    const datasets::StereoFrame& f = seq.frames[i];
    cv::Mat raw_l, raw_r, left, right;
    Status ls = datasets::LoadGrayImage(f.left, &raw_l);
    if (ls.ok()) ls = datasets::LoadGrayImage(f.right, &raw_r);
    if (ls.ok()) ls = rect.Rectify(raw_l, raw_r, &left, &right);
    if (!ls.ok()) {
      spdlog::warn("asv replay: skipping frame {} (t = {} ns): {}", i, f.t_ns, ls.message());
      ++skipped;
      continue;
    }
    vision::PoseSourceInput in;
    in.t_ns = f.t_ns;
    in.left = left;
    in.right = right;
    auto e = vo.Update(in);
    if (!e.ok()) {
      spdlog::warn("asv replay: skipping frame {} (t = {} ns): {}", i, f.t_ns, e.status().message());
      ++skipped;
      continue;
    }
    const double t_s = NsToSeconds(f.t_ns);
    est.Add(t_s, e->T_W_B);
    if (has_gt) {
      if (auto g = GroundTruthAt(seq.ground_truth, f.t_ns)) gt_at_frames.Add(t_s, *g);
    }
    if (e->degraded) ++degraded;
    vo_ms.push_back(e->timings.total_ms);
    matches.push_back(e->stats.circular_matches + e->stats.reloc_matches);
    inliers.push_back(e->stats.inliers);
    cloud.insert(cloud.end(), e->points_W.begin(), e->points_W.end());
    frames_csv += fmt::format("{:.9f},{},{},{},{},{},{},{:.3f}\n", t_s, e->mode, e->degraded ? 1 : 0,
                              e->stats.features_left, e->stats.circular_matches, e->stats.reloc_matches,
                              e->stats.inliers, e->timings.total_ms);
  }
  if (est.empty()) {
    return ReportStatus(cmd, Status::Failed(fmt::format("{}: no frame could be read", args.dataset)));
  }

  nlohmann::json m;
  m["dataset"] = args.dataset;
  m["format"] = seq.format;
  m["seed"] = args.seed;
  m["frames"] = n_frames;
  m["frames_estimated"] = est.size();
  m["vo_failures"] = vo.vo_failures();
  m["degraded_frames"] = degraded;
  m["skipped_frames"] = skipped;
  m["matches_median"] = Percentile(matches, 0.5);
  m["inliers_median"] = Percentile(inliers, 0.5);
  m["vo_ms_median"] = Percentile(vo_ms, 0.5);
  m["vo_ms_p95"] = Percentile(vo_ms, 0.95);
  m["cloud_points"] = cloud.size();
  m["rectified_input"] = rect.is_identity();
  if (has_gt && gt_at_frames.size() == est.size() && est.size() >= 2) {
    const double path = gt_at_frames.PathLengthM();
    const Transform E = gt_at_frames.T_W_B.back().inverse() * est.T_W_B.back();
    const Transform D = (gt_at_frames.T_W_B.front().inverse() * gt_at_frames.T_W_B.back()).inverse() *
                        (est.T_W_B.front().inverse() * est.T_W_B.back());
    m["path_length_m"] = path;
    m["end_drift_m"] = (gt_at_frames.T_W_B.back().translation() - est.T_W_B.back().translation()).norm();
    m["end_rot_drift_deg"] = RadToDeg(RotationAngle(E));
    m["rel_motion_trans_err_m"] = D.translation().norm();
    m["rel_motion_rot_err_deg"] = RadToDeg(RotationAngle(D));
    if (path > 0) {
      m["end_drift_pct"] = 100.0 * m["end_drift_m"].get<double>() / path;
      m["rot_drift_deg_per_m"] = m["end_rot_drift_deg"].get<double>() / path;
    }
    datasets::TrajectoryEvalOptions eo;
    eo.alignment = datasets::Alignment::kNone;
    eo.rpe.unit = datasets::RpeUnit::kFrames;
    eo.rpe.delta = 1;
    auto ev = datasets::EvaluateTrajectory(gt_at_frames, est, eo);
    if (ev.ok()) {
      m["ate_unaligned_rmse_m"] = ev->ate_m.rmse;
      m["rpe_frame_trans_rmse_m"] = ev->rpe.trans_m.rmse;
      m["rpe_frame_rot_rmse_deg"] = ev->rpe.rot_deg.rmse;
    }
    if (est.size() >= 3) {
      eo.alignment = datasets::Alignment::kSe3;
      auto ea = datasets::EvaluateTrajectory(gt_at_frames, est, eo);
      if (ea.ok()) m["ate_rmse_m"] = ea->ate_m.rmse;
    }
    if (path >= 1.0) {
      eo.alignment = datasets::Alignment::kNone;
      eo.rpe.unit = datasets::RpeUnit::kMeters;
      eo.rpe.delta = 1.0;
      auto er = datasets::EvaluateTrajectory(gt_at_frames, est, eo);
      if (er.ok() && er->has_rpe) {
        m["rpe_1m_trans_rmse_m"] = er->rpe.trans_m.rmse;
        m["rpe_1m_rot_rmse_deg"] = er->rpe.rot_deg.rmse;
        m["rpe_trans_pct"] = er->rpe.trans_pct.mean;
      }
    }
  }

  const fs::path dir = staged.path();
  Status ws = WriteFileAtomic(dir / "trajectory.tum", datasets::FormatTumTrajectory(est));
  if (ws.ok()) ws = WriteFileAtomic(dir / "metrics.json", m.dump(2) + "\n");
  if (ws.ok()) ws = WriteFileAtomic(dir / "frames.csv", frames_csv);
  if (ws.ok()) ws = WriteFileAtomic(dir / "cloud.pcd", FormatPcd(cloud));
  if (ws.ok()) ws = staged.Commit();
  if (!ws.ok()) return ReportStatus(cmd, ws);
  std::printf("%s\n", m.dump().c_str());
  return 0;
}

}  // namespace

void AddReplayCommand(CLI::App& root, CommandTable& table) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* sub = root.add_subcommand("replay", "Stereo VO + Kalman filter over a recorded EuRoC or KITTI sequence");
  sub->add_option("dataset", args->dataset, "Sequence folder (EuRoC: holding mav0/; KITTI: sequences/NN)")->required();
  sub->add_option("--format", args->format, "euroc or kitti")->capture_default_str();
  sub->add_option("--out", args->out, "Output folder (default out/replay-<dataset name>)");
  sub->add_option("--max-frames", args->max_frames, "Process at most N frames (0: all)")->capture_default_str();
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
  sub->add_option("--max-disparity", args->max_disparity_px,
                  "Largest disparity the VO's stereo and circular matching search, px (< 0: the default, 128; "
                  "f b / d is the nearest depth it sees)")
      ->capture_default_str();
  table.Add(sub, [args] {
    ReplayArgs a = *args;
    if (a.out.empty()) {
      fs::path p = fs::path(a.dataset).lexically_normal();
      if (!p.has_filename()) p = p.parent_path();
      a.out = (fs::path("out") / ("replay-" + p.filename().string())).string();
      std::error_code ec;
      fs::create_directories("out", ec);
    }
    return RunReplay(a);
  });
}

}  // namespace asv::app
