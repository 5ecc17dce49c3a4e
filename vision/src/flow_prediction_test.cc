// The flow prediction of the circular matching: exact image motion of keyframe
// features with a stereo point, the median depth for those without one.
#include "flow_prediction.h"

#include <gtest/gtest.h>

namespace asv::vision {
namespace {

// 320 x 240 camera, fx = fy = 300 px, baseline 0.1 m.
StereoRig MakeRig() {
  StereoRig rig;
  rig.camera.fx = rig.camera.fy = 300.0;
  rig.camera.cx = 159.5;
  rig.camera.cy = 119.5;
  rig.camera.width = 320;
  rig.camera.height = 240;
  rig.baseline_m = 0.1;
  return rig;
}

StereoFeatures FeaturesAt(const std::vector<Eigen::Vector2d>& uv) {
  StereoFeatures f;
  for (const Eigen::Vector2d& p : uv) {
    Feature feat;
    feat.uv = p;
    f.left.features.push_back(feat);
  }
  return f;
}

TEST(PredictFlow, TranslationMovesEachFeatureByItsOwnOrTheMedianDepth) {
  const StereoRig rig = MakeRig();
  // Features 0 and 1 have points at 2 m and 4 m; feature 2 has none.
  const Eigen::Vector3d p0(0.0, 0.0, 2.0), p1(0.4, -0.2, 4.0);
  const StereoFeatures kf = FeaturesAt({*rig.camera.Project(p0), *rig.camera.Project(p1), {100.0, 50.0}});
  const std::vector<std::optional<Eigen::Vector3d>> points = {p0, p1, std::nullopt};
  // The camera moved 0.1 m along +x: p_C = prior * p_Ckf shifts points by -0.1 m.
  const Transform prior = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.1, 0.0, 0.0));
  const FlowPrediction pred = PredictFlow(rig, kf, points, prior, 30);
  EXPECT_EQ(pred.radius_px, 30);
  ASSERT_EQ(pred.flow_left_px.size(), 3u);
  ASSERT_EQ(pred.flow_right_px.size(), 3u);
  // A lateral translation t moves a point at depth z by f t / z in both images
  // (the right camera is the left one shifted along x), and not vertically.
  const double expected[3] = {-300.0 * 0.1 / 2.0, -300.0 * 0.1 / 4.0,
                              // the upper median of {2, 4} m
                              -300.0 * 0.1 / 4.0};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(pred.flow_left_px[i].x(), expected[i], 1e-9) << i;
    EXPECT_NEAR(pred.flow_left_px[i].y(), 0.0, 1e-9) << i;
    EXPECT_NEAR(pred.flow_right_px[i].x(), expected[i], 1e-9) << i;
    EXPECT_NEAR(pred.flow_right_px[i].y(), 0.0, 1e-9) << i;
  }
}

TEST(PredictFlow, IdentityPriorPredictsNoFlowAndNoPointsGiveZero) {
  const StereoRig rig = MakeRig();
  const StereoFeatures kf = FeaturesAt({{100.0, 50.0}, {200.0, 150.0}});
  // Without any stereo point there is no depth to predict from: zero flow.
  const Transform motion = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0.0, 0.0));
  const FlowPrediction none = PredictFlow(rig, kf, {std::nullopt, std::nullopt}, motion, 24);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(none.flow_left_px[i], Eigen::Vector2d::Zero());
    EXPECT_EQ(none.flow_right_px[i], Eigen::Vector2d::Zero());
  }
  const FlowPrediction still =
      PredictFlow(rig, kf, {Eigen::Vector3d(0.0, 0.0, 3.0), std::nullopt}, Transform::Identity(), 24);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(still.flow_left_px[i].norm(), 0.0, 1e-12);
    EXPECT_NEAR(still.flow_right_px[i].norm(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace asv::vision
