#include "micro_action.h"

#include <cmath>

namespace asv::executive {

MicroSpec HoldMicro(const std::string& name, ControlMode mode, double s, double force_N) {
  MicroSpec m;
  m.kind = MicroKind::kHold;
  m.name = name;
  m.mode = mode;
  m.hold_s = s;
  m.contact_force_N = force_N;
  return m;
}

MicroSpec StraightMicro(const std::string& name, ControlMode mode, const Eigen::Vector3d& p, double yaw_rad,
                        double speed_mps, double force_N) {
  MicroSpec m;
  m.kind = MicroKind::kTrajectory;
  m.name = name;
  m.mode = mode;
  m.points = {p};
  m.yaws = {yaw_rad};
  m.speed_mps = speed_mps;
  m.contact_force_N = force_N;
  return m;
}

MicroSpec PrimitiveMicro(const std::string& name, const MicroAction& a) {
  MicroSpec m;
  m.kind = MicroKind::kPrimitive;
  m.name = name;
  m.primitive = a;
  return m;
}

MicroSpec PlanToMicro(const Waypoint& goal, bool cautious) {
  MicroSpec m;
  m.kind = MicroKind::kPlanTo;
  m.name = "plan_path";
  m.mode = ControlMode::kHover;
  m.goal = goal;
  m.has_goal = true;
  m.cautious = cautious;
  return m;
}

MicroSpec FollowPathMicro(const Path& path, const Waypoint& goal, bool cautious, double speed_mps) {
  MicroSpec m;
  m.kind = MicroKind::kTrajectory;
  m.name = "follow_path";
  m.mode = ControlMode::kFreeFlight;
  double heading = path.empty() ? 0.0 : path.front().yaw_rad;
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d d = path[i].p - path[i - 1].p;
    if (d.head<2>().norm() >= 0.01) heading = std::atan2(d.y(), d.x());
    m.points.push_back(path[i - 1].p);  // turn on the spot (merged when already facing it)
    m.yaws.push_back(heading);
    m.points.push_back(path[i].p);
    m.yaws.push_back(heading);
  }
  if (path.size() >= 2) {
    m.points.push_back(path.back().p);
    m.yaws.push_back(path.back().yaw_rad);
  }
  m.speed_mps = speed_mps;
  m.monitored = true;
  m.goal = goal;
  m.has_goal = true;
  m.cautious = cautious;
  return m;
}

}  // namespace asv::executive
