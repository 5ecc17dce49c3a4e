// Stereo matching on rectified rows: a fronto-parallel textured plane with a
// known disparity, and the bucketing of the detector.
#include "asv/vision/stereo_matcher.h"

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "asv/vision/features.h"
#include "stereo_matcher_testdata.h"

namespace asv::vision {
namespace {

// A pure horizontal shift: every match must report the shift. The SAD parabola
// is exact for a half-pixel shift by symmetry and biased towards integers by at
// most about a quarter pixel elsewhere ("pixel locking"), hence 0.3 px.
class StereoMatchOnPlane : public ::testing::TestWithParam<double> {};

TEST_P(StereoMatchOnPlane, RecoversTheDisparityOfAShiftedTexture) {
  const double disparity = GetParam();
  const cv::Mat left = testing::RandomTexture(320, 240, 7);
  const cv::Mat right = testing::Shift(left, disparity, 0.0);
  auto f = ExtractStereoFeatures(left, right, FeatureOptions{});
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  for (auto search : {StereoMatchOptions::Search::kDense, StereoMatchOptions::Search::kFeatures}) {
    StereoMatchOptions o;
    o.search = search;
    o.max_disparity_px = 40.0;
    const auto matches = MatchStereo(*f, o);
    // At least a third of the features (the rest lose the texture at the left
    // border or fail the distinctiveness tests) is a low bar for an exact shift.
    EXPECT_GT(matches.size(), f->left.features.size() / 3);
    for (const StereoMatch& m : matches) {
      EXPECT_NEAR(m.disparity_px, disparity, 0.3) << "at " << m.uv_left.transpose();
      EXPECT_DOUBLE_EQ(m.uv_right.y(), m.uv_left.y());
      EXPECT_NEAR(m.uv_left.x() - m.uv_right.x(), m.disparity_px, 1e-12);
    }
  }
}

// Named by the shift in hundredths of a pixel (Shifts/StereoMatchOnPlane.*/d950).
INSTANTIATE_TEST_SUITE_P(Shifts, StereoMatchOnPlane, ::testing::Values(9.0, 9.5, 23.25),
                         [](const auto& info) { return "d" + std::to_string(std::lround(info.param * 100.0)); });

TEST(StereoMatch, FindsNothingOutsideTheDisparityRange) {
  const cv::Mat left = testing::RandomTexture(320, 240, 11);
  const cv::Mat right = testing::Shift(left, 30.0, 0.0);
  auto f = ExtractStereoFeatures(left, right, FeatureOptions{});
  ASSERT_TRUE(f.ok());
  StereoMatchOptions o;
  o.max_disparity_px = 20.0;  // the true 30 px lies outside: any match is wrong
  const auto matches = MatchStereo(*f, o);
  // The texture never repeats, so wrong matches must fail the distinctiveness,
  // left-right and neighbour checks; allow a handful of accidental agreements.
  EXPECT_LT(matches.size(), f->left.features.size() / 50 + 1);
}

TEST(Features, BucketingKeepsAtMostTheBudgetPerCellAndCoversTheImage) {
  const cv::Mat img = testing::RandomTexture(320, 240, 3);
  FeatureOptions o;
  o.bucket_width_px = o.bucket_height_px = 40;
  o.max_per_bucket = 5;
  auto f = ExtractFeatures(img, o);
  ASSERT_TRUE(f.ok());
  std::vector<int> count(8 * 6, 0);
  for (const Feature& p : f->features) {
    EXPECT_GE(p.u, o.border_px);
    EXPECT_LT(p.u, 320 - o.border_px);
    EXPECT_LE((p.uv - Eigen::Vector2d(p.u, p.v)).cwiseAbs().maxCoeff(), 1.0);
    ++count[(p.v / 40) * 8 + p.u / 40];
  }
  for (int c : count) {
    EXPECT_LE(c, 5);
    EXPECT_GE(c, 1);  // random texture has corners in every 40 x 40 cell
  }
  EXPECT_EQ(f->descriptors.size(), f->features.size());
}

TEST(Features, StereoFeaturesOfTheRightImageAreTheIntegerFeaturesOfAnExtractionWithoutSubpixel) {
  const cv::Mat left = testing::RandomTexture(320, 240, 3), right = testing::RandomTexture(320, 240, 4);
  FeatureOptions o;
  auto s = ExtractStereoFeatures(left, right, o);
  ASSERT_TRUE(s.ok());
  auto l = ExtractFeatures(left, o);
  o.subpixel = false;
  auto r = ExtractFeatures(right, o);
  ASSERT_TRUE(l.ok() && r.ok());
  ASSERT_EQ(s->left.features.size(), l->features.size());
  ASSERT_EQ(s->right.features.size(), r->features.size());
  ASSERT_GT(r->features.size(), 100u);
  int fractional_left = 0;
  for (std::size_t i = 0; i < l->features.size(); ++i) {
    EXPECT_EQ(s->left.features[i].uv, l->features[i].uv);
    if (l->features[i].uv != Eigen::Vector2d(l->features[i].u, l->features[i].v)) ++fractional_left;
  }
  EXPECT_GT(fractional_left, 0);  // the left image keeps its sub-pixel fit
  for (std::size_t i = 0; i < r->features.size(); ++i) {
    const Feature& f = s->right.features[i];
    EXPECT_EQ(f.uv, Eigen::Vector2d(f.u, f.v));
    EXPECT_EQ(f.u, r->features[i].u);
    EXPECT_EQ(f.v, r->features[i].v);
    EXPECT_EQ(s->right.descriptors[i].bytes, r->descriptors[i].bytes);
  }
}

TEST(Features, TheRightImageIsBucketedWithItsOwnCap) {
  // The same texture in both images: each 40 x 40 cell holds more than 8
  // corners, so the left image keeps 5 per cell and the right one 8.
  const cv::Mat img = testing::RandomTexture(320, 240, 3);
  FeatureOptions o;
  o.bucket_width_px = o.bucket_height_px = 40;
  o.max_per_bucket = 5;
  o.right_max_per_bucket = 8;
  auto s = ExtractStereoFeatures(img, img, o);
  ASSERT_TRUE(s.ok());
  const auto counts = [](const ImageFeatures& f) {
    std::vector<int> count(8 * 6, 0);
    for (const Feature& p : f.features) ++count[(p.v / 40) * 8 + p.u / 40];
    return count;
  };
  const std::vector<int> left = counts(s->left), right = counts(s->right);
  for (std::size_t c = 0; c < left.size(); ++c) {
    EXPECT_EQ(left[c], 5) << "cell " << c;
    EXPECT_EQ(right[c], 8) << "cell " << c;
  }
  // The right features are a superset of the left ones: the 5 strongest of a
  // cell are among its 8 strongest.
  std::size_t found = 0;
  for (const Feature& l : s->left.features) {
    for (const Feature& r : s->right.features) found += (r.u == l.u && r.v == l.v);
  }
  EXPECT_EQ(found, s->left.features.size());
  o.right_max_per_bucket = -1;
  EXPECT_FALSE(ExtractStereoFeatures(img, img, o).ok());
}

TEST(Features, FallbackThresholdFillsOnlyBucketsWithoutStrongCorners) {
  // Left half: full-contrast texture; right half: the same at 1/12 contrast
  // (grey levels about 119..137), whose FAST scores fall below 12.
  cv::Mat img = testing::RandomTexture(320, 240, 5);
  cv::Mat right = img(cv::Rect(160, 0, 160, 240));
  right.convertTo(right, CV_8U, 1.0 / 12.0, 128.0 * 11.0 / 12.0);
  FeatureOptions strong_only;
  FeatureOptions with_fallback;
  with_fallback.fallback_fast_threshold = 2;
  const ImageFeatures a = *ExtractFeatures(img, strong_only);
  const ImageFeatures b = *ExtractFeatures(img, with_fallback);
  auto count = [](const ImageFeatures& f, bool left_half) {
    int n = 0;
    for (const Feature& p : f.features) n += (p.u < 160) == left_half;
    return n;
  };
  EXPECT_LT(count(a, false), count(a, true) / 10);
  EXPECT_GT(count(b, false), count(a, true) / 2);  // the weak half now has features
  // Strong buckets keep exactly the strong corners they had.
  EXPECT_EQ(count(b, true), count(a, true));
  with_fallback.fallback_fast_threshold = 12;  // not below fast_threshold
  EXPECT_FALSE(ExtractFeatures(img, with_fallback).ok());
}

TEST(Features, FallbackCornersAreThoseOfAWholeImageDetectionAtTheFallbackThreshold) {
  // Patches of full, 1/12 and 1/30 contrast on a grid that does not line up with
  // the buckets, so weak buckets form runs of several lengths, border the image
  // edges and sit next to strong ones.
  cv::Mat img = testing::RandomTexture(333, 251, 9);
  for (int y = 0; y < img.rows; y += 37) {
    for (int x = 0; x < img.cols; x += 45) {
      const int k = (x / 45 + 2 * (y / 37)) % 3;
      if (k == 0) continue;
      const double gain = k == 1 ? 1.0 / 12.0 : 1.0 / 30.0;
      cv::Mat patch = img(cv::Rect(x, y, 45, 37) & cv::Rect(0, 0, img.cols, img.rows));
      patch.convertTo(patch, CV_8U, gain, 128.0 * (1.0 - gain));
    }
  }
  FeatureOptions o;
  o.fallback_fast_threshold = 3;
  o.max_per_bucket = 100000;  // keep every candidate
  o.subpixel = false;
  const ImageFeatures f = *ExtractFeatures(img, o);

  // Reference: detect at the fallback threshold over the whole image; a bucket
  // with a corner of at least fast_threshold keeps only those.
  std::vector<cv::KeyPoint> all;
  cv::FAST(img, all, o.fallback_fast_threshold, true, cv::FastFeatureDetector::TYPE_9_16);
  const int bx = (img.cols + 31) / 32;
  std::vector<std::vector<cv::KeyPoint>> cells(static_cast<std::size_t>(bx * ((img.rows + 31) / 32)));
  for (const cv::KeyPoint& k : all) {
    const int u = cvRound(k.pt.x), v = cvRound(k.pt.y);
    if (u < 8 || v < 8 || u >= img.cols - 8 || v >= img.rows - 8) continue;
    cells[(v / 32) * bx + u / 32].push_back(k);
  }
  std::vector<std::array<int, 3>> expected;
  int weak_cells = 0;
  for (const auto& cell : cells) {
    bool strong = false;
    for (const cv::KeyPoint& k : cell) strong |= k.response >= o.fast_threshold;
    weak_cells += !strong && !cell.empty();
    for (const cv::KeyPoint& k : cell) {
      if (!strong || k.response >= o.fast_threshold) {
        expected.push_back({cvRound(k.pt.y), cvRound(k.pt.x), static_cast<int>(k.response)});
      }
    }
  }
  std::sort(expected.begin(), expected.end());
  std::vector<std::array<int, 3>> got;
  for (const Feature& p : f.features) got.push_back({p.v, p.u, static_cast<int>(p.response)});
  EXPECT_GE(weak_cells, 10);
  EXPECT_EQ(got, expected);
}

TEST(Features, RejectsColourAndTinyImages) {
  EXPECT_FALSE(ExtractFeatures(cv::Mat(100, 100, CV_8UC3, cv::Scalar(0)), FeatureOptions{}).ok());
  EXPECT_FALSE(ExtractFeatures(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), FeatureOptions{}).ok());
  EXPECT_FALSE(ExtractFeatures(cv::Mat(), FeatureOptions{}).ok());
}

}  // namespace
}  // namespace asv::vision
