// Clearance of the vehicle's hull: the Euclidean distance between the body box
// (the contact hull of sim::SimVehicle: extents size_m, upright at the vehicle's
// yaw, centred at p_W) and one scene object's exact geometry (core Shape).
//
// Every Shape is convex (boxes, cylinders, finite planes), so the distance is
// found by alternating projections between the two sets (each projection is in
// closed form), certified by a separating-axis lower bound along the current
// closest-pair direction: the iteration stops when the bound and the pair's
// distance agree within kHullClearanceTolM, and the result is the bound (never
// above the true distance, at most the tolerance below it). When the sets intersect the result
// is minus the penetration depth of SimVehicle::Penetration (the contact
// model's own measure, 0 where its 66 hull samples are not inside).
//
// Precondition: size_m > 0. Cost: a few dozen projections per call (at most
// kHullClearanceMaxIter iterations, microseconds). World frame, metres.
#pragma once

#include <Eigen/Core>

#include "asv/core/geometry.h"

namespace asv::sim {

inline constexpr double kHullClearanceTolM = 1e-4;
inline constexpr int kHullClearanceMaxIter = 100;

// Hull-to-surface distance, metres: > 0 apart, <= 0 touching or penetrating.
// If the iteration limit is reached first, the lower bound so far.
double HullClearance(const Shape& shape, const Eigen::Vector3d& size_m, const Eigen::Vector3d& p_W,
                     double yaw_rad);

}  // namespace asv::sim
