// Sobel patch descriptors: the byte layout stated in descriptor.h, up to the
// image border, and the SAD distance.
#include "asv/vision/descriptor.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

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
