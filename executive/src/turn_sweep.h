// The space the body sweeps when it turns on the spot (the follow-path
// flights turn to each segment's heading before flying it, and a look turns
// the camera towards unknown space): the 0.50 x 0.50 m box's corners reach
// 0.354 m from its centre, beyond the box the camera faces. Unknown space
// there may hold a surface nobody has seen (a face the map never held, a thin
// pipe beside the vehicle), so a turn is flown only where that space has been
// observed (the rule "nothing flies into space it has not seen", applied to
// rotation as the speed bound applies it to translation).
//
// Frames: world W, metres, radians (yaw about +z).
#pragma once

#include <optional>

#include <Eigen/Core>

#include "asv/mapping/voxel_grid.h"

namespace asv::executive {

// How far beyond the box at the turn's start a swept point must lie to count,
// metres: the size of the position errors the flight has anyway (tracking and
// the estimate, about 1-2 cm), so a turn of a few degrees (the corners move
// 1.8 cm in 3 degrees) does not count as entering the cube at its corner.
inline constexpr double kTurnSweepToleranceM = 0.02;

// The first point, in an unknown cube, that the body's box (VehicleBodySize(),
// centred at p_W, level) passes turning on the spot from yaw_from to yaw_to
// the shorter way round, more than kTurnSweepToleranceM outside the box at
// yaw_from (the space the body fills cannot hold a surface); nullopt when the
// sweep meets none. Method: the
// box's outline (every half cube along its sides, at heights strictly inside
// its height, every half cube) at yaw steps of at most 0.1 rad (an arc of
// under half a cube at the corners): a point outside the starting box but
// inside a turned one crosses the outline on the way. Cost: O(|turn| / 0.1 *
// 4 * 10 * 5) cube lookups (at most 32 * 200), none for a turn under 1e-3 rad.
std::optional<Eigen::Vector3d> TurnSweepUnknown(const mapping::VoxelGrid& grid, const Eigen::Vector3d& p_W,
                                                double yaw_from, double yaw_to);

// The first point, in an unknown cube, that the body's box (level, at yaw
// yaw_rad) passes moving straight from p_W to q_W without turning, more than
// kTurnSweepToleranceM outside the box at p_W; nullopt when none. Method: the
// box's volume on a lattice of half a cube (its faces included, heights
// strictly inside its height) at steps of at most half a cube along the way,
// the end included. Cost: O(|q - p| / h * 11 * 11 * 5) cube lookups for the
// default body and cube, h half a cube.
std::optional<Eigen::Vector3d> TranslationSweepUnknown(const mapping::VoxelGrid& grid, const Eigen::Vector3d& p_W,
                                                       const Eigen::Vector3d& q_W, double yaw_rad);

}  // namespace asv::executive
