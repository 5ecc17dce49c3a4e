// Rectification maps on a synthetic distorted rig: every rectified pixel must
// look up the raw pixel where the same 3D point projects through the distorted
// camera model.
#include "asv/vision/rectification.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace asv::vision {
namespace {

StereoCalibration DistortedRig() {
  StereoCalibration c;
  c.cam0 = {458.0, 457.0, 367.0, 248.0, 752, 480, {-0.28, 0.074, 0.0002, 0.00002},
            MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
                          Eigen::Vector3d(0.02, -0.06, 0.01))};
  c.cam1 = {457.0, 456.0, 379.0, 255.0, 752, 480, {-0.283, 0.0739, -0.0003, 0.00001},
            Transform::Identity()};
  // cam1 sits 0.11 m to the right of cam0, slightly rotated (1 deg, 0.5 deg).
  const Transform T_C0_C1 = MakeTransform(
      Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(1.0), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(DegToRad(0.5), Eigen::Vector3d::UnitX())),
      Eigen::Vector3d(0.11, 0.002, -0.001));
  c.cam1.T_B_S = c.cam0.T_B_S * T_C0_C1;
  return c;
}

cv::Point2d ProjectRaw(const CameraCalibration& c, const Eigen::Vector3d& p) {
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 4) << c.distortion[0], c.distortion[1], c.distortion[2],
                     c.distortion[3]);
  std::vector<cv::Point3d> pts{{p.x(), p.y(), p.z()}};
  std::vector<cv::Point2d> uv;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, uv);
  return uv[0];
}

TEST(Rectification, MapsLookUpTheDistortedProjectionOfTheSamePoint) {
  const StereoCalibration calib = DistortedRig();
  auto r = Rectifier::Create(calib);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_FALSE(r->is_identity());
  const StereoRig& rig = r->rig();
  // stereoRectify aligns x with the baseline: the rectified baseline is |t|.
  EXPECT_NEAR(rig.baseline_m, Eigen::Vector3d(0.11, 0.002, -0.001).norm(), 1e-9);
  cv::Mat m0x, m0y, m1x, m1y;
  cv::convertMaps(r->map_left_x(), r->map_left_y(), m0x, m0y, CV_32FC1);
  cv::convertMaps(r->map_right_x(), r->map_right_y(), m1x, m1y, CV_32FC1);
  const Transform T_C0raw_C1raw = calib.cam0.T_B_S.inverse() * calib.cam1.T_B_S;
  int checked = 0;
  for (int v = 60; v < 420; v += 45) {
    for (int u = 80; u < 680; u += 50) {
      for (int disparity : {8, 20, 45}) {
        if (u - disparity < 0) continue;
        // Depth with an integer disparity, so the right pixel is integer too.
        const double z = rig.DepthAt(disparity);
        const Eigen::Vector3d p_rect0 = rig.camera.Backproject(Eigen::Vector2d(u, v), z);
        const Eigen::Vector3d p_raw0 = r->R_rect0_raw0().transpose() * p_rect0;
        const Eigen::Vector3d p_raw1 = T_C0raw_C1raw.inverse() * p_raw0;
        const cv::Point2d raw0 = ProjectRaw(calib.cam0, p_raw0);
        const cv::Point2d raw1 = ProjectRaw(calib.cam1, p_raw1);
        // Fixed-point maps interpolate in 1/32 px steps: 0.05 px covers it.
        EXPECT_NEAR(m0x.at<float>(v, u), raw0.x, 0.05);
        EXPECT_NEAR(m0y.at<float>(v, u), raw0.y, 0.05);
        EXPECT_NEAR(m1x.at<float>(v, u - disparity), raw1.x, 0.05);
        EXPECT_NEAR(m1y.at<float>(v, u - disparity), raw1.y, 0.05);
        // The rectified left camera's pose on the body agrees with the raw one.
        const Eigen::Vector3d p_B_rect = rig.T_B_C0 * p_rect0;
        const Eigen::Vector3d p_B_raw = calib.cam0.T_B_S * p_raw0;
        EXPECT_NEAR((p_B_rect - p_B_raw).norm(), 0.0, 1e-9 * z);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(Rectification, AlreadyRectifiedPairTakesTheIdentityPath) {
  StereoCalibration c;
  c.cam0 = {500, 500, 376, 240, 752, 480, {0, 0, 0, 0}, Transform::Identity()};
  c.cam1 = c.cam0;
  c.cam1.T_B_S = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.12, 0, 0));
  auto r = Rectifier::Create(c);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->is_identity());
  EXPECT_DOUBLE_EQ(r->rig().baseline_m, 0.12);
  cv::Mat a(480, 752, CV_8UC1, cv::Scalar(7)), b(480, 752, CV_8UC1, cv::Scalar(9)), l, rr;
  ASSERT_TRUE(r->Rectify(a, b, &l, &rr).ok());
  EXPECT_EQ(l.data, a.data);  // no copy, no remap
  EXPECT_EQ(rr.data, b.data);
  EXPECT_FALSE(r->Rectify(cv::Mat(10, 10, CV_8UC1), b, &l, &rr).ok());
}

TEST(Rectification, RejectsSwappedCamerasAndZeroBaseline) {
  StereoCalibration c = DistortedRig();
  std::swap(c.cam0, c.cam1);
  EXPECT_FALSE(Rectifier::Create(c).ok());
  StereoCalibration z = DistortedRig();
  z.cam1.T_B_S = z.cam0.T_B_S;
  EXPECT_FALSE(Rectifier::Create(z).ok());
}

}  // namespace
}  // namespace asv::vision
