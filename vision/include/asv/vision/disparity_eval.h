// Disparity accuracy against ground truth, counted the way the Middlebury v2 and
// KITTI benchmarks count: percentage of evaluated pixels whose disparity differs
// from the truth by more than a threshold.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "asv/core/status.h"
#include "asv/vision/features.h"
#include "asv/vision/stereo_matcher.h"

namespace asv::vision {

struct DisparityErrorStats {
  int n = 0;                 // pixels (dense) or matches (sparse) evaluated
  double pct_bad_1px = 0.0;  // % with |estimate - truth| > 1 px
  double pct_bad_2px = 0.0;  // % with |estimate - truth| > 2 px
  double mean_abs_error_px = 0.0;
};

// Ground truth: raw image (8 or 16 bit) with disparity = raw / gt_scale, 0 =
// unknown (not evaluated). Mask: optional 8-bit image, pixels with value 255 are
// evaluated (Middlebury nonocc / all / disc); empty = all pixels with known truth.
struct DisparityTruth {
  cv::Mat raw;
  double scale = 1.0;
  cv::Mat mask;
  Status Validate() const;
};

// A dense estimate stored like the truth (raw / estimate_scale; Middlebury's
// results use the scene's scale). A pixel with an unknown estimate (0) counts
// as bad, as in the benchmark.
Result<DisparityErrorStats> EvaluateDenseDisparity(const cv::Mat& estimate_raw,
                                                   double estimate_scale,
                                                   const DisparityTruth& truth);

// Sparse matches: left pixel (sub-pixel, rounded to the nearest pixel for the
// lookup) and disparity in pixels. Matches on unknown truth or outside the mask are
// not counted.
struct SparseDisparity {
  Eigen::Vector2d uv_left;
  double disparity_px;
};
Result<DisparityErrorStats> EvaluateSparseDisparity(const std::vector<SparseDisparity>& matches,
                                                    const DisparityTruth& truth);

// The detector and matcher settings of the sparse accuracy evaluation
// (`asv eval stereo`): denser features than the VO defaults and
// strict distinctiveness, since the evaluation scores every reported match.
// The disparity range is left to the caller.
FeatureOptions SparseEvalFeatureOptions();
StereoMatchOptions SparseEvalMatchOptions();

}  // namespace asv::vision
