#include "asv/core/waypoint.h"

#include <charconv>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "asv/core/pose.h"

namespace asv {

namespace {
// The largest coordinate (m) or yaw (degrees) a waypoint takes.
constexpr double kMaxWaypointMagnitude = 1e6;

Result<std::vector<double>> ParseNumbers(std::string_view text) {
  std::vector<double> out;
  std::string s(text);
  size_t start = 0;
  while (start <= s.size()) {
    size_t end = s.find(',', start);
    if (end == std::string::npos) end = s.size();
    std::string item = s.substr(start, end - start);
    try {
      size_t used = 0;
      double v = std::stod(item, &used);
      while (used < item.size() && item[used] == ' ') ++used;
      if (used != item.size() || !std::isfinite(v) || std::abs(v) > kMaxWaypointMagnitude) {
        throw std::invalid_argument(item);
      }
      out.push_back(v);
    } catch (const std::exception&) {
      return Status::InvalidInput(
          fmt::format("'{}' is not a finite number of magnitude at most 1e6 in '{}'", item, text));
    }
    start = end + 1;
  }
  return out;
}
}  // namespace

Result<Waypoint> ParseWaypoint(std::string_view text) {
  auto v = ParseNumbers(text);
  if (!v.ok()) return v.status();
  if (v->size() != 4) {
    return Status::InvalidInput(fmt::format("expected x,y,z,yaw_deg, got '{}'", text));
  }
  Waypoint w;
  w.p = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
  w.yaw_rad = WrapAngle(DegToRad((*v)[3]));
  return w;
}

Result<Eigen::Vector3d> ParseVector3(std::string_view text) {
  auto v = ParseNumbers(text);
  if (!v.ok()) return v.status();
  if (v->size() != 3) return Status::InvalidInput(fmt::format("expected x,y,z, got '{}'", text));
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

double PathLength(const Path& path) {
  double len = 0.0;
  for (size_t i = 1; i < path.size(); ++i) len += (path[i].p - path[i - 1].p).norm();
  return len;
}

}  // namespace asv
