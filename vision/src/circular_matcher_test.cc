// Circular matching over four images: geometry of the closed circles, and that
// the circle check rejects planted wrong associations.
#include "asv/vision/circular_matcher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "asv/core/random.h"
#include "stereo_matcher_internal.h"
#include "stereo_matcher_testdata.h"

namespace asv::vision {
namespace {

constexpr double kDisparity = 6.0;
constexpr double kFlowU = 4.5, kFlowV = -2.0;

// prev: texture T and its right view; cur: T moved by (kFlowU, kFlowV) px.
struct FourImages {
  StereoFeatures prev, cur;
};
FourImages MakeFourImages() {
  const cv::Mat l0 = testing::RandomTexture(320, 240, 21);
  const cv::Mat r0 = testing::Shift(l0, kDisparity, 0.0);
  const cv::Mat l1 = testing::Shift(l0, -kFlowU, -kFlowV);
  const cv::Mat r1 = testing::Shift(l1, kDisparity, 0.0);
  FourImages f{*ExtractStereoFeatures(l0, r0, FeatureOptions{}),
               *ExtractStereoFeatures(l1, r1, FeatureOptions{})};
  return f;
}

TEST(GridIndex, ForEachInVisitsExactlyTheFeaturesInsideTheWindowInForEachsOrder) {
  // Seeded random windows, some reaching past the image, over one image's
  // features, for square and one-row cells.
  const ImageFeatures f = *ExtractFeatures(testing::RandomTexture(320, 240, 8), FeatureOptions{});
  ASSERT_GT(f.features.size(), 200u);
  RandomStream rng(12);
  for (const auto& [cw, ch] : {std::pair{32, 32}, std::pair{32, 1}, std::pair{7, 5}}) {
    const internal::GridIndex index(f, cw, ch);
    for (int k = 0; k < 200; ++k) {
      const int u0 = static_cast<int>(rng.UniformInt(-40, 340)), v0 = static_cast<int>(rng.UniformInt(-40, 260));
      const int u1 = u0 + static_cast<int>(rng.UniformInt(0, 130)), v1 = v0 + static_cast<int>(rng.UniformInt(0, 50));
      std::vector<int> got, want;
      index.ForEachIn(u0, u1, v0, v1, [&](int j) { got.push_back(j); });
      index.ForEach(u0, u1, v0, v1, [&](int j) {
        const Feature& p = f.features[j];
        if (p.u >= u0 && p.u <= u1 && p.v >= v0 && p.v <= v1) want.push_back(j);
      });
      EXPECT_EQ(got, want);
      std::size_t inside = 0;
      for (const Feature& p : f.features) inside += p.u >= u0 && p.u <= u1 && p.v >= v0 && p.v <= v1;
      EXPECT_EQ(got.size(), inside) << u0 << ".." << u1 << " x " << v0 << ".." << v1;
    }
  }
}

// Half-pixel-free shifts are recovered by the SAD parabola to about a quarter
// pixel (pixel locking), so each position is checked to 0.3 px.
void ExpectGeometry(const QuadMatch& q) {
  EXPECT_NEAR(q.left_cur.x() - q.left_prev.x(), kFlowU, 0.3);
  EXPECT_NEAR(q.left_cur.y() - q.left_prev.y(), kFlowV, 0.3);
  EXPECT_NEAR(q.disparity_prev_px, kDisparity, 0.3);
  EXPECT_NEAR(q.disparity_cur_px, kDisparity, 0.3);
  EXPECT_DOUBLE_EQ(q.right_prev.y(), q.left_prev.y());
  EXPECT_DOUBLE_EQ(q.right_cur.y(), q.left_cur.y());
}

TEST(CircularMatch, ClosedCirclesReportTheTrueFlowAndDisparity) {
  const FourImages f = MakeFourImages();
  const auto quads = MatchCircular(f.prev, f.cur, CircularMatchOptions{});
  // Features within ~5 px of the border move out of view; most others close.
  EXPECT_GT(quads.size(), f.prev.left.features.size() / 2);
  for (const QuadMatch& q : quads) ExpectGeometry(q);
}

TEST(CircularMatch, RejectsPlantedWrongMatches) {
  FourImages f = MakeFourImages();
  // Plant wrong associations: a third of the current right image's features get
  // the descriptor of another one (a derangement: none keeps its own).
  RandomStream rng(99);
  const int n = static_cast<int>(f.cur.right.features.size());
  std::vector<int> chosen;
  for (int i = 0; i < n; ++i) {
    if (rng.Uniform() < 1.0 / 3.0) chosen.push_back(i);
  }
  ASSERT_GT(chosen.size(), 20u);
  // Shuffled (seeded), so that a planted descriptor comes from anywhere in the
  // image, not only from the next feature of the same row.
  std::shuffle(chosen.begin(), chosen.end(), rng.engine());
  std::vector<Descriptor> saved;
  for (int i : chosen) saved.push_back(f.cur.right.descriptors[i]);
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    f.cur.right.descriptors[chosen[k]] = saved[(k + 1) % chosen.size()];
  }
  const std::set<int> planted(chosen.begin(), chosen.end());

  const auto quads = MatchCircular(f.prev, f.cur, CircularMatchOptions{});
  int through_planted = 0;
  for (const QuadMatch& q : quads) {
    ExpectGeometry(q);  // no wrong circle survives
    if (planted.count(q.index_right_cur) != 0) ++through_planted;
  }
  // A circle through a planted feature either reaches cur-left at the owner of
  // the borrowed descriptor and returns to another prev-left feature, or (when
  // the owner lies on the same rows) closes on descriptors alone but fails the
  // patch check at the planted feature's true position.
  EXPECT_EQ(through_planted, 0);
  EXPECT_GT(quads.size(), f.prev.left.features.size() / 3);  // the intact ones remain
}

TEST(DescriptorMatch, MatchesAWideShiftWithoutPrior) {
  const cv::Mat a = testing::RandomTexture(320, 240, 5);
  const cv::Mat b = testing::Shift(a, 60.0, 25.0);  // b(u, v) = a(u + 60, v + 25)
  auto fa = ExtractFeatures(a, FeatureOptions{});
  auto fb = ExtractFeatures(b, FeatureOptions{});
  ASSERT_TRUE(fa.ok() && fb.ok());
  const auto m = MatchDescriptors(*fa, *fb, DescriptorMatchOptions{});
  ASSERT_GT(m.size(), 50u);
  int correct = 0;
  for (const FeatureMatch& x : m) {
    if ((x.uv_a - x.uv_b - Eigen::Vector2d(60.0, 25.0)).norm() < 1.5) ++correct;
  }
  // Mutual best + ratio test on a non-repeating texture: almost all correct.
  EXPECT_GT(correct, static_cast<int>(0.95 * m.size()));
}

// A flow of 150 px (7 frames of a 20 deg/s yaw at 15 Hz) is beyond the wide
// window (120 px); a per-feature prediction off by a few pixels brings it
// within the narrow predicted window, and the circles close on the true flow.
TEST(CircularMatch, PredictedFlowFindsMotionBeyondTheWideWindow) {
  constexpr double kBigFlowU = 150.0;
  const cv::Mat l0 = testing::RandomTexture(480, 240, 23);
  const cv::Mat r0 = testing::Shift(l0, kDisparity, 0.0);
  const cv::Mat l1 = testing::Shift(l0, -kBigFlowU, 0.0);
  const cv::Mat r1 = testing::Shift(l1, kDisparity, 0.0);
  const StereoFeatures prev = *ExtractStereoFeatures(l0, r0, FeatureOptions{});
  const StereoFeatures cur = *ExtractStereoFeatures(l1, r1, FeatureOptions{});
  const auto unpredicted = MatchCircular(prev, cur, CircularMatchOptions{});
  int near_true = 0;
  for (const QuadMatch& q : unpredicted) near_true += std::abs(q.left_cur.x() - q.left_prev.x() - kBigFlowU) < 1.0;
  EXPECT_EQ(near_true, 0);

  FlowPrediction pred;
  const std::size_t n = prev.left.features.size();
  // 7 px error in the prediction: within the 24 px predicted radius.
  pred.flow_left_px.assign(n, Eigen::Vector2d(kBigFlowU - 7.0, 3.0));
  pred.flow_right_px = pred.flow_left_px;
  const auto quads = MatchCircular(prev, cur, CircularMatchOptions{}, &pred);
  // Only the features whose match stays in the image (u >= 150 of 480) can close.
  EXPECT_GT(quads.size(), n / 3);
  for (const QuadMatch& q : quads) {
    EXPECT_NEAR(q.left_cur.x() - q.left_prev.x(), kBigFlowU, 0.3);
    EXPECT_NEAR(q.left_cur.y() - q.left_prev.y(), 0.0, 0.3);
  }
}

}  // namespace
}  // namespace asv::vision
