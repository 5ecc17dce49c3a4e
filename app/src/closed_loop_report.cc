#include "closed_loop_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/statistics.h"
#include "asv/core/io.h"
#include "asv/datasets/trajectory.h"
#include "asv/datasets/trajectory_metrics.h"
#include "asv/mapping/map_io.h"
#include "asv/mapping/voxel_grid.h"
#include "json_text.h"
#include "report_html.h"

namespace asv::app {

namespace {

// JSON numbers must be finite.
nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

TickSample TickSampleOf(SimTimeNs t, const VehicleState& truth, const VehicleState& estimate, double clearance_m) {
  return {NsToSeconds(t), truth.v_W.norm(), clearance_m, (estimate.T_W_B.translation() - truth.T_W_B.translation()).norm()};
}

nlohmann::json ReportJson(const RunRecord& r, const datasets::Trajectory& gt, const datasets::Trajectory& est) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["seed"] = r.seed;
  j["perception"] = r.perception;
  j["pose"] = r.pose;
  j["status"] = r.status;
  j["success"] = r.success;
  j["tp_s"] = r.stats.tp_s;
  j["tr_s"] = r.stats.tr_s;
  j["te_s"] = r.te_s;
  j["lp_m"] = r.lp_m;
  j["nr"] = r.stats.nr;
  j["n_brake"] = r.stats.n_brake;
  j["n_escape"] = r.stats.n_escape;
  j["collisions"] = r.collisions;
  j["min_clearance_m"] = Num(r.min_clearance_m);
  j["min_free_flight_clearance_m"] = Num(r.min_free_flight_clearance_m);
  j["min_centre_clearance_m"] = Num(r.min_centre_clearance_m);
  j["clearance_violations"] = r.clearance_violations;
  nlohmann::json faults = nlohmann::json::array();
  nlohmann::json fault_errors = nlohmann::json::array();
  for (const FaultRecord& f : r.faults) {
    faults.push_back({{"kind", f.kind}, {"start_s", f.start_s}, {"duration_s", f.duration_s}});
    fault_errors.push_back(Num(f.est_error_at_end_m));
  }
  j["faults"] = faults;
  j["est_error_at_fault_end_m"] = fault_errors;
  j["goal_error_m"] = r.goal_error_m ? Num(*r.goal_error_m) : nlohmann::json(nullptr);
  j["goal_yaw_error_deg"] = r.goal_yaw_error_deg ? Num(*r.goal_yaw_error_deg) : nlohmann::json(nullptr);
  if (r.inspection) {
    j["tm_s"] = r.stats.tm_s;
    j["tpp_s"] = r.stats.tpp_s;
  }
  if (r.vision) {
    datasets::TrajectoryEvalOptions eo;
    eo.rpe.unit = datasets::RpeUnit::kMeters;
    eo.rpe.delta = 1.0;
    auto ev = datasets::EvaluateTrajectory(gt, est, eo);
    if (ev.ok()) {
      j["ate_rmse_m"] = ev->ate_m.rmse;
      j["rpe_trans_pct"] = ev->has_rpe ? Num(ev->rpe.trans_pct.rmse) : nlohmann::json(nullptr);
    } else {
      j["ate_rmse_m"] = nullptr;
      j["rpe_trans_pct"] = nullptr;
    }
    j["vo_ms_median"] = Percentile(r.vo_ms, 0.5);
    j["vo_ms_p95"] = Percentile(r.vo_ms, 0.95);
    j["vo_failures"] = r.vo_failures;
    j["pose_status_counts"] = r.pose_status_counts;
  }
  j["plans"] = r.stats.plans;
  j["events"] = r.n_events;
  j["wall_s"] = r.wall_s;
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, sec] : r.stage_wall_s) stages[name] = sec;
  j["stage_wall_s"] = stages;
  j["realtime_factor"] = r.te_s / std::max(1e-9, r.wall_s);
  return j;
}

std::string EventJsonLine(const executive::Event& e) {
  nlohmann::json j;
  j["t"] = NsToSeconds(e.t);
  j["type"] = e.type;
  for (const auto& [k, v] : e.fields) {
    std::visit([&](const auto& x) {
      using T = std::decay_t<decltype(x)>;
      if constexpr (std::is_same_v<T, double>) j[k] = Num(x);
      else j[k] = x;
    }, v);
  }
  return JsonText(j);
}

std::string EventsJsonl(const executive::EventLog& log) {
  std::string out;
  for (const auto& e : log.events()) out += EventJsonLine(e) + "\n";
  return out;
}

Status WriteRunOutputs(const std::filesystem::path& dir, const Scenario& sc, const RunRecord& rec,
                       const executive::EventLog& log, const datasets::Trajectory& gt,
                       const datasets::Trajectory& est, const mapping::VoxelGrid& grid) {
  const nlohmann::json report = ReportJson(rec, gt, est);
  ASV_RETURN_IF_ERROR(WriteFileAtomic(dir / "report.json", JsonText(report, 2) + "\n"));
  ASV_RETURN_IF_ERROR(datasets::WriteTumTrajectory(dir / "trajectory_gt.tum", gt));
  ASV_RETURN_IF_ERROR(datasets::WriteTumTrajectory(dir / "trajectory_est.tum", est));
  ASV_RETURN_IF_ERROR(WriteFileAtomic(dir / "events.jsonl", EventsJsonl(log)));
  auto bt = mapping::ExportOctoMapBinary(grid, dir / "map.bt");
  if (!bt.ok()) return bt.status();
  auto pcd = mapping::ExportObstacleCloud(grid, dir / "cloud.pcd");
  if (!pcd.ok()) return pcd.status();
  ASV_RETURN_IF_ERROR(DrawTopDown(dir / "topdown.png", sc, rec, grid));
  return WriteFileAtomic(dir / "report.html", RunReportHtml(sc, rec, log, report, grid));
}

Status WriteCapturedFrames(const std::filesystem::path& dir, const std::vector<CapturedFrame>& frames) {
  if (frames.empty()) return Status::Ok();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::IoError("cannot create " + dir.string() + ": " + ec.message());
  for (const CapturedFrame& f : frames) {
    const auto file = dir / fmt::format("left_{:06d}.png", std::llround(f.t_s * 1000.0));
    if (!cv::imwrite(file.string(), f.left)) return Status::IoError("cannot write " + file.string());
  }
  return Status::Ok();
}

void PrintSummary(const RunRecord& r, const std::filesystem::path& out_dir) {
  std::printf("\n  %-20s %s\n", "scenario", r.scenario.c_str());
  std::printf("  %-20s %s\n", "status", r.status.c_str());
  std::printf("  %-20s %.3f\n", "Tp (s)", r.stats.tp_s);
  std::printf("  %-20s %.3f\n", "Tr (s)", r.stats.tr_s);
  std::printf("  %-20s %.2f\n", "Te (s)", r.te_s);
  std::printf("  %-20s %.2f\n", "Lp (m)", r.lp_m);
  std::printf("  %-20s %d\n", "Nr", r.stats.nr);
  std::printf("  %-20s %d / %d\n", "brakes / escapes", r.stats.n_brake, r.stats.n_escape);
  std::printf("  %-20s %d\n", "collisions", r.collisions);
  std::printf("  %-20s %.3f (hull), %d violation(s)\n", "min clearance (m)", r.min_clearance_m,
              r.clearance_violations);
  if (r.goal_error_m) std::printf("  %-20s %.3f m, %.1f deg\n", "goal error", *r.goal_error_m, *r.goal_yaw_error_deg);
  std::printf("  %-20s %.2f s (x%.1f real time)\n", "wall clock", r.wall_s, r.te_s / std::max(1e-9, r.wall_s));
  std::printf("  %-20s %s\n", "report", (out_dir / "report.json").string().c_str());
}

}  // namespace asv::app
