// A MapQuery straight from a scenario's exact geometry (core/geometry.h shapes):
// the distance to the nearest object surface at the query point itself, 0 inside
// solids, saturating at max_distance_m; the whole map is known (no unknown
// space). It stands beside VoxelGridMap for maps too large to rasterise: the
// plant's 100 x 100 x 50 m at 0.1 m puts tens of millions of cubes in the
// VoxelGrid's distance halo (minutes and gigabytes to build), while this answers
// each query in a few hundred nanoseconds with no storage. `resolution_m` is
// the step of motion checks and cost integrals (the grid's cube size).
// World frame, metres.
#pragma once

#include <vector>

#include "asv/core/scenario.h"
#include "asv/planning/map_query.h"

namespace asv::planning {

class GeometryMap final : public MapQuery {
 public:
  GeometryMap(const Scenario& scenario, double resolution_m = 0.10, double max_distance_m = 3.0);

  Aabb Bounds() const override { return bounds_; }
  double Resolution() const override { return resolution_; }
  double MaxDistance() const override { return max_distance_; }
  double DistanceToObstacle(const Eigen::Vector3d& p) const override;
  double DistanceToUnknown(const Eigen::Vector3d&) const override { return max_distance_; }
  MapCell CellAt(const Eigen::Vector3d& p) const override;

 private:
  struct Object {
    Shape shape;
    Aabb box;  // shape bounds: their distance is a lower bound of the shape's
  };
  Aabb bounds_;
  double resolution_, max_distance_;
  std::vector<Object> objects_;
};

}  // namespace asv::planning
