#include "asv/mapping/lone_cubes.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace asv::mapping {

namespace {

bool HoldsSurface(CellState s) { return s == CellState::kOccupied || s == CellState::kObstacle; }

// The 26-connected cubes holding surface evidence that contain `seed`, or
// nothing when there are more than kMaxLoneClusterCubes of them.
std::vector<Eigen::Vector3i> SmallCluster(const VoxelGrid& grid, const Eigen::Vector3i& seed) {
  std::vector<Eigen::Vector3i> cluster = {seed};
  for (std::size_t n = 0; n < cluster.size(); ++n) {
    const Eigen::Vector3i c = cluster[n];
    for (int k = -1; k <= 1; ++k)
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          const Eigen::Vector3i q = c + Eigen::Vector3i(i, j, k);
          if (std::find(cluster.begin(), cluster.end(), q) != cluster.end()) continue;
          if (!HoldsSurface(grid.StateAt(grid.CubeCenter(q)))) continue;
          if (static_cast<int>(cluster.size()) == kMaxLoneClusterCubes) return {};
          cluster.push_back(q);
        }
  }
  return cluster;
}

}  // namespace

std::size_t DiscardLoneObstacles(VoxelGrid* grid, const Eigen::Vector3d& center_W, double radius_m) {
  if (grid == nullptr || !center_W.allFinite() || !(radius_m > 0.0) || !std::isfinite(radius_m)) return 0;
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(radius_m);
  const Eigen::Vector3i a = grid->CubeIndex(center_W - reach), b = grid->CubeIndex(center_W + reach);
  std::vector<Eigen::Vector3i> lone;
  for (int k = a.z(); k <= b.z(); ++k)
    for (int j = a.y(); j <= b.y(); ++j)
      for (int i = a.x(); i <= b.x(); ++i) {
        const Eigen::Vector3i idx(i, j, k);
        const Eigen::Vector3d c = grid->CubeCenter(idx);
        if ((c - center_W).norm() > radius_m || grid->StateAt(c) != CellState::kObstacle) continue;
        if (std::find(lone.begin(), lone.end(), idx) != lone.end()) continue;
        for (const Eigen::Vector3i& q : SmallCluster(*grid, idx)) lone.push_back(q);
      }
  if (lone.empty()) return 0;
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(lone.size());
  for (const Eigen::Vector3i& q : lone) centres.push_back(grid->CubeCenter(q));
  grid->SetStates(centres, grid->options().initial_state);
  return centres.size();
}

}  // namespace asv::mapping
