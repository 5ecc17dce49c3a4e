// Lucas-Kanade refinement of circular matches: sub-pixel shifts of a smooth
// texture are recovered far better than by the descriptor's SAD interpolation.
#include "lk_refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
  RefineQuadsLk(MakeLkImage(l0, o), r0, MakeLkImage(l1, o), r1, o, &quads);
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
  RefineQuadsLk(MakeLkImage(l0, o), r0, MakeLkImage(l0, o), r0, o, &quads);
  EXPECT_LT(quads.size(), n / 10);
}

}  // namespace
}  // namespace asv::vision
