// Outputs of a closed-loop run (ARCHITECTURE.md, `asv run`): report.json with the
// paper's figures, the two TUM trajectories, events.jsonl, map.bt, cloud.pcd and
// topdown.png, report.html (report_html.h), and the summary table printed at
// the end.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/core/time.h"
#include "asv/core/vehicle_interface.h"
#include "asv/executive/events.h"
#include "asv/executive/plan_supervisor.h"
#include "closed_loop.h"

namespace asv::datasets {
struct Trajectory;
}
namespace asv::mapping {
class VoxelGrid;
}

namespace asv::app {

// An injected fault and the estimate's position error at its end (NaN when
// the run ended first).
struct FaultRecord {
  std::string kind;
  double start_s = 0.0, duration_s = 0.0;
  double est_error_at_end_m = 0.0;
};

// One control tick of the run, for report.html's time plots (not in
// report.json): the true state's speed, the hull clearance to the nearest
// visible object (m; infinity when none is visible, sim::WorldObservation) and
// the distance between the executive's estimated position and the true one (m).
struct TickSample {
  double t_s = 0.0;
  double speed_mps = 0.0;
  double clearance_m = 0.0;
  double est_error_m = 0.0;
};
TickSample TickSampleOf(SimTimeNs t, const VehicleState& truth, const VehicleState& estimate, double clearance_m);

// One pose-source frame (vision: the VO step; oracle: the motion capture):
// its time (s), VO inliers and the whole step's wall time (ms).
struct PoseFrameSample {
  double t_s = 0.0;
  int inliers = 0;
  double total_ms = 0.0;
};

struct RunRecord {
  std::string scenario, perception, pose, status;
  std::uint64_t seed = 1;
  bool success = false;
  double te_s = 0.0, wall_s = 0.0, lp_m = 0.0;
  int collisions = 0;
  // Clearance (sim/world.h): hull to the nearest surface over the run, over
  // the ticks with a requirement, and the old body-centre figure (centre
  // distance minus kVehicleRadiusM); violation episodes of the requirement.
  double min_clearance_m = 0.0;
  double min_free_flight_clearance_m = 0.0;
  double min_centre_clearance_m = 0.0;
  int clearance_violations = 0;
  std::vector<FaultRecord> faults;
  std::optional<double> goal_error_m, goal_yaw_error_deg;
  bool inspection = false, vision = false;
  std::vector<double> vo_ms;
  int vo_failures = 0;                            // frames without an accepted VO measurement
  std::map<std::string, int> pose_status_counts;  // frames per vision::PoseStatus name
  executive::SupervisorStats stats;
  std::vector<Eigen::Vector3d> executed;  // true positions at the control rate
  std::vector<TickSample> ticks;          // one per control tick, aligned with `executed`
  std::vector<PoseFrameSample> pose_frames;
  std::size_t n_events = 0;
  // Wall-clock seconds per stage of the loop (closed_loop.cc, StageSeconds).
  std::vector<std::pair<std::string, double>> stage_wall_s;
};

// The report as JSON (ARCHITECTURE.md names); the wall-clock fields are
// wall_s, realtime_factor, tp_s, tr_s, tm_s, tpp_s, vo_ms_median, vo_ms_p95.
nlohmann::json ReportJson(const RunRecord& rec, const datasets::Trajectory& gt, const datasets::Trajectory& est);
// One JSON object per line: {"t": seconds, "type": ..., fields...}.
std::string EventsJsonl(const executive::EventLog& log);
// One event's line of events.jsonl, without the newline.
std::string EventJsonLine(const executive::Event& e);

// Writes every output file into `dir` (report.json, the trajectories,
// events.jsonl, map.bt, cloud.pcd, topdown.png, report.html).
Status WriteRunOutputs(const std::filesystem::path& dir, const Scenario& sc, const RunRecord& rec,
                       const executive::EventLog& log, const datasets::Trajectory& gt,
                       const datasets::Trajectory& est, const mapping::VoxelGrid& grid);

// topdown.png: obstacle cubes (shaded by height), planned paths, the executed
// path, reaction points, start and target, in the x-y plane of the bounds.
Status DrawTopDown(const std::filesystem::path& png, const Scenario& sc, const RunRecord& rec,
                   const mapping::VoxelGrid& grid);

// frames/left_<ms>.png for each captured frame (nothing when there is none).
Status WriteCapturedFrames(const std::filesystem::path& dir, const std::vector<CapturedFrame>& frames);

void PrintSummary(const RunRecord& rec, const std::filesystem::path& out_dir);

}  // namespace asv::app
