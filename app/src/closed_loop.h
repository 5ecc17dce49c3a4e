// The closed-loop runner behind `asv run`: wires the simulated world (sim:
// vehicle dynamics, IMU, pop-up obstacles, collisions, clearance), rendering
// and vision or the oracle perception (closed_loop_perception.h), the voxel map
// (mapping) and the executive (task planner, user module, plan supervisor) on
// one simulated clock: the executive and the vehicle's references at the
// control rate (100 Hz), perception and map updates at the camera rate
// (15 Hz), the IMU at its rate (200 Hz). Deterministic for a seed (planning queries are bounded by solve
// counts; see plan_supervisor.h). Writes the run's outputs (report.json,
// trajectories, events.jsonl, map.bt, cloud.pcd, topdown.png) through a staged
// directory, also when the mission fails.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/executive/command_script.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/sim/sensor_faults.h"
#include "asv/vision/pose_source.h"

namespace asv::app {

// Where the map's geometry comes from: the oracle (exact scene geometry revealed
// within the visibility horizon, sim/oracle_perception.h) or vision (the
// rendered stereo rig's VO inliers and stereo cloud).
enum class PerceptionMode { kOracle, kVision };
// Where the executive's pose comes from: motion capture (the true pose with
// noise) or the VO pose source (vision/pose_source.h).
enum class PoseMode { kMocap, kVo };

// The flag and report.json spellings: "oracle" / "vision", "mocap" / "vo".
std::string_view PerceptionModeName(PerceptionMode m);
std::string_view PoseModeName(PoseMode m);
// InvalidInput naming the flag for another spelling.
Result<PerceptionMode> ParsePerceptionMode(std::string_view text);
Result<PoseMode> ParsePoseMode(std::string_view text);

// The longest simulated run, s: --max-time, the times of a commands script and
// the limit derived from the mission (TimeLimitS) are all bounded by it, so no
// input makes a run go on for longer (at the vision loop's measured realtime
// factor of about 4, 6 h simulated is at most 1.5 h wall-clock).
inline constexpr double kMaxSimTimeS = 6 * 3600.0;

struct ClosedLoopOptions {
  Scenario scenario;
  // Where the scenario came from (its file, or its catalogue name): named in
  // Validate()'s messages about it.
  std::string scenario_source;
  std::uint64_t seed = 1;
  PerceptionMode perception = PerceptionMode::kOracle;
  PoseMode pose = PoseMode::kMocap;  // kVo needs kVision
  std::vector<executive::UserCommand> commands;
  bool interactive = false;  // read commands from stdin; paces the loop to real time
  std::filesystem::path out_dir;
  bool force = false;  // replace an existing out_dir (asv run --force)
  // Files the run reads (scenario, commands script): out_dir may never be or
  // contain one of them (StagedDirectory::Create).
  std::vector<std::filesystem::path> input_paths;
  double max_sim_time_s = 0.0;  // <= 0: from the mission (distance / min speed, bounded); <= kMaxSimTimeS
  bool print = true;            // a line per macro-action, the summary table
  // Camera frames to keep (simulated seconds, ascending): at the first camera
  // tick at or after each time, the left image at the true body pose is kept in
  // the result and written to DIR/frames/left_<ms>.png (ms: the tick's time).
  // With the oracle a renderer is created for them (default RenderOptions, the
  // run's render seed, no noise), so the images match a vision run's.
  std::vector<double> capture_times_s;
  // Vision: the map also takes a block-matching cloud of every tracked frame
  // (vision/stereo_cloud.h) besides the VO's inliers.
  bool stereo_cloud = true;
  // Vision: never-observed cubes start kUnknown (rays mark what the camera saw
  // free), so the planner's unknown-cell cost keeps paths in observed space;
  // false: the paper's initially free grid. The oracle's map is always
  // initially free (it reveals the geometry within its horizon).
  bool unknown_space = true;
  // The simulated IMU's samples since the previous camera frame go to the pose
  // source (vision::PoseSourceInput::imu); false: none (the VO source keeps
  // its constant-velocity filter).
  bool imu = true;
  // The clearance contract: in the free-flight modes the hull keeps
  // min(segment md, clearance_cap_m) from every true surface (metres; one map
  // cube: the map locates a surface to within its resolution).
  double clearance_cap_m = 0.10;
  // Injected sensor faults (camera blackouts), in any order.
  std::vector<sim::SensorFault> faults;
  Status Validate() const;
};

struct CapturedFrame {
  double t_s = 0.0;  // simulated time of the camera tick
  cv::Mat left;      // CV_8UC1, the rig's left camera
};

// The mission's outcome: kSucceeded when the goal was achieved without a
// collision (report.json's `success`).
enum class MissionStatus { kSucceeded, kFailed };

struct ClosedLoopResult {
  MissionStatus status = MissionStatus::kFailed;
  std::string message;  // "success" or why not (report.json's `status`)
  double te_s = 0.0;
  double realtime_factor = 0.0;
  std::filesystem::path out_dir;
  std::vector<CapturedFrame> frames;  // one per capture time reached
};

// Runs the mission. Bad options are InvalidInput (exit 2, nothing written); a
// mission that fails returns ok with status kFailed (the report is written).
// The simulated time limit of a run, s: --max-time when given, else from the
// mission's length at its maximum speed (120 s + 4 x length / v_max, plus the
// last command's time), generously; at most kMaxSimTimeS.
double TimeLimitS(const ClosedLoopOptions& o);

// The vision loop's turn rate limit, rad/s (the executive's max_yaw_rate,
// the peak of a turn's quintic profile): 2.9 degrees per frame at 15 Hz, the
// turn per frame the stereo odometry is built to track (3 degrees) with a
// margin. A turn of 90 degrees takes 1.875 x (pi / 2) / 0.75 = 3.9 s.
inline constexpr double kVisionMaxYawRate = 0.75;

// How far past the scenario's bounds obstacles count in the closed loop's
// distance field, metres: the bounding sphere (0.354 m) plus the largest
// clearance a decision asks of it (the planner's, the segment constraints',
// the stop distance) fits in it.
inline constexpr double kDistanceClipMarginM = 1.0;

// The closed loop's map: the paper's inlier-count grid, 0.10 m cubes;
// initially free, or unknown for vision with unknown_space. The distance
// field is clipped to the bounds widened by kDistanceClipMarginM on the sides
// and the top (a room's walls stand just outside its bounds: only obstacles
// inside the clip box count), not below (a ground plane at the bounds' floor
// costs its halo above the ground only).
mapping::VoxelGridOptions ClosedLoopMapOptions(const ClosedLoopOptions& o);

Result<ClosedLoopResult> RunClosedLoop(const ClosedLoopOptions& options);

// The VO pose source's options of a vision run (`--pose vo`) in scenario sc
// with the rectified rig, starting at the body pose T_W_B_start: hold on a
// lost frame, a disparity range that reaches the mission's nearest surface
// (a visual or physical inspection's standoff), the speed gate of the
// missions' limits.
vision::VoPoseSourceOptions ClosedLoopVoOptions(const Scenario& sc, const StereoRig& rig,
                                               const Transform& T_W_B_start);

}  // namespace asv::app
