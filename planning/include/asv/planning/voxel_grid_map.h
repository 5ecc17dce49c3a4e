// The adapter that plugs the mapping module's VoxelGrid (section 1.3) into the
// planner's MapQuery. Cube states fold as: kObstacle -> obstacle; kUnknown ->
// unknown; free, occupied (below the inlier threshold), target, ignored -> free
// (the grid's own rule: only obstacle cubes block). Obstacle distances are the
// grid's centre-to-centre distances or, for sensed maps, distances to the
// obstacle cubes' boxes (ObstacleDistance). Unknown cubes the executive holds
// as obstacles (KeepOut: space the camera faced and could not map, such as a
// face too plain for the stereo matcher) fold as obstacles while they stay
// unknown. World frame, metres.
#pragma once

#include <cstddef>
#include <vector>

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
  double DistanceToObstacle(const Eigen::Vector3d& p) const override;
  double DistanceToUnknown(const Eigen::Vector3d& p) const override;
  MapCell CellAt(const Eigen::Vector3d& p) const override;
  double MaxDistance() const override { return grid_->options().max_distance_m; }
  bool SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    double min_distance_m) const override {
    // The grid's own traversal measures cube centres; surfaces sphere-trace.
    if (distance_ == ObstacleDistance::kCubeSurfaces || !kept_out_.empty()) {
      return MapQuery::SegmentClear(a, b, min_distance_m);
    }
    return grid_->SegmentClear(a, b, min_distance_m);
  }
  // Re-reads whether the grid holds unknown cubes (after the grid changed) and
  // drops the kept-out cubes the grid no longer holds unknown.
  void Refresh();
  // Holds the cube of p_W as an obstacle while the grid keeps it unknown: in
  // DistanceToObstacle (to the cube's box with kCubeSurfaces, between cube
  // centres otherwise), SegmentClear and CellAt. A cube already kept out, or
  // not unknown, is not added; returns whether it was. Every kept-out cube
  // costs each DistanceToObstacle query a few flops: for a handful of cubes
  // (the executive keeps at most a few dozen per macro-action), not a region.
  bool KeepOut(const Eigen::Vector3d& p_W);
  bool IsKeptOut(const Eigen::Vector3d& p_W) const;
  std::size_t NumKeptOut() const { return kept_out_.size(); }
  void ClearKeptOut() { kept_out_.clear(); }
  // Drops the cubes kept out after the first n (those KeepOut added since
  // NumKeptOut() read n; Refresh may have dropped some before them): a
  // keep-out tried and taken back.
  void DropKeptOutFrom(std::size_t n) {
    if (n < kept_out_.size()) kept_out_.resize(n);
  }

 private:
  const mapping::VoxelGrid* grid_;
  Aabb bounds_;
  double unknown_look_m_;
  ObstacleDistance distance_;
  bool may_have_unknown_ = true;
  std::vector<Eigen::Vector3i> kept_out_;  // cube indices
};

}  // namespace asv::planning
