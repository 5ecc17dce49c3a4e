// Exact scene geometry: boxes (with yaw), cylinders (axis along x, y or z) and
// finite planes (rectangles). Used by the renderer (meshes), the simulator
// (collisions, wall contact), the oracle perception (ray casts) and the tests
// (analytic truth). World frame, metres.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace asv {

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Eigen::Vector3d Size() const { return max - min; }
};

enum class ShapeType { kBox, kCylinder, kPlane };

struct Shape {
  ShapeType type = ShapeType::kBox;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  // kBox: full extents along its local x, y, z. kPlane: extents along the two
  // in-plane axes in x = size.x(), y = size.y() (z unused).
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double yaw_rad = 0.0;   // kBox only: rotation about world z
  double radius = 0.5;    // kCylinder
  double length = 1.0;    // kCylinder: along its axis
  int axis = 2;           // kCylinder: 0 = x, 1 = y, 2 = z
  // kPlane: the unit normal (which side is seen does not matter; both are).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();

  // Euclidean distance from p to the shape's surface; negative inside solids
  // (boxes, cylinders). Planes have no inside: always >= 0.
  double SignedDistance(const Eigen::Vector3d& p) const;
  // First intersection of the ray origin + t * dir (dir unit) with t in
  // (t_min, t_max]; nullopt when it misses.
  std::optional<double> Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                double t_min, double t_max) const;
  Aabb Bounds() const;
  // Two unit vectors spanning a plane shape (u along size.x(), v along size.y()).
  void PlaneAxes(Eigen::Vector3d* u, Eigen::Vector3d* v) const;
};

}  // namespace asv
