// Tests for pose helpers, seeded random streams, the camera model and staged output.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "asv/core/camera.h"
#include "asv/core/io.h"
#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "asv/core/waypoint.h"

namespace asv {
namespace {

TEST(RandomStream, SameSeedSameSequenceDifferentNamesDifferentSeeds) {
  RandomStream a(DeriveSeed(7, "planner")), b(DeriveSeed(7, "planner"));
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.Normal(), b.Normal());
  EXPECT_NE(DeriveSeed(7, "planner"), DeriveSeed(7, "vision"));
  EXPECT_NE(DeriveSeed(7, "planner"), DeriveSeed(8, "planner"));
}

TEST(RandomStream, NormalHasUnitMomentsOverManySamples) {
  RandomStream r(1);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    double x = r.Normal();
    s += x;
    s2 += x * x;
  }
  // Standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032; 5 sigma.
  EXPECT_NEAR(s / n, 0.0, 0.011);
  EXPECT_NEAR(s2 / n, 1.0, 0.016);
}

TEST(Pose, YawRoundTripsAndWrapAngleStaysInRange) {
  for (double yaw = -3.0; yaw <= 3.0; yaw += 0.25) {
    EXPECT_NEAR(YawOf(PoseFromYaw(Eigen::Vector3d(1, 2, 3), yaw)), yaw, 1e-12);
  }
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI / 2 + 4 * M_PI), -M_PI / 2, 1e-12);
}

TEST(Camera, ForwardCameraLooksAlongBodyX) {
  const StereoRig rig = StereoRig::Default();
  ASSERT_TRUE(rig.Validate().ok());
  const Eigen::Vector3d z_C_in_B = rig.T_B_C0.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(z_C_in_B.isApprox(Eigen::Vector3d::UnitX()));
  // Right camera sits to the right of the left one: body -y.
  EXPECT_NEAR(rig.T_B_C1().translation().y(), -rig.baseline_m, 1e-12);
  auto uv = rig.camera.Project(Eigen::Vector3d(0.2, -0.1, 2.0));
  ASSERT_TRUE(uv);
  EXPECT_TRUE(rig.camera.Backproject(*uv, 2.0).isApprox(Eigen::Vector3d(0.2, -0.1, 2.0)));
  EXPECT_NEAR(rig.DepthAt(rig.DisparityAt(3.7)), 3.7, 1e-12);
}

TEST(Waypoint, ParsesDegreesAndRejectsGarbage) {
  auto w = ParseWaypoint("1, 2,3,90");
  ASSERT_TRUE(w.ok());
  EXPECT_NEAR(w->yaw_rad, M_PI / 2, 1e-12);
  EXPECT_FALSE(ParseWaypoint("1,2,3").ok());
  EXPECT_FALSE(ParseWaypoint("1,2,x,4").ok());
  EXPECT_FALSE(ParseWaypoint("1,2,nan,4").ok());
}

TEST(StagedDirectory, LeavesNothingBehindUnlessCommitted) {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / "asv_staged_test";
  fs::remove_all(base);
  fs::create_directories(base);
  {
    auto dir = StagedDirectory::Create(base / "out");
    ASSERT_TRUE(dir.ok());
    std::ofstream(dir->path() / "x.txt") << "half";
  }
  EXPECT_TRUE(fs::is_empty(base));
  {
    auto dir = StagedDirectory::Create(base / "out");
    ASSERT_TRUE(dir.ok());
    ASSERT_TRUE(WriteFileAtomic(dir->path() / "x.txt", "whole").ok());
    ASSERT_TRUE(dir->Commit().ok());
  }
  EXPECT_EQ(*ReadFile(base / "out" / "x.txt"), "whole");
  // An existing result is refused unless replacing is asked for.
  {
    auto refused = StagedDirectory::Create(base / "out");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.status().code(), StatusCode::kInvalidInput);
    EXPECT_NE(refused.status().message().find("--force"), std::string::npos);
    auto dir = StagedDirectory::Create(base / "out", /*replace_existing=*/true);
    ASSERT_TRUE(dir.ok());
    ASSERT_TRUE(WriteFileAtomic(dir->path() / "y.txt", "new").ok());
    ASSERT_TRUE(dir->Commit().ok());
  }
  EXPECT_EQ(*ReadFile(base / "out" / "y.txt"), "new");
  EXPECT_FALSE(fs::exists(base / "out" / "x.txt"));
  EXPECT_FALSE(StagedDirectory::Create("/proc/forbidden/out").ok());
  fs::remove_all(base);
}

}  // namespace
}  // namespace asv
