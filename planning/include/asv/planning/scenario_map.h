// The planner's map of a scenario built from its exact geometry (the whole map
// known): a mapping::VoxelGrid filled by RasterizeScenario, behind the
// VoxelGridMap adapter. Used by `asv plan` and `asv bench plan`.
#pragma once

#include <memory>

#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/planning/voxel_grid_map.h"

namespace asv::planning {

struct ScenarioMapOptions {
  double resolution_m = 0.10;    // the paper's cubes
  double max_distance_m = 3.0;   // distance-field saturation (>= clearance + influence)
};

struct ScenarioMap {
  std::unique_ptr<mapping::VoxelGrid> grid;
  std::unique_ptr<VoxelGridMap> map;  // bounds: the scenario's
  double build_time_s = 0.0;          // wall clock of rasterisation and distance field
};

Result<ScenarioMap> BuildScenarioMap(const Scenario& scenario, const ScenarioMapOptions& options = {});

}  // namespace asv::planning
