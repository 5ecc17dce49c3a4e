#include "asv/executive/path_monitor.h"

#include <algorithm>
#include <cstdio>

namespace asv::executive {

Status PathMonitorOptions::Validate() const {
  if (!(clearance_m >= 0) || !(min_mean_speed_mps > 0))
    return Status::InvalidInput("path monitor: clearance must be >= 0 and the speed floor > 0");
  return Status::Ok();
}

PathMonitor::PathMonitor(PathMonitorOptions options) : options_(options) {
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
}

void PathMonitor::SetPath(std::vector<Eigen::Vector3d> waypoints_W, double v_mean_mps) {
  path_ = std::move(waypoints_W);
  v_mean_mps_ = v_mean_mps;
  next_ = 0;
}

std::optional<PathEvent> PathMonitor::CheckDeviation(const VehicleState& state, const Reference& ref,
                                                     const ModeSpec& spec) const {
  const double dev = (state.T_W_B.translation() - ref.p_W).norm();
  if (dev <= spec.tracking_tolerance_m) return std::nullopt;
  PathEvent e;
  e.kind = PathEventKind::kDeviation;
  e.deviation_m = dev;
  e.tolerance_m = spec.tracking_tolerance_m;
  char b[160];
  std::snprintf(b, sizeof(b), "deviation %.3f m > tolerance %.3f m of mode %s", dev, spec.tracking_tolerance_m,
                std::string(ControlModeName(state.mode)).c_str());
  e.message = b;
  return e;
}

std::optional<PathEvent> PathMonitor::CheckObstacles(const mapping::VoxelGrid& map,
                                                     const Eigen::Vector3d& p_W) const {
  if (next_ >= path_.size()) return std::nullopt;
  std::vector<Eigen::Vector3d> rest;
  rest.reserve(path_.size() - next_ + 1);
  rest.push_back(p_W);
  rest.insert(rest.end(), path_.begin() + static_cast<long>(next_), path_.end());
  const auto hit = map.FirstObstacleAlong(rest, options_.clearance_m);
  if (!hit) return std::nullopt;
  PathEvent e;
  e.kind = PathEventKind::kObstacleOnPath;
  e.q_obs = hit->q_obs;
  e.d_obs_m = hit->distance_along_m;
  e.t_ttc_s = e.d_obs_m / std::max(v_mean_mps_, options_.min_mean_speed_mps);
  e.waypoint_index = next_ + hit->segment;
  char b[200];
  std::snprintf(b, sizeof(b), "obstacle on the path at (%.2f, %.2f, %.2f), d_obs %.2f m, t_ttc %.2f s",
                e.q_obs.x(), e.q_obs.y(), e.q_obs.z(), e.d_obs_m, e.t_ttc_s);
  e.message = b;
  return e;
}

}  // namespace asv::executive
