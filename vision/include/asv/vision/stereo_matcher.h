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
  // kDense: each left feature is compared with the descriptor at EVERY integer
  // disparity of its row in the right image (block matching at the feature; the
  // accurate mode, about 2 * (max - min disparity) descriptor samplings per
  // feature). kFeatures: only against right-image features (libviso2's mode;
  // faster, but misses matches whose right corner was not detected).
  enum class Search { kDense, kFeatures };
  Search search = Search::kDense;
  // Candidates in the right image may lie this many rows off the left feature's
  // row (detector jitter); the final right position is refined on the left row.
  int row_tolerance_px = 1;
  // Disparity d = u_left - u_right, pixels, searched in [min, max].
  double min_disparity_px = 0.5;
  double max_disparity_px = 128.0;
  // A match is kept only when its SAD is at most this (0..255*64; about 15 grey
  // levels of Sobel/4 per byte: correct matches on real images stay below it,
  // unrelated patches of natural texture lie near 1500-3000) ...
  int max_distance = 1000;
  // ... and the best candidate more than 1 px away from it is at least this
  // factor worse (distinctiveness; 1.0 disables it).
  double min_ratio = 1.1;
  // Left-right check: the best left feature for the chosen right feature must be
  // the one we started from.
  bool left_right_check = true;
  // Dense mode: the left column found back may differ by this many pixels.
  int left_right_tolerance_px = 1;
  // Dense mode: the patches this many pixels left, right, above and below the
  // feature must find their least SAD within 1 px of the feature's disparity
  // (searched over +-3 px). This rejects features near depth discontinuities,
  // where the patch straddles two surfaces; 8 px puts the shifted patch (radius 5
  // plus the Sobel support) clear of an edge the feature sits on. Features closer
  // than kDescriptorRadiusPx + this to the border are then not matched.
  // 0 disables the check.
  int neighbour_check_px = 8;
  // Dense mode, with the neighbour check: also the four diagonal neighbours
  // (+-n, +-n). A feature near the corner of a foreground object (a car's
  // bumper against the road) has a straight neighbour on each surface only
  // when the boundary runs along a row or column; the diagonal ones see the
  // other surface across a slanted or cornered boundary too.
  bool neighbour_diagonals = false;
  // Dense mode, with the neighbour check: each neighbour searches the whole
  // disparity range (as the feature did) instead of +-3 px around the
  // feature's disparity, and must find its least SAD within 1 px of it. In the
  // +-3 px window a neighbour on another surface (true disparity outside the
  // window) still has a least SAD somewhere in it, and that may fall within
  // 1 px of the centre by chance; over the whole range it finds its own
  // surface's disparity and fails. About 4 (8 with diagonals) more full row
  // searches per feature that passed the other tests.
  bool neighbour_full_range = false;
  // Dense mode: the feature's patch is searched again (whole range) on the
  // right image's rows v - 0.5 and v + 0.5 (Sobel rows averaged in pairs), and
  // both least SADs must lie within this many pixels of the column found on
  // row v; 0 disables. A patch whose texture is an edge at a small angle to
  // the rows (a lane marking or a shadow's edge on the road, a car's roof
  // line) matches anywhere along the edge about equally well: its column then
  // moves by cot(angle) pixels per row of vertical offset, and a rectification
  // error or a surface slanted across the rows moves it off the truth. At
  // 1 px, edges within about 27 deg of the rows are rejected.
  int row_shift_check_px = 0;
  // Sub-pixel disparity by a parabola through the SAD at d-1, d, d+1.
  bool subpixel = true;

  Status Validate() const;
};

struct StereoMatch {
  int left_index = -1;   // into StereoFeatures::left.features
  int right_index = -1;  // into StereoFeatures::right.features; -1 in dense mode
  Eigen::Vector2d uv_left = Eigen::Vector2d::Zero();   // rectified pixels
  Eigen::Vector2d uv_right = Eigen::Vector2d::Zero();  // same row as uv_left
  double disparity_px = 0.0;  // uv_left.x() - uv_right.x() > 0
  int distance = 0;           // SAD of the descriptors
};

std::vector<StereoMatch> MatchStereo(const StereoFeatures& features,
                                     const StereoMatchOptions& options);

}  // namespace asv::vision
