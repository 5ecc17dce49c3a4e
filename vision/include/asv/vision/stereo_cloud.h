// A mapping cloud from block matching on the rectified pair at reduced
// resolution (the closed loop's obstacle map). The VO's
// inlier points (100-300 per frame, paper sec. 1.3) are too sparse to hold an
// obstacle's faces before the vehicle is close to them; this cloud samples the
// whole disparity image on a grid, so every textured surface in view gets
// points at every frame. It feeds the same inlier-count grid with the same
// camera origin (an obstacle cube still needs inliers from distinct camera
// positions), so its noise is filtered the way the paper's map filters the VO's.
//
// Method: both images are reduced by `downsample` (area averaging), OpenCV's
// StereoBM (SAD block matching on rectified rows, with the prefilter, texture
// threshold, uniqueness ratio and speckle filter) gives a disparity per pixel,
// a left-right consistency check (a second matching of the mirrored pair)
// drops disparities the right image does not confirm,
// and every `grid_step_px`-th pixel with a valid disparity is triangulated with
// the full-resolution pinhole model (triangulation.h) after scaling the pixel
// and the disparity back. Cost: O(pixels / downsample^2 * num_disparities)
// for the matching, O(pixels / (downsample * grid_step_px)^2) for the points
// (timings in bench/RESULTS.md, closed-loop section).
//
// Frames: points in the rectified left camera C (x right, y down, z forward),
// metres. Not thread-safe: one builder per thread (it keeps its matchers and
// buffers between calls; with concurrent_lr_check a call runs one of its two
// matchings on a thread of its own and joins it before returning).
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "asv/core/camera.h"
#include "asv/core/status.h"

namespace asv::vision {

struct StereoCloudOptions {
  // Image reduction factor (1: full resolution). At 2 the rig's f * b of
  // 88.7 px m becomes 44.3 px m: a 0.25 px disparity error is 5 cm at 3 m.
  int downsample = 2;
  // Disparities searched at the reduced resolution, [0, num_disparities):
  // a multiple of 16. It must reach min_range_m: a surface nearer than the
  // range's end is matched at a wrong, smaller disparity, i.e. placed behind
  // itself, and its rays clear the space it fills. 144 at downsample 2 sees
  // down to 44.3 / 143 = 0.31 m, the nearest a surface comes to the camera
  // (at the body's centre) in free flight.
  int num_disparities = 144;
  int block_size = 9;          // odd, >= 5; SAD window at the reduced resolution
  int texture_threshold = 10;  // StereoBM: minimum summed prefiltered gradient
  int uniqueness_ratio = 15;   // StereoBM: best SAD this % below the second best
  int speckle_window = 60;     // StereoBM: regions below this many pixels are dropped
  int speckle_range_px = 1;    // ... when their disparity varies by at most this
  // Left-right consistency (reduced pixels; negative: off): a second block
  // matching of the mirrored pair gives the right image's disparities, and a
  // left disparity d at u is kept only when the right disparity at u - d
  // differs from it by at most this. A mismatch on a weakly textured or
  // glossy face usually lands at a smaller disparity (behind the face), whose
  // ray would clear the cubes the face fills; the two searches rarely agree
  // on one. Doubles the matching cost.
  int lr_check_px = 1;
  // Run the mirrored matching on a second thread while this one matches the
  // pair (each with its own matcher and buffers; the result is the same).
  // Halves the check's latency when a core is free, e.g. while the closed
  // loop's other thread waits for this one.
  bool concurrent_lr_check = true;
  // Sampling of the disparity image (reduced pixels): one point per cell.
  int grid_step_px = 3;
  // Points outside [min_range_m, max_range_m] of depth are dropped: far points
  // carry more depth error (z^2 / (f b) per pixel of disparity) than a 0.10 m
  // cube: at 3 m a 0.25 px disparity error is 5 cm (half a cube), at 4 m 9 cm.
  double min_range_m = 0.3;
  double max_range_m = 3.0;
  // Free space beyond the trusted range: a sampled pixel whose depth lies in
  // [far_ray_min_factor * max_range_m, far_ray_max_depth_m] gives a
  // free-space ray cut short at depth max_range_m (StereoCloud::far_rays_C,
  // for VoxelGrid::InsertPoints' free_ends_W): its surface is too far to
  // place, but the space before it is seen to be empty. Without them, the
  // space in front of a wall farther than max_range_m stays unknown however
  // long the camera looks at it. The factor keeps the cut-off clear of the
  // depth error near max_range_m: at 1.2 x 3 m a depth read 3 m too short
  // is a disparity 2.5 reduced pixels off, a mismatch, not noise.
  // far_ray_max_depth_m <= far_ray_min_factor * max_range_m: none.
  double far_ray_min_factor = 1.2;
  double far_ray_max_depth_m = 20.0;

  Status Validate() const;
};

struct StereoCloud {
  std::vector<Eigen::Vector3d> points_C;
  // Free-space ray ends (see far_ray_max_depth_m), in C, at depth max_range_m.
  std::vector<Eigen::Vector3d> far_rays_C;
  int valid_pixels = 0;  // reduced pixels with a valid disparity
  double time_ms = 0.0;
};

class StereoCloudBuilder {
 public:
  // Precondition: rig.Validate() and options.Validate() are ok.
  StereoCloudBuilder(const StereoRig& rig, const StereoCloudOptions& options);
  ~StereoCloudBuilder();
  StereoCloudBuilder(StereoCloudBuilder&&) noexcept;
  StereoCloudBuilder& operator=(StereoCloudBuilder&&) noexcept;

  // left, right: rectified CV_8UC1 of the rig's size. InvalidInput otherwise.
  Result<StereoCloud> Compute(const cv::Mat& left, const cv::Mat& right);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asv::vision
