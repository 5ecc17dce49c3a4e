#include "asv/render/scene_mesh.h"

#include <cmath>

#include <Eigen/Geometry>

#include "asv/core/check.h"

namespace asv::render {

namespace {

void Push(Mesh* m, const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector2d& uv) {
  MeshVertex v;
  for (int i = 0; i < 3; ++i) {
    v.position[i] = static_cast<float>(p[i]);
    v.normal[i] = static_cast<float>(n[i]);
  }
  v.uv[0] = static_cast<float>(uv.x());
  v.uv[1] = static_cast<float>(uv.y());
  m->vertices.push_back(v);
}

// A rectangle centre c, in-plane unit axes a, b with half extents ha, hb.
// uv measured from the corner (-ha, -hb) in metres / scale.
void AddQuad(Mesh* m, const Eigen::Vector3d& c, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             double ha, double hb, const Eigen::Vector3d& n, const MeshOptions& o) {
  const auto base = static_cast<std::uint32_t>(m->vertices.size());
  const double s = o.texture_scale_m;
  const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (const auto& k : corners) {
    const Eigen::Vector3d p = c + k[0] * ha * a + k[1] * hb * b;
    const Eigen::Vector2d uv((k[0] + 1) * ha / s, (k[1] + 1) * hb / s);
    Push(m, p, n, uv + o.uv_offset);
  }
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m->indices.push_back(base + i);
}

// Cylinder local frame (axis along local z) to world axes, the inverse of
// geometry.cc's ToAxisZ.
Eigen::Vector3d FromAxisZ(const Eigen::Vector3d& l, int axis) {
  if (axis == 0) return {l.z(), l.x(), l.y()};
  if (axis == 1) return {l.y(), l.z(), l.x()};
  return l;
}

void BuildBox(const Shape& s, const MeshOptions& o, Mesh* m) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d h = 0.5 * s.size;
  for (int axis = 0; axis < 3; ++axis) {
    const int ia = (axis + 1) % 3, ib = (axis + 2) % 3;
    for (double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d n = sign * R.col(axis);
      const Eigen::Vector3d c = s.center + h[axis] * n;
      AddQuad(m, c, R.col(ia), R.col(ib), h[ia], h[ib], n, o);
    }
  }
}

void BuildCylinder(const Shape& s, const MeshOptions& o, Mesh* m) {
  const int n = o.cylinder_segments;
  const double hz = 0.5 * s.length;
  // Whole number of tiles around the circumference, so the seam matches.
  const double circumference = 2.0 * M_PI * s.radius;
  const double tiles_around = std::max(1.0, std::round(circumference / o.texture_scale_m));
  const double su = circumference / tiles_around;
  const auto side = static_cast<std::uint32_t>(m->vertices.size());
  for (int i = 0; i <= n; ++i) {
    const double th = 2.0 * M_PI * i / n;
    const Eigen::Vector3d radial(std::cos(th), std::sin(th), 0.0);
    const Eigen::Vector3d nw = FromAxisZ(radial, s.axis);
    for (double z : {-hz, hz}) {
      const Eigen::Vector3d p = s.center + FromAxisZ(s.radius * radial + Eigen::Vector3d(0, 0, z), s.axis);
      Push(m, p, nw, Eigen::Vector2d(th * s.radius / su, (z + hz) / o.texture_scale_m) + o.uv_offset);
    }
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a = side + 2 * i, b = a + 1, c = a + 2, d = a + 3;
    for (std::uint32_t k : {a, c, d, a, d, b}) m->indices.push_back(k);
  }
  for (double sign : {-1.0, 1.0}) {
    const Eigen::Vector3d nw = FromAxisZ(Eigen::Vector3d(0, 0, sign), s.axis);
    const auto centre = static_cast<std::uint32_t>(m->vertices.size());
    const Eigen::Vector3d pc = s.center + FromAxisZ(Eigen::Vector3d(0, 0, sign * hz), s.axis);
    Push(m, pc, nw, Eigen::Vector2d::Zero() + o.uv_offset);
    for (int i = 0; i <= n; ++i) {
      const double th = 2.0 * M_PI * i / n;
      const Eigen::Vector3d l(s.radius * std::cos(th), s.radius * std::sin(th), sign * hz);
      Push(m, s.center + FromAxisZ(l, s.axis), nw,
           Eigen::Vector2d(l.x(), l.y()) / o.texture_scale_m + o.uv_offset);
    }
    for (int i = 0; i < n; ++i) {
      for (std::uint32_t k : {centre, centre + 1 + i, centre + 2 + i}) m->indices.push_back(k);
    }
  }
}

void BuildPlane(const Shape& s, const MeshOptions& o, Mesh* m) {
  Eigen::Vector3d u, v;
  s.PlaneAxes(&u, &v);
  AddQuad(m, s.center, u, v, 0.5 * s.size.x(), 0.5 * s.size.y(), s.normal.normalized(), o);
}

}  // namespace

Status MeshOptions::Validate() const {
  if (!(texture_scale_m > 0) || !std::isfinite(texture_scale_m)) {
    return Status::InvalidInput("texture_scale_m must be positive and finite");
  }
  if (!uv_offset.allFinite()) return Status::InvalidInput("uv_offset must be finite");
  if (cylinder_segments < 3) return Status::InvalidInput("a cylinder needs at least 3 segments");
  return Status::Ok();
}

Mesh BuildMesh(const Shape& shape, const MeshOptions& options) {
  const Status valid = options.Validate();
  ASV_CHECK(valid.ok(), "MeshOptions: " + valid.message());
  Mesh m;
  switch (shape.type) {
    case ShapeType::kBox: BuildBox(shape, options, &m); break;
    case ShapeType::kCylinder: BuildCylinder(shape, options, &m); break;
    case ShapeType::kPlane: BuildPlane(shape, options, &m); break;
  }
  return m;
}

}  // namespace asv::render
