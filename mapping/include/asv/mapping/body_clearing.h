// Space the vehicle's own body fills holds no surface: unknown cubes there are
// observed free without a camera ray (the footprint clearing of 2D costmaps,
// and voxblox's clearSphereAroundPoint for a planner's start). A forward
// stereo camera never observes the cubes beside and just below its own body:
// without this, the space a vehicle has just flown through stays unknown, and
// every turn on the spot there sweeps "unknown" space (turning room,
// executive/src/turn_sweep.h). Two uses:
//  - the body's box at every measured pose (ClearUnknownInBox);
//  - the volume the vehicle needs to turn on the spot at its start
//    (ClearUnknownInCylinder): the operator launches it where that volume is
//    clear, as a planner assumes of its start.
// Only kUnknown cubes (never observed, or reset to unknown) change; free,
// occupied, obstacle, target and ignored cubes keep their state, so a point
// seen later still counts.
// Frames: world W, metres.
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "asv/core/pose.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::mapping {

// Unknown cubes that lie wholly inside the box of `size_m` (x, y, z in the
// body frame B) centred at T_W_B, shrunk by inset_m on every side (the pose
// estimate's error), become free: a cube that reaches out of the body may
// hold a surface just beside it (where a turning corner goes). Returns how many changed. No-op for a
// non-finite pose, a non-positive or non-finite size, or an inset that
// leaves nothing. Cost: O(cubes in the box's world bounding box), with one
// distance-field update when any changed (freeing does not move obstacles).
std::size_t ClearUnknownInBox(VoxelGrid* grid, const Transform& T_W_B, const Eigen::Vector3d& size_m,
                              double inset_m);

// Unknown cubes whose centre lies within radius_m of the vertical axis
// through center_W and within half_height_m of it vertically become free
// (the caller asserts that nothing lies within half a cube's diagonal more).
// Returns how many changed; no-op for non-finite or non-positive arguments.
std::size_t ClearUnknownInCylinder(VoxelGrid* grid, const Eigen::Vector3d& center_W, double radius_m,
                                   double half_height_m);

}  // namespace asv::mapping
