// Triangle meshes of the scene shapes (core/geometry.h) for the renderer:
// boxes with yaw, cylinders along x, y or z with end caps, finite planes.
// World frame, metres. Texture coordinates are in tiles: one unit of (u, v)
// spans `texture_scale_m` metres of surface, so a texture repeats at that
// world size on every face.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "asv/core/geometry.h"
#include "asv/core/status.h"

namespace asv::render {

struct MeshVertex {
  float position[3];  // world frame, metres
  float normal[3];    // unit, outward for solids (planes: Shape::normal)
  float uv[2];        // texture tiles
};

struct Mesh {
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles
};

struct MeshOptions {
  double texture_scale_m = 1.0;  // world size of one texture tile, > 0
  Eigen::Vector2d uv_offset = Eigen::Vector2d::Zero();  // tiles, added to every uv
  // Cylinder facets around the axis; the chord error is r * (1 - cos(pi / n)),
  // 1.2 mm for r = 1 m at n = 64.
  int cylinder_segments = 64;
  // texture_scale_m positive and finite, uv_offset finite, cylinder_segments >= 3.
  Status Validate() const;
};

// Preconditions: the shape is valid (positive extents, unit-length normal) and
// options.Validate() is ok (aborts otherwise).
Mesh BuildMesh(const Shape& shape, const MeshOptions& options);

}  // namespace asv::render
