// OctoMap on the same input as the voxel grid (see octomap_baseline.h).
#include "asv/mapping/octomap_baseline.h"

#include <octomap/OcTree.h>

#include <chrono>

namespace asv::mapping {

struct OctoMapBaseline::Impl {
  Impl(double res, double range) : tree(res), max_range(range) {}
  octomap::OcTree tree;
  double max_range;
};

OctoMapBaseline::OctoMapBaseline(double resolution_m, double max_range_m)
    : impl_(std::make_unique<Impl>(resolution_m, max_range_m)) {}
OctoMapBaseline::~OctoMapBaseline() = default;

namespace {
double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

double OctoMapBaseline::InsertPointCloud(const std::vector<Eigen::Vector3d>& points_W,
                                         const Eigen::Vector3d& origin_W) {
  octomap::Pointcloud cloud;
  cloud.reserve(points_W.size());
  for (const Eigen::Vector3d& p : points_W) {
    cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  const octomap::point3d o(static_cast<float>(origin_W.x()), static_cast<float>(origin_W.y()),
                           static_cast<float>(origin_W.z()));
  const auto t0 = std::chrono::steady_clock::now();
  impl_->tree.insertPointCloud(cloud, o, impl_->max_range > 0 ? impl_->max_range : -1.0);
  return MsSince(t0);
}

double OctoMapBaseline::UpdateEndpoints(const std::vector<Eigen::Vector3d>& points_W) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const Eigen::Vector3d& p : points_W) {
    impl_->tree.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                            static_cast<float>(p.z())),
                           true);
  }
  return MsSince(t0);
}

std::vector<Eigen::Vector3i> OctoMapBaseline::OccupiedCubes() const {
  std::vector<Eigen::Vector3i> out;
  const octomap::OcTree& t = impl_->tree;
  const int depth = static_cast<int>(t.getTreeDepth());
  constexpr int kOffset = 1 << 15;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    if (!t.isNodeOccupied(*it)) continue;
    const int n = 1 << (depth - static_cast<int>(it.getDepth()));
    const octomap::OcTreeKey k = it.getIndexKey();
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) out.emplace_back(k[0] + x - kOffset, k[1] + y - kOffset, k[2] + z - kOffset);
  }
  return out;
}

std::size_t OctoMapBaseline::NumLeafNodes() const { return impl_->tree.getNumLeafNodes(); }
std::size_t OctoMapBaseline::MemoryBytes() const { return impl_->tree.memoryUsage(); }
void OctoMapBaseline::Clear() { impl_->tree.clear(); }

}  // namespace asv::mapping
