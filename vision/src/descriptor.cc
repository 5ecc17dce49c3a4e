// Sobel patch descriptors (libviso2 style, paper ref. [6]).
#include "asv/vision/descriptor.h"

#include <emmintrin.h>

#include <opencv2/imgproc.hpp>

namespace asv::vision {
namespace {

// 32 sample offsets (du, dv) on a 6 x 6 grid of step 2 px without its corners:
// u, v in {-5, -3, -1, 1, 3, 5}. Each sample contributes du and dv (64 bytes).
struct Offset {
  int du, dv;
};
constexpr std::array<Offset, 32> MakePattern() {
  std::array<Offset, 32> p{};
  int k = 0;
  for (int y = -5; y <= 5; y += 2) {
    for (int x = -5; x <= 5; x += 2) {
      const bool corner = (x == -5 || x == 5) && (y == -5 || y == 5);
      if (!corner) p[k++] = {x, y};
    }
  }
  return p;
}
constexpr std::array<Offset, 32> kPattern = MakePattern();
static_assert(2 * kPattern.size() == kDescriptorBytes);

}  // namespace

void ComputeSobel8(const cv::Mat& grey, cv::Mat* du, cv::Mat* dv) {
  cv::Mat gx, gy;
  cv::Sobel(grey, gx, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(grey, gy, CV_16S, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  // 3x3 Sobel spans +-1020; a quarter of it plus 128, saturated, keeps the sign
  // and the usual range of texture gradients in 8 bits.
  gx.convertTo(*du, CV_8U, 0.25, 128.0);
  gy.convertTo(*dv, CV_8U, 0.25, 128.0);
}

Descriptor DescriptorAt(const cv::Mat& du, const cv::Mat& dv, int u, int v) {
  Descriptor d;
  int k = 0;
  for (const Offset& o : kPattern) {
    d.bytes[k++] = du.ptr<std::uint8_t>(v + o.dv)[u + o.du];
    d.bytes[k++] = dv.ptr<std::uint8_t>(v + o.dv)[u + o.du];
  }
  return d;
}

std::uint32_t DescriptorDistance(const Descriptor& a, const Descriptor& b) {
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
