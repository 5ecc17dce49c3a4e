#include "asv/vision/stereo_cloud.h"

#include <cmath>
#include <limits>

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

// A patch of the left image that the right image does not hold (a highlight
// on a glossy face, an occlusion): block matching still finds disparities
// there, at random, most of them wrong. The left-right check drops what the
// mirrored search does not confirm and keeps the plane's good matches.
TEST(StereoCloud, LeftRightCheckDropsMatchesTheRightImageDoesNotConfirm) {
  const StereoRig rig = StereoRig::Default();
  cv::Mat left, right;
  const int d_px = 40;
  PlanePair(rig, d_px, &left, &right);
  cv::Mat patch(40, 50, CV_8UC1);
  cv::RNG rng(11);  // fixed seed
  rng.fill(patch, cv::RNG::UNIFORM, 0, 256);
  cv::resize(patch, left(cv::Rect(300, 140, 200, 160)), cv::Size(200, 160), 0, 0, cv::INTER_LINEAR);
  const double z_true = rig.DepthAt(d_px);
  const double tol = 0.10;  // a cube of the map: a point further off moves its ray's end
  auto count = [&](int lr_check_px, int* wrong) {
    StereoCloudOptions o;
    o.lr_check_px = lr_check_px;
    StereoCloudBuilder builder(rig, o);
    auto cloud = builder.Compute(left, right);
    EXPECT_TRUE(cloud.ok());
    *wrong = 0;
    for (const Eigen::Vector3d& p : cloud->points_C) *wrong += std::abs(p.z() - z_true) > tol ? 1 : 0;
    return static_cast<int>(cloud->points_C.size());
  };
  int wrong_off = 0, wrong_on = 0;
  const int n_off = count(-1, &wrong_off);
  const int n_on = count(1, &wrong_on);
  EXPECT_GT(wrong_off, 15) << "the patch must give wrong matches without the check";
  EXPECT_LT(wrong_on, wrong_off / 5) << wrong_on << " vs " << wrong_off;
  // The plane's good matches stay: at most 5 % fewer.
  EXPECT_GT(n_on - wrong_on, (n_off - wrong_off) * 95 / 100) << n_on << " vs " << n_off;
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

// A plane past far_ray_min_factor x max_range_m gives free-space rays cut at
// max_range_m along each sampled pixel's line of sight; one in the gap
// between max_range_m and that gives neither rays nor points; a zero
// far_ray_max_depth_m turns them off.
TEST(StereoCloud, PlaneBeyondTheRangeGivesFreeRaysCutAtTheRange) {
  const StereoRig rig = StereoRig::Default();
  const StereoCloudOptions o;
  cv::Mat left, right;
  PlanePair(rig, 16, &left, &right);  // z = 5.5 m
  auto far = StereoCloudBuilder(rig, o).Compute(left, right);
  ASSERT_TRUE(far.ok());
  // One sample per grid_step_px^2 reduced pixels: at least half of those the matcher found.
  const int step2 = o.grid_step_px * o.grid_step_px;
  EXPECT_GT(static_cast<int>(far->far_rays_C.size()), far->valid_pixels / step2 / 2);
  for (const Eigen::Vector3d& p : far->far_rays_C) {
    ASSERT_NEAR(p.z(), o.max_range_m, 1e-12);
    const double u = rig.camera.fx * p.x() / p.z() + rig.camera.cx, v = rig.camera.fy * p.y() / p.z() + rig.camera.cy;
    ASSERT_TRUE(u > -1 && u < rig.camera.width && v > -1 && v < rig.camera.height) << u << " " << v;
  }
  StereoCloudOptions off = o;
  off.far_ray_max_depth_m = 0.0;
  auto none = StereoCloudBuilder(rig, off).Compute(left, right);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->far_rays_C.empty());

  PlanePair(rig, 26, &left, &right);  // z = 3.4 m: past the range, short of 1.2 x 3 m
  auto gap = StereoCloudBuilder(rig, o).Compute(left, right);
  ASSERT_TRUE(gap.ok());
  EXPECT_GT(gap->valid_pixels, 1000);
  EXPECT_LT(gap->far_rays_C.size() + gap->points_C.size(), gap->valid_pixels / 100u + 1);
}

TEST(StereoCloud, WrongImageSizeIsInvalidInput) {
  StereoCloudBuilder builder(StereoRig::Default(), StereoCloudOptions{});
  cv::Mat small(10, 10, CV_8UC1, cv::Scalar(0));
  auto cloud = builder.Compute(small, small);
  EXPECT_FALSE(cloud.ok());
}

TEST(StereoCloudOptions, RejectsBadFarRayBounds) {
  StereoCloudOptions o;
  o.far_ray_min_factor = 0.9;
  EXPECT_FALSE(o.Validate().ok());
  o = StereoCloudOptions{};
  o.far_ray_max_depth_m = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.Validate().ok());
}

TEST(StereoCloudOptions, RejectsDisparityCountNotAMultipleOf16) {
  StereoCloudOptions o;
  o.num_disparities = 40;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace asv::vision
