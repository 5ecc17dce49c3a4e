#include "asv/core/pose.h"

#include <cmath>

namespace asv {

Transform MakeTransform(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  Transform T = Transform::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

Transform MakeTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Transform T = Transform::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Transform PoseFromYaw(const Eigen::Vector3d& p_W, double yaw_rad) {
  return MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ())), p_W);
}

double YawOf(const Transform& T_W_B) {
  const Eigen::Vector3d x = T_W_B.linear().col(0);
  return std::atan2(x.y(), x.x());
}

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

double RotationAngle(const Transform& T) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(T.linear())).angle();
}

bool IsValidTransform(const Transform& T, double tol) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < tol && R.determinant() > 0.0;
}

Eigen::Matrix3d ForwardCameraRotation() {
  Eigen::Matrix3d R_B_C;
  // columns: camera x (right) = -body y, camera y (down) = -body z, camera z = body x
  R_B_C << 0, 0, 1,
          -1, 0, 0,
           0, -1, 0;
  return R_B_C;
}

}  // namespace asv
