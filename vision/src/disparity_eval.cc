// Disparity error counting as in the Middlebury v2 / KITTI stereo benchmarks.
#include "asv/vision/disparity_eval.h"

#include <cmath>

namespace asv::vision {
namespace {

double RawAt(const cv::Mat& m, int y, int x) {
  switch (m.depth()) {
    case CV_8U: return m.at<std::uint8_t>(y, x);
    case CV_16U: return m.at<std::uint16_t>(y, x);
    case CV_32F: return m.at<float>(y, x);
    default: return m.at<double>(y, x);
  }
}

bool Evaluated(const DisparityTruth& t, int y, int x) {
  if (RawAt(t.raw, y, x) <= 0.0) return false;
  return t.mask.empty() || t.mask.at<std::uint8_t>(y, x) == 255;
}

struct Counter {
  long n = 0, bad1 = 0, bad2 = 0;
  double sum_abs = 0.0;
  void Add(double err_px) {
    ++n;
    sum_abs += err_px;
    if (err_px > 1.0) ++bad1;
    if (err_px > 2.0) ++bad2;
  }
  DisparityErrorStats Stats() const {
    DisparityErrorStats s;
    s.n = static_cast<int>(n);
    if (n > 0) {
      s.pct_bad_1px = 100.0 * static_cast<double>(bad1) / static_cast<double>(n);
      s.pct_bad_2px = 100.0 * static_cast<double>(bad2) / static_cast<double>(n);
      s.mean_abs_error_px = sum_abs / static_cast<double>(n);
    }
    return s;
  }
};

}  // namespace

Status DisparityTruth::Validate() const {
  if (raw.empty() || raw.channels() != 1) {
    return Status::InvalidInput("ground-truth disparity must be a non-empty single-channel image");
  }
  const int d = raw.depth();
  if (d != CV_8U && d != CV_16U && d != CV_32F && d != CV_64F) {
    return Status::InvalidInput("ground-truth disparity must be 8-bit, 16-bit or floating point");
  }
  if (!(scale > 0.0)) return Status::InvalidInput("ground-truth scale must be positive");
  if (!mask.empty() && (mask.size() != raw.size() || mask.type() != CV_8UC1)) {
    return Status::InvalidInput("mask must be an 8-bit grey image of the ground truth's size");
  }
  return Status::Ok();
}

Result<DisparityErrorStats> EvaluateDenseDisparity(const cv::Mat& estimate_raw,
                                                   double estimate_scale,
                                                   const DisparityTruth& truth) {
  ASV_RETURN_IF_ERROR(truth.Validate());
  if (estimate_raw.size() != truth.raw.size() || estimate_raw.channels() != 1) {
    return Status::InvalidInput("disparity estimate must be single-channel, of the truth's size");
  }
  if (!(estimate_scale > 0.0)) return Status::InvalidInput("estimate scale must be positive");
  Counter c;
  for (int y = 0; y < truth.raw.rows; ++y) {
    for (int x = 0; x < truth.raw.cols; ++x) {
      if (!Evaluated(truth, y, x)) continue;
      const double gt = RawAt(truth.raw, y, x) / truth.scale;
      const double est = RawAt(estimate_raw, y, x) / estimate_scale;
      c.Add(std::abs(est - gt));
    }
  }
  return c.Stats();
}

Result<DisparityErrorStats> EvaluateSparseDisparity(const std::vector<SparseDisparity>& matches,
                                                    const DisparityTruth& truth) {
  ASV_RETURN_IF_ERROR(truth.Validate());
  Counter c;
  for (const SparseDisparity& m : matches) {
    const int x = static_cast<int>(std::lround(m.uv_left.x()));
    const int y = static_cast<int>(std::lround(m.uv_left.y()));
    if (x < 0 || y < 0 || x >= truth.raw.cols || y >= truth.raw.rows) continue;
    if (!Evaluated(truth, y, x)) continue;
    c.Add(std::abs(m.disparity_px - RawAt(truth.raw, y, x) / truth.scale));
  }
  return c.Stats();
}

}  // namespace asv::vision

namespace asv::vision {

FeatureOptions SparseEvalFeatureOptions() {
  FeatureOptions o;
  o.fast_threshold = 6;
  o.bucket_width_px = 10;
  o.bucket_height_px = 10;
  o.max_per_bucket = 3;
  // The disparity is measured at the integer pixel of the feature; scoring it
  // there (not at the sub-pixel corner position) keeps the truth lookup on the
  // pixel that was matched.
  o.subpixel = false;
  return o;
}

StereoMatchOptions SparseEvalMatchOptions() {
  StereoMatchOptions o;
  o.search = StereoMatchOptions::Search::kDense;
  o.max_distance = 1000;
  o.min_ratio = 1.8;
  o.left_right_check = true;
  o.left_right_tolerance_px = 1;
  o.neighbour_check_px = 8;
  // Every reported match is scored, occluded pixels included: reject features
  // whose 27 x 27 px neighbourhood does not agree on one disparity in any of
  // eight directions, each neighbour searched over the whole range (features
  // at depth discontinuities, where the patch straddles two surfaces).
  o.neighbour_diagonals = true;
  o.neighbour_full_range = true;
  // ... and features whose match slides along an edge nearly parallel to the
  // rows (road markings, shadow edges) when the rows are offset by half a pixel.
  o.row_shift_check_px = 1;
  o.subpixel = true;
  return o;
}

}  // namespace asv::vision
