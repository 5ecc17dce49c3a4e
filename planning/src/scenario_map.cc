#include "asv/planning/scenario_map.h"

#include <chrono>

#include "asv/planning/geometry_map.h"
#include "asv/planning/voxel_grid_map.h"

namespace asv::planning {

const char* ScenarioMapKindName(ScenarioMapKind k) {
  switch (k) {
    case ScenarioMapKind::kAuto: return "auto";
    case ScenarioMapKind::kVoxelGrid: return "voxel_grid";
    case ScenarioMapKind::kGeometry: return "geometry";
  }
  return "auto";
}

Status ScenarioMapOptions::Validate() const {
  if (!(resolution_m > 0.0) || !(max_distance_m > 0.0) || !(max_grid_cubes > 0.0)) {
    return Status::InvalidInput("map resolution, max distance and grid-cube limit must be > 0");
  }
  return Status::Ok();
}

Result<ScenarioMap> BuildScenarioMap(const Scenario& scenario, const ScenarioMapOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  const auto t0 = std::chrono::steady_clock::now();
  ScenarioMap out;
  out.kind = options.kind;
  if (out.kind == ScenarioMapKind::kAuto) {
    const Eigen::Vector3d n = scenario.bounds.Size() / options.resolution_m;
    out.kind = n.x() * n.y() * n.z() <= options.max_grid_cubes ? ScenarioMapKind::kVoxelGrid
                                                                : ScenarioMapKind::kGeometry;
  }
  if (out.kind == ScenarioMapKind::kGeometry) {
    out.map = std::make_unique<GeometryMap>(scenario, options.resolution_m, options.max_distance_m);
  } else {
    mapping::VoxelGridOptions go;
    go.resolution_m = options.resolution_m;
    go.max_distance_m = options.max_distance_m;
    go.initial_state = mapping::CellState::kFree;  // whole map known: unobstructed space is free
    ASV_RETURN_IF_ERROR(go.Validate());
    out.grid = std::make_unique<mapping::VoxelGrid>(go);
    // Only obstacles within max_distance of the bounds (that can be nearest to
    // a point inside) are rasterised. This keeps the plant's 130 x 130 m ground
    // plane from costing a halo far past the bounds. The field is not clipped
    // (a clip box drops the obstacles outside it, walls just past the bounds
    // among them).
    mapping::RasterizeOptions ro;  // obstacles only
    ro.clip_min = (scenario.bounds.min.array() - options.max_distance_m).matrix();
    ro.clip_max = (scenario.bounds.max.array() + options.max_distance_m).matrix();
    ASV_RETURN_IF_ERROR(mapping::RasterizeScenario(scenario, ro, out.grid.get()));
    out.map = std::make_unique<VoxelGridMap>(out.grid.get(), scenario.bounds);
  }
  out.build_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace asv::planning
