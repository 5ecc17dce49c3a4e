// Sobel patch descriptors (libviso2 style, ref. [6] of the paper) and their
// distance. Used by features.cc and the matchers; public so benchmarks and tests
// can compare descriptors directly.
#pragma once

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "asv/vision/features.h"

namespace asv::vision {

// The 8-bit Sobel images of a grey image (CV_8UC1): du / dv = clamp(sobel / 4 + 128).
void ComputeSobel8(const cv::Mat& grey, cv::Mat* du, cv::Mat* dv);

// The descriptor at integer pixel (u, v): bytes 2k and 2k + 1 are du and dv at
// (u + x_k, v + y_k), the offsets x, y in {-5, -3, -1, 1, 3, 5} taken row by row
// (y, then x) without the four corners (+-5, +-5). Precondition: (u, v) is at
// least kDescriptorRadiusPx from the image border; du and dv are CV_8UC1 of one size.
inline constexpr int kDescriptorRadiusPx = 5;
Descriptor DescriptorAt(const cv::Mat& du, const cv::Mat& dv, int u, int v);

// Sum of absolute byte differences, 0 .. 255 * kDescriptorBytes.
std::uint32_t DescriptorDistance(const Descriptor& a, const Descriptor& b);

}  // namespace asv::vision
