// Rigid transforms on Eigen, with the project's naming convention:
// T_A_B maps points of frame B into frame A (p_A = T_A_B * p_B).
// Frames: world W (z up), body B (x forward, y left, z up),
// camera C (x right, y down, z forward). Units: metres, radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace asv {

using Transform = Eigen::Isometry3d;

// A transform from a rotation (any quaternion; it is normalised) and a translation.
Transform MakeTransform(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);
Transform MakeTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

// Body pose with the given position and yaw about world z (roll = pitch = 0).
Transform PoseFromYaw(const Eigen::Vector3d& p_W, double yaw_rad);

// Yaw (rotation about world z) of the body x axis, in (-pi, pi].
double YawOf(const Transform& T_W_B);

// Wraps an angle to (-pi, pi].
double WrapAngle(double a_rad);

// Rotation angle of a transform's rotation part, in [0, pi].
double RotationAngle(const Transform& T);

// True when every entry of the transform is finite and the rotation is orthonormal
// within `tol`.
bool IsValidTransform(const Transform& T, double tol = 1e-6);

// Fixed rotation from camera axes (x right, y down, z forward) to body axes
// (x forward, y left, z up) for a forward-looking camera: R_B_C.
Eigen::Matrix3d ForwardCameraRotation();

inline double DegToRad(double d) { return d * M_PI / 180.0; }
inline double RadToDeg(double r) { return r * 180.0 / M_PI; }

}  // namespace asv
