// Stereo rectification (cv::stereoRectify + precomputed remap maps).
#include "asv/vision/rectification.h"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace asv::vision {
namespace {

cv::Mat KOf(const CameraCalibration& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}
cv::Mat DOf(const CameraCalibration& c) {
  return (cv::Mat_<double>(1, 4) << c.distortion[0], c.distortion[1], c.distortion[2],
          c.distortion[3]);
}

}  // namespace

Status CameraCalibration::Validate() const {
  if (!(fx > 0.0) || !(fy > 0.0) || width <= 0 || height <= 0) {
    return Status::InvalidInput("camera calibration: focal lengths and image size must be positive");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    return Status::InvalidInput("camera calibration: principal point is not finite");
  }
  for (double d : distortion) {
    if (!std::isfinite(d)) return Status::InvalidInput("camera calibration: distortion not finite");
  }
  if (!IsValidTransform(T_B_S, 1e-6)) {
    return Status::InvalidInput("camera calibration: T_BS is not a rigid transform");
  }
  return Status::Ok();
}

Status StereoCalibration::Validate() const {
  ASV_RETURN_IF_ERROR(cam0.Validate());
  ASV_RETURN_IF_ERROR(cam1.Validate());
  if (cam0.width != cam1.width || cam0.height != cam1.height) {
    return Status::InvalidInput("stereo calibration: cam0 and cam1 image sizes differ");
  }
  const double b = (cam0.T_B_S.translation() - cam1.T_B_S.translation()).norm();
  if (!(b > 1e-6)) return Status::InvalidInput("stereo calibration: zero baseline");
  return Status::Ok();
}

Status RectificationOptions::Validate() const {
  if (!(alpha == -1.0 || (alpha >= 0.0 && alpha <= 1.0))) {
    return Status::InvalidInput("RectificationOptions.alpha must be -1 or in [0, 1]");
  }
  if (!(identity_tolerance_px >= 0.0) || !(identity_tolerance_rad >= 0.0)) {
    return Status::InvalidInput("RectificationOptions: tolerances must be >= 0");
  }
  return Status::Ok();
}

Result<Rectifier> Rectifier::Create(const StereoCalibration& calib,
                                    const RectificationOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  ASV_RETURN_IF_ERROR(calib.Validate());
  const CameraCalibration& c0 = calib.cam0;
  const CameraCalibration& c1 = calib.cam1;
  // T_C1_C0 maps left-camera points into the right camera (OpenCV's R, T).
  const Transform T_C1_C0 = c1.T_B_S.inverse() * c0.T_B_S;
  Rectifier r;
  r.width_ = c0.width;
  r.height_ = c0.height;

  const double tol_px = options.identity_tolerance_px;
  const bool no_distortion = [&] {
    for (int i = 0; i < 4; ++i) {
      if (c0.distortion[i] != 0.0 || c1.distortion[i] != 0.0) return false;
    }
    return true;
  }();
  const Eigen::Vector3d t = T_C1_C0.translation();
  const bool same_k = std::abs(c0.fx - c1.fx) <= tol_px && std::abs(c0.fy - c1.fy) <= tol_px &&
                      std::abs(c0.cx - c1.cx) <= tol_px && std::abs(c0.cy - c1.cy) <= tol_px;
  const bool pure_x = RotationAngle(T_C1_C0) <= options.identity_tolerance_rad &&
                      t.x() < 0.0 && std::hypot(t.y(), t.z()) <= 1e-9;
  if (no_distortion && same_k && pure_x && std::abs(c0.fx - c0.fy) <= tol_px) {
    r.identity_ = true;
    r.rig_.camera = PinholeCamera{c0.fx, c0.fy, c0.cx, c0.cy, c0.width, c0.height};
    r.rig_.baseline_m = -t.x();
    r.rig_.T_B_C0 = c0.T_B_S;
    return r;
  }

  cv::Mat R(3, 3, CV_64F), T(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R.at<double>(i, j) = T_C1_C0.linear()(i, j);
    T.at<double>(i) = t(i);
  }
  cv::Mat R1, R2, P1, P2, Q;
  const cv::Size size(c0.width, c0.height);
  cv::stereoRectify(KOf(c0), DOf(c0), KOf(c1), DOf(c1), size, R, T, R1, R2, P1, P2, Q,
                    cv::CALIB_ZERO_DISPARITY, options.alpha, size);
  // P2(0, 3) = -f * b for a right camera at +b along the rectified x axis.
  const double f = P1.at<double>(0, 0);
  const double baseline = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  if (!(baseline > 0.0) || !(f > 0.0)) {
    return Status::InvalidInput(
        "stereo calibration: cam1 is not to the right of cam0 (swapped cameras or "
        "a vertical rig)");
  }
  cv::initUndistortRectifyMap(KOf(c0), DOf(c0), R1, P1, size, CV_16SC2, r.map0x_, r.map0y_);
  cv::initUndistortRectifyMap(KOf(c1), DOf(c1), R2, P2, size, CV_16SC2, r.map1x_, r.map1y_);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r.R0_(i, j) = R1.at<double>(i, j);
      r.R1_(i, j) = R2.at<double>(i, j);
    }
  }
  r.rig_.camera = PinholeCamera{f, P1.at<double>(1, 1), P1.at<double>(0, 2), P1.at<double>(1, 2),
                                c0.width, c0.height};
  r.rig_.baseline_m = baseline;
  // The rectified left camera: raw cam0 rotated by R_rect0_raw0 about its centre.
  Transform T_raw0_rect0 = Transform::Identity();
  T_raw0_rect0.linear() = r.R0_.transpose();
  r.rig_.T_B_C0 = c0.T_B_S * T_raw0_rect0;
  return r;
}

Status Rectifier::Rectify(const cv::Mat& raw_left, const cv::Mat& raw_right, cv::Mat* left,
                          cv::Mat* right) const {
  if (raw_left.cols != width_ || raw_left.rows != height_ || raw_right.cols != width_ ||
      raw_right.rows != height_) {
    return Status::InvalidInput("Rectify: image size differs from the calibration's " +
                                std::to_string(width_) + " x " + std::to_string(height_));
  }
  if (identity_) {
    *left = raw_left;
    *right = raw_right;
    return Status::Ok();
  }
  cv::remap(raw_left, *left, map0x_, map0y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(raw_right, *right, map1x_, map1y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return Status::Ok();
}

}  // namespace asv::vision
