// Analytic worlds for the planning unit tests (voxblox-style: known boxes, so
// every distance is exact and hand-computable). Not part of the library.
#pragma once

#include <algorithm>
#include <vector>

#include <Eigen/Core>

#include "asv/planning/map_query.h"

namespace asv::planning::testing {

// Axis-aligned boxes as obstacles and one optional axis-aligned unknown region;
// exact Euclidean distances (to the box surface, 0 inside) saturating at max_distance.
class BoxWorld final : public MapQuery {
 public:
  explicit BoxWorld(const Aabb& bounds, double resolution = 0.1, double max_distance = 3.0)
      : bounds_(bounds), resolution_(resolution), max_distance_(max_distance) {}
  void AddBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max) { boxes_.push_back({min, max}); }
  void SetUnknown(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
    unknown_ = {min, max};
    has_unknown_ = true;
  }

  Aabb Bounds() const override { return bounds_; }
  double Resolution() const override { return resolution_; }
  double MaxDistance() const override { return max_distance_; }
  double DistanceToObstacle(const Eigen::Vector3d& p) const override {
    double d = max_distance_;
    for (const Aabb& b : boxes_) d = std::min(d, BoxDistance(b, p));
    return d;
  }
  double DistanceToUnknown(const Eigen::Vector3d& p) const override {
    return has_unknown_ ? std::min(max_distance_, BoxDistance(unknown_, p)) : max_distance_;
  }
  MapCell CellAt(const Eigen::Vector3d& p) const override {
    if (!bounds_.Contains(p)) return MapCell::kOutside;
    for (const Aabb& b : boxes_) {
      if (b.Contains(p)) return MapCell::kObstacle;
    }
    if (has_unknown_ && unknown_.Contains(p)) return MapCell::kUnknown;
    return MapCell::kFree;
  }

  static double BoxDistance(const Aabb& b, const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p.cwiseMax(b.min).cwiseMin(b.max);
    return (p - q).norm();
  }

 private:
  Aabb bounds_;
  double resolution_, max_distance_;
  std::vector<Aabb> boxes_;
  Aabb unknown_;
  bool has_unknown_ = false;
};

inline Aabb Box(double x0, double y0, double z0, double x1, double y1, double z1) {
  Aabb b;
  b.min = Eigen::Vector3d(x0, y0, z0);
  b.max = Eigen::Vector3d(x1, y1, z1);
  return b;
}

}  // namespace asv::planning::testing
