// Feature detection with spatial bucketing, sub-pixel refinement and Sobel patch
// descriptors: the front end of the paper's libviso2-style stereo odometry
// (Sec. 1.3 "3D Mapping", ref. [6] Geiger et al., StereoScan).
//
// Pixels: (u, v), centre of the top-left pixel at (0, 0) (core/camera.h).
// Images are 8-bit single channel (grey), rectified when used for stereo.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "asv/core/status.h"

namespace asv::vision {

// Length of one descriptor in bytes: 32 samples of the horizontal and vertical
// Sobel responses (each saturated to 8 bits) on a fixed pattern within 5 px of the
// feature (see descriptor.h).
inline constexpr int kDescriptorBytes = 64;

// A descriptor; compared by the sum of absolute differences (SAD) of its bytes.
struct alignas(16) Descriptor {
  std::array<std::uint8_t, kDescriptorBytes> bytes{};
};

struct Feature {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // sub-pixel position, pixels
  int u = 0, v = 0;        // integer pixel where the descriptor is sampled
  float response = 0.0f;   // detector score (FAST), larger is stronger
};

struct FeatureOptions {
  // FAST corner threshold on grey levels (0..255); lower gives more candidates.
  int fast_threshold = 12;
  // When > 0 (and below fast_threshold): corners are detected down to this
  // threshold, and a bucket keeps them only when it holds no corner of at
  // least fast_threshold (ORB-SLAM's per-cell fallback). Low-contrast surfaces
  // (the plant's distant ground at 5 m altitude) then still give features
  // without diluting well-textured cells with weak corners. 0 disables.
  int fallback_fast_threshold = 0;
  // Bucketing: the image is cut into cells of this size (pixels) and at most
  // max_per_bucket features of largest response are kept in each cell, so the
  // features cover the whole image (libviso2's bucketing).
  int bucket_width_px = 32;
  int bucket_height_px = 32;
  int max_per_bucket = 6;
  // The per-bucket cap of the right image of a stereo pair
  // (ExtractStereoFeatures); 0: max_per_bucket. The right image's features are
  // where the stereo legs look for a left feature's partner (and the start of
  // the leg back to the left image for the partners found): a partner is found
  // only when the right image's own bucketing kept it, among the other corners
  // that the disparity shift brings into its cell and with a FAST score that
  // differs from the left one by noise. More right features raise that chance
  // without starting more matches.
  int right_max_per_bucket = 0;
  // Features closer than this to the image border are dropped (the descriptor
  // pattern reaches 5 px plus 1 px of Sobel support, plus refinement steps).
  int border_px = 8;
  // Refine each feature position to sub-pixel accuracy by fitting a parabola to
  // the Shi-Tomasi corner response around the integer maximum.
  bool subpixel = true;

  Status Validate() const;
};

// Features and descriptors of one image, with the Sobel images the descriptors
// are sampled from (kept so matches can be refined to sub-pixel positions by
// sampling descriptors at neighbouring pixels).
struct ImageFeatures {
  std::vector<Feature> features;
  std::vector<Descriptor> descriptors;  // descriptors[i] belongs to features[i]
  cv::Mat du, dv;  // CV_8U Sobel x / y responses, 128 = zero gradient
  int width = 0, height = 0;
};

// Features of one rectified stereo pair at one time. Computed once per frame and
// reused: by MatchStereo for this frame and by MatchCircular for this frame and the
// next one.
struct StereoFeatures {
  ImageFeatures left, right;
};

// Detects and describes features of one grey image. InvalidInput when the image
// is empty, not CV_8UC1, or smaller than 2 * border_px + 1 in either direction.
Result<ImageFeatures> ExtractFeatures(const cv::Mat& grey, const FeatureOptions& options);

// Both images of a rectified pair (same size, CV_8UC1). The right image's
// features are bucketed with right_max_per_bucket and keep their integer positions (uv = (u, v), no sub-pixel fit): the
// matchers read only a right feature's integer pixel and refine a right match
// on the left feature's row.
Result<StereoFeatures> ExtractStereoFeatures(const cv::Mat& left, const cv::Mat& right,
                                             const FeatureOptions& options);

}  // namespace asv::vision
