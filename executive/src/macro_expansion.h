// Macro-action expansion (paper section 1: the plan supervisor executes each
// macro-action of the task planner as a sequence of micro-actions): pure
// functions of the macro-action, the vehicle's pose and the search space.
// World frame W, metres, seconds, radians.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "asv/core/geometry.h"
#include "asv/core/status.h"
#include "asv/core/waypoint.h"
#include "asv/executive/task_planner.h"
#include "micro_action.h"

namespace asv::executive {

struct ExpansionOptions {
  double speed_min_mps = 0.1;  // cautious and close-range motion
  double speed_max_mps = 0.3;  // sliding in contact
  double take_off_height_m = 1.0;
  double hover_s = 2.0;
  double observe_s = 3.0;
  double contact_force_N = 5.0;  // normal push while docked and sliding
  Status Validate() const;
};

// The micro-actions of `a` started from `here`. A take-off climbs by its
// height, at most to 0.2 m under the top of `bounds`. A move plans a path (a
// kPlanTo); an approach plans to a point 0.5 m out from the standoff pose and
// then approaches straight (physical inspection: with the hull front, half the
// body depth ahead of the centre, at the standoff, by the approach primitive);
// contact work runs as primitives.
std::vector<MicroSpec> ExpandMacro(const MacroAction& a, const Waypoint& here, const Aabb& bounds,
                                   const ExpansionOptions& options);

// The horizontal unit normal of a physical inspection's line, perpendicular to
// it, on the side of `from`.
Eigen::Vector3d LineNormal(const GoalArgs& a, const Eigen::Vector3d& from);

// Raster scan points of a visual inspection at the standoff: rows along z
// every scan step from the top, boustrophedon along the surface's horizontal
// axis (z x n).
std::vector<Eigen::Vector3d> ScanPoints(const GoalArgs& a);

}  // namespace asv::executive
