// The perception stage of the closed loop (closed_loop.h): at every camera
// tick, the pose estimate and the map's new content.
//
// - Vision (`--perception vision`): the stereo renderer draws the rig's images
//   at the true body pose; the pose source (VO, or mocap) and the map insertion
//   of the VO inliers and the block-matching cloud run on a second thread on
//   the PREVIOUS frame while this thread renders the current one. The estimate
//   therefore arrives one camera period late, always the same way, so a run is
//   deterministic; nothing else touches the grid or the pose source until the
//   worker has returned. A camera blackout (sim/sensor_faults.h) replaces both
//   images by black ones of the same size.
//   With a map that keeps unknown space, the body's own space is observed free
//   too (mapping/body_clearing.h): at a hovering start, the volume the vehicle turns
//   in on the spot (kStartTurnRadiusM, kStartTurnHalfHeightM: the operator
//   launches it where nothing lies within 0.50 m horizontally and 0.20 m
//   vertically of its centre), and at every measured pose the body's box
//   less kBodyClearInsetM. Near an Inspect or GoTo target, lone obstacle cubes
//   (a stereo mismatch in observed-free space, mapping/lone_cubes.h) are
//   discarded after every insertion (kTargetLoneCubeRadiusM).
// - Oracle (`--perception oracle`): the mocap pose of the current frame; the
//   scenario's true geometry within the visibility horizon is set in the map
//   in batches of travel (sim/oracle_perception.h).
// Every frame carries the IMU samples since the previous frame.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "asv/core/imu.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/vision/pose_source.h"
#include "closed_loop.h"

namespace asv::mapping {
class VoxelGrid;
}

namespace asv::app {

// The cylinder about the start pose cleared at the start: the body's corners
// reach 0.354 m, and a cube one of them enters has its centre within half a
// cube's diagonal (0.071 m) of it; vertically the body's half height (0.10 m)
// and half a cube.
inline constexpr double kStartTurnRadiusM = 0.43;
inline constexpr double kStartTurnHalfHeightM = 0.15;
// The body's box at a measured pose is cleared less this on each side (the
// estimate's error, about 1-2 cm in the closed loop).
inline constexpr double kBodyClearInsetM = 0.02;
// Around an Inspect or GoTo target, lone obstacle cubes (mapping/lone_cubes.h)
// whose centre lies within this are discarded after every insertion: the
// operator's target keeps the hull's bounding sphere (kVehicleRadiusM) off
// every surface (a closer one is refused before the flight), and a cube whose
// box comes within the planner's goal clearance (0.369 m) has its centre
// within that plus half a cube's diagonal (0.087 m).
inline constexpr double kTargetLoneCubeRadiusM = 0.46;

// What one camera tick produced.
struct PerceptionFrame {
  // The estimate that became available at this tick (vision: of the previous
  // frame; none at the first), and the true body pose at its frame.
  std::optional<vision::PoseEstimate> est;
  Transform T_W_B_true_of_est = Transform::Identity();
  // The estimate may move the vehicle's frame of reference (EstimatedVehicle):
  // vision only with a pose usable for control (measured, or a short inertial
  // propagation); otherwise the vehicle holds on its last good one.
  bool steer = false;
  // The ground-truth trajectory's sample of this tick (vision: the previous frame).
  std::optional<std::pair<double, Transform>> gt;
  std::optional<CapturedFrame> captured;  // when asked to capture
  // Lone obstacle cubes near the mission's target discarded after this
  // frame's insertion (vision; mapping/lone_cubes.h).
  std::size_t lone_cubes_discarded = 0;
};

// Wall-clock seconds of the stage (report.json stage_wall_s).
struct PerceptionTimings {
  double render = 0, wait = 0, worker = 0, worker_cloud = 0, worker_insert = 0, oracle_map = 0;
};

class PerceptionStage {
 public:
  // The renderer (vision, or any run that captures frames), the oracle or the
  // mapping cloud, and the pose source of the options. `grid` must outlive the stage.
  static Result<std::unique_ptr<PerceptionStage>> Create(const ClosedLoopOptions& options,
                                                         const Transform& T_W_B_start, mapping::VoxelGrid* grid);
  ~PerceptionStage();

  // True when a camera tick falls at t (15 Hz on the simulated clock).
  bool Due(SimTimeNs t) const { return t >= next_frame_; }
  // The camera tick at t: images (unless oracle), the pose source's estimate,
  // the map insertion of measured points. `odometer` is the true distance
  // flown (the grid's hover guard); `imu` the samples since the last tick.
  Result<PerceptionFrame> Frame(SimTimeNs t, const Transform& T_W_B_true, double odometer,
                                std::vector<ImuSample> imu, bool black, bool capture);
  // After Frame: the oracle's map update at the true position (no-op with vision).
  void UpdateOracleMap(const Eigen::Vector3d& p_true);
  // Ends the tick: the next camera tick's time.
  void Advance();

  // A pop-up object became visible: in the rendered images and in the oracle's map.
  void ShowObject(std::size_t object);

  const PerceptionTimings& timings() const { return timings_; }

 private:
  PerceptionStage(const ClosedLoopOptions& options, mapping::VoxelGrid* grid);
  Result<PerceptionFrame> VisionFrame(vision::PoseSourceInput in, double odometer, bool black, bool capture);
  Result<PerceptionFrame> OracleFrame(vision::PoseSourceInput in, bool capture);
  Result<vision::PoseEstimate> VisionWork(const vision::PoseSourceInput& frame, double odometer);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  const ClosedLoopOptions& options_;
  mapping::VoxelGrid* grid_;
  std::int64_t frame_ = 0;
  SimTimeNs next_frame_ = 0;
  PerceptionTimings timings_;
};

}  // namespace asv::app
