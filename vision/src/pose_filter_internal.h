// Pieces shared by the two pose filters (kalman_filter.h's constant-velocity
// filter and inertial_filter.h's error-state filter) and the egomotion solver.
// Both filters order their error state as [dp_W (0-2), dv_W (3-5), dtheta_B
// (6-8), ...]; a pose measurement observes [dtheta_B; dp_W].
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace asv::vision::internal {

// The cross-product matrix: Skew(a) b = a x b.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// The 6 x 6 covariance of [dtheta_B; dp_W] inside an N-state covariance.
template <int N>
Eigen::Matrix<double, 6, 6> PoseCovarianceBlock(const Eigen::Matrix<double, N, N>& P) {
  Eigen::Matrix<double, 6, 6> C;
  C.topLeftCorner<3, 3>() = P.template block<3, 3>(6, 6);
  C.topRightCorner<3, 3>() = P.template block<3, 3>(6, 0);
  C.bottomLeftCorner<3, 3>() = P.template block<3, 3>(0, 6);
  C.bottomRightCorner<3, 3>() = P.template block<3, 3>(0, 0);
  return C;
}

// One Kalman update with a pose residual r = [dtheta_B; dp_W] of covariance Rm:
// returns the error-state correction in *dx and updates *P in Joseph form
// (kept symmetric positive definite); the return value is the normalised
// innovation squared r^T S^-1 r. O(N^2).
template <int N>
double PoseUpdate(const Eigen::Matrix<double, 6, 1>& r, const Eigen::Matrix<double, 6, 6>& Rm,
                  Eigen::Matrix<double, N, N>* P, Eigen::Matrix<double, N, 1>* dx) {
  using MatrixN = Eigen::Matrix<double, N, N>;
  Eigen::Matrix<double, 6, N> H = Eigen::Matrix<double, 6, N>::Zero();
  H.template block<3, 3>(0, 6) = Eigen::Matrix3d::Identity();
  H.template block<3, 3>(3, 0) = Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 6, N> HP = H * *P;
  const Eigen::Matrix<double, 6, 6> S = HP * H.transpose() + Rm;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(S);
  const Eigen::Matrix<double, N, 6> K = ldlt.solve(HP).transpose();  // P H^T S^-1
  *dx = K * r;
  const double nis = r.dot(ldlt.solve(r));
  const MatrixN IKH = MatrixN::Identity() - K * H;
  *P = IKH * *P * IKH.transpose() + K * Rm * K.transpose();
  *P = 0.5 * (*P + P->transpose());
  return nis;
}

}  // namespace asv::vision::internal
