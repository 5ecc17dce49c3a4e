// FromDatasetCalibration: the supported distortion models and the rejected ones.
#include "asv/vision/dataset_calibration.h"

#include <gtest/gtest.h>

namespace asv::vision {
namespace {

datasets::CameraCalibration EurocLike() {
  datasets::CameraCalibration c;
  c.camera.fx = 458.654;
  c.camera.fy = 457.296;
  c.camera.cx = 367.215;
  c.camera.cy = 248.375;
  c.camera.width = 752;
  c.camera.height = 480;
  c.distortion_model = "radial-tangential";
  c.distortion = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  c.T_B_S.translation() = Eigen::Vector3d(-0.0216, -0.0647, 0.0098);
  return c;
}

TEST(FromDatasetCalibration, CopiesIntrinsicsDistortionAndExtrinsics) {
  const datasets::CameraCalibration c = EurocLike();
  auto v = FromDatasetCalibration(c, "cam0");
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->fx, c.camera.fx);
  EXPECT_EQ(v->cy, c.camera.cy);
  EXPECT_EQ(v->width, 752);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(v->distortion[i], c.distortion[i]);
  EXPECT_TRUE(v->T_B_S.isApprox(c.T_B_S, 0.0));
}

TEST(FromDatasetCalibration, RejectsAnotherModelOrANonZeroK3NamingTheSource) {
  datasets::CameraCalibration c = EurocLike();
  c.distortion_model = "equidistant";
  auto v = FromDatasetCalibration(c, "cam0/sensor.yaml");
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(v.status().message().find("cam0/sensor.yaml"), std::string::npos);
  c = EurocLike();
  c.distortion.push_back(0.01);  // k3
  EXPECT_FALSE(FromDatasetCalibration(c, "cam0").ok());
  c.distortion.back() = 0.0;
  EXPECT_TRUE(FromDatasetCalibration(c, "cam0").ok());
}

}  // namespace
}  // namespace asv::vision
