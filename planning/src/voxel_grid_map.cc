#include "asv/planning/voxel_grid_map.h"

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
    case mapping::CellState::kUnknown: return MapCell::kUnknown;
    default: return MapCell::kFree;
  }
}

}  // namespace asv::planning
