#include "asv/core/geometry.h"

#include <cmath>

#include <gtest/gtest.h>

#include "asv/core/random.h"

namespace asv {
namespace {

// Property: for random rays that hit, the hit point lies on the surface
// (|signed distance| ~ 0), and SignedDistance is negative inside solids.
void CheckRaycastLandsOnSurface(const Shape& s) {
  RandomStream rng(42);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d o(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-5, 5));
    if (s.SignedDistance(o) < 0.01) continue;
    Eigen::Vector3d target = s.center + Eigen::Vector3d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5),
                                                        rng.Uniform(-0.5, 0.5));
    Eigen::Vector3d d = (target - o).normalized();
    auto t = s.Raycast(o, d, 0.0, 100.0);
    if (!t) continue;
    ++hits;
    EXPECT_NEAR(s.SignedDistance(o + *t * d), 0.0, 1e-9);
  }
  EXPECT_GT(hits, 100);
}

TEST(Shape, BoxRaycastAndDistanceAgree) {
  Shape b;
  b.type = ShapeType::kBox;
  b.center = {1, 2, 3};
  b.size = {1, 2, 0.5};
  b.yaw_rad = 0.3;
  CheckRaycastLandsOnSurface(b);
  EXPECT_LT(b.SignedDistance(b.center), 0.0);
  EXPECT_NEAR(b.SignedDistance(b.center + Eigen::Vector3d(0, 0, 1.25)), 1.0, 1e-12);
}

TEST(Shape, CylinderRaycastAndDistanceAgree) {
  for (int axis = 0; axis < 3; ++axis) {
    Shape c;
    c.type = ShapeType::kCylinder;
    c.center = {0.5, -1, 2};
    c.radius = 0.4;
    c.length = 1.5;
    c.axis = axis;
    CheckRaycastLandsOnSurface(c);
    Eigen::Vector3d radial = Eigen::Vector3d::Zero();
    radial[(axis + 1) % 3] = 1.0;
    EXPECT_NEAR(c.SignedDistance(c.center + radial), 0.6, 1e-12);
  }
}

TEST(Shape, PlaneIsTwoSidedAndFinite) {
  Shape p;
  p.type = ShapeType::kPlane;
  p.center = {0, 0, 0};
  p.size = {2, 2, 0};
  p.normal = {0, 0, 1};
  auto down = p.Raycast({0.5, 0.5, 3}, {0, 0, -1}, 0, 10);
  ASSERT_TRUE(down);
  EXPECT_NEAR(*down, 3.0, 1e-12);
  auto up = p.Raycast({0.5, 0.5, -2}, {0, 0, 1}, 0, 10);
  ASSERT_TRUE(up);
  EXPECT_NEAR(*up, 2.0, 1e-12);
  EXPECT_FALSE(p.Raycast({1.5, 0, 3}, {0, 0, -1}, 0, 10));  // beyond the edge
  EXPECT_NEAR(p.SignedDistance({2, 0, 0}), 1.0, 1e-12);
}

}  // namespace
}  // namespace asv
