// Private: whether a cube touches the surface of a scene shape (used by
// RasterizeScenario and by the tests as analytic truth).
#pragma once

#include <Eigen/Core>

#include "asv/core/geometry.h"

namespace asv::mapping {

// True when the surface of `shape` passes through the closed axis-aligned cube of
// edge `res` centred at c (W, metres); a surface on a face touches both cubes. Exact when the surface passes within res / 2 of
// c or farther than res sqrt(3) / 2; in between, decided on a 3 x 3 x 3 lattice of
// the cube for solids and by the plane / rectangle overlap for planes.
bool CubeTouchesSurface(const Shape& shape, const Eigen::Vector3d& c, double res);

}  // namespace asv::mapping
