// ExtractFeatures' sub-pixel positions against the definition in features.h:
// a parabola through the Shi-Tomasi responses (5 x 5 structure tensor of the
// 8-bit Sobel images) at the corner and its four neighbours, per axis.
#include "asv/vision/features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "asv/vision/descriptor.h"

namespace asv::vision {
namespace {

double MinEigenAt(const cv::Mat& du, const cv::Mat& dv, int u, int v) {
  double xx = 0, yy = 0, xy = 0;
  for (int y = v - 2; y <= v + 2; ++y) {
    for (int x = u - 2; x <= u + 2; ++x) {
      const int gx = du.at<std::uint8_t>(y, x) - 128, gy = dv.at<std::uint8_t>(y, x) - 128;
      xx += gx * gx;
      yy += gy * gy;
      xy += gx * gy;
    }
  }
  const double tr = 0.5 * (xx + yy), det = xx * yy - xy * xy;
  return tr - std::sqrt(std::max(0.0, tr * tr - det));
}

double Peak(double a, double b, double c) {
  const double den = a - 2.0 * b + c;
  if (den >= 0.0) return 0.0;
  return std::clamp(0.5 * (a - c) / den, -1.0, 1.0);
}

TEST(Features, SubpixelPositionsAreTheParabolaPeaksOfTheShiTomasiResponse) {
  cv::Mat img(240, 320, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 0.0);
  const auto f = ExtractFeatures(img, FeatureOptions{});
  ASSERT_TRUE(f.ok());
  cv::Mat du, dv;
  ComputeSobel8(img, &du, &dv);
  ASSERT_GT(f->features.size(), 200u);
  int moved = 0;
  for (const Feature& k : f->features) {
    const double c = MinEigenAt(du, dv, k.u, k.v);
    const double du_px = Peak(MinEigenAt(du, dv, k.u - 1, k.v), c, MinEigenAt(du, dv, k.u + 1, k.v));
    const double dv_px = Peak(MinEigenAt(du, dv, k.u, k.v - 1), c, MinEigenAt(du, dv, k.u, k.v + 1));
    // Bit-equal: the tensor sums are integers, exact in any order.
    ASSERT_EQ(k.uv.x(), k.u + du_px) << k.u << "," << k.v;
    ASSERT_EQ(k.uv.y(), k.v + dv_px) << k.u << "," << k.v;
    moved += (du_px != 0.0 || dv_px != 0.0);
  }
  EXPECT_GT(moved, 100);
}

}  // namespace
}  // namespace asv::vision
