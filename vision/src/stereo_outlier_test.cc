// Sparse stereo outliers on synthetic pairs with known disparity everywhere:
// a textured foreground box in front of a textured background (a depth
// discontinuity with occlusion beside it), a texture that repeats along the
// rows, and bars nearly parallel to the rows with a small rectification
// error. The sparse evaluation's settings (SparseEvalMatchOptions) must report
// no match off by more than 1 px, occluded pixels included: exact shifts give
// sub-pixel errors below 0.3 px (stereo_matcher_test.cc), while a match on the
// wrong surface is off by the surfaces' disparity difference (16 px here) and
// a match on the wrong period by the period (10 px).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "asv/core/random.h"

#include "asv/vision/disparity_eval.h"
#include "asv/vision/features.h"
#include "asv/vision/stereo_matcher.h"
#include "stereo_matcher_testdata.h"

namespace asv::vision {
namespace {

constexpr int kW = 320, kH = 240;

// Background at disparity 6 px, a 100 x 100 px box at 22 px in front of it
// (left columns [120, 220), rows [70, 170)). Background pixels up to 16 px left
// of the box are hidden by it in the right image (occluded). The background
// has 0.3 of the box's contrast (a road beside a car): a patch straddling the
// box's edge is then dominated by the box and takes its disparity.
struct BoxScene {
  static constexpr double kBackground = 6.0, kForeground = 22.0;
  static constexpr double kBackgroundContrast = 0.3;
  cv::Mat left, right;
  static bool InBox(int u, int v) { return u >= 120 && u < 220 && v >= 70 && v < 170; }
  static double Truth(int u, int v) { return InBox(u, v) ? kForeground : kBackground; }
  BoxScene() {
    cv::Mat bg;
    testing::RandomTexture(kW, kH, 21).convertTo(bg, CV_8U, kBackgroundContrast, 128.0 * (1.0 - kBackgroundContrast));
    const cv::Mat fg = testing::RandomTexture(kW, kH, 22);
    left = bg.clone();
    fg(cv::Rect(120, 70, 100, 100)).copyTo(left(cv::Rect(120, 70, 100, 100)));
    right = testing::Shift(bg, kBackground, 0.0);  // right(u) = bg(u + 6)
    const cv::Mat fg_right = testing::Shift(fg, kForeground, 0.0);
    const int u0 = 120 - static_cast<int>(kForeground);
    fg_right(cv::Rect(u0, 70, 100, 100)).copyTo(right(cv::Rect(u0, 70, 100, 100)));
  }
};

struct Errors {
  int matches = 0, bad = 0;
};

Errors Count(const cv::Mat& left, const cv::Mat& right, const StereoMatchOptions& o,
             const std::function<double(int, int)>& truth) {
  auto f = ExtractStereoFeatures(left, right, SparseEvalFeatureOptions());
  EXPECT_TRUE(f.ok()) << f.status().ToString();
  Errors e;
  for (const StereoMatch& m : MatchStereo(*f, o)) {
    const int u = static_cast<int>(std::lround(m.uv_left.x()));
    const int v = static_cast<int>(std::lround(m.uv_left.y()));
    ++e.matches;
    if (std::abs(m.disparity_px - truth(u, v)) > 1.0) ++e.bad;
  }
  return e;
}

StereoMatchOptions EvalOptions() {
  StereoMatchOptions o = SparseEvalMatchOptions();
  o.max_disparity_px = 40.0;
  return o;
}

TEST(StereoOutliers, NoMatchOffByMoreThan1PxAtTheBoundaryOfAForegroundBox) {
  const BoxScene s;
  const Errors e = Count(s.left, s.right, EvalOptions(), BoxScene::Truth);
  EXPECT_EQ(e.bad, 0) << "of " << e.matches;
  // The textured surfaces away from the boundary still match: 3 features per
  // 10 x 10 px bucket are detected, and a tenth of them is a low bar.
  EXPECT_GT(e.matches, 200);
}

// The scene exercises the failure the two neighbour options remove: with the
// four straight neighbours searched over +-3 px only, features on the
// boundary take the other surface's disparity.
TEST(StereoOutliers, TheBoxSceneFoolsTheStraightNarrowNeighbourCheck) {
  const BoxScene s;
  StereoMatchOptions o = EvalOptions();
  o.neighbour_diagonals = false;
  o.neighbour_full_range = false;
  const Errors e = Count(s.left, s.right, o, BoxScene::Truth);
  EXPECT_GT(e.bad, 0) << "of " << e.matches;
}

// A texture of period 10 px along the rows, three quarters of the contrast,
// over a non-repeating quarter (a facade's windows), shifted by 15 px: within
// the searched [0.5, 40] px the patch at 5, 25 and 35 px differs from the true
// one only by the weak non-repeating part, so a match must either find the
// true disparity or be rejected, never be one period off. The
// distinctiveness test (min_ratio) already holds this with or without the
// neighbour options; the test guards it.
TEST(StereoOutliers, NoMatchOnePeriodOffOnARepeatedTexture) {
  const cv::Mat tile = testing::RandomTexture(10, kH, 31);
  cv::Mat periodic;
  cv::repeat(tile, 1, kW / 10, periodic);
  cv::Mat left;
  cv::addWeighted(periodic, 0.75, testing::RandomTexture(kW, kH, 32), 0.25, 0.0, left);
  const cv::Mat right = testing::Shift(left, 15.0, 0.0);
  const Errors e = Count(left, right, EvalOptions(), [](int, int) { return 15.0; });
  EXPECT_EQ(e.bad, 0) << "of " << e.matches;
  // The non-repeating quarter keeps most patches distinct: about 1800 match.
  EXPECT_GT(e.matches, 300);
}

// Short bright and dark bars 15 deg off the rows (road markings, shadow edges)
// on a smooth background, and a right image 0.3 px off the rows (a
// rectification error): along a bar's side the best column on the row lies
// up to 0.3 / tan(15 deg) = 1.1 px off the true shift, while the bars' ends
// and crossings still pin it down. The row-shift check keeps a match only
// when its column moves at most 1 px per half row, so at most 0.6 px for the
// 0.3 px offset; with the sub-pixel fit's 0.3 px that stays within 1 px.
cv::Mat SlantedBars(std::uint64_t seed) {
  RandomStream rng(seed);
  cv::Mat img(kH, kW, CV_8UC1, cv::Scalar(128));
  const double c = std::cos(15.0 * M_PI / 180.0), s = std::sin(15.0 * M_PI / 180.0);
  for (int k = 0; k < 220; ++k) {
    const double x = rng.UniformInt(0, kW), y = rng.UniformInt(0, kH), len = rng.UniformInt(15, 40);
    const int grey = rng.UniformInt(0, 1) ? rng.UniformInt(190, 250) : rng.UniformInt(10, 70);
    cv::line(img, cv::Point2d(x, y), cv::Point2d(x + len * c, y - len * s), cv::Scalar(grey), 3, cv::LINE_AA);
  }
  cv::Mat out;
  cv::GaussianBlur(img, out, cv::Size(0, 0), 0.8);
  return out;
}

Errors SlantedBarsErrors(const StereoMatchOptions& o) {
  const cv::Mat left = SlantedBars(41);
  const cv::Mat right = testing::Shift(left, 12.0, 0.3);
  return Count(left, right, o, [](int, int) { return 12.0; });
}

TEST(StereoOutliers, NoMatchOffByMoreThan1PxAlongEdgesNearlyParallelToTheRows) {
  const Errors e = SlantedBarsErrors(EvalOptions());
  EXPECT_EQ(e.bad, 0) << "of " << e.matches;
  EXPECT_GT(e.matches, 100);  // about 330: the bars' ends and crossings
}

TEST(StereoOutliers, EdgesNearlyParallelToTheRowsFoolTheMatcherWithoutTheRowShiftCheck) {
  StereoMatchOptions o = EvalOptions();
  o.row_shift_check_px = 0;
  const Errors e = SlantedBarsErrors(o);
  EXPECT_GT(e.bad, 0) << "of " << e.matches;  // 4 of about 390
}

}  // namespace
}  // namespace asv::vision
