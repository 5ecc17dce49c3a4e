// Triangulation of rectified stereo matches with the pinhole model (paper Sec. 1.3,
// ref. [7] Hartley and Zisserman), with a per-point depth uncertainty.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "asv/core/camera.h"

namespace asv::vision {

struct TriangulatedPoint {
  Eigen::Vector3d p_C0 = Eigen::Vector3d::Zero();  // left camera frame, metres
  double sigma_z_m = 0.0;  // depth standard deviation: z^2 / (f b) * sigma_d
};

// The point seen at rectified left pixel uv_left with disparity d (pixels):
// z = f b / d, x = (u - cx) z / fx, y = (v - cy) z / fy. sigma_d_px is the
// disparity standard deviation. nullopt when d <= min_disparity_px (point at
// infinity or behind). Precondition: rig.Validate().ok().
std::optional<TriangulatedPoint> TriangulateRectified(const StereoRig& rig,
                                                      const Eigen::Vector2d& uv_left,
                                                      double disparity_px, double sigma_d_px,
                                                      double min_disparity_px = 1e-3);

// Depth standard deviation (metres) of a point at depth z_m: z^2 / (f b) sigma_d.
double DepthSigma(const StereoRig& rig, double z_m, double sigma_d_px);

}  // namespace asv::vision
