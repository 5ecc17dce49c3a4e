// Segment constraints cst = (ms, md, et) of section 1.2: for each path segment the
// maximum speed ms is proportional to the minimum obstacle distance mo along it
// (clamped to the scenario's speed range), the tracking error et is proportional
// to ms (the accuracy of the mode's controller), and md = mo - et is the minimum
// distance the trajectory must keep; when md would not be positive the speed is
// lowered until it is. The operator may reset any segment's cst (override).
#pragma once

#include <map>
#include <vector>

#include "asv/core/status.h"
#include "asv/core/waypoint.h"
#include "asv/planning/validity.h"

namespace asv::planning {

struct SegmentConstraint {
  double max_speed_mps = 0.0;     // ms
  double min_distance_m = 0.0;    // md = mo - et
  double tracking_error_m = 0.0;  // et = k_err * ms
  double min_obstacle_m = 0.0;    // mo: smallest hull-to-obstacle distance on the segment
  bool lowered = false;     // ms was lowered (below the proportional value) to keep md > 0
  bool overridden = false;  // set by the operator
};

struct ConstraintOptions {
  double speed_min_mps = 0.1;  // the scenario's speed range
  double speed_max_mps = 0.3;
  double speed_per_metre = 0.5;    // ms = k_speed * mo before clamping, 1/s
  double error_per_speed_s = 0.4;  // et = k_err * ms, seconds (metres per m/s)
  // md must exceed this after lowering (metres); the speed is lowered to
  // (mo - min_margin) / k_err when needed, even below speed_min_mps.
  double min_margin_m = 0.01;
  Status Validate() const;
};

// One constraint per segment (path.size() - 1). mo is measured from the vehicle's
// bounding sphere: DistanceToObstacle - vehicle_radius_m, minimised over samples
// no farther apart than the map cube. Segments listed in `overrides` (by index)
// take the operator's value verbatim, marked overridden.
std::vector<SegmentConstraint> ComputeSegmentConstraints(
    const Path& path, const ClearanceValidityChecker& checker, const ConstraintOptions& options,
    const std::map<int, SegmentConstraint>& overrides = {});

// The same rule for one segment given its mo (metres).
SegmentConstraint ConstraintFromDistance(double mo_m, const ConstraintOptions& options);

}  // namespace asv::planning
