#include "asv/planning/voxel_grid_map.h"

#include <algorithm>

namespace asv::planning {

VoxelGridMap::VoxelGridMap(const mapping::VoxelGrid* grid, const Aabb& bounds, double unknown_look_m,
                           ObstacleDistance distance)
    : grid_(grid), bounds_(bounds), unknown_look_m_(unknown_look_m), distance_(distance) {
  ASV_CHECK(grid_ != nullptr, "VoxelGridMap needs a grid");
  Refresh();
}

void VoxelGridMap::Refresh() {
  const auto counts = grid_->CountByState();
  may_have_unknown_ = grid_->options().initial_state == mapping::CellState::kUnknown ||
                      counts[static_cast<int>(mapping::CellState::kUnknown)] > 0;
  kept_out_.erase(std::remove_if(kept_out_.begin(), kept_out_.end(),
                                 [this](const Eigen::Vector3i& c) {
                                   return grid_->StateAt(grid_->CubeCenter(c)) != mapping::CellState::kUnknown;
                                 }),
                  kept_out_.end());
}

double VoxelGridMap::DistanceToObstacle(const Eigen::Vector3d& p) const {
  const bool surfaces = distance_ == ObstacleDistance::kCubeSurfaces;
  double d = surfaces ? grid_->DistanceToObstacleSurface(p) : grid_->DistanceToObstacle(p);
  if (kept_out_.empty()) return d;
  const double h = 0.5 * grid_->resolution();
  const Eigen::Vector3d q = surfaces ? p : grid_->CubeCenter(grid_->CubeIndex(p));
  for (const Eigen::Vector3i& c : kept_out_) {
    const Eigen::Vector3d off = (q - grid_->CubeCenter(c)).cwiseAbs();
    d = std::min(d, surfaces ? (off - Eigen::Vector3d::Constant(h)).cwiseMax(0.0).norm() : off.norm());
  }
  return d;
}

bool VoxelGridMap::KeepOut(const Eigen::Vector3d& p_W) {
  if (!p_W.allFinite() || IsKeptOut(p_W) || grid_->StateAt(p_W) != mapping::CellState::kUnknown) return false;
  kept_out_.push_back(grid_->CubeIndex(p_W));
  return true;
}

bool VoxelGridMap::IsKeptOut(const Eigen::Vector3d& p_W) const {
  if (kept_out_.empty() || !p_W.allFinite()) return false;
  const Eigen::Vector3i c = grid_->CubeIndex(p_W);
  return std::find(kept_out_.begin(), kept_out_.end(), c) != kept_out_.end();
}

double VoxelGridMap::DistanceToUnknown(const Eigen::Vector3d& p) const {
  if (!may_have_unknown_) return MaxDistance();
  const double d = grid_->DistanceToUnknown(p, unknown_look_m_);
  return d >= unknown_look_m_ ? MaxDistance() : d;
}

MapCell VoxelGridMap::CellAt(const Eigen::Vector3d& p) const {
  if (!bounds_.Contains(p)) return MapCell::kOutside;
  switch (grid_->StateAt(p)) {
    case mapping::CellState::kObstacle: return MapCell::kObstacle;
    case mapping::CellState::kUnknown: return IsKeptOut(p) ? MapCell::kObstacle : MapCell::kUnknown;
    default: return MapCell::kFree;
  }
}

}  // namespace asv::planning
