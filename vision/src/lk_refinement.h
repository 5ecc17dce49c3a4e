// Sub-pixel refinement of circular matches by Lucas-Kanade on image intensity
// (libviso2 [6] refines its matches by parabola fitting on the SAD of its
// sparse descriptors, which locks towards integer pixels; bench/RESULTS.md,
// "vision: figures moved from headers", has what that cost). Each leg of a QuadMatch is refined from the keyframe's
// left feature position: keyframe left -> keyframe right (the disparity of the
// point), keyframe left -> current left, current left -> current right.
// The temporal leg is a 2D translation (OpenCV's pyramidal LK, one level); the
// two stereo legs are 1D, along the rectified row: a free vertical shift lets
// a window on a slanted surface (a road, a floor), whose disparity changes
// across the window's rows, slide off the row, so a 2D stereo leg loses those
// matches or returns them with a biased disparity.
//
// Pixels as in features.h; the images are the rectified CV_8UC1 pairs the
// features came from.
#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>

#include "asv/core/status.h"
#include "asv/vision/circular_matcher.h"

namespace asv::vision {

struct LkRefinementOptions {
  int window_px = 11;           // square LK window (odd, pixels)
  int max_iterations = 10;
  double epsilon_px = 0.01;     // stop when the update is below this
  // A refined position may move at most this far from the descriptor match
  // (pixels); farther, the descriptor match and LK disagree and the quad is
  // dropped.
  double max_shift_px = 1.0;
  Status Validate() const;
};

// Precomputed LK pyramid (one level with its derivatives) of one image, built
// once per image and reused by every refinement that starts in it.
struct LkImage {
  cv::Mat image;
  std::vector<cv::Mat> pyramid;
};
LkImage MakeLkImage(const cv::Mat& grey, const LkRefinementOptions& options);

// Refines every quad in place; removes the quads whose legs fail (a window
// leaving the image, a flat window, a shift beyond max_shift_px). `kf_left`
// holds the keyframe's left image and pyramid (the start of every leg but the
// last); the current frame's images are only tracked into (and the last leg's
// start), so they need no pyramid.
void RefineQuadsLk(const LkImage& kf_left, const cv::Mat& kf_right, const cv::Mat& cur_left,
                   const cv::Mat& cur_right, const LkRefinementOptions& options,
                   std::vector<QuadMatch>* quads);

}  // namespace asv::vision
