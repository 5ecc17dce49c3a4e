// Circular matching over four images (paper Sec. 1.3: "around 120 feature
// correspondences on 4 images"; libviso2 / StereoScan, ref. [6]):
// prev-left -> prev-right -> cur-right -> cur-left -> prev-left, kept only when
// the circle closes. Also the wide-baseline descriptor matching that
// relocalisation needs (one left image against another, no motion prior).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/vision/features.h"
#include "asv/vision/stereo_matcher.h"

namespace asv::vision {

struct CircularMatchOptions {
  // Stereo legs (prev-left <-> prev-right, cur-right <-> cur-left): as MatchStereo.
  int row_tolerance_px = 1;
  double min_disparity_px = 0.5;
  double max_disparity_px = 128.0;
  // Temporal legs (prev -> cur): the feature may move up to this far between
  // frames in u and in v (pixels), around the optional prior flow below.
  int search_radius_u_px = 120;
  int search_radius_v_px = 80;
  // Expected image motion of the left features from prev to cur (pixels), e.g.
  // from a motion prediction; zero when unknown.
  Eigen::Vector2d prior_flow_px = Eigen::Vector2d::Zero();
  // Each leg keeps its best candidate only when its SAD is at most this, and the
  // patch found at each refined position too (see StereoMatchOptions).
  int max_distance = 1000;
  // The circle closes when the returned prev-left feature lies within this of
  // the starting one (pixels); 0 requires the very same feature.
  double closure_tolerance_px = 1.5;
  // Sub-pixel refinement of all four positions (parabola on SAD).
  bool subpixel = true;

  Status Validate() const;
};

struct QuadMatch {
  int index_left_prev = -1, index_right_prev = -1;  // into prev.left / prev.right
  int index_left_cur = -1, index_right_cur = -1;    // into cur.left / cur.right
  // Rectified pixels. right_* lie on the row of the corresponding left_*.
  Eigen::Vector2d left_prev, right_prev, left_cur, right_cur;
  double disparity_prev_px = 0.0;  // left_prev.x() - right_prev.x()
  double disparity_cur_px = 0.0;   // left_cur.x() - right_cur.x()
  int distance = 0;                // sum of the SADs of the four legs
};

// Predicted image motion of each prev-left feature from prev to cur (pixels),
// e.g. the keyframe's stereo points projected with a constant-velocity motion
// prediction: flow_left_px[i] for prev.left feature i in the left image and
// flow_right_px[i] for the same point in the right image. With a prediction,
// the temporal legs search `radius_px` around the predicted position instead
// of CircularMatchOptions' wide window around prior_flow_px, so a fast
// rotation (20 deg/s at 15 Hz moves features about 19 px per frame at 806 px
// focal length, 130 px after 7 frames) stays matchable and the narrow window
// admits fewer wrong candidates.
struct FlowPrediction {
  std::vector<Eigen::Vector2d> flow_left_px, flow_right_px;  // size prev.left.features
  int radius_px = 24;
};

// Precondition: prev and cur come from the same rig (same image size); when
// `prediction` is given, its vectors have one entry per prev.left feature.
std::vector<QuadMatch> MatchCircular(const StereoFeatures& prev, const StereoFeatures& cur,
                                     const CircularMatchOptions& options,
                                     const FlowPrediction* prediction = nullptr);

struct DescriptorMatchOptions {
  // Best SAD must be at most this and the second best at least min_ratio times it.
  int max_distance = 3000;
  double min_ratio = 1.15;
  // Keep a match only if it is also the best from b back to a.
  bool mutual = true;
  Status Validate() const;
};

struct FeatureMatch {
  int index_a = -1, index_b = -1;
  Eigen::Vector2d uv_a, uv_b;  // pixels
  int distance = 0;
};

// Every feature of `a` against every feature of `b` (whole image, no motion
// prior): for relocalisation against a keyframe after a large jump.
std::vector<FeatureMatch> MatchDescriptors(const ImageFeatures& a, const ImageFeatures& b,
                                           const DescriptorMatchOptions& options);

}  // namespace asv::vision
