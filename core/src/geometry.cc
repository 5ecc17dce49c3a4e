#include "asv/core/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asv {

namespace {
Eigen::Matrix3d YawRotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

// Signed distance to an axis-aligned box centred at the origin with half extents h.
double BoxSdf(const Eigen::Vector3d& q, const Eigen::Vector3d& h) {
  const Eigen::Vector3d d = q.cwiseAbs() - h;
  const double outside = d.cwiseMax(0.0).norm();
  const double inside = std::min(d.maxCoeff(), 0.0);
  return outside + inside;
}

// Slab test against an axis-aligned box [lo, hi]; returns entry t > t_min.
std::optional<double> RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                             const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double t_min,
                             double t_max) {
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < lo[i] || o[i] > hi[i]) return std::nullopt;
      continue;
    }
    double a = (lo[i] - o[i]) / d[i];
    double b = (hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return std::nullopt;
  if (t0 > t_min && t0 <= t_max) return t0;
  if (t1 > t_min && t1 <= t_max) return t1;  // origin inside the box
  return std::nullopt;
}

// Permutation that brings the cylinder axis to local z.
Eigen::Vector3d ToAxisZ(const Eigen::Vector3d& v, int axis) {
  if (axis == 0) return {v.y(), v.z(), v.x()};
  if (axis == 1) return {v.z(), v.x(), v.y()};
  return v;
}
}  // namespace

void Shape::PlaneAxes(Eigen::Vector3d* u, Eigen::Vector3d* v) const {
  const Eigen::Vector3d n = normal.normalized();
  // u: the horizontal in-plane direction when there is one, else world x.
  Eigen::Vector3d a = Eigen::Vector3d::UnitZ().cross(n);
  if (a.norm() < 1e-9) a = Eigen::Vector3d::UnitX();
  *u = a.normalized();
  *v = n.cross(*u).normalized();
}

double Shape::SignedDistance(const Eigen::Vector3d& p) const {
  switch (type) {
    case ShapeType::kBox: {
      const Eigen::Vector3d q = YawRotation(yaw_rad).transpose() * (p - center);
      return BoxSdf(q, 0.5 * size);
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector3d q = ToAxisZ(p - center, axis);
      const double dr = std::hypot(q.x(), q.y()) - radius;
      const double dz = std::abs(q.z()) - 0.5 * length;
      const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
      return outside + std::min(std::max(dr, dz), 0.0);
    }
    case ShapeType::kPlane: {
      Eigen::Vector3d u, v;
      PlaneAxes(&u, &v);
      const Eigen::Vector3d d = p - center;
      const double du = std::max(std::abs(d.dot(u)) - 0.5 * size.x(), 0.0);
      const double dv = std::max(std::abs(d.dot(v)) - 0.5 * size.y(), 0.0);
      const double dn = d.dot(normal.normalized());
      return std::sqrt(du * du + dv * dv + dn * dn);
    }
  }
  return std::numeric_limits<double>::infinity();
}

std::optional<double> Shape::Raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                                     double t_max) const {
  switch (type) {
    case ShapeType::kBox: {
      const Eigen::Matrix3d Rt = YawRotation(yaw_rad).transpose();
      const Eigen::Vector3d h = 0.5 * size;
      return RayBox(Rt * (o - center), Rt * d, -h, h, t_min, t_max);
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector3d lo = ToAxisZ(o - center, axis);
      const Eigen::Vector3d ld = ToAxisZ(d, axis);
      const double hz = 0.5 * length;
      double best = std::numeric_limits<double>::infinity();
      // Side: solve |(lo + t ld)_xy|^2 = r^2.
      const double a = ld.x() * ld.x() + ld.y() * ld.y();
      if (a > 1e-15) {
        const double b = 2.0 * (lo.x() * ld.x() + lo.y() * ld.y());
        const double c = lo.x() * lo.x() + lo.y() * lo.y() - radius * radius;
        const double disc = b * b - 4 * a * c;
        if (disc >= 0) {
          const double sq = std::sqrt(disc);
          for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
            if (t > t_min && t <= t_max && std::abs(lo.z() + t * ld.z()) <= hz) best = std::min(best, t);
          }
        }
      }
      // Caps.
      if (std::abs(ld.z()) > 1e-15) {
        for (double zc : {-hz, hz}) {
          const double t = (zc - lo.z()) / ld.z();
          const Eigen::Vector3d q = lo + t * ld;
          if (t > t_min && t <= t_max && q.x() * q.x() + q.y() * q.y() <= radius * radius) {
            best = std::min(best, t);
          }
        }
      }
      if (std::isfinite(best)) return best;
      return std::nullopt;
    }
    case ShapeType::kPlane: {
      const Eigen::Vector3d n = normal.normalized();
      const double denom = n.dot(d);
      if (std::abs(denom) < 1e-15) return std::nullopt;
      const double t = n.dot(center - o) / denom;
      if (!(t > t_min && t <= t_max)) return std::nullopt;
      Eigen::Vector3d u, v;
      PlaneAxes(&u, &v);
      const Eigen::Vector3d q = o + t * d - center;
      if (std::abs(q.dot(u)) > 0.5 * size.x() || std::abs(q.dot(v)) > 0.5 * size.y()) return std::nullopt;
      return t;
    }
  }
  return std::nullopt;
}

Aabb Shape::Bounds() const {
  Aabb b;
  switch (type) {
    case ShapeType::kBox: {
      const Eigen::Matrix3d R = YawRotation(yaw_rad);
      const Eigen::Vector3d h = R.cwiseAbs() * (0.5 * size);
      b.min = center - h;
      b.max = center + h;
      break;
    }
    case ShapeType::kCylinder: {
      Eigen::Vector3d h = Eigen::Vector3d::Constant(radius);
      h[axis] = 0.5 * length;
      b.min = center - h;
      b.max = center + h;
      break;
    }
    case ShapeType::kPlane: {
      Eigen::Vector3d u, v;
      PlaneAxes(&u, &v);
      const Eigen::Vector3d h = (u.cwiseAbs() * 0.5 * size.x() + v.cwiseAbs() * 0.5 * size.y());
      b.min = center - h;
      b.max = center + h;
      break;
    }
  }
  return b;
}

}  // namespace asv
