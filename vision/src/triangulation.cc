// Pinhole triangulation of rectified stereo matches (paper Sec. 1.3, ref. [7]).
#include "asv/vision/triangulation.h"

namespace asv::vision {

double DepthSigma(const StereoRig& rig, double z_m, double sigma_d_px) {
  // z = f b / d  =>  dz/dd = -f b / d^2 = -z^2 / (f b).
  return z_m * z_m / (rig.camera.fx * rig.baseline_m) * sigma_d_px;
}

std::optional<TriangulatedPoint> TriangulateRectified(const StereoRig& rig,
                                                      const Eigen::Vector2d& uv_left,
                                                      double disparity_px, double sigma_d_px,
                                                      double min_disparity_px) {
  if (!(disparity_px > min_disparity_px)) return std::nullopt;
  const double z = rig.DepthAt(disparity_px);
  TriangulatedPoint p;
  p.p_C0 = rig.camera.Backproject(uv_left, z);
  p.sigma_z_m = DepthSigma(rig, z, sigma_d_px);
  return p;
}

}  // namespace asv::vision
