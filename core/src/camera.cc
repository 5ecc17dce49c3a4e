#include "asv/core/camera.h"

#include <cmath>

#include <fmt/format.h>

namespace asv {

PinholeCamera PinholeCamera::FromHorizontalFov(int width, int height, double hfov_rad) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * hfov_rad);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

Status PinholeCamera::Validate() const {
  if (!(width > 0 && height > 0 && width <= kMaxImageSide && height <= kMaxImageSide)) {
    return Status::InvalidInput(
        fmt::format("camera size must be 1 to {} pixels a side, got {} x {}", kMaxImageSide, width, height));
  }
  const double max_f = 1000.0 * width;
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0 && fx <= max_f && fy <= max_f)) {
    return Status::InvalidInput(
        fmt::format("camera focal lengths must be positive and at most {} px, got fx={} fy={}", max_f, fx, fy));
  }
  if (!(std::isfinite(cx) && std::isfinite(cy) && std::abs(cx - 0.5 * width) <= 1.5 * width &&
        std::abs(cy - 0.5 * height) <= 1.5 * height)) {
    return Status::InvalidInput(fmt::format(
        "camera principal point ({}, {}) is not finite or lies more than an image size outside the {} x {} image",
        cx, cy, width, height));
  }
  return Status::Ok();
}

std::optional<Eigen::Vector2d> PinholeCamera::Project(const Eigen::Vector3d& p_C) const {
  if (!(p_C.z() > 1e-9)) return std::nullopt;
  return Eigen::Vector2d(fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy);
}

Eigen::Vector3d PinholeCamera::Backproject(const Eigen::Vector2d& uv, double z) const {
  return {(uv.x() - cx) / fx * z, (uv.y() - cy) / fy * z, z};
}

bool PinholeCamera::InImage(const Eigen::Vector2d& uv, double border) const {
  return uv.x() >= border && uv.y() >= border && uv.x() <= width - 1 - border &&
         uv.y() <= height - 1 - border;
}

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

StereoRig StereoRig::Default() {
  StereoRig rig;
  rig.camera = PinholeCamera::FromHorizontalFov(752, 480, DegToRad(50.0));
  rig.baseline_m = 0.11;
  rig.T_B_C0 = MakeTransform(ForwardCameraRotation(), Eigen::Vector3d::Zero());
  return rig;
}

Status StereoRig::Validate() const {
  ASV_RETURN_IF_ERROR(camera.Validate());
  if (!(baseline_m > 0 && std::isfinite(baseline_m))) {
    return Status::InvalidInput(fmt::format("stereo baseline must be positive, got {}", baseline_m));
  }
  if (!IsValidTransform(T_B_C0)) return Status::InvalidInput("T_B_C0 is not a rigid transform");
  return Status::Ok();
}

Transform StereoRig::T_B_C1() const {
  Transform T_C0_C1 = Transform::Identity();
  T_C0_C1.translation() = Eigen::Vector3d(baseline_m, 0, 0);
  return T_B_C0 * T_C0_C1;
}

}  // namespace asv
