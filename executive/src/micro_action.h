// One micro-action of the plan supervisor (paper section 1: a macro-action is
// executed as micro-actions "endowed with detailed information about the
// geometrical paths"): a value type, built by the macro expansion and by the
// reactions, run by the executor of its kind (micro_executors.h).
// World frame W, metres, seconds, radians.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/vehicle_interface.h"
#include "asv/core/waypoint.h"
#include "asv/executive/primitive_supervisor.h"

namespace asv::executive {

enum class MicroKind {
  kTrajectory,  // a quintic trajectory through `points`, streamed in `mode`
  kHold,        // hold a pose for `hold_s`
  kPlanTo,      // plan a path to `goal` (Refine_RRT); replaced by the flight along it
  kPrimitive,   // a contact primitive of the primitive supervisor (approach, dock, slide, undock)
};
inline constexpr int kMicroKindCount = 4;

struct MicroSpec {
  MicroKind kind = MicroKind::kHold;
  std::string name;
  ControlMode mode = ControlMode::kHover;
  // kTrajectory: waypoints after the current position; the trajectory is built
  // from the current reference when the micro-action starts.
  std::vector<Eigen::Vector3d> points;
  std::vector<double> yaws;
  double speed_mps = 0.3;
  bool monitored = false;  // free flight: watched by the path monitor
  // kPlanTo (and kTrajectory that fly to a goal): the goal to (re)plan to.
  Waypoint goal;
  bool has_goal = false;
  bool cautious = false;
  int attempts = 0;
  bool backed_off = false;  // kPlanTo: a back-off from a too-close start was flown
  bool made_turn_room = false;  // kPlanTo: a move out of the first turn's sweep was flown
  // kHold
  double hold_s = 0.0;
  double contact_force_N = 0.0;
  // kTrajectory that starts from the current motion (replanning) instead of rest.
  bool from_motion = false;
  // kHold at the vehicle's position when it starts (after a brake) instead of
  // at the last reference.
  bool at_vehicle = false;
  // kPrimitive
  MicroAction primitive;
};

MicroSpec HoldMicro(const std::string& name, ControlMode mode, double s, double force_N = 0.0);
// A straight trajectory to one pose.
MicroSpec StraightMicro(const std::string& name, ControlMode mode, const Eigen::Vector3d& p, double yaw_rad,
                        double speed_mps, double force_N = 0.0);
MicroSpec PrimitiveMicro(const std::string& name, const MicroAction& a);
MicroSpec PlanToMicro(const Waypoint& goal, bool cautious);
// The monitored free flight along a planned path (section 1.2): the vehicle
// turns on the spot to face each segment (a segment with less than 1 cm of
// horizontal extent keeps the heading it has), flies it facing forward so the
// forward stereo rig maps what lies ahead, and turns to the goal's yaw at the end.
MicroSpec FollowPathMicro(const Path& path, const Waypoint& goal, bool cautious, double speed_mps);

}  // namespace asv::executive
