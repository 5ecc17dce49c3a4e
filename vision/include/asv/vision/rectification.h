// Stereo rectification from a calibration (intrinsics, radial-tangential
// distortion, T_BS of both cameras as in EuRoC's sensor.yaml): cv::stereoRectify
// once, remap maps precomputed once, then a cheap remap per frame. Already
// rectified inputs (KITTI, rendered images) take an identity path: no remap.
#pragma once

#include <array>

#include <opencv2/core/mat.hpp>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"

namespace asv::vision {

// One camera of a calibrated rig, as in EuRoC's sensor.yaml.
struct CameraCalibration {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // pixels
  int width = 0, height = 0;                      // pixels
  // radial-tangential (OpenCV order): k1, k2, p1, p2.
  std::array<double, 4> distortion{0.0, 0.0, 0.0, 0.0};
  Transform T_B_S = Transform::Identity();  // sensor (camera) frame into body frame

  Status Validate() const;
};

struct StereoCalibration {
  CameraCalibration cam0;  // left
  CameraCalibration cam1;  // right
  Status Validate() const;
};

struct RectificationOptions {
  // cv::stereoRectify's alpha: 0 keeps only valid pixels (zoomed in), 1 keeps all
  // source pixels (black borders). -1 lets OpenCV choose.
  double alpha = 0.0;
  // When both cameras are undistorted, share intrinsics and differ by a pure
  // translation along x within these tolerances, the pair is treated as already
  // rectified (identity path).
  double identity_tolerance_px = 1e-6;
  double identity_tolerance_rad = 1e-9;
  Status Validate() const;
};

class Rectifier {
 public:
  // InvalidInput when the calibration is inconsistent (sizes differ, focal
  // lengths not positive, baseline zero).
  static Result<Rectifier> Create(const StereoCalibration& calib,
                                  const RectificationOptions& options = {});

  // The rectified rig: shared pinhole, baseline, T_B_C0 of the rectified left
  // camera (its rotation differs from cam0's raw frame by the rectifying rotation).
  const StereoRig& rig() const { return rig_; }
  bool is_identity() const { return identity_; }

  // Rectifies one raw pair (same size as the calibration). On the identity path
  // the outputs share the inputs' pixels (no copy). The outputs must not alias the
  // inputs on the remap path (cv::remap is not in place). InvalidInput on a size
  // mismatch.
  Status Rectify(const cv::Mat& raw_left, const cv::Mat& raw_right, cv::Mat* left,
                 cv::Mat* right) const;

  // Maps for cv::remap (CV_16SC2 + CV_16UC1), empty on the identity path.
  const cv::Mat& map_left_x() const { return map0x_; }
  const cv::Mat& map_left_y() const { return map0y_; }
  const cv::Mat& map_right_x() const { return map1x_; }
  const cv::Mat& map_right_y() const { return map1y_; }

  // Rectifying rotations R_rect_raw of the left and right camera (rectified
  // frame from raw camera frame).
  const Eigen::Matrix3d& R_rect0_raw0() const { return R0_; }
  const Eigen::Matrix3d& R_rect1_raw1() const { return R1_; }

 private:
  Rectifier() = default;
  StereoRig rig_;
  bool identity_ = false;
  int width_ = 0, height_ = 0;
  cv::Mat map0x_, map0y_, map1x_, map1y_;
  Eigen::Matrix3d R0_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R1_ = Eigen::Matrix3d::Identity();
};

}  // namespace asv::vision
