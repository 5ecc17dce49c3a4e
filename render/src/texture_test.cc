#include "asv/render/texture.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace asv::render {
namespace {

const MaterialKind kTextured[] = {MaterialKind::kConcrete, MaterialKind::kBrick, MaterialKind::kRust,
                                  MaterialKind::kPaintedMetal, MaterialKind::kNoise};

// Mean absolute difference between horizontally (dx = 1, 0) or vertically
// adjacent texels, with the pair across the tile border when `across`.
double NeighbourDiff(const cv::Mat& t, bool vertical, bool across) {
  const int n = t.rows;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    if (across) {
      s += vertical ? std::abs(t.at<uchar>(n - 1, i) - t.at<uchar>(0, i))
                    : std::abs(t.at<uchar>(i, n - 1) - t.at<uchar>(i, 0));
    } else {
      s += vertical ? std::abs(t.at<uchar>(n / 2 - 1, i) - t.at<uchar>(n / 2, i))
                    : std::abs(t.at<uchar>(i, n / 2 - 1) - t.at<uchar>(i, n / 2));
    }
  }
  return s / n;
}

TEST(Texture, SameSeedSameBytesOtherSeedOtherBytes) {
  for (MaterialKind k : kTextured) {
    const cv::Mat a = GenerateMaterialTexture(k, 11, 128), b = GenerateMaterialTexture(k, 11, 128);
    const cv::Mat c = GenerateMaterialTexture(k, 12, 128);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << MaterialKindName(k);
    EXPECT_GT(cv::norm(a, c, cv::NORM_L1) / a.total(), 2.0) << MaterialKindName(k);
  }
}

TEST(Texture, TilesWithoutASeam) {
  // Texels across the wrap-around border differ no more than a column pair in
  // the middle of the tile (within 50 % + 2 grey levels: both are single lines
  // of 256 samples of the same statistics).
  for (MaterialKind k : kTextured) {
    const cv::Mat t = GenerateMaterialTexture(k, 3, 256);
    for (bool vertical : {false, true}) {
      const double across = NeighbourDiff(t, vertical, true), inside = NeighbourDiff(t, vertical, false);
      EXPECT_LT(across, 1.5 * inside + 2.0) << MaterialKindName(k) << (vertical ? " vertical" : " horizontal");
    }
  }
}

TEST(Texture, HasContrastAtEveryMipLevelForTracking) {
  // Down to a 16 x 16 mip level (a tile seen from ~60 tile sizes away) the
  // texture keeps a standard deviation of several grey levels, and at full size
  // a Laplacian response (corners, edges) well above 8-bit quantisation.
  for (MaterialKind k : kTextured) {
    cv::Mat level = GenerateMaterialTexture(k, 5, 512);
    cv::Mat lap;
    cv::Laplacian(level, lap, CV_32F);
    cv::Scalar m, sd;
    cv::meanStdDev(lap, m, sd);
    EXPECT_GT(sd[0], 2.0) << MaterialKindName(k) << " fine detail";
    while (level.rows > 16) {
      cv::Mat next;
      cv::resize(level, next, cv::Size(level.cols / 2, level.rows / 2), 0, 0, cv::INTER_AREA);
      level = next;
      cv::meanStdDev(level, m, sd);
      EXPECT_GT(sd[0], 4.0) << MaterialKindName(k) << " at " << level.rows;
    }
  }
}

TEST(Texture, SolidIsWhite) {
  const cv::Mat t = GenerateMaterialTexture(MaterialKind::kSolid, 1, 64);
  EXPECT_EQ(cv::countNonZero(t != 255), 0);
}

}  // namespace
}  // namespace asv::render
