// The replay pipeline (see replay_pipeline.h).
#include "replay_pipeline.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "asv/core/io.h"
#include "asv/core/log.h"
#include "asv/core/statistics.h"
#include "asv/datasets/euroc.h"
#include "asv/datasets/euroc_imu.h"
#include "asv/datasets/kitti.h"
#include "asv/datasets/trajectory_metrics.h"
#include "asv/vision/dataset_calibration.h"
#include "asv/vision/rectification.h"
#include "asv/mapping/voxel_grid.h"
#include "json_text.h"
#include "progress_line.h"
#include "voxel_map_files.h"

namespace asv::app {
namespace {

namespace fs = std::filesystem;

std::string FormatPcd(const std::vector<Eigen::Vector3d>& pts) {
  std::string s = fmt::format(
      "# .PCD v0.7 - triangulated VO inliers, world frame (metres)\nVERSION 0.7\nFIELDS x y z\n"
      "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA ascii\n",
      pts.size(), pts.size());
  for (const auto& p : pts) s += fmt::format("{:.4f} {:.4f} {:.4f}\n", p.x(), p.y(), p.z());
  return s;
}

ReplaySummary Fail(ReplayStatus status, Status error) {
  ReplaySummary r;
  r.status = status;
  r.error = std::move(error);
  return r;
}

vision::VoPoseSourceOptions MakeVoOptions(const ReplayOptions& o) {
  vision::VoPoseSourceOptions vo;
  vo.odometry.egomotion.seed = DeriveSeed(o.seed, "vo.egomotion");
  if (o.window_keyframes == 0) {
    vo.odometry.window_refinement = false;
  } else if (o.window_keyframes > 0) {
    vo.odometry.window_refinement = true;
    vo.odometry.window_keyframes = o.window_keyframes;
  }
  if (o.keyframe_max_rotation_deg >= 0) vo.odometry.keyframe_max_rotation_deg = o.keyframe_max_rotation_deg;
  if (o.keyframe_min_inliers >= 0) vo.odometry.keyframe_min_inliers = o.keyframe_min_inliers;
  if (o.keyframe_points_from_tracks >= 0) vo.odometry.keyframe_points_from_tracks = o.keyframe_points_from_tracks == 1;
  if (o.max_disparity_px >= 0) {
    vo.odometry.stereo.max_disparity_px = o.max_disparity_px;
    vo.odometry.circular.max_disparity_px = o.max_disparity_px;
  }
  vo.use_imu = o.use_imu;
  return vo;
}

// What the frame loop produced.
struct FrameLoopOutput {
  datasets::Trajectory est, gt_at_frames;
  std::vector<Eigen::Vector3d> cloud;
  std::vector<int> cloud_counts;                 // cloud points per estimated frame
  std::vector<Eigen::Vector3d> camera_origins_W;  // per estimated frame
  std::vector<double> vo_ms, matches, inliers;
  std::map<std::string, int> status_counts;  // by FrameStatusName
  std::map<std::string, int> vo_status_counts;  // by the pose source's status (inertial frames too)
  mapping::InsertStats map_insert;  // summed over the frames (time_ms: the insertion time)
  int skipped = 0, degraded = 0, inertial = 0, imu_samples = 0;
  std::string first_read_error;  // the first frame that could not be read or rectified (names the file)
  std::string frames_csv = "# t_s,mode,degraded,features,circular_matches,reloc_matches,inliers,vo_ms,status\n";
};

void RunFrames(const datasets::StereoSequence& seq, const vision::Rectifier& rect,
               const std::vector<ImuSample>& imu, std::size_t n_frames, vision::VoPoseSource* vo,
               mapping::VoxelGrid* grid, ProgressLine* progress, FrameLoopOutput* o) {
  const bool has_gt = !seq.ground_truth.empty();
  std::size_t imu_i = 0;
  for (std::size_t i = 0; i < n_frames; ++i) {
    progress->Update(static_cast<int>(i));
    const datasets::StereoFrame& f = seq.frames[i];
    vision::PoseSourceInput in;
    in.t_ns = f.t_ns;
    // Samples since the previous frame (before the first frame only the last
    // one, the reading held from there).
    while (imu_i < imu.size() && imu[imu_i].t <= f.t_ns) {
      if (i > 0 || imu_i + 1 == imu.size() || imu[imu_i + 1].t > f.t_ns) in.imu.push_back(imu[imu_i]);
      ++imu_i;
    }
    cv::Mat raw_l, raw_r;
    Status ls = datasets::LoadGrayImage(f.left, &raw_l);
    if (ls.ok()) ls = datasets::LoadGrayImage(f.right, &raw_r);
    if (ls.ok()) ls = rect.Rectify(raw_l, raw_r, &in.left, &in.right);
    if (!ls.ok()) {
      // The samples stay for the next frame that is read.
      spdlog::warn("asv replay: skipping frame {} (t = {} ns): {}", i, f.t_ns, ls.message());
      ++o->skipped;
      if (o->first_read_error.empty()) o->first_read_error = ls.message();
      imu_i -= in.imu.size();
      continue;
    }
    o->imu_samples += static_cast<int>(in.imu.size());
    auto e = vo->Update(in);
    if (!e.ok()) {
      spdlog::warn("asv replay: skipping frame {} (t = {} ns): {}", i, f.t_ns, e.status().message());
      ++o->skipped;
      continue;
    }
    const double t_s = NsToSeconds(f.t_ns);
    o->est.Add(t_s, e->T_W_B);
    if (has_gt) {
      if (auto g = datasets::InterpolatePose(seq.ground_truth, f.t_ns)) o->gt_at_frames.Add(t_s, *g);
    }
    if (e->degraded) ++o->degraded;
    if (e->inertial_only) ++o->inertial;
    const char* status = FrameStatusName(*e);
    ++o->status_counts[status];
    ++o->vo_status_counts[vision::ToString(e->status)];
    o->vo_ms.push_back(e->timings.total_ms);
    o->matches.push_back(e->stats.circular_matches + e->stats.reloc_matches);
    o->inliers.push_back(e->stats.inliers);
    o->cloud.insert(o->cloud.end(), e->points_W.begin(), e->points_W.end());
    o->cloud_counts.push_back(static_cast<int>(e->points_W.size()));
    o->camera_origins_W.push_back(e->camera_origin_W);
    if (!e->points_W.empty()) {
      const mapping::InsertStats st = grid->InsertPoints(e->points_W, e->camera_origin_W, f.t_ns, 0.0);
      o->map_insert.points += st.points;
      o->map_insert.skipped_nonfinite += st.skipped_nonfinite;
      o->map_insert.skipped_range += st.skipped_range;
      o->map_insert.counted += st.counted;
      o->map_insert.time_ms += st.time_ms;
    }
    o->frames_csv += fmt::format("{:.9f},{},{},{},{},{},{},{:.3f},{}\n", t_s, e->mode, e->degraded ? 1 : 0,
                                 e->stats.features_left, e->stats.circular_matches, e->stats.reloc_matches,
                                 e->stats.inliers, e->timings.total_ms, status);
  }
}

// Accuracy figures against the ground truth at the estimated frames.
void AddAccuracy(const datasets::Trajectory& gt, const datasets::Trajectory& est, nlohmann::json* m_out) {
  nlohmann::json& m = *m_out;
  const double path = gt.PathLengthM();
  const Transform E = gt.T_W_B.back().inverse() * est.T_W_B.back();
  const Transform D = (gt.T_W_B.front().inverse() * gt.T_W_B.back()).inverse() *
                      (est.T_W_B.front().inverse() * est.T_W_B.back());
  m["path_length_m"] = path;
  m["end_drift_m"] = (gt.T_W_B.back().translation() - est.T_W_B.back().translation()).norm();
  m["end_rot_drift_deg"] = RadToDeg(RotationAngle(E));
  m["rel_motion_trans_err_m"] = D.translation().norm();
  m["rel_motion_rot_err_deg"] = RadToDeg(RotationAngle(D));
  if (path > 0) {
    m["end_drift_pct"] = 100.0 * m["end_drift_m"].get<double>() / path;
    m["rot_drift_deg_per_m"] = m["end_rot_drift_deg"].get<double>() / path;
  }
  const datasets::KittiSegmentErrors kitti = datasets::ComputeKittiSegmentErrors(gt.T_W_B, est.T_W_B);
  if (kitti.segments > 0) {
    m["kitti_t_rel_pct"] = kitti.t_rel_pct;
    m["kitti_r_rel_deg_per_100m"] = kitti.r_rel_deg_per_100m;
    m["kitti_segments"] = kitti.segments;
    m["kitti_segment_lengths_m"] = kitti.lengths_m;
  }
  datasets::TrajectoryEvalOptions eo;
  eo.alignment = datasets::Alignment::kNone;
  eo.rpe.unit = datasets::RpeUnit::kFrames;
  eo.rpe.delta = 1;
  auto ev = datasets::EvaluateTrajectory(gt, est, eo);
  if (ev.ok()) {
    m["ate_unaligned_rmse_m"] = ev->ate_m.rmse;
    m["rpe_frame_trans_rmse_m"] = ev->rpe.trans_m.rmse;
    m["rpe_frame_rot_rmse_deg"] = ev->rpe.rot_deg.rmse;
  }
  if (est.size() >= 3) {
    eo.alignment = datasets::Alignment::kSe3;
    auto ea = datasets::EvaluateTrajectory(gt, est, eo);
    if (ea.ok()) m["ate_rmse_m"] = ea->ate_m.rmse;
  }
  if (path >= 1.0) {
    eo.alignment = datasets::Alignment::kNone;
    eo.rpe.unit = datasets::RpeUnit::kMeters;
    eo.rpe.delta = 1.0;
    auto er = datasets::EvaluateTrajectory(gt, est, eo);
    if (er.ok() && er->has_rpe) {
      m["rpe_1m_trans_rmse_m"] = er->rpe.trans_m.rmse;
      m["rpe_1m_rot_rmse_deg"] = er->rpe.rot_deg.rmse;
      m["rpe_trans_pct"] = er->rpe.trans_pct.mean;
    }
  }
}

}  // namespace

mapping::VoxelGridOptions MapOptions(const ReplayOptions& o) {
  mapping::VoxelGridOptions g;
  g.resolution_m = o.map_resolution_m;
  g.max_range_m = o.map_max_range_m;
  g.obstacle_threshold = 1;
  g.initial_state = mapping::CellState::kUnknown;
  g.ray_clearing = true;
  g.update_distance_field = false;  // the distance field is not exported
  g.max_distance_m = 0.5;
  return g;
}

Status ReplayOptions::Validate() const {
  if (dataset.empty()) return Status::InvalidInput("replay: no dataset given");
  if (format != "euroc" && format != "kitti") {
    return Status::InvalidInput(fmt::format("--format must be euroc or kitti, got '{}'", format));
  }
  if (out.empty()) return Status::InvalidInput("replay: no output folder given");
  if (max_frames < 0) return Status::InvalidInput("--max-frames must be >= 0");
  if (Status s = MapOptions(*this).Validate(); !s.ok()) {
    return Status::InvalidInput(fmt::format("--resolution / --max-range: {}", s.message()));
  }
  if (window_keyframes == 1 || window_keyframes < -1) {
    return Status::InvalidInput("--window-keyframes must be -1, 0 or >= 2");
  }
  return Status::Ok();
}

const char* ToString(ReplayStatus s) {
  switch (s) {
    case ReplayStatus::kCompleted: return "completed";
    case ReplayStatus::kInvalidInput: return "invalid_input";
    case ReplayStatus::kNoFrames: return "no_frames";
    case ReplayStatus::kIoError: return "io_error";
  }
  return "?";
}

const char* FrameStatusName(const vision::PoseEstimate& e) {
  return e.inertial_only ? "inertial" : vision::ToString(e.status);
}

Result<ReplayInput> OpenReplayDataset(const ReplayOptions& opt) {
  auto seq_or = opt.format == "euroc" ? datasets::ReadEuroc(opt.dataset) : datasets::ReadKittiOdometry(opt.dataset);
  // Every reader failure is bad input here (missing folder, calibration, csv).
  if (!seq_or.ok()) return Status::InvalidInput(seq_or.status().message());
  if (seq_or->frames.empty()) {
    return Status::InvalidInput(fmt::format("{}: the sequence has no stereo frames", opt.dataset));
  }
  std::vector<ImuSample> imu;
  if (opt.use_imu && seq_or->format == "euroc") {
    auto imu_or = datasets::ReadEurocImu(opt.dataset);
    if (imu_or.ok()) {
      imu = std::move(imu_or->samples);
    } else if (imu_or.status().code() != StatusCode::kNotFound) {
      return Status::InvalidInput(imu_or.status().message());
    }
  }
  const fs::path cam_dir(opt.dataset);
  auto c0 = vision::FromDatasetCalibration(seq_or->cam0, (cam_dir / "cam0 calibration").string());
  if (!c0.ok()) return c0.status();
  auto c1 = vision::FromDatasetCalibration(seq_or->cam1, (cam_dir / "cam1 calibration").string());
  if (!c1.ok()) return c1.status();
  auto rect_or = vision::Rectifier::Create(vision::StereoCalibration{*c0, *c1});
  if (!rect_or.ok()) {
    return Status::InvalidInput(fmt::format("{}: calibration: {}", opt.dataset, rect_or.status().message()));
  }
  return ReplayInput{std::move(seq_or).value(), std::move(rect_or).value(), std::move(imu)};
}

ReplaySummary RunReplayPipeline(const ReplayOptions& opt) {
  if (Status s = opt.Validate(); !s.ok()) return Fail(ReplayStatus::kInvalidInput, s);
  auto input = OpenReplayDataset(opt);
  if (!input.ok()) return Fail(ReplayStatus::kInvalidInput, input.status());
  const datasets::StereoSequence& seq = input->seq;
  const std::vector<ImuSample>& imu = input->imu;
  const vision::Rectifier& rect = input->rect;
  if (seq.times_assumed) spdlog::warn("asv replay: {}: no times.txt, frames taken at 10 Hz", opt.dataset);

  const std::size_t n_frames = opt.max_frames > 0 ? std::min<std::size_t>(seq.frames.size(), opt.max_frames)
                                                  : seq.frames.size();
  vision::VoPoseSourceOptions vo_opt = MakeVoOptions(opt);
  if (Status vs = vo_opt.Validate(); !vs.ok()) return Fail(ReplayStatus::kInvalidInput, vs);
  if (auto T0 = datasets::InterpolatePose(seq.ground_truth, seq.frames.front().t_ns)) vo_opt.T_W_B_initial = *T0;
  vision::VoPoseSource vo(rect.rig(), vo_opt);

  auto staged_or = StagedDirectory::Create(opt.out, opt.force, {opt.dataset});
  if (!staged_or.ok()) {
    return Fail(staged_or.status().code() == StatusCode::kInvalidInput ? ReplayStatus::kInvalidInput
                                                                         : ReplayStatus::kIoError,
                staged_or.status());
  }
  StagedDirectory& staged = *staged_or;

  FrameLoopOutput o;
  mapping::VoxelGrid grid(MapOptions(opt));
  ProgressLine progress(stderr, ProgressStyleFor(stderr, opt.quiet), "asv replay", static_cast<int>(n_frames));
  RunFrames(seq, rect, imu, n_frames, &vo, &grid, &progress, &o);
  progress.Finish(static_cast<int>(n_frames));
  if (o.est.empty() && !o.first_read_error.empty() && o.skipped == static_cast<int>(n_frames)) {
    // Not one frame could be read: the dataset is bad input (exit 2), the first failure names its file.
    return Fail(ReplayStatus::kInvalidInput,
                Status::InvalidInput(fmt::format("{}: no frame could be read; the first: {}", opt.dataset,
                                                 o.first_read_error)));
  }
  if (o.est.empty()) {
    return Fail(ReplayStatus::kNoFrames, Status::Failed(fmt::format("{}: no frame could be read", opt.dataset)));
  }

  ReplaySummary r;
  nlohmann::json& m = r.metrics;
  m["dataset"] = opt.dataset;
  m["format"] = seq.format;
  m["seed"] = opt.seed;
  m["frames"] = n_frames;
  m["frames_estimated"] = o.est.size();
  m["vo_failures"] = vo.vo_failures();
  m["degraded_frames"] = o.degraded;
  m["skipped_frames"] = o.skipped;
  m["imu"] = vo.inertial();
  m["imu_samples"] = o.imu_samples;
  m["inertial_frames"] = o.inertial;
  m["status_counts"] = o.status_counts;
  for (const char* s : {"tracked", "relocalised", "reinitialised", "lost"}) {
    const auto it = o.vo_status_counts.find(s);
    m[fmt::format("{}_frames", s)] = it == o.vo_status_counts.end() ? 0 : it->second;
  }
  m["matches_median"] = Percentile(o.matches, 0.5);
  m["inliers_median"] = Percentile(o.inliers, 0.5);
  m["vo_ms_median"] = Percentile(o.vo_ms, 0.5);
  m["vo_ms_p95"] = Percentile(o.vo_ms, 0.95);
  m["cloud_points"] = o.cloud.size();
  m["rectified_input"] = rect.is_identity();
  m["times_assumed_10hz"] = seq.times_assumed;
  if (!seq.ground_truth.empty() && o.gt_at_frames.size() == o.est.size() && o.est.size() >= 2) {
    AddAccuracy(o.gt_at_frames, o.est, &m);
  }

  const fs::path dir = staged.path();
  Status ws = WriteFileAtomic(dir / "trajectory.tum", datasets::FormatTumTrajectory(o.est));
  if (ws.ok()) ws = WriteFileAtomic(dir / "metrics.json", JsonText(m, 2) + "\n");
  if (ws.ok()) ws = WriteFileAtomic(dir / "frames.csv", o.frames_csv);
  if (ws.ok()) ws = WriteFileAtomic(dir / "cloud.pcd", FormatPcd(o.cloud));
  if (ws.ok()) {
    auto map_stats = WriteVoxelMapFiles(grid, dir, ObstacleCloudFile::kSkip);
    if (map_stats.ok()) {
      nlohmann::json& j = *map_stats;
      j["points"] = o.map_insert.points;
      j["skipped_nonfinite"] = o.map_insert.skipped_nonfinite;
      j["skipped_range"] = o.map_insert.skipped_range;
      j["insert_ms"] = o.map_insert.time_ms;
      j["frames"] = o.est.size();
      ws = WriteFileAtomic(dir / "stats.json", JsonText(j, 2) + "\n");
    } else {
      ws = map_stats.status();
    }
  }
  if (ws.ok()) ws = staged.Commit();
  if (!ws.ok()) return Fail(ReplayStatus::kIoError, ws);
  r.status = ReplayStatus::kCompleted;
  r.error = Status::Ok();
  r.trajectory = std::move(o.est);
  r.cloud_counts = std::move(o.cloud_counts);
  r.camera_origins_W = std::move(o.camera_origins_W);
  r.used_imu = vo.inertial();
  r.frames = static_cast<int>(n_frames);
  r.skipped_frames = o.skipped;
  return r;
}

}  // namespace asv::app
