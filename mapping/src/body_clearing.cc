#include "asv/mapping/body_clearing.h"

#include <cmath>
#include <vector>

namespace asv::mapping {

namespace {

// Unknown cubes of the world box [lo, hi] whose centre passes `inside`, as
// points for SetStates.
template <typename Inside>
std::size_t ClearUnknownWhere(VoxelGrid* grid, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                              const Inside& inside) {
  const Eigen::Vector3i a = grid->CubeIndex(lo), b = grid->CubeIndex(hi);
  std::vector<Eigen::Vector3d> cubes;
  for (int k = a.z(); k <= b.z(); ++k) {
    for (int j = a.y(); j <= b.y(); ++j) {
      for (int i = a.x(); i <= b.x(); ++i) {
        const Eigen::Vector3d c = grid->CubeCenter(Eigen::Vector3i(i, j, k));
        if (inside(c) && grid->StateAt(c) == CellState::kUnknown) cubes.push_back(c);
      }
    }
  }
  if (!cubes.empty()) grid->SetStates(cubes, CellState::kFree);
  return cubes.size();
}

}  // namespace

std::size_t ClearUnknownInBox(VoxelGrid* grid, const Transform& T_W_B, const Eigen::Vector3d& size_m,
                              double inset_m) {
  if (grid == nullptr || !T_W_B.matrix().allFinite() || !size_m.allFinite() || !std::isfinite(inset_m)) return 0;
  const Eigen::Vector3d half = 0.5 * size_m - Eigen::Vector3d::Constant(inset_m);
  if (!(half.minCoeff() > 0.0)) return 0;
  const Eigen::Matrix3d R = T_W_B.linear();
  const Eigen::Vector3d t = T_W_B.translation();
  // World half extents of the turned box: |R| * half.
  const Eigen::Vector3d reach = R.cwiseAbs() * half;
  const double h = 0.5 * grid->resolution();
  return ClearUnknownWhere(grid, t - reach, t + reach, [&](const Eigen::Vector3d& c) {
    // The whole cube: its eight corners inside the (convex) box.
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner = c + Eigen::Vector3d((k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h);
      if (((R.transpose() * (corner - t)).cwiseAbs() - half).maxCoeff() > 0.0) return false;
    }
    return true;
  });
}

std::size_t ClearUnknownInCylinder(VoxelGrid* grid, const Eigen::Vector3d& center_W, double radius_m,
                                   double half_height_m) {
  if (grid == nullptr || !center_W.allFinite() || !(radius_m > 0.0) || !(half_height_m > 0.0) ||
      !std::isfinite(radius_m) || !std::isfinite(half_height_m)) {
    return 0;
  }
  const Eigen::Vector3d reach(radius_m, radius_m, half_height_m);
  return ClearUnknownWhere(grid, center_W - reach, center_W + reach, [&](const Eigen::Vector3d& c) {
    const Eigen::Vector3d d = c - center_W;
    return d.head<2>().norm() <= radius_m && std::abs(d.z()) <= half_height_m;
  });
}

}  // namespace asv::mapping
