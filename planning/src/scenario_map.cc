#include "asv/planning/scenario_map.h"

#include <chrono>

namespace asv::planning {

Result<ScenarioMap> BuildScenarioMap(const Scenario& scenario, const ScenarioMapOptions& options) {
  mapping::VoxelGridOptions go;
  go.resolution_m = options.resolution_m;
  go.max_distance_m = options.max_distance_m;
  go.initial_state = mapping::CellState::kFree;  // whole map known: unobstructed space is free
  ASV_RETURN_IF_ERROR(go.Validate());
  const auto t0 = std::chrono::steady_clock::now();
  ScenarioMap out;
  out.grid = std::make_unique<mapping::VoxelGrid>(go);
  mapping::RasterizeOptions ro;  // everywhere, obstacles only
  ASV_RETURN_IF_ERROR(mapping::RasterizeScenario(scenario, ro, out.grid.get()));
  out.map = std::make_unique<VoxelGridMap>(out.grid.get(), scenario.bounds);
  out.build_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace asv::planning
