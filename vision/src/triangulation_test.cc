// Triangulation against analytic depth: seeded points projected into a known rig.
#include "asv/vision/triangulation.h"

#include <gtest/gtest.h>

#include "asv/core/random.h"

namespace asv::vision {
namespace {

TEST(Triangulation, RecoversSeededPointsProjectedIntoTheRig) {
  const StereoRig rig = StereoRig::Default();
  RandomStream rng(2024);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(rng.Uniform(-2, 2), rng.Uniform(-1, 1), rng.Uniform(0.3, 30.0));
    const auto uv_l = rig.camera.Project(p);
    const auto uv_r = rig.camera.Project(p - Eigen::Vector3d(rig.baseline_m, 0, 0));
    ASSERT_TRUE(uv_l && uv_r);
    ASSERT_NEAR(uv_l->y(), uv_r->y(), 1e-9);  // rectified: same row
    const double d = uv_l->x() - uv_r->x();
    const auto t = TriangulateRectified(rig, *uv_l, d, 0.5);
    ASSERT_TRUE(t.has_value());
    // Exact arithmetic up to rounding: relative 1e-9.
    EXPECT_NEAR((t->p_C0 - p).norm(), 0.0, 1e-9 * p.norm());
    // sigma_z against the derivative of z(d) = f b / d by central differences.
    const double h = 1e-4;
    const double dz_dd = (rig.DepthAt(d - h) - rig.DepthAt(d + h)) / (2 * h);
    EXPECT_NEAR(t->sigma_z_m, dz_dd * 0.5, 1e-6 * t->sigma_z_m);
    EXPECT_NEAR(t->sigma_z_m, p.z() * p.z() / (rig.camera.fx * rig.baseline_m) * 0.5, 1e-9 * p.z());
  }
}

TEST(Triangulation, RejectsZeroAndNegativeDisparity) {
  const StereoRig rig = StereoRig::Default();
  EXPECT_FALSE(TriangulateRectified(rig, {100, 100}, 0.0, 0.5).has_value());
  EXPECT_FALSE(TriangulateRectified(rig, {100, 100}, -3.0, 0.5).has_value());
}

TEST(Triangulation, DepthSigmaGrowsWithTheSquareOfDepth) {
  const StereoRig rig = StereoRig::Default();
  EXPECT_NEAR(DepthSigma(rig, 4.0, 1.0) / DepthSigma(rig, 2.0, 1.0), 4.0, 1e-12);
}

}  // namespace
}  // namespace asv::vision
