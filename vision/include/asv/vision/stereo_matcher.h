// Stereo matching on rectified rows: the left image's features against the right
// image's, with the epipolar constraint, a disparity range, a left-right
// consistency check and sub-pixel disparity refinement (paper Sec. 1.3, ref. [6]).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/vision/features.h"

namespace asv::vision {

struct StereoMatchOptions {
  // Candidates in the right image may lie this many rows off the left feature's
  // row (detector jitter); the final right position is refined on the left row.
  int row_tolerance_px = 1;
  // Disparity d = u_left - u_right, pixels, searched in [min, max].
  double min_disparity_px = 0.5;
  double max_disparity_px = 128.0;
  // A match is kept only when its SAD is at most this (0..255*64) ...
  int max_distance = 2400;
  // ... and the second best candidate is at least this factor worse
  // (libviso2-free distinctiveness test; 1.0 disables it).
  double min_ratio = 1.0;
  // Left-right check: the best left feature for the chosen right feature must be
  // the one we started from.
  bool left_right_check = true;
  // Sub-pixel disparity by a parabola through the SAD at d-1, d, d+1.
  bool subpixel = true;

  Status Validate() const;
};

struct StereoMatch {
  int left_index = -1;   // into StereoFeatures::left.features
  int right_index = -1;  // into StereoFeatures::right.features
  Eigen::Vector2d uv_left = Eigen::Vector2d::Zero();   // rectified pixels
  Eigen::Vector2d uv_right = Eigen::Vector2d::Zero();  // same row as uv_left
  double disparity_px = 0.0;  // uv_left.x() - uv_right.x() > 0
  int distance = 0;           // SAD of the descriptors
};

std::vector<StereoMatch> MatchStereo(const StereoFeatures& features,
                                     const StereoMatchOptions& options);

}  // namespace asv::vision
