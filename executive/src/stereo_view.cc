#include "stereo_view.h"

#include <cmath>

namespace asv::executive {

bool InStereoView(const Transform& T_W_B, const Eigen::Vector3d& p_W, const StereoViewOptions& o) {
  const Eigen::Vector3d b = T_W_B.inverse() * p_W;
  const double fwd = b.x();
  if (!(fwd >= o.min_range_m && fwd <= o.max_range_m)) return false;
  const double right = -b.y(), up = b.z();
  const double th = std::tan(o.half_hfov_rad), tv = std::tan(o.half_vfov_rad);
  if (std::abs(up) > tv * fwd) return false;
  // Left camera at the origin, right camera baseline_m to its right.
  return std::abs(right) <= th * fwd && std::abs(right - o.baseline_m) <= th * fwd;
}

}  // namespace asv::executive
