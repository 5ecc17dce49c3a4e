// Lone obstacle cubes near a point the operator has asserted free: the spatial
// filter of the inlier-count map (paper section 1.3) for the mission's target.
//
// A surface the stereo rig maps fills cubes next to each other (a face, a
// pipe's run: occupied or obstacle cubes in a row). A stereo mismatch that
// repeats from a few camera positions (a repeated texture's neighbouring
// repeat) can raise one cube, or two side by side where its points straddle a
// cube boundary, to an obstacle in the middle of space the other rays have
// seen empty (or left unobserved in its shadow, once it stops them).
// Anywhere along a flight such a cube costs a detour; within the target's
// clearance it makes the mission's goal invalid, and the mission fails with
// nothing there. Near the target, where the operator has asserted the
// vehicle's bounding sphere is free (app: a target nearer a true surface is
// refused before the flight), a lone cube is therefore discarded back to the
// grid's initial state, as the paper's vanishing discards an unreliable cube:
// the camera observes it again, and a real surface raises it again within
// three camera positions, where it no longer stands alone once its
// neighbours are seen.
// Frames: world W, metres.
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "asv/mapping/voxel_grid.h"

namespace asv::mapping {

// At most this many cubes with surface evidence, 26-connected, stand alone.
inline constexpr int kMaxLoneClusterCubes = 2;

// An obstacle cube whose centre lies within radius_m of center_W and that
// belongs to a 26-connected set of at most kMaxLoneClusterCubes cubes holding
// surface evidence (occupied or obstacle) goes back to the grid's initial
// state with zero inliers, with the rest of its set. Cubes of a larger set, and
// occupied cubes without an obstacle one in their set (they block nothing),
// are kept. Returns how many changed; no-op for a null grid, a non-finite
// centre or a non-positive or non-finite radius. Cost: O((radius / r)^3)
// lookups plus 26 * kMaxLoneClusterCubes per obstacle cube found, and one
// distance-field update when any changed.
std::size_t DiscardLoneObstacles(VoxelGrid* grid, const Eigen::Vector3d& center_W, double radius_m);

}  // namespace asv::mapping
