// The voxel map files of map build and replay (see voxel_map_files.h).
#include "voxel_map_files.h"

#include "asv/mapping/map_io.h"

namespace asv::app {

Result<nlohmann::json> WriteVoxelMapFiles(const mapping::VoxelGrid& grid, const std::filesystem::path& dir,
                                          ObstacleCloudFile cloud) {
  auto bt = mapping::ExportOctoMapBinary(grid, dir / "map.bt");
  if (!bt.ok()) return bt.status();
  auto ot = mapping::ExportColorOctoMap(grid, dir / "map.ot");
  if (!ot.ok()) return ot.status();
  nlohmann::json j;
  if (cloud == ObstacleCloudFile::kWrite) {
    auto pcd = mapping::ExportObstacleCloud(grid, dir / "cloud.pcd");
    if (!pcd.ok()) return pcd.status();
    j["cloud_pcd_points"] = *pcd;
  }
  const auto counts = grid.CountByState();
  for (int i = 0; i < mapping::kNumCellStates; ++i) {
    j["cubes_by_state"][mapping::CellStateName(static_cast<mapping::CellState>(i))] = counts[i];
  }
  j["memory_bytes"] = grid.MemoryBytes();
  j["allocated_cubes"] = grid.NumCubes();
  j["resolution_m"] = grid.options().resolution_m;
  j["max_range_m"] = grid.options().max_range_m;
  j["obstacle_threshold"] = grid.options().obstacle_threshold;
  j["octomap_occupied"] = bt->occupied;
  j["octomap_free"] = bt->free;
  j["octomap_skipped"] = bt->skipped + ot->skipped;
  return j;
}

}  // namespace asv::app
