// A path waypoint (x, y, z, yaw) as in section 1.2 of the paper. World frame,
// metres; yaw in radians inside the code, degrees on the command line.
#pragma once

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"

namespace asv {

struct Waypoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

using Path = std::vector<Waypoint>;

// Parses "x,y,z,yaw_deg" (yaw in degrees, as the command line takes it); every
// value finite and at most 1e6 in magnitude.
Result<Waypoint> ParseWaypoint(std::string_view text);
// Parses "x,y,z" (or with `allow_yaw`, optionally a fourth value in degrees).
Result<Eigen::Vector3d> ParseVector3(std::string_view text);

// Length of the polyline through the waypoints' positions, metres.
double PathLength(const Path& path);

}  // namespace asv
