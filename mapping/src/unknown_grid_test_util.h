// Test helper: a grid whose never-observed space is unknown (the vision
// loop's map), with the default options otherwise.
#pragma once

#include "asv/mapping/voxel_grid.h"

namespace asv::mapping::testing {

inline VoxelGrid UnknownGrid() {
  VoxelGridOptions o;
  o.initial_state = CellState::kUnknown;
  return VoxelGrid(o);
}

}  // namespace asv::mapping::testing
