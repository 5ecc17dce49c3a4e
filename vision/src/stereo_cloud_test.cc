#include "asv/vision/stereo_cloud.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace asv::vision {
namespace {

// A fronto-parallel textured plane at disparity d_px (full resolution): the
// right image is the left one shifted d_px to the left (a point at left column
// u is at u - d_px in the right image), so every point lies at z = f b / d.
void PlanePair(const StereoRig& rig, int d_px, cv::Mat* left, cv::Mat* right) {
  const int w = rig.camera.width, h = rig.camera.height;
  cv::Mat noise(h / 4, (w + d_px) / 4 + 1, CV_8UC1);
  cv::RNG rng(7);  // fixed seed
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat wide;
  cv::resize(noise, wide, cv::Size(noise.cols * 4, noise.rows * 4), 0, 0, cv::INTER_LINEAR);
  *left = wide(cv::Rect(0, 0, w, h)).clone();
  *right = wide(cv::Rect(d_px, 0, w, h)).clone();
}

TEST(StereoCloud, TexturedPlanePointsLieAtTheirTriangulatedDepth) {
  const StereoRig rig = StereoRig::Default();
  cv::Mat left, right;
  const int d_px = 40;  // z = 88.7 px m / 40 px = 2.22 m
  PlanePair(rig, d_px, &left, &right);
  StereoCloudBuilder builder(rig, StereoCloudOptions{});
  auto cloud = builder.Compute(left, right);
  ASSERT_TRUE(cloud.ok()) << cloud.status().message();
  const double z_true = rig.DepthAt(d_px);
  // Only the columns the right camera does not see (20 reduced) and the
  // block's border stay unmatched: the padding gives StereoBM's first
  // num_disparities columns their search range. At least 80 % are valid.
  EXPECT_GT(cloud->valid_pixels, 376 * 240 * 8 / 10);
  ASSERT_GT(cloud->points_C.size(), 2000u);
  // A quarter reduced pixel of disparity error (StereoBM's sub-pixel step is
  // 1/16, its interpolation bias a fraction of a pixel) is 0.5 full pixels:
  // z^2 / (f b) * 0.5 = 0.028 m at 2.22 m.
  const double tol = z_true * z_true / (rig.camera.fx * rig.baseline_m) * 0.5;
  int off = 0;
  for (const Eigen::Vector3d& p : cloud->points_C) {
    if (std::abs(p.z() - z_true) > tol) ++off;
  }
  // Speckle and uniqueness filtering leave isolated wrong matches below 1 %.
  EXPECT_LT(off, static_cast<int>(cloud->points_C.size() / 100)) << off << " of " << cloud->points_C.size();
}

// A surface at the near end of the range (0.37 m, 120 reduced pixels of
// disparity) is matched at its depth: none of its points lies behind it,
// where its rays would clear the space the surface fills.
TEST(StereoCloud, NearPlaneIsNotPlacedBehindItself) {
  const StereoRig rig = StereoRig::Default();
  cv::Mat left, right;
  const int d_px = 240;
  PlanePair(rig, d_px, &left, &right);
  StereoCloudBuilder builder(rig, StereoCloudOptions{});
  auto cloud = builder.Compute(left, right);
  ASSERT_TRUE(cloud.ok()) << cloud.status().message();
  const double z_true = rig.DepthAt(d_px);
  ASSERT_GT(cloud->points_C.size(), 500u);
  const double tol = z_true * z_true / (rig.camera.fx * rig.baseline_m) * 0.5;
  int behind = 0;
  for (const Eigen::Vector3d& p : cloud->points_C) {
    if (p.z() > z_true + tol) ++behind;
  }
  EXPECT_LT(behind, static_cast<int>(cloud->points_C.size() / 100)) << behind << " of " << cloud->points_C.size();
}

TEST(StereoCloud, PlaneBeyondTheRangeGivesNoPoints) {
  const StereoRig rig = StereoRig::Default();
  cv::Mat left, right;
  PlanePair(rig, 16, &left, &right);  // z = 5.5 m > max_range_m 3.0
  StereoCloudBuilder builder(rig, StereoCloudOptions{});
  auto cloud = builder.Compute(left, right);
  ASSERT_TRUE(cloud.ok());
  EXPECT_GT(cloud->valid_pixels, 1000);
  EXPECT_LT(cloud->points_C.size(), cloud->valid_pixels / 100u + 1);
}

TEST(StereoCloud, WrongImageSizeIsInvalidInput) {
  StereoCloudBuilder builder(StereoRig::Default(), StereoCloudOptions{});
  cv::Mat small(10, 10, CV_8UC1, cv::Scalar(0));
  auto cloud = builder.Compute(small, small);
  EXPECT_FALSE(cloud.ok());
}

TEST(StereoCloudOptions, RejectsDisparityCountNotAMultipleOf16) {
  StereoCloudOptions o;
  o.num_disparities = 40;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace asv::vision
