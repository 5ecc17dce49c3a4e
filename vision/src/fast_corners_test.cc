// DetectFast9 against cv::FAST: the same keypoints in the same order.
#include "fast_corners.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace asv::vision {
namespace {

cv::Mat Noise(int w, int h, int seed, int blur) {
  cv::Mat m(h, w, CV_8UC1);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  if (blur > 1) cv::GaussianBlur(m, m, cv::Size(blur, blur), 0.0);
  return m;
}

// Equal keypoints in equal order; *count gets their number.
void ExpectSameAsOpenCv(const cv::Mat& grey, int threshold, const std::string& what, std::size_t* count) {
  std::vector<cv::KeyPoint> expected, got;
  cv::FAST(grey, expected, threshold, true, cv::FastFeatureDetector::TYPE_9_16);
  got.emplace_back(1.f, 2.f, 3.f);  // replaced, as cv::FAST replaces
  if (!internal::DetectFast9Simd(grey, threshold, &got)) {
    GTEST_SKIP() << "no AVX2 here: DetectFast9 runs cv::FAST";
  }
  ASSERT_EQ(got.size(), expected.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].pt.x, expected[i].pt.x) << what << " #" << i;
    ASSERT_EQ(got[i].pt.y, expected[i].pt.y) << what << " #" << i;
    ASSERT_EQ(got[i].response, expected[i].response) << what << " #" << i;
    ASSERT_EQ(got[i].size, expected[i].size) << what;
    ASSERT_EQ(got[i].angle, expected[i].angle) << what;
    ASSERT_EQ(got[i].octave, expected[i].octave) << what;
    ASSERT_EQ(got[i].class_id, expected[i].class_id) << what;
  }
  if (count != nullptr) *count = got.size();
}

TEST(Fast9, EqualsOpenCvOnNoiseOfManySizesAndThresholds) {
  const int sizes[][2] = {{38, 7}, {39, 8}, {70, 9}, {71, 40}, {100, 37}, {1226, 370}, {752, 48}};
  int seed = 1;
  for (const auto& s : sizes) {
    for (int blur : {1, 3, 5}) {
      const cv::Mat m = Noise(s[0], s[1], seed++, blur);
      for (int t : {1, 6, 12, 40, 120, 254}) {
        const std::string what = std::to_string(s[0]) + "x" + std::to_string(s[1]) + " blur " +
                                 std::to_string(blur) + " t " + std::to_string(t);
        ExpectSameAsOpenCv(m, t, what, nullptr);
      }
    }
  }
}

TEST(Fast9, EqualsOpenCvOnRegionsOfALargerImage) {
  const cv::Mat m = Noise(400, 200, 7, 3);
  std::size_t n = 0;
  for (const cv::Rect r : {cv::Rect(0, 0, 400, 200), cv::Rect(1, 2, 41, 9), cv::Rect(37, 11, 300, 150),
                           cv::Rect(359, 190, 41, 10), cv::Rect(5, 0, 77, 200)}) {
    std::size_t c = 0;
    ExpectSameAsOpenCv(m(r), 6, "rect x " + std::to_string(r.x) + " w " + std::to_string(r.width), &c);
    n += c;
  }
  EXPECT_GT(n, 100u);  // the comparison saw corners
}

TEST(Fast9, EqualsOpenCvOnSaturatedAndFlatImages) {
  cv::Mat board(64, 96, CV_8UC1);
  for (int y = 0; y < board.rows; ++y) {
    for (int x = 0; x < board.cols; ++x) board.at<std::uint8_t>(y, x) = ((x / 5 + y / 4) % 2) ? 255 : 0;
  }
  board.at<std::uint8_t>(30, 40) = 255;
  board.at<std::uint8_t>(31, 60) = 0;
  std::size_t c = 0;
  for (int t : {1, 100, 254}) ExpectSameAsOpenCv(board, t, "board t " + std::to_string(t), &c);
  cv::Mat dots(50, 80, CV_8UC1, cv::Scalar(128));
  for (int k = 0; k < 12; ++k) dots.at<std::uint8_t>(5 + 3 * k, 6 + 6 * k) = (k % 2) ? 255 : 0;
  ExpectSameAsOpenCv(dots, 12, "dots", &c);
  EXPECT_GT(c, 0u);
  ExpectSameAsOpenCv(cv::Mat(40, 60, CV_8UC1, cv::Scalar(9)), 1, "flat", &c);
  EXPECT_EQ(c, 0u);
}

TEST(Fast9, SmallImagesFallBackToOpenCv) {
  const cv::Mat m = Noise(37, 30, 3, 1);
  std::vector<cv::KeyPoint> got, expected;
  EXPECT_FALSE(internal::DetectFast9Simd(m, 6, &got));
  DetectFast9(m, 6, &got);
  cv::FAST(m, expected, 6, true, cv::FastFeatureDetector::TYPE_9_16);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].pt, expected[i].pt);
}

}  // namespace
}  // namespace asv::vision
