// FAST-9 corners with non-maximum suppression, equal to cv::FAST (see
// fast_corners.h).
//
// Why the scores alone decide: with b_k = max(centre - circle_k, 0) and
// e_k = max(circle_k - centre, 0) (saturating 8-bit differences), let M be the
// largest, over the 16 arcs of 9 contiguous circle pixels and both
// polarities, of the arc's smallest difference. The segment test at threshold t
// passes exactly when M > t, and cornerScore returns M - 1 for every pixel that
// passes it (its arcs' minima of the signed differences, clamped at 0 here,
// which changes nothing once M > t >= 1). So a pixel is a corner exactly when
// M > t and its score is M - 1. OpenCV's quick rejection (two neighbouring
// ones of the circle pixels 0, 4, 8, 12 beyond the threshold, of one polarity)
// is a necessary condition of the test, so it only skips blocks of 32 pixels
// without a corner.
#include "fast_corners.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <opencv2/features2d.hpp>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define ASV_FAST_HAVE_AVX2_PATH 1
#endif

namespace asv::vision {
namespace {

#if ASV_FAST_HAVE_AVX2_PATH

constexpr int kBlock = 32;  // pixels per AVX2 vector

struct Circle {
  std::ptrdiff_t off[16];
};

// The 16 circle pixels in cyclic order (OpenCV's pattern).
Circle MakeCircle(std::ptrdiff_t step) {
  static constexpr int kUv[16][2] = {{0, 3},  {1, 3},  {2, 2},  {3, 1},   {3, 0},   {3, -1},
                                     {2, -2}, {1, -3}, {0, -3}, {-1, -3}, {-2, -2}, {-3, -1},
                                     {-3, 0}, {-3, 1}, {-2, 2}, {-1, 3}};
  Circle c;
  for (int k = 0; k < 16; ++k) c.off[k] = kUv[k][0] + kUv[k][1] * step;
  return c;
}

__attribute__((target("avx2"))) inline __m256i load(const std::uint8_t* q) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q));
}

// Largest over the 16 cyclic arcs of 9 of the arc's minimum of d. As in
// cornerScore: for each even k the minimum a of d[k + 1 .. k + 8] serves the two
// arcs that add d[k] or d[k + 9]; a comes from pairwise minima at odd starts.
__attribute__((target("avx2"))) inline __m256i MaxArcMin(const __m256i* d) {
  __m256i m2[8], m4[8];
  for (int j = 0; j < 8; ++j) m2[j] = _mm256_min_epu8(d[2 * j + 1], d[(2 * j + 2) & 15]);  // d[2j+1 .. 2j+2]
  for (int j = 0; j < 8; ++j) m4[j] = _mm256_min_epu8(m2[j], m2[(j + 1) & 7]);             // d[2j+1 .. 2j+4]
  __m256i best = _mm256_setzero_si256();
  for (int j = 0; j < 8; ++j) {
    const __m256i a = _mm256_min_epu8(m4[j], m4[(j + 2) & 7]);  // d[2j+1 .. 2j+8]
    best = _mm256_max_epu8(best, _mm256_min_epu8(a, d[2 * j]));
    best = _mm256_max_epu8(best, _mm256_min_epu8(a, d[(2 * j + 9) & 15]));
  }
  return best;
}

// Scores (0: not a corner) of the 32 pixels from p into out.
__attribute__((target("avx2"))) inline void ScoreBlock(const std::uint8_t* p, const Circle& c, __m256i t,
                                                       std::uint8_t* out) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i v = load(p);
  // Quick rejection on the circle pixels 0, 4, 8 and 12.
  __m256i bt[4], et[4];
  for (int q = 0; q < 4; ++q) {
    const __m256i x = load(p + c.off[4 * q]);
    bt[q] = _mm256_subs_epu8(_mm256_subs_epu8(v, x), t);
    et[q] = _mm256_subs_epu8(_mm256_subs_epu8(x, v), t);
  }
  __m256i cand = zero;
  for (int q = 0; q < 4; ++q) {
    cand = _mm256_max_epu8(cand, _mm256_min_epu8(bt[q], bt[(q + 1) & 3]));
    cand = _mm256_max_epu8(cand, _mm256_min_epu8(et[q], et[(q + 1) & 3]));
  }
  if (_mm256_testz_si256(cand, cand)) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), zero);
    return;
  }
  __m256i d[16];
  for (int k = 0; k < 16; ++k) d[k] = _mm256_subs_epu8(v, load(p + c.off[k]));
  const __m256i mb = MaxArcMin(d);
  for (int k = 0; k < 16; ++k) d[k] = _mm256_subs_epu8(load(p + c.off[k]), v);
  const __m256i m = _mm256_max_epu8(mb, MaxArcMin(d));
  // Corner: m > t; score m - 1.
  const __m256i corner =
      _mm256_xor_si256(_mm256_cmpeq_epi8(_mm256_subs_epu8(m, t), zero), _mm256_set1_epi8(-1));
  const __m256i score = _mm256_and_si256(_mm256_sub_epi8(m, _mm256_set1_epi8(1)), corner);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), score);
}

// Appends the corners of row y whose scores are in cur (rows above and below in
// prev and next): a score larger than its 8 neighbours'. Lanes below `from`
// of the block at x0 are skipped (already visited by the block before).
__attribute__((target("avx2"))) inline void SuppressBlock(const std::uint8_t* prev, const std::uint8_t* cur,
                                                          const std::uint8_t* next, int x0, int from, int y,
                                                          std::vector<cv::KeyPoint>* corners) {
  const __m256i s = load(cur + x0);
  if (_mm256_testz_si256(s, s)) return;
  __m256i n = _mm256_max_epu8(load(cur + x0 - 1), load(cur + x0 + 1));
  n = _mm256_max_epu8(n, _mm256_max_epu8(load(prev + x0 - 1), load(prev + x0)));
  n = _mm256_max_epu8(n, _mm256_max_epu8(load(prev + x0 + 1), load(next + x0 - 1)));
  n = _mm256_max_epu8(n, _mm256_max_epu8(load(next + x0), load(next + x0 + 1)));
  const __m256i not_kept = _mm256_cmpeq_epi8(_mm256_subs_epu8(s, n), _mm256_setzero_si256());
  std::uint32_t keep = ~static_cast<std::uint32_t>(_mm256_movemask_epi8(not_kept));
  keep &= ~0u << (from - x0);
  while (keep != 0) {
    const int x = x0 + __builtin_ctz(keep);
    keep &= keep - 1;
    corners->emplace_back(static_cast<float>(x), static_cast<float>(y), 7.f, -1.f,
                          static_cast<float>(cur[x]));
  }
}

// Score rows: three rows (y % 3) of cols + 2 * kBlock bytes, zero outside the
// columns [3, cols - 3) and on rows without detection.
struct ScoreRows {
  std::size_t stride = 0;
  std::vector<std::uint8_t> buf;
  std::uint8_t* Row(int y) { return buf.data() + static_cast<std::size_t>(y % 3) * stride + kBlock; }
};

__attribute__((target("avx2"))) void SuppressRow(ScoreRows* s, const std::vector<int>& x0s, int y,
                                                 std::vector<cv::KeyPoint>* corners) {
  int from = 3;
  for (int x0 : x0s) {
    SuppressBlock(s->Row(y - 1), s->Row(y), s->Row(y + 1), x0, from > x0 ? from : x0, y, corners);
    from = x0 + kBlock;
  }
}

__attribute__((target("avx2"))) void Fast9Avx2(const cv::Mat& grey, int threshold,
                                               std::vector<cv::KeyPoint>* corners) {
  const int cols = grey.cols, rows = grey.rows;
  const Circle circle = MakeCircle(static_cast<std::ptrdiff_t>(grey.step[0]));
  // Blocks of 32 pixels over the columns [3, cols - 3); the last one ends at
  // cols - 3 and may overlap the one before it.
  std::vector<int> x0s;
  for (int x = 3; x + kBlock <= cols - 3; x += kBlock) x0s.push_back(x);
  if (x0s.back() + kBlock < cols - 3) x0s.push_back(cols - 3 - kBlock);
  ScoreRows s;
  s.stride = static_cast<std::size_t>(cols) + 2 * kBlock;
  s.buf.assign(3 * s.stride, 0);
  const __m256i t = _mm256_set1_epi8(static_cast<char>(threshold));
  corners->clear();
  for (int y = 3; y < rows - 3; ++y) {
    const std::uint8_t* p = grey.ptr<std::uint8_t>(y);
    std::uint8_t* out = s.Row(y);
    for (int x0 : x0s) ScoreBlock(p + x0, circle, t, out + x0);
    if (y > 3) SuppressRow(&s, x0s, y - 1, corners);
  }
  // The last detected row's neighbours below score 0.
  std::fill_n(s.Row(rows - 3) - kBlock, s.stride, std::uint8_t{0});
  SuppressRow(&s, x0s, rows - 4, corners);
}

bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have;
}

#endif  // ASV_FAST_HAVE_AVX2_PATH

}  // namespace

namespace internal {
bool DetectFast9Simd(const cv::Mat& grey, int threshold, std::vector<cv::KeyPoint>* corners) {
#if ASV_FAST_HAVE_AVX2_PATH
  if (!HaveAvx2() || grey.type() != CV_8UC1 || grey.cols < kBlock + 6 || grey.rows < 7 || threshold < 1 ||
      threshold > 254) {
    return false;
  }
  Fast9Avx2(grey, threshold, corners);
  return true;
#else
  (void)grey;
  (void)threshold;
  (void)corners;
  return false;
#endif
}
}  // namespace internal

void DetectFast9(const cv::Mat& grey, int threshold, std::vector<cv::KeyPoint>* corners) {
  if (internal::DetectFast9Simd(grey, threshold, corners)) return;
  cv::FAST(grey, *corners, threshold, /*nonmaxSuppression=*/true, cv::FastFeatureDetector::TYPE_9_16);
}

}  // namespace asv::vision
