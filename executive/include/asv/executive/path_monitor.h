// Path monitor (paper, section 1.4: the PM "checks for trajectory deviations and
// unexpected obstacles" and can interrupt the plan supervisor). Two checks, both
// pure functions of their inputs, called by the owner each control tick:
//  - deviation: the vehicle is farther from its reference than the current
//    mode's tracking tolerance (control manager ModeSpec);
//  - obstacle on the rest of the path: after a map update, the first point of
//    the remaining path (from the vehicle's position through the remaining
//    waypoints) that comes closer than the clearance to an obstacle cube of the
//    mapping module's VoxelGrid: q_obs, d_obs (path length to it) and
//    t_ttc = d_obs / v_mean, the inputs of the planner's brake / escape / replan
//    policy (section 1.2, T_b and T_e).
// World frame, metres, seconds.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/vehicle_interface.h"
#include "asv/executive/control_manager.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::executive {

enum class PathEventKind { kDeviation, kObstacleOnPath };

struct PathEvent {
  PathEventKind kind = PathEventKind::kDeviation;
  std::string message;
  // kDeviation
  double deviation_m = 0.0;
  double tolerance_m = 0.0;
  // kObstacleOnPath
  Eigen::Vector3d q_obs = Eigen::Vector3d::Zero();  // first path point closer than the clearance
  double d_obs_m = 0.0;     // path length from the vehicle to q_obs
  double t_ttc_s = 0.0;     // d_obs / v_mean
  std::size_t waypoint_index = 0;  // q_obs lies on the segment ending at remaining waypoint this index
};

struct PathMonitorOptions {
  // Clearance the path must keep from obstacle cube centres, metres: the
  // vehicle's horizontal half-diagonal (0.354 m for 0.50 x 0.50) plus half a cube.
  double clearance_m = 0.40;
  double min_mean_speed_mps = 0.02;  // v_mean floor for t_ttc (a hovering vehicle)
  Status Validate() const;
};

class PathMonitor {
 public:
  explicit PathMonitor(PathMonitorOptions options = {});

  // The path being followed (waypoints after the start) and its mean speed
  // (path length / trajectory duration), m/s.
  void SetPath(std::vector<Eigen::Vector3d> waypoints_W, double v_mean_mps);
  // Marks waypoints before `index` as passed (the remaining path starts at index).
  void SetNextWaypoint(std::size_t index) { next_ = std::min(index, path_.size()); }
  std::size_t next_waypoint() const { return next_; }
  const std::vector<Eigen::Vector3d>& path() const { return path_; }

  // Deviation event when |p - p_ref| > spec.tracking_tolerance_m.
  std::optional<PathEvent> CheckDeviation(const VehicleState& state, const Reference& ref,
                                          const ModeSpec& spec) const;
  // Obstacle event for the remaining path from p_W (the vehicle's position).
  std::optional<PathEvent> CheckObstacles(const mapping::VoxelGrid& map, const Eigen::Vector3d& p_W) const;

 private:
  PathMonitorOptions options_;
  std::vector<Eigen::Vector3d> path_;
  double v_mean_mps_ = 0.0;
  std::size_t next_ = 0;
};

}  // namespace asv::executive
