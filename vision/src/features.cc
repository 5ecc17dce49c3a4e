// Feature detection with spatial bucketing and sub-pixel refinement (libviso2's
// bucketing, paper ref. [6]); FAST corners as candidates.
#include "asv/vision/features.h"

#include <algorithm>
#include <cmath>

#include <opencv2/features2d.hpp>

#include "asv/vision/descriptor.h"

namespace asv::vision {
namespace {

// Shi-Tomasi response (smaller eigenvalue of the structure tensor) over a 5 x 5
// window of the 8-bit Sobel images at (u, v). Precondition: 2 px inside.
double MinEigen(const cv::Mat& du, const cv::Mat& dv, int u, int v) {
  // Integer sums: each product is at most 128^2 and 25 of them fit in 32 bits;
  // exact, so the same values as summing in double in any order.
  int sxx_i = 0, syy_i = 0, sxy_i = 0;
  for (int y = v - 2; y <= v + 2; ++y) {
    const std::uint8_t* rx = du.ptr<std::uint8_t>(y) + (u - 2);
    const std::uint8_t* ry = dv.ptr<std::uint8_t>(y) + (u - 2);
    for (int x = 0; x < 5; ++x) {
      const int gx = static_cast<int>(rx[x]) - 128;
      const int gy = static_cast<int>(ry[x]) - 128;
      sxx_i += gx * gx;
      syy_i += gy * gy;
      sxy_i += gx * gy;
    }
  }
  const double sxx = sxx_i, syy = syy_i, sxy = sxy_i;
  const double tr = 0.5 * (sxx + syy);
  const double det = sxx * syy - sxy * sxy;
  return tr - std::sqrt(std::max(0.0, tr * tr - det));
}

// Vertex offset of the parabola through (-1, a), (0, b), (1, c), in [-1, 1];
// 0 when the samples are not a maximum-shaped parabola.
double ParabolaPeak(double a, double b, double c) {
  const double den = a - 2.0 * b + c;
  if (den >= 0.0) return 0.0;
  return std::clamp(0.5 * (a - c) / den, -1.0, 1.0);
}

}  // namespace

Status FeatureOptions::Validate() const {
  if (fast_threshold < 1 || fast_threshold > 254) {
    return Status::InvalidInput("FeatureOptions.fast_threshold must be in [1, 254]");
  }
  if (fallback_fast_threshold < 0 || fallback_fast_threshold >= fast_threshold) {
    return Status::InvalidInput("FeatureOptions.fallback_fast_threshold must be 0 or in [1, fast_threshold)");
  }
  if (bucket_width_px < 4 || bucket_height_px < 4 || max_per_bucket < 1) {
    return Status::InvalidInput("FeatureOptions: buckets must be >= 4 px and keep >= 1 feature");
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
  const bool fallback = options.fallback_fast_threshold > 0;
  cv::FAST(grey, corners, fallback ? options.fallback_fast_threshold : options.fast_threshold,
           /*nonmaxSuppression=*/true, cv::FastFeatureDetector::TYPE_9_16);

  // Bucketing: keep the strongest max_per_bucket corners of each cell.
  const int bx = (grey.cols + options.bucket_width_px - 1) / options.bucket_width_px;
  const int by = (grey.rows + options.bucket_height_px - 1) / options.bucket_height_px;
  std::vector<std::vector<int>> buckets(static_cast<std::size_t>(bx * by));
  const int b = options.border_px;
  for (int i = 0; i < static_cast<int>(corners.size()); ++i) {
    const int u = cvRound(corners[i].pt.x), v = cvRound(corners[i].pt.y);
    if (u < b || v < b || u >= grey.cols - b || v >= grey.rows - b) continue;
    buckets[(v / options.bucket_height_px) * bx + u / options.bucket_width_px].push_back(i);
  }
  for (auto& bucket : buckets) {
    const auto stronger = [&](int a, int c) { return corners[a].response > corners[c].response; };
    if (fallback) {
      // OpenCV's FAST response is the largest threshold at which the corner
      // is still detected: strong corners are those with response >= fast_threshold.
      const auto weak = [&](int a) { return corners[a].response < options.fast_threshold; };
      if (!std::all_of(bucket.begin(), bucket.end(), weak)) {
        bucket.erase(std::remove_if(bucket.begin(), bucket.end(), weak), bucket.end());
      }
    }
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
        const double c = MinEigen(out.du, out.dv, f.u, f.v);
        const double dx = ParabolaPeak(MinEigen(out.du, out.dv, f.u - 1, f.v), c,
                                       MinEigen(out.du, out.dv, f.u + 1, f.v));
        const double dy = ParabolaPeak(MinEigen(out.du, out.dv, f.u, f.v - 1), c,
                                       MinEigen(out.du, out.dv, f.u, f.v + 1));
        f.uv += Eigen::Vector2d(dx, dy);
      }
      out.features.push_back(f);
    }
  }
  // Row-major order (by v, then u): deterministic and cache-friendly for matching.
  std::sort(out.features.begin(), out.features.end(), [](const Feature& a, const Feature& c) {
    return a.v != c.v ? a.v < c.v : a.u < c.u;
  });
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
  auto r = ExtractFeatures(right, options);
  if (!r.ok()) return r.status();
  return StereoFeatures{std::move(l).value(), std::move(r).value()};
}

}  // namespace asv::vision
