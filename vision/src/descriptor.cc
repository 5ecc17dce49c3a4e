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
// DescriptorAt below writes the pattern row by row with these row lengths.
static_assert(kPattern[0].du == -3 && kPattern[0].dv == -5 && kPattern[3].du == 3 &&
              kPattern[4].du == -5 && kPattern[4].dv == -3 && kPattern[27].du == 5 &&
              kPattern[27].dv == 3 && kPattern[28].du == -3 && kPattern[28].dv == 5 &&
              kPattern[31].du == 3);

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
  // kPattern row by row: six samples on each of the rows v-3 .. v+3 (12 bytes),
  // the middle four on rows v-5 and v+5 (8 bytes). A row's columns u-5 .. u+5
  // are read as two 8-byte loads (u-5 .. u+2 and u-2 .. u+5, both inside the
  // image by the precondition), du and dv interleaved, and the even columns'
  // (du, dv) pairs kept.
  const auto row_pairs = [&](int y) {
    const auto columns = [&](const cv::Mat& m) {
      const std::uint8_t* p = m.ptr<std::uint8_t>(v + y) + u;
      const __m128i a = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p - 5));
      const __m128i b = _mm_srli_si128(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p - 2)), 5);
      return _mm_unpacklo_epi64(a, b);  // bytes 0..10: columns u-5 .. u+5
    };
    const __m128i x = columns(du), y_ = columns(dv);
    const __m128i lo = _mm_unpacklo_epi8(x, y_);  // (du, dv) of columns u-5 .. u+2
    const __m128i hi = _mm_unpackhi_epi8(x, y_);  // u+3 .. u+10
    const auto even = [](__m128i w) { return _mm_srai_epi32(_mm_slli_epi32(w, 16), 16); };
    // 16-bit lanes: pairs of columns u-5, u-3, u-1, u+1, u+3, u+5, (unused) x2.
    return _mm_packs_epi32(even(lo), even(hi));
  };
  Descriptor d;
  std::uint8_t* out = d.bytes.data();
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out), _mm_srli_si128(row_pairs(-5), 2));
  // Each middle row writes 16 bytes of which 12 are its own; the next row's
  // store overwrites the other 4.
  for (int k = 0; k < 4; ++k) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 8 + 12 * k), row_pairs(-3 + 2 * k));
  }
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 56), _mm_srli_si128(row_pairs(5), 2));
  return d;
}

}  // namespace asv::vision
