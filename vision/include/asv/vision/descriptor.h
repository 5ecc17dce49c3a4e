// Sobel patch descriptors (libviso2 style, ref. [6] of the paper) and their
// distance. Used by features.cc and the matchers; public so benchmarks and tests
// can compare descriptors directly.
#pragma once

#include <emmintrin.h>

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "asv/vision/features.h"

namespace asv::vision {

// The 8-bit Sobel images of a grey image (CV_8UC1, non-empty): du / dv =
// clamp(sobel / 4 + 128) of the 3x3 Sobel x / y derivatives, borders
// replicated, the quarter rounded half to even: exactly what cv::spatialGradient
// followed by convertTo(CV_8U, 0.25, 128) gives, in one pass over the image
// without 16-bit intermediates. du and dv are (re)allocated only when their
// size or type differs. O(width x height).
void ComputeSobel8(const cv::Mat& grey, cv::Mat* du, cv::Mat* dv);

// The descriptor at integer pixel (u, v): bytes 2k and 2k + 1 are du and dv at
// (u + x_k, v + y_k), the offsets x, y in {-5, -3, -1, 1, 3, 5} taken row by row
// (y, then x) without the four corners (+-5, +-5). Precondition: (u, v) is at
// least kDescriptorRadiusPx from the image border; du and dv are CV_8UC1 of one size.
inline constexpr int kDescriptorRadiusPx = 5;
Descriptor DescriptorAt(const cv::Mat& du, const cv::Mat& dv, int u, int v);

// Distances from ref to the descriptors along row v: (*out)[i] =
// DescriptorDistance(ref, DescriptorAt(du, dv, u_lo + i, v)) for u_lo <= u <= u_hi
// (resized to u_hi - u_lo + 1). Faster than that loop from about 16 columns on:
// the six pattern rows are rearranged once so that every descriptor's samples
// lie contiguous. Precondition: as DescriptorAt's for every u; u_lo <= u_hi.
void DescriptorDistancesAlongRow(const Descriptor& ref, const cv::Mat& du, const cv::Mat& dv, int v,
                                 int u_lo, int u_hi, std::vector<std::uint32_t>* out);

// Sum of absolute byte differences, 0 .. 255 * kDescriptorBytes. Inline: the
// matchers call it for every candidate pair.
inline std::uint32_t DescriptorDistance(const Descriptor& a, const Descriptor& b) {
  const __m128i* pa = reinterpret_cast<const __m128i*>(a.bytes.data());
  const __m128i* pb = reinterpret_cast<const __m128i*>(b.bytes.data());
  __m128i acc = _mm_setzero_si128();
  for (int i = 0; i < kDescriptorBytes / 16; ++i) {
    acc = _mm_add_epi64(acc, _mm_sad_epu8(_mm_load_si128(pa + i), _mm_load_si128(pb + i)));
  }
  return static_cast<std::uint32_t>(_mm_cvtsi128_si32(acc) +
                                    _mm_cvtsi128_si32(_mm_srli_si128(acc, 8)));
}

}  // namespace asv::vision
