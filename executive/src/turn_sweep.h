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

// The largest margin a turn keeps from unknown space, metres: a segment's md
// is planned on the map of its time (up to 1.5 m in open space), but a
// surface in space the map has not observed can stand just beyond the
// margin; this much is kept from it (a decimetre, a cube).
inline constexpr double kTurnSweepMarginMaxM = 0.10;

// The first point, in an unknown cube, that the body's box (VehicleBodySize(),
// centred at p_W, level) meets turning on the spot from yaw_from to yaw_to the
// shorter way round: a point the box enters more than kTurnSweepToleranceM
// outside the box at yaw_from (the space the body fills cannot hold a
// surface), or one the turn brings within margin_m of the box that lay more
// than margin_m + kTurnSweepToleranceM from it at yaw_from (unknown space
// already that near is not made nearer); nullopt when the sweep meets none.
// margin_m is the clearance the turn must keep from every surface (the
// segment's md, clamped to [0, kTurnSweepMarginMaxM] here): an unknown cube
// may hold a surface at its near face. Method: two outlines, the box and the
// box grown by margin_m on every side (every half cube along their sides, at
// heights strictly inside their heights, every half cube), at yaw steps of at
// most 0.1 rad (an arc of under half a cube at the corners): a point that
// comes inside an outline crosses it on the way. Cost: O(|turn| / 0.1 * 4 *
// (10 * 5 + 14 * 9)) cube lookups at the largest margin, none for a turn
// under 1e-3 rad.
std::optional<Eigen::Vector3d> TurnSweepUnknown(const mapping::VoxelGrid& grid, const Eigen::Vector3d& p_W,
                                                double yaw_from, double yaw_to, double margin_m = 0.0);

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
