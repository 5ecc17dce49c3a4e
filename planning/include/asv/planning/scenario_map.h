// The planner's map of a scenario built from its exact geometry (the whole map
// known), used by `asv plan` and `asv bench plan`: either a mapping::VoxelGrid
// filled by RasterizeScenario behind the VoxelGridMap adapter, or, for scenes too
// large to rasterise quickly, the GeometryMap of exact distances.
#pragma once

#include <memory>

#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/planning/map_query.h"

namespace asv::planning {

enum class ScenarioMapKind {
  kAuto,       // the voxel grid when the bounds hold at most max_grid_cubes cubes, else geometry
  kVoxelGrid,  // RasterizeScenario into a VoxelGrid (cube-centre distances)
  kGeometry,   // exact distances to the scene's shapes
};

struct ScenarioMapOptions {
  ScenarioMapKind kind = ScenarioMapKind::kAuto;
  double resolution_m = 0.10;   // the paper's cubes
  // Distance saturation, metres: at least the free-flight clearance (0.369 m) plus
  // the cost's obstacle influence (1 m). The grid's halo, and so its build time,
  // grows with it.
  double max_distance_m = 1.5;
  // kAuto's limit on the cubes inside the bounds: 2e9 (the plant's 100 x 100 x 50 m
  // at 0.1 m is 5e8; the grid stores only the surfaces and their distance halo
  // inside the bounds, about 460 MB and a few seconds for the plant).
  double max_grid_cubes = 2e9;
  Status Validate() const;
};

struct ScenarioMap {
  std::unique_ptr<mapping::VoxelGrid> grid;  // kVoxelGrid only
  std::unique_ptr<MapQuery> map;             // bounds: the scenario's
  ScenarioMapKind kind = ScenarioMapKind::kVoxelGrid;
  double build_time_s = 0.0;  // wall clock of rasterisation and distance field
};

Result<ScenarioMap> BuildScenarioMap(const Scenario& scenario, const ScenarioMapOptions& options = {});
const char* ScenarioMapKindName(ScenarioMapKind k);

}  // namespace asv::planning
