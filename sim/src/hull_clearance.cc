#include "asv/sim/hull_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "asv/sim/sim_vehicle.h"

namespace asv::sim {
namespace {

Eigen::Matrix3d Yaw(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// An oriented box: centre c, axes (columns of R), half extents h.
struct Obb {
  Eigen::Vector3d c;
  Eigen::Matrix3d R;
  Eigen::Vector3d h;
  Eigen::Vector3d Project(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d q = R.transpose() * (x - c);
    return c + R * q.cwiseMax(-h).cwiseMin(h);
  }
  Eigen::Vector3d Support(const Eigen::Vector3d& n) const {
    const Eigen::Vector3d l = R.transpose() * n;
    Eigen::Vector3d s;
    for (int i = 0; i < 3; ++i) s[i] = l[i] >= 0 ? h[i] : -h[i];
    return c + R * s;
  }
};

// The scene object as a convex set: projection, support point and the
// directions of its faces (candidate separating axes).
class ConvexShape {
 public:
  explicit ConvexShape(const Shape& s) : s_(s) {
    if (s.type == ShapeType::kBox) {
      box_ = Obb{s.center, Yaw(s.yaw_rad), 0.5 * s.size};
      for (int i = 0; i < 3; ++i) axes_.push_back(box_.R.col(i));
    } else if (s.type == ShapeType::kCylinder) {
      axis_ = Eigen::Vector3d::Unit(s.axis);
      axes_.push_back(axis_);
    } else {
      s.PlaneAxes(&u_, &v_);
      axes_ = {s.normal.normalized(), u_, v_};
    }
  }
  Eigen::Vector3d Project(const Eigen::Vector3d& x) const {
    switch (s_.type) {
      case ShapeType::kBox: return box_.Project(x);
      case ShapeType::kCylinder: {
        const Eigen::Vector3d d = x - s_.center;
        const double z = std::clamp(d.dot(axis_), -0.5 * s_.length, 0.5 * s_.length);
        Eigen::Vector3d r = d - d.dot(axis_) * axis_;
        const double rn = r.norm();
        if (rn > s_.radius) r *= s_.radius / rn;
        return s_.center + z * axis_ + r;
      }
      case ShapeType::kPlane: {
        const Eigen::Vector3d d = x - s_.center;
        const double a = std::clamp(d.dot(u_), -0.5 * s_.size.x(), 0.5 * s_.size.x());
        const double b = std::clamp(d.dot(v_), -0.5 * s_.size.y(), 0.5 * s_.size.y());
        return s_.center + a * u_ + b * v_;
      }
    }
    return x;
  }
  // The point of the set maximising n . x.
  Eigen::Vector3d Support(const Eigen::Vector3d& n) const {
    switch (s_.type) {
      case ShapeType::kBox: return box_.Support(n);
      case ShapeType::kCylinder: {
        Eigen::Vector3d p = s_.center + (n.dot(axis_) >= 0 ? 0.5 : -0.5) * s_.length * axis_;
        const Eigen::Vector3d r = n - n.dot(axis_) * axis_;
        if (r.norm() > 1e-12) p += s_.radius * r.normalized();
        return p;
      }
      case ShapeType::kPlane:
        return s_.center + (n.dot(u_) >= 0 ? 0.5 : -0.5) * s_.size.x() * u_ +
               (n.dot(v_) >= 0 ? 0.5 : -0.5) * s_.size.y() * v_;
    }
    return s_.center;
  }
  const std::vector<Eigen::Vector3d>& axes() const { return axes_; }

 private:
  const Shape& s_;
  Obb box_{};
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ(), u_ = Eigen::Vector3d::UnitX(), v_ = Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector3d> axes_;
};

// Separating-axis lower bound on the distance along unit n (either sign):
// the gap between the two sets' projections onto the line of n.
double Gap(const Obb& hull, const ConvexShape& shape, const Eigen::Vector3d& n) {
  const double ahead = shape.Support(-n).dot(n) - hull.Support(n).dot(n);   // shape on the +n side
  const double behind = hull.Support(-n).dot(n) - shape.Support(n).dot(n);  // shape on the -n side
  return std::max(ahead, behind);
}

}  // namespace

double HullClearance(const Shape& shape, const Eigen::Vector3d& size_m, const Eigen::Vector3d& p_W, double yaw_rad) {
  const Obb hull{p_W, Yaw(yaw_rad), 0.5 * size_m};
  const ConvexShape s(shape);
  // Lower bound from the face directions of both sets and their cross
  // products: exact for face-vertex, face-face and edge-edge closest pairs.
  double lower = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d hi = hull.R.col(i);
    lower = std::max(lower, Gap(hull, s, hi));
    for (const Eigen::Vector3d& sj : s.axes()) {
      const Eigen::Vector3d c = hi.cross(sj);
      if (c.norm() > 1e-9) lower = std::max(lower, Gap(hull, s, c.normalized()));
    }
  }
  for (const Eigen::Vector3d& sj : s.axes()) lower = std::max(lower, Gap(hull, s, sj));

  Eigen::Vector3d b = s.Project(p_W);
  double upper = std::numeric_limits<double>::infinity();
  for (int it = 0; it < kHullClearanceMaxIter; ++it) {
    const Eigen::Vector3d a = hull.Project(b);
    b = s.Project(a);
    const Eigen::Vector3d d = b - a;
    upper = std::min(upper, d.norm());
    if (upper < 1e-9) break;  // the sets meet
    lower = std::max(lower, Gap(hull, s, d / d.norm()));
    if (upper - lower <= kHullClearanceTolM) return lower;
  }
  if (upper < 1e-9 || lower <= 0) {
    // Touching or penetrating: the contact model's depth.
    return -SimVehicle::Penetration(shape, size_m, p_W, yaw_rad, nullptr, nullptr);
  }
  return lower;
}

}  // namespace asv::sim
