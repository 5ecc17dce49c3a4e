// The map queries the planner needs (section 1.2 of the paper plans on the 3D
// grid of section 1.3). A small pure virtual interface in the spirit of OMPL's
// StateValidityChecker, so the planner is written and tested against analytic
// worlds and plugged into the mapping module's VoxelGrid through an adapter
// (voxel_grid_map.h). World frame, metres.
#pragma once

#include <Eigen/Core>

#include "asv/core/geometry.h"

namespace asv::planning {

// What a point of the map is, as far as planning is concerned. The grid's finer
// states (occupied, target, ignored) are folded by the adapter: obstacle cells are
// kObstacle, unexplored cells kUnknown, everything else kFree.
enum class MapCell { kFree, kObstacle, kUnknown, kOutside };

class MapQuery {
 public:
  virtual ~MapQuery() = default;
  // The region the map covers; the planner's search space is its own bounds,
  // which must lie inside.
  virtual Aabb Bounds() const = 0;
  // Size of one map cube, metres (> 0). Motion checks step no coarser than this.
  virtual double Resolution() const = 0;
  // Euclidean distance from p to the nearest obstacle, metres, saturating at
  // MaxDistance(). 0 inside obstacles. Must be a lower bound on the true distance
  // up to half a cube (grid quantisation); the planner relies on it to certify
  // whole balls of free space.
  virtual double DistanceToObstacle(const Eigen::Vector3d& p) const = 0;
  // Distance to the nearest unknown cube, metres, saturating at MaxDistance().
  virtual double DistanceToUnknown(const Eigen::Vector3d& p) const = 0;
  virtual MapCell CellAt(const Eigen::Vector3d& p) const = 0;
  // The saturation distance of the two distance queries, metres.
  virtual double MaxDistance() const = 0;
  // True when every point of the segment a-b has DistanceToObstacle >=
  // min_distance_m. The default sphere-traces: from a sample with distance d the
  // next one is max(d - min_distance_m - Resolution(), Resolution() / 2) further
  // (the cube subtracted for quantisation), so no cube is skipped that could
  // break the bound. Grids with their own traversal override it.
  virtual bool SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            double min_distance_m) const;
};

}  // namespace asv::planning
