// Where the forward stereo rig can triangulate a point: the space the camera
// faces and maps. A point in unknown space that stays unknown while the
// camera faces it from close up is a surface the stereo matcher cannot match
// (a plain face, a thin edge seen end-on), not space the camera cannot see;
// the speed bound treats the two differently (micro_executors.cc).
//
// Frames: world W and body B (x forward, y left, z up), metres, radians. The
// left camera sits at the body's origin looking along +x (the default rig,
// core/camera.h), the right one baseline_m to its right (-y).
#pragma once

#include <Eigen/Core>

#include "asv/core/pose.h"

namespace asv::executive {

struct StereoViewOptions {
  double half_hfov_rad = 0.4363323129985824;  // the default rig: 50 degrees across
  double half_vfov_rad = 0.28972;             // 16.6 degrees above and below the axis
  double baseline_m = 0.11;
  // Nearer than this the matcher's disparity range cannot reach (the mapping
  // cloud's range: 144 reduced pixels at f b = 44.3 px m), metres.
  double min_range_m = 0.31;
  // Farther than this the mapping cloud places nothing (its range), metres.
  double max_range_m = 3.0;
};

// Whether p_W lies in both cameras' fields of view of a body at T_W_B, from
// min_range_m to max_range_m in front of them. Cost: O(1).
bool InStereoView(const Transform& T_W_B, const Eigen::Vector3d& p_W, const StereoViewOptions& o);

}  // namespace asv::executive
