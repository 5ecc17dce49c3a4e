// FAST-9 corners (the 16-pixel Bresenham circle of radius 3) with non-maximum
// suppression, as OpenCV's cv::FAST computes them, in fewer instructions.
//
// Contract: DetectFast9(grey, threshold, &corners) leaves in corners exactly
// what cv::FAST(grey, corners, threshold, true, FastFeatureDetector::TYPE_9_16)
// leaves there: the same keypoints (pt, size 7, angle -1, response = score,
// octave 0, class_id -1) in the same order (row-major). A pixel at least 3 px
// inside the image is a corner when 9 contiguous circle pixels are all brighter
// than centre + threshold or all darker than centre - threshold; its score is
// the largest threshold at which it is still a corner (OpenCV's cornerScore,
// whichever of its code paths runs); a corner is kept when its score is larger
// than the scores of all 8 neighbours (0 for a pixel that is not a corner).
//
// On an x86-64 processor with AVX2 and an image at least 38 x 7 pixels the
// score of 32 pixels is computed at once (the segment test is read from the
// score: a pixel is a corner exactly when its score >= threshold); otherwise
// cv::FAST runs. grey: CV_8UC1, any step (a region of a larger image is read
// only inside the region, as cv::FAST reads it). threshold in [1, 254].
#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace asv::vision {

void DetectFast9(const cv::Mat& grey, int threshold, std::vector<cv::KeyPoint>* corners);

namespace internal {
// The fast path itself, for tests: false (corners untouched) when it cannot
// run here (no AVX2, or the image smaller than 38 x 7).
bool DetectFast9Simd(const cv::Mat& grey, int threshold, std::vector<cv::KeyPoint>* corners);
}  // namespace internal

}  // namespace asv::vision
