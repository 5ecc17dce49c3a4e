#include "asv/planning/segment_constraints.h"

#include <algorithm>
#include <cmath>

namespace asv::planning {

Status ConstraintOptions::Validate() const {
  if (!(speed_min_mps > 0.0 && speed_max_mps >= speed_min_mps)) {
    return Status::InvalidInput("speed range must satisfy 0 < min <= max");
  }
  if (!(speed_per_metre > 0.0) || !(error_per_speed_s > 0.0) || !(min_margin_m >= 0.0)) {
    return Status::InvalidInput("constraint gains must be > 0 and the margin >= 0");
  }
  return Status::Ok();
}

SegmentConstraint ConstraintFromDistance(double mo_m, const ConstraintOptions& o) {
  SegmentConstraint c;
  c.min_obstacle_m = mo_m;
  // ms proportional to mo, clamped to the scenario's speed range.
  c.max_speed_mps = std::clamp(o.speed_per_metre * mo_m, o.speed_min_mps, o.speed_max_mps);
  c.tracking_error_m = o.error_per_speed_s * c.max_speed_mps;
  c.min_distance_m = mo_m - c.tracking_error_m;
  if (c.min_distance_m <= o.min_margin_m) {
    // Lower the speed until md = mo - k_err * ms exceeds the margin (possibly
    // below the speed range; 0 when the segment touches the hull bound).
    c.max_speed_mps = std::max(0.0, (mo_m - o.min_margin_m) / o.error_per_speed_s);
    c.max_speed_mps = std::min(c.max_speed_mps, o.speed_max_mps);
    c.tracking_error_m = o.error_per_speed_s * c.max_speed_mps;
    c.min_distance_m = mo_m - c.tracking_error_m;
    c.lowered = true;
  }
  return c;
}

std::vector<SegmentConstraint> ComputeSegmentConstraints(
    const Path& path, const ClearanceValidityChecker& checker, const ConstraintOptions& options,
    const std::map<int, SegmentConstraint>& overrides) {
  std::vector<SegmentConstraint> out;
  if (path.size() < 2) return out;
  const MapQuery& map = checker.map();
  const double radius = checker.options().vehicle_radius_m;
  const double step = map.Resolution();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    auto it = overrides.find(static_cast<int>(i));
    if (it != overrides.end()) {
      SegmentConstraint c = it->second;
      c.overridden = true;
      out.push_back(c);
      continue;
    }
    const Eigen::Vector3d a = path[i].p, b = path[i + 1].p;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    double mo = map.MaxDistance();
    for (int k = 0; k <= n; ++k) {
      mo = std::min(mo, map.DistanceToObstacle(a + (b - a) * (static_cast<double>(k) / n)));
    }
    out.push_back(ConstraintFromDistance(std::max(0.0, mo - radius), options));
  }
  return out;
}

}  // namespace asv::planning
