#include "asv/render/scene_mesh.h"

#include <cmath>

#include <gtest/gtest.h>

#include "asv/core/random.h"

namespace asv::render {
namespace {

Eigen::Vector3d P(const MeshVertex& v) { return {v.position[0], v.position[1], v.position[2]}; }
Eigen::Vector3d N(const MeshVertex& v) { return {v.normal[0], v.normal[1], v.normal[2]}; }

// Every vertex lies on the exact surface (float precision) and every normal is
// unit and points out: a step along it leaves the solid.
void ExpectOnSurface(const Shape& s, const Mesh& m, double tol) {
  ASSERT_FALSE(m.vertices.empty());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (auto i : m.indices) ASSERT_LT(i, m.vertices.size());
  for (const auto& v : m.vertices) {
    EXPECT_NEAR(s.SignedDistance(P(v)), 0.0, tol);
    EXPECT_NEAR(N(v).norm(), 1.0, 1e-6);
    if (s.type != ShapeType::kPlane) {
      EXPECT_GT(s.SignedDistance(P(v) + 0.01 * N(v)), 0.005);
    }
  }
}

TEST(SceneMesh, BoxCylinderAndPlaneVerticesLieOnTheShapes) {
  RandomStream rng(9);
  for (int k = 0; k < 20; ++k) {
    Shape box;
    box.type = ShapeType::kBox;
    box.center = Eigen::Vector3d(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(0, 3));
    box.size = Eigen::Vector3d(rng.Uniform(0.1, 2), rng.Uniform(0.1, 2), rng.Uniform(0.1, 2));
    box.yaw_rad = rng.Uniform(-M_PI, M_PI);
    ExpectOnSurface(box, BuildMesh(box, {}), 1e-5);

    Shape cyl;
    cyl.type = ShapeType::kCylinder;
    cyl.center = box.center;
    cyl.radius = rng.Uniform(0.05, 1.0);
    cyl.length = rng.Uniform(0.2, 3.0);
    cyl.axis = k % 3;
    ExpectOnSurface(cyl, BuildMesh(cyl, {}), 1e-5);

    Shape plane;
    plane.type = ShapeType::kPlane;
    plane.center = box.center;
    plane.size = Eigen::Vector3d(rng.Uniform(0.5, 5), rng.Uniform(0.5, 5), 0);
    plane.normal = Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)).normalized();
    ExpectOnSurface(plane, BuildMesh(plane, {}), 1e-5);
  }
}

TEST(SceneMesh, TextureCoordinatesAreInTilesOfTheScale) {
  Shape plane;
  plane.type = ShapeType::kPlane;
  plane.size = Eigen::Vector3d(4.0, 2.0, 0);
  MeshOptions o;
  o.texture_scale_m = 0.5;
  const Mesh m = BuildMesh(plane, o);
  ASSERT_EQ(m.vertices.size(), 4u);
  // Between two corners along the 4 m side: 8 tiles.
  float umin = 1e9f, umax = -1e9f, vmin = 1e9f, vmax = -1e9f;
  for (const auto& v : m.vertices) {
    umin = std::min(umin, v.uv[0]), umax = std::max(umax, v.uv[0]);
    vmin = std::min(vmin, v.uv[1]), vmax = std::max(vmax, v.uv[1]);
  }
  EXPECT_NEAR(umax - umin, 8.0, 1e-6);
  EXPECT_NEAR(vmax - vmin, 4.0, 1e-6);
}

TEST(SceneMesh, CylinderSeamHasAWholeNumberOfTiles) {
  Shape cyl;
  cyl.type = ShapeType::kCylinder;
  cyl.radius = 0.37;
  MeshOptions o;
  o.texture_scale_m = 0.5;
  const Mesh m = BuildMesh(cyl, o);
  // Side vertices 0 and 2n are the same point at theta = 0 and 2 pi.
  const float du = m.vertices[2 * o.cylinder_segments].uv[0] - m.vertices[0].uv[0];
  EXPECT_NEAR(du, std::round(du), 1e-4);
  EXPECT_GE(du, 1.0f);
}

}  // namespace
}  // namespace asv::render
