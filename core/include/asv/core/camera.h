// Pinhole camera and stereo rig models. Camera frame C: x right, y down, z forward.
// Pixel coordinates: (u, v) with the centre of the top-left pixel at (0, 0).
#pragma once

#include <optional>

#include <Eigen/Core>

#include "asv/core/pose.h"
#include "asv/core/status.h"

namespace asv {

// The largest image side a camera may have, pixels (images are allocated from
// it: 16384 x 16384 8-bit is 256 MB).
inline constexpr int kMaxImageSide = 16384;

struct PinholeCamera {
  double fx = 0.0, fy = 0.0;  // focal lengths, pixels
  double cx = 0.0, cy = 0.0;  // principal point, pixels
  int width = 0, height = 0;  // image size, pixels

  // A camera of the given size and horizontal field of view, principal point at
  // the image centre, square pixels.
  static PinholeCamera FromHorizontalFov(int width, int height, double hfov_rad);

  // Size in [1, kMaxImageSide] on each side; fx, fy positive, finite and at
  // most 1000 times the image width (a field of view above 0.06 deg); the
  // principal point finite and within one image size of the image.
  Status Validate() const;
  // Projects a point in camera frame; nullopt when it is not in front (z <= 1e-9).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_C) const;
  // The point at depth z (along the optical axis) seen at pixel (u, v).
  Eigen::Vector3d Backproject(const Eigen::Vector2d& uv, double z) const;
  bool InImage(const Eigen::Vector2d& uv, double border_px = 0.0) const;
  Eigen::Matrix3d K() const;
};

// A rectified stereo pair: both cameras share the intrinsics; the right camera
// C1 sits at +baseline along the left camera's x axis (T_C0_C1 = translation
// (baseline, 0, 0)). T_B_C0 places the left camera on the body.
struct StereoRig {
  PinholeCamera camera;
  double baseline_m = 0.0;
  Transform T_B_C0 = Transform::Identity();

  // The paper's rig: 752 x 480, about 50 deg horizontal FOV, forward-looking,
  // 0.11 m baseline (a EuRoC-like rig), left camera at body origin.
  static StereoRig Default();

  Status Validate() const;
  Transform T_B_C1() const;
  // Disparity (pixels) of a point at depth z (metres): d = fx * b / z.
  double DisparityAt(double z_m) const { return camera.fx * baseline_m / z_m; }
  double DepthAt(double disparity_px) const { return camera.fx * baseline_m / disparity_px; }
};

}  // namespace asv
