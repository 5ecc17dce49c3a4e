#include "asv/planning/cost.h"

#include <algorithm>
#include <cmath>

#include "asv/planning/validity.h"

namespace asv::planning {

Status CostOptions::Validate() const {
  const CostWeights& w = weights;
  if (!(w.length >= 0 && w.angular >= 0 && w.waypoints >= 0 && w.obstacle >= 0 && w.unknown >= 0)) {
    return Status::InvalidInput("cost weights must be >= 0");
  }
  if (!(obstacle_influence_m > 0.0) || !(unknown_influence_m > 0.0)) {
    return Status::InvalidInput("cost influence radii must be > 0");
  }
  if (!(required_clearance_m >= 0.0)) return Status::InvalidInput("required clearance must be >= 0");
  return Status::Ok();
}

CostModel::CostModel(const MapQuery* map, const CostOptions& options)
    : map_(map), options_(options) {
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
  ASV_CHECK(map_ != nullptr || (options_.weights.obstacle == 0.0 && options_.weights.unknown == 0.0),
            "a CostModel with obstacle or unknown weights needs a map");
}

void CostModel::SegmentTerms(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double* obstacle,
                             double* unknown) const {
  *obstacle = 0.0;
  *unknown = 0.0;
  const bool want_obs = options_.weights.obstacle > 0.0;
  const bool want_unk = options_.weights.unknown > 0.0;
  if (map_ == nullptr || (!want_obs && !want_unk)) return;
  const double len = (b - a).norm();
  if (len <= 0.0) return;
  // Midpoint rule, steps no longer than one cube.
  const int n = std::max(1, static_cast<int>(std::ceil(len / map_->Resolution())));
  const double h = len / n;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = a + (b - a) * ((i + 0.5) / n);
    if (want_obs) {
      const double d = map_->DistanceToObstacle(p) - options_.required_clearance_m;
      *obstacle += h * std::max(0.0, 1.0 - d / options_.obstacle_influence_m);
    }
    if (want_unk) {
      const double u = map_->DistanceToUnknown(p);
      *unknown += h * std::max(0.0, 1.0 - u / options_.unknown_influence_m);
    }
  }
}

double CostModel::AngularChange(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c) {
  return YawChange(a, b, c) + std::abs(SegmentPitch(b, c) - SegmentPitch(a, b));
}

double CostModel::SegmentCost(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const CostWeights& w = options_.weights;
  double obs = 0.0, unk = 0.0;
  SegmentTerms(a, b, &obs, &unk);
  return w.length * (b - a).norm() + w.waypoints + w.obstacle * obs + w.unknown * unk;
}

double CostModel::JunctionCost(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) const {
  if (options_.weights.angular == 0.0) return 0.0;
  return options_.weights.angular * AngularChange(a, b, c);
}

double CostModel::LowerBound(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  return options_.weights.length * (b - a).norm();
}

CostTerms CostModel::Evaluate(const std::vector<Eigen::Vector3d>& pts) const {
  CostTerms t;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    t.length += (pts[i + 1] - pts[i]).norm();
    double obs = 0.0, unk = 0.0;
    SegmentTerms(pts[i], pts[i + 1], &obs, &unk);
    t.obstacle += obs;
    t.unknown += unk;
    if (i > 0) t.angular += AngularChange(pts[i - 1], pts[i], pts[i + 1]);
  }
  t.waypoints = pts.empty() ? 0.0 : static_cast<double>(pts.size() - 1);
  const CostWeights& w = options_.weights;
  t.total = w.length * t.length + w.angular * t.angular + w.waypoints * t.waypoints +
            w.obstacle * t.obstacle + w.unknown * t.unknown;
  return t;
}

CostTerms CostModel::Evaluate(const Path& path) const { return Evaluate(Positions(path)); }

std::vector<Eigen::Vector3d> Positions(const Path& path) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(path.size());
  for (const auto& w : path) out.push_back(w.p);
  return out;
}

Path MakePath(const std::vector<Eigen::Vector3d>& points, double start_yaw_rad,
              double goal_yaw_rad) {
  Path out;
  out.reserve(points.size());
  double yaw = start_yaw_rad;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i + 1 < points.size()) {
      const Eigen::Vector2d d = (points[i + 1] - points[i]).head<2>();
      if (d.norm() > 1e-6) yaw = std::atan2(d.y(), d.x());
    } else {
      yaw = goal_yaw_rad;
    }
    out.push_back(Waypoint{points[i], yaw});
  }
  return out;
}

}  // namespace asv::planning
