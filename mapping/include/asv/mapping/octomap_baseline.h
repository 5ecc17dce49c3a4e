// OctoMap itself on the same input as the voxel grid, for the agreement tests and
// the side-by-side benchmark (`asv bench map`). A thin owner of an octomap::OcTree
// (the header stays free of OctoMap includes).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace asv::mapping {

class OctoMapBaseline {
 public:
  // resolution_m: leaf size; max_range_m: OctoMap's maxrange for insertPointCloud (<= 0: unlimited).
  OctoMapBaseline(double resolution_m, double max_range_m);
  ~OctoMapBaseline();
  OctoMapBaseline(const OctoMapBaseline&) = delete;
  OctoMapBaseline& operator=(const OctoMapBaseline&) = delete;

  // octomap::OcTree::insertPointCloud (free-space ray casting, endpoints occupied).
  // Returns wall-clock milliseconds.
  double InsertPointCloud(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Vector3d& origin_W);
  // Endpoint-only: updateNode(p, true) for every point. Returns milliseconds.
  double UpdateEndpoints(const std::vector<Eigen::Vector3d>& points_W);
  // Leaf keys of occupied nodes (expanded to the finest depth) as cube indices (key - 2^15).
  std::vector<Eigen::Vector3i> OccupiedCubes() const;
  std::size_t NumLeafNodes() const;
  std::size_t MemoryBytes() const;
  void Clear();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asv::mapping
