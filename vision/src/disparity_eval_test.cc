// Disparity error counting on hand-made images.
#include "asv/vision/disparity_eval.h"

#include <gtest/gtest.h>

namespace asv::vision {
namespace {

TEST(DisparityEval, CountsPixelsOffByMoreThanOneAndTwoPixelsOnRawValues) {
  // Truth 10 px everywhere at scale 4 (raw 40); estimate at the same scale.
  DisparityTruth t{cv::Mat(2, 5, CV_8UC1, cv::Scalar(40)), 4.0, {}};
  cv::Mat est(2, 5, CV_8UC1, cv::Scalar(40));
  est.at<std::uint8_t>(0, 0) = 44;  // exactly 1 px off: not bad (> 1 is bad)
  est.at<std::uint8_t>(0, 1) = 45;  // 1.25 px: bad1
  est.at<std::uint8_t>(0, 2) = 29;  // 2.75 px: bad1 and bad2
  est.at<std::uint8_t>(0, 3) = 0;   // no estimate: bad
  t.raw.at<std::uint8_t>(1, 4) = 0;  // unknown truth: not counted
  auto s = EvaluateDenseDisparity(est, 4.0, t);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->n, 9);
  EXPECT_NEAR(s->pct_bad_1px, 100.0 * 3 / 9, 1e-9);
  EXPECT_NEAR(s->pct_bad_2px, 100.0 * 2 / 9, 1e-9);
  // A mask that keeps only the first row.
  t.mask = cv::Mat(2, 5, CV_8UC1, cv::Scalar(0));
  t.mask.row(0).setTo(255);
  s = EvaluateDenseDisparity(est, 4.0, t);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->n, 5);
  EXPECT_NEAR(s->pct_bad_1px, 60.0, 1e-9);
}

TEST(DisparityEval, SparseMatchesLookUpTheNearestPixel) {
  cv::Mat raw(4, 4, CV_16UC1, cv::Scalar(256 * 20));
  DisparityTruth t{raw, 256.0, {}};
  std::vector<SparseDisparity> m{{{1.4, 1.6}, 20.5}, {{2.0, 2.0}, 22.0}, {{9.0, 1.0}, 20.0}};
  auto s = EvaluateSparseDisparity(m, t);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->n, 2);  // the third lies outside the image
  EXPECT_NEAR(s->pct_bad_1px, 50.0, 1e-9);
  EXPECT_NEAR(s->mean_abs_error_px, 1.25, 1e-9);
}

TEST(DisparityEval, RejectsMismatchedSizes) {
  DisparityTruth t{cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)), 1.0, {}};
  EXPECT_FALSE(EvaluateDenseDisparity(cv::Mat(3, 4, CV_8UC1), 1.0, t).ok());
  t.mask = cv::Mat(2, 2, CV_8UC1);
  EXPECT_FALSE(t.Validate().ok());
}

}  // namespace
}  // namespace asv::vision
