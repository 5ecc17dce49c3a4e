// OctoMap / PCL interop of the voxel grid (see map_io.h).
#include "asv/mapping/map_io.h"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "asv/core/io.h"

namespace asv::mapping {

namespace {

constexpr int kKeyOffset = 1 << 15;  // OctoMap's tree_max_val at depth 16 (OctoMapExtentM)

bool ToKey(const Eigen::Vector3i& ci, octomap::OcTreeKey* key) {
  for (int a = 0; a < 3; ++a) {
    if (ci[a] < -kKeyOffset || ci[a] >= kKeyOffset) return false;
    (*key)[a] = static_cast<octomap::key_type>(ci[a] + kKeyOffset);
  }
  return true;
}

std::string PathName(const std::filesystem::path& p) { return p.string(); }

}  // namespace

double OctoMapExtentM(double resolution_m) { return resolution_m * kKeyOffset; }

Result<ExportStats> ExportOctoMapBinary(const VoxelGrid& grid, const std::filesystem::path& path) {
  octomap::OcTree tree(grid.resolution());
  ExportStats st;
  const float occ = tree.getClampingThresMaxLog(), fre = tree.getClampingThresMinLog();
  grid.ForEachCube([&](const CubeInfo& c) {
    const bool occupied = c.state == CellState::kObstacle;
    const bool free = c.state == CellState::kFree || c.state == CellState::kIgnored;
    if (!occupied && !free) return;
    octomap::OcTreeKey key;
    if (!ToKey(c.index, &key)) {
      ++st.skipped;
      return;
    }
    tree.setNodeValue(key, occupied ? occ : fre, /*lazy_eval=*/true);
    ++(occupied ? st.occupied : st.free);
  });
  tree.updateInnerOccupancy();
  std::ostringstream out;
  if (!tree.writeBinary(out)) return Status::IoError("cannot serialise the OctoMap for " + PathName(path));
  ASV_RETURN_IF_ERROR(WriteFileAtomic(path, out.str()));
  return st;
}

Result<ExportStats> ExportColorOctoMap(const VoxelGrid& grid, const std::filesystem::path& path) {
  octomap::ColorOcTree tree(grid.resolution());
  ExportStats st;
  const float occ = tree.getClampingThresMaxLog(), fre = tree.getClampingThresMinLog();
  grid.ForEachCube([&](const CubeInfo& c) {
    if (c.state == CellState::kUnknown) return;
    octomap::OcTreeKey key;
    if (!ToKey(c.index, &key)) {
      ++st.skipped;
      return;
    }
    const bool occupied =
        c.state == CellState::kObstacle || c.state == CellState::kOccupied || c.state == CellState::kTarget;
    tree.setNodeValue(key, occupied ? occ : fre, /*lazy_eval=*/true);
    const auto& rgb = kStateColors[static_cast<int>(c.state)];
    tree.setNodeColor(key, rgb[0], rgb[1], rgb[2]);
    ++(occupied ? st.occupied : st.free);
  });
  // ColorOcTree's updateInnerOccupancy dereferences the root unchecked: an
  // empty tree (every cube skipped) would crash there.
  if (tree.getRoot() != nullptr) tree.updateInnerOccupancy();
  std::ostringstream out;
  if (!tree.write(out)) return Status::IoError("cannot serialise the ColorOcTree for " + PathName(path));
  ASV_RETURN_IF_ERROR(WriteFileAtomic(path, out.str()));
  return st;
}

Result<std::size_t> ExportObstacleCloud(const VoxelGrid& grid, const std::filesystem::path& path) {
  std::string body;
  std::size_t n = 0;
  grid.ForEachCube([&](const CubeInfo& c) {
    if (c.state != CellState::kObstacle) return;
    const float v[4] = {static_cast<float>(c.center.x()), static_cast<float>(c.center.y()),
                        static_cast<float>(c.center.z()), static_cast<float>(c.inliers)};
    body.append(reinterpret_cast<const char*>(v), sizeof(v));
    ++n;
  });
  std::string out =
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "# ASV Inspect obstacle cube centres (world frame, metres); intensity = inlier count\n"
      "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n";
  out += "WIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) +
         "\nDATA binary\n";
  out += body;
  ASV_RETURN_IF_ERROR(WriteFileAtomic(path, out));
  return n;
}

Status OctoMapImportOptions::Validate() const { return Status::Ok(); }

Result<ImportStats> ImportOctoMapBinary(const std::filesystem::path& path, const OctoMapImportOptions& options,
                                        VoxelGrid* grid) {
  if (grid == nullptr) return Status::InvalidInput("ImportOctoMapBinary: no grid");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status::NotFound(PathName(path) + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError(PathName(path) + ": cannot open");
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(in) || in.bad()) {
    return Status::InvalidInput(PathName(path) + ": not a valid OctoMap binary (.bt) file or truncated");
  }
  // A truncated body leaves the stream failed (readBinaryData stops at EOF).
  if (in.fail()) return Status::InvalidInput(PathName(path) + ": truncated OctoMap binary");
  ImportStats st;
  st.map_resolution_m = tree.getResolution();
  const double r = grid->resolution();
  const bool same = std::abs(tree.getResolution() - r) < 1e-9 * r;
  const int depth = static_cast<int>(tree.getTreeDepth());
  std::vector<Eigen::Vector3d> occ, fre;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const bool occupied = tree.isNodeOccupied(*it);
    if (!occupied && !options.import_free) continue;
    std::vector<Eigen::Vector3d>& out = occupied ? occ : fre;
    if (same) {
      const int n = 1 << (depth - static_cast<int>(it.getDepth()));
      const octomap::OcTreeKey k = it.getIndexKey();
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) {
            const Eigen::Vector3i ci(k[0] + x - kKeyOffset, k[1] + y - kKeyOffset, k[2] + z - kKeyOffset);
            out.push_back(grid->CubeCenter(ci));
          }
    } else {
      const octomap::point3d c = it.getCoordinate();
      const double h = 0.5 * it.getSize();
      const Eigen::Vector3d center(c.x(), c.y(), c.z());
      const Eigen::Vector3i lo = grid->CubeIndex(center.array() - h + 0.5 * r);
      const Eigen::Vector3i hi = grid->CubeIndex(center.array() + h - 0.5 * r);
      bool any = false;
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x) {
            const Eigen::Vector3d cc = grid->CubeCenter({x, y, z});
            if (((cc - center).array().abs() <= h).all()) {
              out.push_back(cc);
              any = true;
            }
          }
      if (!any) out.push_back(grid->CubeCenter(grid->CubeIndex(center)));
    }
  }
  st.occupied_cubes = occ.size();
  st.free_cubes = fre.size();
  grid->SetStates(fre, CellState::kFree);
  grid->SetStates(occ, CellState::kObstacle);  // obstacles win where leaves of both kinds share a cube
  return st;
}

Status CloudFilterOptions::Validate() const {
  if (!(voxel_leaf_m >= 0.0) || !std::isfinite(voxel_leaf_m)) return Status::InvalidInput("voxel_leaf_m must be >= 0");
  if (outlier_mean_k < 0) return Status::InvalidInput("outlier_mean_k must be >= 0");
  if (!(outlier_stddev_mul > 0.0)) return Status::InvalidInput("outlier_stddev_mul must be > 0");
  return Status::Ok();
}

std::vector<Eigen::Vector3d> FilterCloud(const std::vector<Eigen::Vector3d>& points,
                                         const CloudFilterOptions& options) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    if (p.allFinite()) cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                      static_cast<float>(p.z())));
  }
  if (options.voxel_leaf_m > 0.0) {
    pcl::VoxelGrid<pcl::PointXYZ> vg;
    vg.setInputCloud(cloud);
    const float leaf = static_cast<float>(options.voxel_leaf_m);
    vg.setLeafSize(leaf, leaf, leaf);
    auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    vg.filter(*out);
    cloud = out;
  }
  if (options.outlier_mean_k > 0 && cloud->size() > static_cast<std::size_t>(options.outlier_mean_k)) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(cloud);
    sor.setMeanK(options.outlier_mean_k);
    sor.setStddevMulThresh(options.outlier_stddev_mul);
    auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    sor.filter(*out);
    cloud = out;
  }
  std::vector<Eigen::Vector3d> result;
  result.reserve(cloud->size());
  for (const auto& p : cloud->points) result.emplace_back(p.x, p.y, p.z);
  return result;
}

}  // namespace asv::mapping
