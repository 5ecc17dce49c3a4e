// Feature detection with spatial bucketing and sub-pixel refinement (libviso2's
// bucketing, paper ref. [6]); FAST corners as candidates.
#include "asv/vision/features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <emmintrin.h>

#include <opencv2/core/types.hpp>

#include "asv/vision/descriptor.h"
#include "fast_corners.h"

namespace asv::vision {
namespace {

// Structure tensor sums (integers: each product is at most 128^2 and 25 of
// them fit in 32 bits, so every order of summation gives the same values).
struct Tensor {
  int xx = 0, yy = 0, xy = 0;
};

// Smaller eigenvalue of a structure tensor.
double MinEigen(const Tensor& t) {
  const double sxx = t.xx, syy = t.yy, sxy = t.xy;
  const double tr = 0.5 * (sxx + syy);
  const double det = sxx * syy - sxy * sxy;
  return tr - std::sqrt(std::max(0.0, tr * tr - det));
}

// Shi-Tomasi responses (MinEigen of the structure tensor over a 5 x 5 window of
// the 8-bit Sobel images) centred at (u, v) and its four neighbours, as
// {centre, u - 1, u + 1, v - 1, v + 1}. The products of the 7 x 7 patch are
// summed per column over the rows of each window (SSE2, 32-bit), then over the
// window's columns: integer sums, so the values do not depend on the order.
// Precondition: (u, v) at least 4 px inside the image (the row loads read
// columns u - 3 .. u + 4).
std::array<double, 5> MinEigenCross(const cv::Mat& du, const cv::Mat& dv, int u, int v) {
  const __m128i zero = _mm_setzero_si128(), k128 = _mm_set1_epi16(128);
  // rows[r][k]: products k (xx, yy, xy) of patch row r (v - 3 + r), columns u - 3 .. u + 4.
  __m128i rows[7][3][2];
  for (int r = 0; r < 7; ++r) {
    const auto grad = [&](const cv::Mat& m) {
      const __m128i b = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(m.ptr<std::uint8_t>(v - 3 + r) + u - 3));
      return _mm_sub_epi16(_mm_unpacklo_epi8(b, zero), k128);
    };
    const __m128i gx = grad(du), gy = grad(dv);
    // |products| <= 128^2: exact in 16 bits; widened to 32 before summing.
    const __m128i p[3] = {_mm_mullo_epi16(gx, gx), _mm_mullo_epi16(gy, gy), _mm_mullo_epi16(gx, gy)};
    for (int k = 0; k < 3; ++k) {
      rows[r][k][0] = _mm_srai_epi32(_mm_unpacklo_epi16(p[k], p[k]), 16);
      rows[r][k][1] = _mm_srai_epi32(_mm_unpackhi_epi16(p[k], p[k]), 16);
    }
  }
  // Column sums over rows v-2 .. v+2 (centre), v-3 .. v+1 (up), v-1 .. v+3 (down).
  alignas(16) std::int32_t cs[3][3][8];
  for (int k = 0; k < 3; ++k) {
    for (int h = 0; h < 2; ++h) {
      __m128i c = rows[1][k][h];
      for (int r = 2; r <= 5; ++r) c = _mm_add_epi32(c, rows[r][k][h]);
      const __m128i up = _mm_add_epi32(_mm_sub_epi32(c, rows[5][k][h]), rows[0][k][h]);
      const __m128i down = _mm_add_epi32(_mm_sub_epi32(c, rows[1][k][h]), rows[6][k][h]);
      _mm_store_si128(reinterpret_cast<__m128i*>(&cs[0][k][4 * h]), c);
      _mm_store_si128(reinterpret_cast<__m128i*>(&cs[1][k][4 * h]), up);
      _mm_store_si128(reinterpret_cast<__m128i*>(&cs[2][k][4 * h]), down);
    }
  }
  // Window = (row set, first column index of 5): centre, left, right, up, down.
  static constexpr int kWin[5][2] = {{0, 1}, {0, 0}, {0, 2}, {1, 1}, {2, 1}};
  std::array<double, 5> out{};
  for (int w = 0; w < 5; ++w) {
    Tensor t;
    int* sums[3] = {&t.xx, &t.yy, &t.xy};
    for (int k = 0; k < 3; ++k) {
      const std::int32_t* col = &cs[kWin[w][0]][k][kWin[w][1]];
      *sums[k] = col[0] + col[1] + col[2] + col[3] + col[4];
    }
    out[static_cast<std::size_t>(w)] = MinEigen(t);
  }
  return out;
}

// Vertex offset of the parabola through (-1, a), (0, b), (1, c), in [-1, 1];
// 0 when the samples are not a maximum-shaped parabola.
double ParabolaPeak(double a, double b, double c) {
  const double den = a - 2.0 * b + c;
  if (den >= 0.0) return 0.0;
  return std::clamp(0.5 * (a - c) / den, -1.0, 1.0);
}


// Bucket grid of an image: cells of bucket_width_px x bucket_height_px, the
// last column / row cut at the image edge; corners count only at least border_px
// inside the image.
struct BucketGrid {
  int cols = 0, rows = 0;  // cells across / down
  int w = 0, h = 0, border = 0, width = 0, height = 0;
  // Cell of an integer pixel, -1 when the pixel lies within the border.
  int CellOf(int u, int v) const {
    if (u < border || v < border || u >= width - border || v >= height - border) return -1;
    return (v / h) * cols + u / w;
  }
};

// Appends to *corners the FAST corners at `threshold` (non-maximum suppressed)
// that cv::FAST over the whole image would give at integer pixels inside
// `rect`, with the same positions, scores and order (row-major): FAST reads 3 px
// around a candidate and non-maximum suppression the scores of its 8 neighbours,
// so the detector runs on `rect` grown by 4 px (cut at the image edge).
void FastInRect(const cv::Mat& grey, const cv::Rect& rect, int threshold,
                std::vector<cv::KeyPoint>* corners) {
  constexpr int kMargin = 4;
  const cv::Rect padded =
      cv::Rect(rect.x - kMargin, rect.y - kMargin, rect.width + 2 * kMargin, rect.height + 2 * kMargin) &
      cv::Rect(0, 0, grey.cols, grey.rows);
  std::vector<cv::KeyPoint> local;
  DetectFast9(grey(padded), threshold, &local);
  for (cv::KeyPoint& k : local) {
    k.pt.x += static_cast<float>(padded.x);
    k.pt.y += static_cast<float>(padded.y);
    if (rect.contains(cv::Point(cvRound(k.pt.x), cvRound(k.pt.y)))) corners->push_back(k);
  }
}

// FAST corners of the image, as indices into *corners by bucket (each bucket in
// row-major order). With a fallback threshold, a bucket holding no corner of at
// least fast_threshold takes the corners down to the fallback threshold; those
// are detected only in such buckets (runs of neighbouring cells in one bucket row
// at a time). OpenCV's FAST score of a detected corner is the largest threshold
// at which it is still detected, independent of the threshold it was detected
// at, so a corner scores >= fast_threshold exactly when it is detected at
// fast_threshold, and non-maximum suppression among the lower-threshold corners
// never removes such a corner: the result equals detecting at the fallback
// threshold over the whole image and dropping the weak corners of buckets that
// have a strong one.
std::vector<std::vector<int>> BucketCorners(const cv::Mat& grey, const FeatureOptions& options,
                                            std::vector<cv::KeyPoint>* corners) {
  BucketGrid g;
  g.w = options.bucket_width_px;
  g.h = options.bucket_height_px;
  g.cols = (grey.cols + g.w - 1) / g.w;
  g.rows = (grey.rows + g.h - 1) / g.h;
  g.border = options.border_px;
  g.width = grey.cols;
  g.height = grey.rows;
  std::vector<std::vector<int>> buckets(static_cast<std::size_t>(g.cols * g.rows));
  const auto assign = [&](std::size_t first, const std::vector<char>* only) {
    for (std::size_t i = first; i < corners->size(); ++i) {
      const int cell = g.CellOf(cvRound((*corners)[i].pt.x), cvRound((*corners)[i].pt.y));
      if (cell >= 0 && (only == nullptr || (*only)[cell])) buckets[cell].push_back(static_cast<int>(i));
    }
  };
  DetectFast9(grey, options.fast_threshold, corners);
  assign(0, nullptr);
  if (options.fallback_fast_threshold <= 0) return buckets;

  std::vector<char> empty(buckets.size());
  for (std::size_t c = 0; c < buckets.size(); ++c) empty[c] = buckets[c].empty();
  const std::size_t first_weak = corners->size();
  // Pixels where corners count: [border, width - border) x [border, height - border).
  const cv::Rect inside(g.border, g.border, g.width - 2 * g.border, g.height - 2 * g.border);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols;) {
      if (!empty[r * g.cols + c]) {
        ++c;
        continue;
      }
      int end = c;
      while (end < g.cols && empty[r * g.cols + end]) ++end;
      const cv::Rect run = cv::Rect(c * g.w, r * g.h, (end - c) * g.w, g.h) & inside;
      if (run.area() > 0) FastInRect(grey, run, options.fallback_fast_threshold, corners);
      c = end;
    }
  }
  // Row-major within each bucket: the runs of one bucket row are disjoint in x
  // and visited left to right, and each run's corners come out row-major.
  assign(first_weak, &empty);
  return buckets;
}

// Sorts features by (v, u) with 0 <= v < height: counted into rows, then each
// row (a few features) by u. The positions are distinct (one corner per pixel;
// the fallback's corners lie in buckets without another corner), so the order
// is the one any sort by (v, u) gives.
void SortRowMajor(std::vector<Feature>* features, int height) {
  std::vector<int> end(static_cast<std::size_t>(height) + 1, 0);
  for (const Feature& f : *features) ++end[static_cast<std::size_t>(f.v) + 1];
  for (int y = 0; y < height; ++y) end[y + 1] += end[y];
  std::vector<Feature> sorted(features->size());
  for (const Feature& f : *features) sorted[static_cast<std::size_t>(end[f.v]++)] = f;
  int begin = 0;  // end[y] is now the end of row y
  for (int y = 0; y < height; ++y) {
    for (int i = begin + 1; i < end[y]; ++i) {
      const Feature f = sorted[i];
      int j = i;
      for (; j > begin && sorted[j - 1].u > f.u; --j) sorted[j] = sorted[j - 1];
      sorted[j] = f;
    }
    begin = end[y];
  }
  features->swap(sorted);
}

}  // namespace

Status FeatureOptions::Validate() const {
  if (fast_threshold < 1 || fast_threshold > 254) {
    return Status::InvalidInput("FeatureOptions.fast_threshold must be in [1, 254]");
  }
  if (fallback_fast_threshold < 0 || fallback_fast_threshold >= fast_threshold) {
    return Status::InvalidInput("FeatureOptions.fallback_fast_threshold must be 0 or in [1, fast_threshold)");
  }
  if (bucket_width_px < 4 || bucket_height_px < 4 || max_per_bucket < 1 || right_max_per_bucket < 0) {
    return Status::InvalidInput(
        "FeatureOptions: buckets must be >= 4 px and keep >= 1 feature (right_max_per_bucket >= 0, 0: the same)");
  }
  if (border_px < kDescriptorRadiusPx + 3) {
    return Status::InvalidInput("FeatureOptions.border_px must be at least 8 (descriptor + refinement)");
  }
  return Status::Ok();
}

Result<ImageFeatures> ExtractFeatures(const cv::Mat& grey, const FeatureOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  if (grey.empty() || grey.type() != CV_8UC1) {
    return Status::InvalidInput("ExtractFeatures: image must be non-empty 8-bit grey (CV_8UC1)");
  }
  if (grey.cols < 2 * options.border_px + 1 || grey.rows < 2 * options.border_px + 1) {
    return Status::InvalidInput("ExtractFeatures: image smaller than twice the border");
  }
  ImageFeatures out;
  out.width = grey.cols;
  out.height = grey.rows;
  ComputeSobel8(grey, &out.du, &out.dv);

  std::vector<cv::KeyPoint> corners;
  std::vector<std::vector<int>> buckets = BucketCorners(grey, options, &corners);
  for (std::vector<int>& bucket : buckets) {
    const auto stronger = [&](int a, int c) { return corners[a].response > corners[c].response; };
    if (static_cast<int>(bucket.size()) > options.max_per_bucket) {
      std::nth_element(bucket.begin(), bucket.begin() + options.max_per_bucket - 1, bucket.end(),
                       stronger);
      bucket.resize(options.max_per_bucket);
    }
    for (int i : bucket) {
      Feature f;
      f.u = cvRound(corners[i].pt.x);
      f.v = cvRound(corners[i].pt.y);
      f.response = corners[i].response;
      f.uv = Eigen::Vector2d(f.u, f.v);
      if (options.subpixel) {
        const std::array<double, 5> r = MinEigenCross(out.du, out.dv, f.u, f.v);
        f.uv += Eigen::Vector2d(ParabolaPeak(r[1], r[0], r[2]), ParabolaPeak(r[3], r[0], r[4]));
      }
      out.features.push_back(f);
    }
  }
  // Row-major order (by v, then u): deterministic and cache-friendly for matching.
  SortRowMajor(&out.features, grey.rows);
  out.descriptors.reserve(out.features.size());
  for (const Feature& f : out.features) out.descriptors.push_back(DescriptorAt(out.du, out.dv, f.u, f.v));
  return out;
}

Result<StereoFeatures> ExtractStereoFeatures(const cv::Mat& left, const cv::Mat& right,
                                             const FeatureOptions& options) {
  if (left.size() != right.size()) {
    return Status::InvalidInput("ExtractStereoFeatures: left and right images differ in size");
  }
  auto l = ExtractFeatures(left, options);
  if (!l.ok()) return l.status();
  FeatureOptions right_options = options;
  if (options.right_max_per_bucket > 0) right_options.max_per_bucket = options.right_max_per_bucket;
  right_options.subpixel = false;
  auto r = ExtractFeatures(right, right_options);
  if (!r.ok()) return r.status();
  return StereoFeatures{std::move(l).value(), std::move(r).value()};
}

}  // namespace asv::vision
