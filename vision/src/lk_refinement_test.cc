// Lucas-Kanade refinement of circular matches: sub-pixel shifts of a smooth
// texture are recovered far better than by the descriptor's SAD interpolation.
#include "lk_refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "asv/vision/features.h"
#include "stereo_matcher_testdata.h"

namespace asv::vision {
namespace {

// True geometry: disparity 6.3 px in both frames, flow (4.37, -2.21) px.
constexpr double kDisparity = 6.3, kFlowU = 4.37, kFlowV = -2.21;

TEST(LkRefinement, RecoversSubpixelFlowAndDisparityFromRoundedMatches) {
  const cv::Mat l0 = testing::RandomTexture(320, 240, 31);
  const cv::Mat r0 = testing::Shift(l0, kDisparity, 0.0);
  const cv::Mat l1 = testing::Shift(l0, -kFlowU, -kFlowV);
  const cv::Mat r1 = testing::Shift(l1, kDisparity, 0.0);
  const ImageFeatures f0 = *ExtractFeatures(l0, FeatureOptions{});
  ASSERT_GT(f0.features.size(), 100u);
  // Quads as the descriptor matcher gives them: positions rounded to the pixel
  // (errors up to 0.5 px in each coordinate).
  std::vector<QuadMatch> quads;
  for (const Feature& f : f0.features) {
    if (f.u < 20 || f.u > 300 || f.v < 20 || f.v > 220) continue;
    QuadMatch q;
    q.left_prev = f.uv;
    q.disparity_prev_px = std::round(kDisparity);
    q.right_prev = f.uv - Eigen::Vector2d(q.disparity_prev_px, 0.0);
    q.left_cur = Eigen::Vector2d(std::round(f.uv.x() + kFlowU), std::round(f.uv.y() + kFlowV));
    q.disparity_cur_px = std::round(kDisparity);
    q.right_cur = q.left_cur - Eigen::Vector2d(q.disparity_cur_px, 0.0);
    quads.push_back(q);
  }
  const std::size_t n = quads.size();
  const LkRefinementOptions o;
  RefineQuadsLk(MakeLkImage(l0, o), r0, l1, r1, o, &quads);
  // Bilinear shifts of a texture smoothed at 1 px, quantised to 8 bits: LK
  // converges to a few hundredths of a pixel where the gradient is strong; a
  // few features in nearly flat 3 x 3 blobs stay within 0.1 px. Both bounds are
  // far below the 0.5 px rounding of the input.
  EXPECT_GT(quads.size(), 9 * n / 10);
  std::size_t within = 0;
  for (const QuadMatch& q : quads) {
    const double e = std::max({std::abs(q.left_cur.x() - q.left_prev.x() - kFlowU),
                               std::abs(q.left_cur.y() - q.left_prev.y() - kFlowV),
                               std::abs(q.disparity_prev_px - kDisparity), std::abs(q.disparity_cur_px - kDisparity)});
    EXPECT_LT(e, 0.1);
    within += e < 0.05;
    EXPECT_DOUBLE_EQ(q.right_cur.y(), q.left_cur.y());
  }
  EXPECT_GT(within, 95 * quads.size() / 100);
}

// Oblique edges (a pole, a branch, a kerb seen at an angle): a texture that
// varies (nearly) only across stripes 30 degrees from vertical. A window shifted along
// the row by a fraction of a pixel can also be explained by a shift along the
// stripes, so a 2D refinement of the stereo legs moves the match off the row
// and leaves part of the start's 0.3 px error in the disparity (OpenCV's 2D
// LK: 0.041 px median, 0.126 px at the 90th percentile). Along the row the
// shift is determined (0.016 / 0.035 px).
TEST(LkRefinement, StereoLegsOnObliqueEdgesGiveTheTrueDisparity) {
  constexpr double kAngle = 30.0 * 3.14159265358979 / 180.0;
  const cv::Mat profile = testing::RandomTexture(1200, 3, 34).row(1);
  cv::Mat l0(240, 320, CV_8UC1);
  for (int v = 0; v < l0.rows; ++v) {
    for (int u = 0; u < l0.cols; ++u) {
      const double x = 100.0 + u * std::cos(kAngle) + v * std::sin(kAngle);
      const int x0 = static_cast<int>(std::floor(x));
      const double a = x - x0;
      l0.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(
          (1.0 - a) * profile.at<std::uint8_t>(0, x0) + a * profile.at<std::uint8_t>(0, x0 + 1));
    }
  }
  // A faint 2D texture on top keeps the temporal leg (2D) well posed.
  cv::addWeighted(l0, 0.9, testing::RandomTexture(320, 240, 35), 0.1, 0.0, l0);
  const cv::Mat r0 = testing::Shift(l0, kDisparity, 0.0);
  std::vector<QuadMatch> quads;
  for (int v = 30; v <= 210; v += 12) {
    for (int u = 30; u <= 290; u += 12) {
      QuadMatch q;
      q.left_prev = q.left_cur = Eigen::Vector2d(u, v);
      q.disparity_prev_px = q.disparity_cur_px = std::round(kDisparity);
      q.right_prev = q.right_cur = q.left_prev - Eigen::Vector2d(q.disparity_prev_px, 0.0);
      quads.push_back(q);
    }
  }
  const std::size_t n = quads.size();
  const LkRefinementOptions o;
  RefineQuadsLk(MakeLkImage(l0, o), r0, l0, r0, o, &quads);
  EXPECT_GT(quads.size(), 95 * n / 100);
  std::vector<double> errors;
  for (const QuadMatch& q : quads) {
    errors.push_back(std::max(std::abs(q.disparity_prev_px - kDisparity), std::abs(q.disparity_cur_px - kDisparity)));
    EXPECT_DOUBLE_EQ(q.right_prev.y(), q.left_prev.y());
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.025);
  EXPECT_LT(errors[errors.size() * 9 / 10], 0.06);
}

TEST(LkRefinement, DropsQuadsWhoseDescriptorMatchIsFarFromTheIntensityMatch) {
  const cv::Mat l0 = testing::RandomTexture(320, 240, 32);
  const cv::Mat r0 = testing::Shift(l0, kDisparity, 0.0);
  const ImageFeatures f0 = *ExtractFeatures(l0, FeatureOptions{});
  std::vector<QuadMatch> quads;
  for (const Feature& f : f0.features) {
    if (f.u < 40 || f.u > 280 || f.v < 40 || f.v > 200) continue;
    QuadMatch q;
    q.left_prev = f.uv;
    q.disparity_prev_px = kDisparity;
    q.right_prev = f.uv - Eigen::Vector2d(kDisparity, 0.0);
    // A wrong temporal match 9 px away: LK must not pull it 9 px (max shift 1 px).
    q.left_cur = f.uv + Eigen::Vector2d(9.0, 0.0);
    q.disparity_cur_px = kDisparity;
    q.right_cur = q.left_cur - Eigen::Vector2d(kDisparity, 0.0);
    quads.push_back(q);
  }
  ASSERT_GT(quads.size(), 50u);
  const LkRefinementOptions o;
  const std::size_t n = quads.size();
  RefineQuadsLk(MakeLkImage(l0, o), r0, l0, r0, o, &quads);
  EXPECT_LT(quads.size(), n / 10);
}

}  // namespace
}  // namespace asv::vision
