// The voxel map files that `asv map build` and `asv replay` write, in one place:
// map.bt (OctoMap binary: obstacle cubes occupied, observed free cubes free),
// map.ot (ColorOcTree of every observed cube, coloured by state) and, when
// asked, cloud.pcd (obstacle cube centres, mapping::ExportObstacleCloud). The
// returned JSON holds the map's part of stats.json: cubes_by_state (observed
// cubes per mapping::CellState name), memory_bytes, allocated_cubes,
// resolution_m, max_range_m, obstacle_threshold, octomap_occupied /
// octomap_free / octomap_skipped and (with the cloud) cloud_pcd_points.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "asv/core/status.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::app {

enum class ObstacleCloudFile { kWrite, kSkip };

// Writes into dir (an existing folder, normally a StagedDirectory's); the
// first failed write is returned (the caller discards the staged folder).
Result<nlohmann::json> WriteVoxelMapFiles(const mapping::VoxelGrid& grid, const std::filesystem::path& dir,
                                          ObstacleCloudFile cloud);

}  // namespace asv::app
