// Flow prediction for the circular matching of a frame against the keyframe
// (StereoOdometry, OdometryOptions::predict_flow): where each keyframe feature
// is expected in the current left and right images under a motion prior.
// Pixels as in features.h; frames as in odometry.h.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/vision/circular_matcher.h"
#include "asv/vision/features.h"

namespace asv::vision {

// The expected flow of every keyframe feature (left and right images, pixels)
// when the camera moves by `prior` (p_C = prior * p_Ckf): exact for a feature
// with a stereo point; a feature without one is taken at the median depth of
// those with one (exact for the rotation, approximate for the parallax), and
// one that cannot be projected gets the median flow. O(n log n) in the
// keyframe's features.
// Precondition: kf_points has one entry per kf_features.left feature.
FlowPrediction PredictFlow(const StereoRig& rig, const StereoFeatures& kf_features,
                           const std::vector<std::optional<Eigen::Vector3d>>& kf_points, const Transform& prior,
                           int radius_px);

}  // namespace asv::vision
