// Interop of the voxel grid with OctoMap and PCL: export of map.bt
// (OctoMap binary), map.ot (ColorOcTree, a colour per state) and cloud.pcd
// (obstacle cube centres, inlier count as intensity); import of an OctoMap .bt
// as a prior map; point-cloud files (PCD, OctoMap ScanGraph .graph, plain text)
// and optional PCL filtering of incoming clouds. OctoMap and PCL stay behind this
// header (no third-party includes here).
//
// Cube <-> OctoMap key: our cube index i (floor(p / r)) is OctoMap key i + 2^15
// at the same resolution, so cubes with |i| >= 2^15 (beyond +-3276.8 m at 0.1 m,
// OctoMap's depth-16 extent) cannot be exported and are counted as skipped.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::mapping {

// Colours of map.ot per CellState (RGB), indexed by CellState.
inline constexpr std::array<std::array<std::uint8_t, 3>, kNumCellStates> kStateColors = {{
    {128, 128, 128},  // unknown (observed as unknown: only through SetState)
    {170, 210, 255},  // free
    {255, 165, 0},    // occupied (below the inlier threshold)
    {220, 20, 20},    // obstacle
    {20, 200, 20},    // target
    {200, 200, 200},  // ignored
}};

struct ExportStats {
  std::size_t occupied = 0;  // nodes written as occupied
  std::size_t free = 0;      // nodes written as free
  std::size_t skipped = 0;   // cubes outside OctoMap's key range
};

// map.bt: obstacle cubes occupied, observed-free (and ignored) cubes free, at the
// grid's resolution; written atomically (temporary name + rename).
Result<ExportStats> ExportOctoMapBinary(const VoxelGrid& grid, const std::filesystem::path& path);
// map.ot: a ColorOcTree with every observed cube; obstacle, occupied and target
// occupied, free and ignored free; colour from kStateColors.
Result<ExportStats> ExportColorOctoMap(const VoxelGrid& grid, const std::filesystem::path& path);
// cloud.pcd (binary PCD v0.7, PCL's pcl::PointXYZI layout): obstacle cube centres,
// intensity = inlier count. Returns the number of points.
Result<std::size_t> ExportObstacleCloud(const VoxelGrid& grid, const std::filesystem::path& path);

struct OctoMapImportOptions {
  bool import_free = true;  // also write the map's free leaves as observed-free cubes
  Status Validate() const;  // every value is valid (kept for the Options idiom)
};
struct ImportStats {
  std::size_t occupied_cubes = 0, free_cubes = 0;
  double map_resolution_m = 0.0;
};
// Reads an OctoMap binary (.bt) as a prior map: occupied leaves -> kObstacle,
// free leaves -> kFree. At equal resolution the leaves map one to one onto cubes
// (pruned leaves are expanded); otherwise every cube whose centre lies in a leaf
// takes its state (a leaf smaller than a cube sets the cube holding its centre).
// Missing / unreadable / truncated file: NotFound / InvalidInput naming it.
Result<ImportStats> ImportOctoMapBinary(const std::filesystem::path& path, const OctoMapImportOptions& options,
                                        VoxelGrid* grid);

// The half-width of the cube of space OctoMap's 16-bit keys address at
// `resolution_m`: 2^15 cubes each side of the origin (3276.8 m at 0.10 m).
double OctoMapExtentM(double resolution_m);

// The most points one cloud file may hold (all scans together): 20 million
// (480 MB as Eigen::Vector3d). Larger files are refused before allocating.
inline constexpr std::size_t kMaxCloudPoints = 20'000'000;

// One scan of a cloud file: points in the world frame and the sensor origin.
struct Scan {
  std::vector<Eigen::Vector3d> points_W;
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  bool has_origin = false;  // false: the file gave no origin (PCD / text without NODE)
};
// Reads a point cloud: .pcd (any PCL PCD encoding; x y z fields), .graph
// (octomap::ScanGraph binary: each node's scan transformed by its pose, origin =
// the pose's translation), anything else as text: one "x y z" per line (more
// numeric columns ignored, '#' comments), optionally "NODE x y z roll pitch yaw"
// lines starting a new scan from that origin (OctoMap's log format). NaN / inf
// points are kept (InsertPoints skips and counts them); a NaN / inf origin is an
// error. A PCD header is checked before PCL reads the file: known entries only,
// FIELDS / SIZE / TYPE / COUNT consistent, WIDTH x HEIGHT = POINTS at most
// kMaxCloudPoints, DATA ascii / binary / binary_compressed with the bytes (or,
// for ascii, the lines of numbers) the header promises. Missing file: NotFound;
// a truncated or malformed file or more than kMaxCloudPoints points:
// InvalidInput naming the file (and line).
Result<std::vector<Scan>> ReadCloudFile(const std::filesystem::path& path);

// Every scan origin (a scan without one: `default_origin_W`) and every finite
// point inside OctoMapExtentM(resolution_m) of the world origin, less one cube,
// so the map and its rays stay exportable. InvalidInput naming `file` (or
// `origin_flag` for the default origin), the scan / point and the extent.
Status CheckCloudExtent(const std::vector<Scan>& scans, const Eigen::Vector3d& default_origin_W,
                        double resolution_m, const std::string& file, const std::string& origin_flag);

// Optional PCL filtering of an incoming cloud (off by default).
struct CloudFilterOptions {
  double voxel_leaf_m = 0.0;      // > 0: pcl::VoxelGrid downsampling (centroid per leaf)
  int outlier_mean_k = 0;         // > 0: pcl::StatisticalOutlierRemoval with this many neighbours
  double outlier_stddev_mul = 1.0;
  Status Validate() const;
};
// Non-finite points are dropped first. Frame unchanged.
std::vector<Eigen::Vector3d> FilterCloud(const std::vector<Eigen::Vector3d>& points, const CloudFilterOptions& options);

}  // namespace asv::mapping
