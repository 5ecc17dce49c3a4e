// Sobel patch descriptors: the byte layout stated in descriptor.h, up to the
// image border, and the SAD distance.
#include "asv/vision/descriptor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo_matcher_testdata.h"

namespace asv::vision {
namespace {

TEST(Descriptor, BytesAreTheSobelSamplesOfThePatternRowByRowUpToTheBorder) {
  for (const cv::Size size : {cv::Size(11, 11), cv::Size(37, 23), cv::Size(160, 97)}) {
    const cv::Mat img = testing::RandomTexture(size.width, size.height, 4);
    cv::Mat du, dv;
    ComputeSobel8(img, &du, &dv);
    const int r = kDescriptorRadiusPx;
    for (int v = r; v < size.height - r; ++v) {
      for (int u = r; u < size.width - r; ++u) {
        const Descriptor d = DescriptorAt(du, dv, u, v);
        int k = 0;
        for (int y = -5; y <= 5; y += 2) {
          for (int x = -5; x <= 5; x += 2) {
            if (std::abs(x) == 5 && std::abs(y) == 5) continue;
            ASSERT_EQ(d.bytes[k++], du.at<std::uint8_t>(v + y, u + x)) << u << "," << v;
            ASSERT_EQ(d.bytes[k++], dv.at<std::uint8_t>(v + y, u + x)) << u << "," << v;
          }
        }
        ASSERT_EQ(k, kDescriptorBytes);
      }
    }
  }
}

TEST(Descriptor, Sobel8EqualsOpenCvsSpatialGradientQuarteredPlus128) {
  // Sizes around the 8-column vector step and the 10-column scalar cut-off;
  // a smooth random texture, a 0 / 255 pattern (saturation and quarters that
  // end in .5) and white noise.
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(3, 2), cv::Size(9, 5), cv::Size(10, 7),
                              cv::Size(17, 9), cv::Size(64, 33), cv::Size(1226, 37)}) {
    for (int kind = 0; kind < 3; ++kind) {
      cv::Mat img = testing::RandomTexture(size.width, size.height, 3 + kind);
      if (kind == 2) {
        cv::RNG rng(7);  // seeded: white noise hits every rounding residue
        rng.fill(img, cv::RNG::UNIFORM, 0, 256);
      } else if (kind == 1) {
        for (int v = 0; v < img.rows; ++v) {
          for (int u = 0; u < img.cols; ++u) img.at<std::uint8_t>(v, u) = (u + v) % 7 < 3 ? 0 : 255;
        }
      }
      cv::Mat gx, gy, du_ref, dv_ref, du, dv;
      cv::spatialGradient(img, gx, gy, 3, cv::BORDER_REPLICATE);
      gx.convertTo(du_ref, CV_8U, 0.25, 128.0);
      gy.convertTo(dv_ref, CV_8U, 0.25, 128.0);
      ComputeSobel8(img, &du, &dv);
      ASSERT_EQ(du.type(), CV_8UC1);
      ASSERT_EQ(du.size(), img.size());
      EXPECT_EQ(cv::countNonZero(du != du_ref), 0) << size << " kind " << kind;
      EXPECT_EQ(cv::countNonZero(dv != dv_ref), 0) << size << " kind " << kind;
    }
  }
}

TEST(Descriptor, DistancesAlongARowAreThoseOfTheDescriptorsThere) {
  const cv::Mat img = testing::RandomTexture(96, 40, 6);
  cv::Mat du, dv;
  ComputeSobel8(img, &du, &dv);
  const Descriptor ref = DescriptorAt(du, dv, 50, 20);
  std::vector<std::uint32_t> got;
  const int r = kDescriptorRadiusPx;
  for (int v : {r, 17, 40 - 1 - r}) {
    for (int u_lo = r; u_lo < 96 - r; u_lo += 7) {
      for (int u_hi = u_lo; u_hi < 96 - r; u_hi += 5) {
        DescriptorDistancesAlongRow(ref, du, dv, v, u_lo, u_hi, &got);
        ASSERT_EQ(got.size(), static_cast<std::size_t>(u_hi - u_lo + 1));
        for (int u = u_lo; u <= u_hi; ++u) {
          ASSERT_EQ(got[u - u_lo], DescriptorDistance(ref, DescriptorAt(du, dv, u, v))) << u << "," << v;
        }
      }
    }
  }
  DescriptorDistancesAlongRow(ref, du, dv, 20, 50, 50, &got);
  EXPECT_EQ(got, std::vector<std::uint32_t>{0u});
}

TEST(Descriptor, SobelImagesAreAQuarterOfThe3x3SobelPlus128RoundedAndSaturated) {
  cv::Mat img = testing::RandomTexture(64, 48, 8);
  img(cv::Rect(0, 0, 16, 16)).setTo(0);
  img(cv::Rect(8, 8, 16, 16)).setTo(255);  // steps that saturate
  cv::Mat du, dv;
  ComputeSobel8(img, &du, &dv);
  cv::Mat gx, gy;
  cv::Sobel(img, gx, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(img, gy, CV_16S, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  int saturated = 0;
  for (int v = 0; v < img.rows; ++v) {
    for (int u = 0; u < img.cols; ++u) {
      for (const auto& [g, d] : {std::pair{&gx, &du}, std::pair{&gy, &dv}}) {
        const double want = std::clamp(std::nearbyint(g->at<std::int16_t>(v, u) * 0.25 + 128.0), 0.0, 255.0);
        ASSERT_EQ(d->at<std::uint8_t>(v, u), want) << u << "," << v;
        saturated += want == 0.0 || want == 255.0;
      }
    }
  }
  EXPECT_GT(saturated, 10);
}

TEST(Descriptor, DistanceIsTheSumOfAbsoluteByteDifferences) {
  Descriptor a, b;
  int expected = 0;
  for (int k = 0; k < kDescriptorBytes; ++k) {
    a.bytes[k] = static_cast<std::uint8_t>((k * 37) % 256);
    b.bytes[k] = static_cast<std::uint8_t>((k * 91 + 13) % 256);
    expected += std::abs(a.bytes[k] - b.bytes[k]);
  }
  EXPECT_EQ(DescriptorDistance(a, b), static_cast<std::uint32_t>(expected));
  EXPECT_EQ(DescriptorDistance(a, a), 0u);
}

}  // namespace
}  // namespace asv::vision
