// Sobel patch descriptors (libviso2 style, paper ref. [6]).
#include "asv/vision/descriptor.h"

#include <emmintrin.h>
#include <immintrin.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "asv/core/check.h"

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

namespace {

// clamp(s / 4 + 128) of 3x3 Sobel responses s in [-1020, 1020], the quotient
// rounded half to even as cv::Mat::convertTo(CV_8U, 0.25, 128) rounds it: with
// x = s + 512 = 4q + r, (x + 1 + (q & 1)) >> 2 is q, or q + 1 for r = 3 and for
// r = 2 with q odd.
inline std::uint8_t QuarterPlus128(int s) {
  const int x = s + 512;
  return static_cast<std::uint8_t>(std::clamp((x + 1 + ((x >> 2) & 1)) >> 2, 0, 255));
}
inline __m128i QuarterPlus128(__m128i s) {
  const __m128i x = _mm_add_epi16(s, _mm_set1_epi16(512));
  const __m128i odd = _mm_and_si128(_mm_srai_epi16(x, 2), _mm_set1_epi16(1));
  return _mm_srai_epi16(_mm_add_epi16(_mm_add_epi16(x, _mm_set1_epi16(1)), odd), 2);
}

// The vertical pass of Sobel8Row for columns [x, w), one at a time, and the
// replicated columns -1 and w of s and d.
inline void VerticalPassTail(const std::uint8_t* a, const std::uint8_t* b, const std::uint8_t* c, int x, int w,
                             std::int16_t* s, std::int16_t* d) {
  for (; x < w; ++x) {
    s[x + 1] = static_cast<std::int16_t>(a[x] + 2 * b[x] + c[x]);
    d[x + 1] = static_cast<std::int16_t>(c[x] - a[x]);
  }
  s[0] = s[1];
  d[0] = d[1];
  s[w + 1] = s[w];
  d[w + 1] = d[w];
}

// One output row of ComputeSobel8 from the input rows above (a), at (b) and
// below (c) it, replicated at the image's top and bottom by the caller. Two
// passes: the vertical smoothing a + 2b + c and difference c - a of every
// column into s and d (16-bit, entry x + 1 for column x, columns -1 and w
// replicated), then the horizontal difference of s and smoothing of d.
// Precondition: s and d hold w + 2 entries.
void Sobel8Row(const std::uint8_t* a, const std::uint8_t* b, const std::uint8_t* c, int w, std::int16_t* s,
               std::int16_t* d, std::uint8_t* du, std::uint8_t* dv) {
  const __m128i zero = _mm_setzero_si128();
  int x = 0;
  for (; x + 16 <= w; x += 16) {
    const auto load = [x](const std::uint8_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + x)); };
    const __m128i ra = load(a), rb = load(b), rc = load(c);
    const auto store = [](std::int16_t* p, __m128i v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); };
    const __m128i al = _mm_unpacklo_epi8(ra, zero), ah = _mm_unpackhi_epi8(ra, zero);
    const __m128i bl = _mm_unpacklo_epi8(rb, zero), bh = _mm_unpackhi_epi8(rb, zero);
    const __m128i cl = _mm_unpacklo_epi8(rc, zero), ch = _mm_unpackhi_epi8(rc, zero);
    store(s + x + 1, _mm_add_epi16(_mm_add_epi16(al, cl), _mm_add_epi16(bl, bl)));
    store(s + x + 9, _mm_add_epi16(_mm_add_epi16(ah, ch), _mm_add_epi16(bh, bh)));
    store(d + x + 1, _mm_sub_epi16(cl, al));
    store(d + x + 9, _mm_sub_epi16(ch, ah));
  }
  VerticalPassTail(a, b, c, x, w, s, d);
  x = 0;
  for (; x + 8 <= w; x += 8) {
    const auto load = [x](const std::int16_t* p, int k) {
      return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + x + k));
    };
    const __m128i gx = _mm_sub_epi16(load(s, 2), load(s, 0));
    const __m128i d1 = load(d, 1);
    const __m128i gy = _mm_add_epi16(_mm_add_epi16(load(d, 0), load(d, 2)), _mm_add_epi16(d1, d1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(du + x), _mm_packus_epi16(QuarterPlus128(gx), zero));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(dv + x), _mm_packus_epi16(QuarterPlus128(gy), zero));
  }
  for (; x < w; ++x) {
    du[x] = QuarterPlus128(s[x + 2] - s[x]);
    dv[x] = QuarterPlus128(d[x] + 2 * d[x + 1] + d[x + 2]);
  }
}

__attribute__((target("avx2"))) inline __m256i Widen(const std::uint8_t* p) {
  return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}
__attribute__((target("avx2"))) inline __m256i Load16(const std::int16_t* p) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}
// QuarterPlus128 of 16 responses, saturated to 8 bits.
__attribute__((target("avx2"))) inline __m128i Quarter(__m256i v) {
  const __m256i x4 = _mm256_add_epi16(v, _mm256_set1_epi16(512));
  const __m256i odd = _mm256_and_si256(_mm256_srai_epi16(x4, 2), _mm256_set1_epi16(1));
  const __m256i q = _mm256_srai_epi16(_mm256_add_epi16(_mm256_add_epi16(x4, _mm256_set1_epi16(1)), odd), 2);
  return _mm256_castsi256_si128(_mm256_permute4x64_epi64(_mm256_packus_epi16(q, q), 0x08));
}

// Sobel8Row with 16 columns per AVX2 step (the same integer arithmetic; the
// columns left over as in Sobel8Row).
__attribute__((target("avx2"))) void Sobel8RowAvx2(const std::uint8_t* a, const std::uint8_t* b,
                                                   const std::uint8_t* c, int w, std::int16_t* s,
                                                   std::int16_t* d, std::uint8_t* du, std::uint8_t* dv) {
  int x = 0;
  for (; x + 16 <= w; x += 16) {
    const __m256i ra = Widen(a + x), rb = Widen(b + x), rc = Widen(c + x);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(s + x + 1),
                        _mm256_add_epi16(_mm256_add_epi16(ra, rc), _mm256_add_epi16(rb, rb)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(d + x + 1), _mm256_sub_epi16(rc, ra));
  }
  VerticalPassTail(a, b, c, x, w, s, d);
  x = 0;
  for (; x + 16 <= w; x += 16) {
    const __m256i gx = _mm256_sub_epi16(Load16(s + x + 2), Load16(s + x));
    const __m256i d1 = Load16(d + x + 1);
    const __m256i gy = _mm256_add_epi16(_mm256_add_epi16(Load16(d + x), Load16(d + x + 2)), _mm256_add_epi16(d1, d1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(du + x), Quarter(gx));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dv + x), Quarter(gy));
  }
  for (; x < w; ++x) {
    du[x] = QuarterPlus128(s[x + 2] - s[x]);
    dv[x] = QuarterPlus128(d[x] + 2 * d[x + 1] + d[x + 2]);
  }
}

}  // namespace

void ComputeSobel8(const cv::Mat& grey, cv::Mat* du, cv::Mat* dv) {
  ASV_CHECK(grey.type() == CV_8UC1 && !grey.empty(), "ComputeSobel8: needs a non-empty CV_8UC1 image");
  du->create(grey.size(), CV_8UC1);
  dv->create(grey.size(), CV_8UC1);
  const int h = grey.rows, w = grey.cols;
  std::vector<std::int16_t> s(static_cast<std::size_t>(w + 2)), d(s.size());
  static const bool avx2 = __builtin_cpu_supports("avx2");
  const auto row = avx2 ? Sobel8RowAvx2 : Sobel8Row;
  for (int y = 0; y < h; ++y) {
    row(grey.ptr<std::uint8_t>(std::max(y - 1, 0)), grey.ptr<std::uint8_t>(y),
              grey.ptr<std::uint8_t>(std::min(y + 1, h - 1)), w, s.data(), d.data(), du->ptr<std::uint8_t>(y),
              dv->ptr<std::uint8_t>(y));
  }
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

void DescriptorDistancesAlongRow(const Descriptor& ref, const cv::Mat& du, const cv::Mat& dv, int v,
                                 int u_lo, int u_hi, std::vector<std::uint32_t>* out) {
  const int n = u_hi - u_lo + 1;
  out->resize(static_cast<std::size_t>(n));
  // For pattern row y (0..5: v-5, v-3, .., v+5) and parity p: the (du, dv) pairs
  // of columns c0 + p, c0 + p + 2, ... (c0 = u_lo - 5), so the descriptor at u
  // reads 6 pairs (4 on rows 0 and 5) from pair (u - u_lo) / 2 of parity
  // (u - u_lo) % 2. 16 bytes of slack for the last 16-byte load.
  const int cols = n + 10;              // columns c0 .. u_hi + 5
  const int pairs = (cols + 1) / 2;     // pairs per parity
  const int stride = 2 * pairs + 16;
  std::vector<std::uint8_t> planes(static_cast<std::size_t>(12 * stride), 0);
  const int c0 = u_lo - 5;
  for (int y = 0; y < 6; ++y) {
    const std::uint8_t* a = du.ptr<std::uint8_t>(v - 5 + 2 * y) + c0;
    const std::uint8_t* b = dv.ptr<std::uint8_t>(v - 5 + 2 * y) + c0;
    std::uint8_t* even = &planes[static_cast<std::size_t>((2 * y) * stride)];
    std::uint8_t* odd = &planes[static_cast<std::size_t>((2 * y + 1) * stride)];
    int c = 0;
    for (; c + 16 <= cols; c += 16) {  // 16 columns: 8 even and 8 odd pairs
      const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + c));
      const __m128i y_ = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + c));
      const __m128i lo = _mm_unpacklo_epi8(x, y_), hi = _mm_unpackhi_epi8(x, y_);
      const auto low_half = [](__m128i w) { return _mm_srai_epi32(_mm_slli_epi32(w, 16), 16); };
      _mm_storeu_si128(reinterpret_cast<__m128i*>(even + c), _mm_packs_epi32(low_half(lo), low_half(hi)));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(odd + c),
                       _mm_packs_epi32(_mm_srai_epi32(lo, 16), _mm_srai_epi32(hi, 16)));
    }
    for (; c < cols; ++c) {
      std::uint8_t* dst = (c % 2 == 0 ? even : odd) + 2 * (c / 2);
      dst[0] = a[c];
      dst[1] = b[c];
    }
  }
  // The reference in the same order: rows 0 and 5 (8 bytes), rows 1..4 (12).
  const std::uint8_t* r = ref.bytes.data();
  const __m128i mask12 = _mm_setr_epi32(-1, -1, -1, 0);
  const __m128i r0 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(r));
  const __m128i r5 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(r + 56));
  __m128i rm[4];
  for (int k = 0; k < 4; ++k) {
    rm[k] = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(r + 8 + 12 * k)), mask12);
  }
  for (int i = 0; i < n; ++i) {
    const std::size_t par = static_cast<std::size_t>(i % 2), at = static_cast<std::size_t>(2 * (i / 2));
    const auto row = [&](int y) { return &planes[(2 * y + par) * stride + at]; };
    __m128i acc = _mm_sad_epu8(r0, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row(0) + 2)));
    acc = _mm_add_epi64(acc, _mm_sad_epu8(r5, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row(5) + 2))));
    for (int k = 0; k < 4; ++k) {
      const __m128i x = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row(k + 1))), mask12);
      acc = _mm_add_epi64(acc, _mm_sad_epu8(rm[k], x));
    }
    (*out)[static_cast<std::size_t>(i)] =
        static_cast<std::uint32_t>(_mm_cvtsi128_si32(acc) + _mm_cvtsi128_si32(_mm_srli_si128(acc, 8)));
  }
}

}  // namespace asv::vision
