// The airframe's geometry, defined once: the paper's ducted-fan vehicle is a
// 0.50 x 0.50 x 0.20 m box (body frame B: x forward, y left, z up), its
// circumscribed sphere has radius |(0.25, 0.25, 0.10)| = 0.3674 m, used
// to the millimetre. Options
// structs that carry a body size or radius take these as their defaults.
#pragma once

#include <Eigen/Core>

namespace asv {

// Full extents of the body box along B's x, y, z (metres).
inline Eigen::Vector3d VehicleBodySize() { return {0.50, 0.50, 0.20}; }

// Radius of the box's circumscribed sphere (metres).
inline constexpr double kVehicleRadiusM = 0.367;

}  // namespace asv
