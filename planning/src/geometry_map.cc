#include "asv/planning/geometry_map.h"

#include <algorithm>

namespace asv::planning {

GeometryMap::GeometryMap(const Scenario& scenario, double resolution_m, double max_distance_m)
    : bounds_(scenario.bounds), resolution_(resolution_m), max_distance_(max_distance_m) {
  ASV_CHECK(resolution_ > 0.0 && max_distance_ > 0.0, "GeometryMap needs positive sizes");
  for (const SceneObject& o : scenario.objects) objects_.push_back({o.shape, o.shape.Bounds()});
}

double GeometryMap::DistanceToObstacle(const Eigen::Vector3d& p) const {
  double best = max_distance_;
  for (const Object& o : objects_) {
    const Eigen::Vector3d q = p.cwiseMax(o.box.min).cwiseMin(o.box.max);
    if ((p - q).squaredNorm() >= best * best) continue;  // the box is already farther
    best = std::min(best, std::max(0.0, o.shape.SignedDistance(p)));
    if (best <= 0.0) return 0.0;
  }
  return best;
}

MapCell GeometryMap::CellAt(const Eigen::Vector3d& p) const {
  if (!bounds_.Contains(p)) return MapCell::kOutside;
  // A cube touching a surface is an obstacle cube (the rasteriser's rule).
  return DistanceToObstacle(p) <= 0.5 * resolution_ ? MapCell::kObstacle : MapCell::kFree;
}

}  // namespace asv::planning
