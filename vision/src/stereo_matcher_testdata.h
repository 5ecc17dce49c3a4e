// Synthetic images for the stereo front-end unit tests: a seeded random texture
// and exact shifts of it (a fronto-parallel plane seen by a rectified rig).
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "asv/core/random.h"

namespace asv::vision::testing {

// Blobs of random grey level on 3 x 3 px cells, smoothed (sigma 1 px): corners
// everywhere and no repetition. Deterministic for a seed.
inline cv::Mat RandomTexture(int width, int height, std::uint64_t seed) {
  RandomStream rng(seed);
  cv::Mat small((height + 2) / 3, (width + 2) / 3, CV_8UC1);
  for (int y = 0; y < small.rows; ++y) {
    for (int x = 0; x < small.cols; ++x) small.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(rng.UniformInt(20, 235));
  }
  cv::Mat big;
  cv::resize(small, big, cv::Size(small.cols * 3, small.rows * 3), 0, 0, cv::INTER_NEAREST);
  cv::Mat out;
  cv::GaussianBlur(big(cv::Rect(0, 0, width, height)), out, cv::Size(0, 0), 1.0);
  return out;
}

// out(u, v) = in(u + du, v + dv) (bilinear; borders replicated).
inline cv::Mat Shift(const cv::Mat& in, double du, double dv) {
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, du, 0, 1, dv);
  cv::Mat out;
  cv::warpAffine(in, out, m, in.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  return out;
}

}  // namespace asv::vision::testing
