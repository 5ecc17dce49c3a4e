// The adapter that plugs the mapping module's VoxelGrid (section 1.3) into the
// planner's MapQuery. Cube states fold as: kObstacle -> obstacle; kUnknown ->
// unknown; free, occupied (below the inlier threshold), target, ignored -> free
// (the grid's own rule: only obstacle cubes block). Obstacle distances are the
// grid's centre-to-centre distances or, for sensed maps, distances to the
// obstacle cubes' boxes (ObstacleDistance). World frame, metres.
#pragma once

#include "asv/core/geometry.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/planning/map_query.h"

namespace asv::planning {

// What DistanceToObstacle measures. kCubeCentres: the grid's centre-to-centre
// distance (the cube of the query to the nearest obstacle cube). kCubeSurfaces:
// from the query point to the nearest obstacle cube's box
// (VoxelGrid::DistanceToObstacleSurface), a lower bound on the distance to any
// surface the map's obstacle cubes hold, for maps measured by a sensor whose
// surfaces are known only to within a cube.
enum class ObstacleDistance { kCubeCentres, kCubeSurfaces };

class VoxelGridMap final : public MapQuery {
 public:
  // `grid` must outlive the adapter and not change while a query runs.
  // `bounds`: the region the map represents (the scenario's bounds).
  // `unknown_look_m`: how far DistanceToUnknown searches (its cost grows with the
  // cube of it); beyond, it reports MaxDistance(). When the grid's initial state is
  // free and it holds no unknown cube, DistanceToUnknown answers MaxDistance()
  // without searching.
  VoxelGridMap(const mapping::VoxelGrid* grid, const Aabb& bounds, double unknown_look_m = 0.5,
               ObstacleDistance distance = ObstacleDistance::kCubeCentres);

  Aabb Bounds() const override { return bounds_; }
  double Resolution() const override { return grid_->resolution(); }
  double DistanceToObstacle(const Eigen::Vector3d& p) const override {
    return distance_ == ObstacleDistance::kCubeSurfaces ? grid_->DistanceToObstacleSurface(p)
                                                        : grid_->DistanceToObstacle(p);
  }
  double DistanceToUnknown(const Eigen::Vector3d& p) const override;
  MapCell CellAt(const Eigen::Vector3d& p) const override;
  double MaxDistance() const override { return grid_->options().max_distance_m; }
  bool SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    double min_distance_m) const override {
    // The grid's own traversal measures cube centres; surfaces sphere-trace.
    if (distance_ == ObstacleDistance::kCubeSurfaces) return MapQuery::SegmentClear(a, b, min_distance_m);
    return grid_->SegmentClear(a, b, min_distance_m);
  }
  // Re-reads whether the grid holds unknown cubes (after the grid changed).
  void Refresh();

 private:
  const mapping::VoxelGrid* grid_;
  Aabb bounds_;
  double unknown_look_m_;
  ObstacleDistance distance_;
  bool may_have_unknown_ = true;
};

}  // namespace asv::planning
