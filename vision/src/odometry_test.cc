// Keyframe stereo odometry on a synthetic fronto-parallel textured plane:
// constant lateral motion is tracked, and a frame of an unrelated scene (the
// keyframe cannot be found in it) re-initialises the keyframe instead of
// leaving the odometry lost for good.
#include "asv/vision/odometry.h"

#include <gtest/gtest.h>

#include "stereo_matcher_testdata.h"

namespace asv::vision {
namespace {

// 320 x 240 camera, fx = 300 px, baseline 0.1 m; the plane at 5 m has a
// disparity of 6 px. A lateral motion of 0.05 m per frame moves the image by
// 3 px per frame (pure translation: shifting the image is exact for a plane
// parallel to the image).
constexpr double kFx = 300.0, kBaseline = 0.1, kDepth = 5.0;
constexpr double kDisparity = kFx * kBaseline / kDepth;       // 6 px
constexpr double kStepM = 0.05, kStepPx = kFx * kStepM / kDepth;  // 3 px

StereoRig MakeRig() {
  StereoRig rig;
  rig.camera.fx = rig.camera.fy = kFx;
  rig.camera.cx = 159.5;
  rig.camera.cy = 119.5;
  rig.camera.width = 320;
  rig.camera.height = 240;
  rig.baseline_m = kBaseline;
  return rig;
}

// Frame k of the scene: the camera moved k * kStepM along +x, so the plane's
// texture moved k * kStepPx to the left.
std::pair<cv::Mat, cv::Mat> Frame(const cv::Mat& texture, int k) {
  const cv::Mat left = testing::Shift(texture, 40.0 + k * kStepPx, 0.0)(cv::Rect(0, 0, 320, 240)).clone();
  const cv::Mat right = testing::Shift(texture, 40.0 + k * kStepPx + kDisparity, 0.0)(cv::Rect(0, 0, 320, 240)).clone();
  return {left, right};
}

// With every frame a keyframe, the sliding-window refinement runs on each
// tracked frame over the tracks linking the keyframes; the chained motion stays
// on the true lateral path (same 5 mm per step bound as the plain tracking).
TEST(StereoOdometry, WindowRefinementRunsOnKeyframesAndKeepsTheChainOnPath) {
  const cv::Mat scene = testing::RandomTexture(480, 240, 41);
  OdometryOptions o;
  o.window_refinement = true;
  o.keyframe_max_frames = 1;
  StereoOdometry vo(MakeRig(), o);
  Transform T_C_C0 = Transform::Identity();
  int ran = 0;
  for (int k = 0; k < 6; ++k) {
    const auto [l, r] = Frame(scene, k);
    auto s = vo.Process(l, r);
    ASSERT_TRUE(s.ok()) << s.status().message();
    if (k == 0) continue;
    ASSERT_EQ(s->mode, OdometryMode::kTracked) << k << " " << s->egomotion.message;
    ASSERT_TRUE(s->new_keyframe);
    if (s->window.ran) ++ran;
    T_C_C0 = s->egomotion.T_C_Cref * T_C_C0;
    EXPECT_NEAR(T_C_C0.translation().x(), -kStepM * k, 0.005 * k) << k;
    EXPECT_NEAR(T_C_C0.translation().y(), 0.0, 0.005 * k) << k;
  }
  EXPECT_EQ(ran, 5);  // every keyframe after the first extends the window
}

TEST(StereoOdometry, TracksLateralMotionAndReinitialisesOnAnUnrelatedScene) {
  const cv::Mat scene_a = testing::RandomTexture(480, 240, 41);
  const cv::Mat scene_b = testing::RandomTexture(480, 240, 42);
  StereoOdometry vo(MakeRig(), OdometryOptions{});
  for (int k = 0; k < 6; ++k) {
    const auto [l, r] = Frame(scene_a, k);
    auto s = vo.Process(l, r);
    ASSERT_TRUE(s.ok()) << s.status().message();
    if (k == 0) {
      EXPECT_EQ(s->mode, OdometryMode::kInitialised);
      continue;
    }
    ASSERT_EQ(s->mode, OdometryMode::kTracked) << k << " " << s->egomotion.message;
    // p_C = T_C_Ckf p_Ckf: the camera moved +x, so points move -x. Sub-pixel
    // matching of 6 px disparities gives a few per cent of depth, hence
    // translation, error: 5 mm per 0.05 m step.
    // The texture keeps about 300 inliers: no keyframe switch in 6 frames.
    ASSERT_EQ(s->keyframe_id, 0);
    const Eigen::Vector3d t = s->egomotion.T_C_Cref.translation();
    EXPECT_NEAR(t.x(), -kStepM * k, 0.005 * k) << k;
    EXPECT_NEAR(t.y(), 0.0, 0.005 * k);
  }
  // An unrelated scene: neither tracking nor relocalisation can relate it to
  // the keyframe, but it is textured, so it becomes the new keyframe.
  const auto [lb, rb] = Frame(scene_b, 0);
  auto s = vo.Process(lb, rb);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->mode, OdometryMode::kInitialised) << s->egomotion.message;
  EXPECT_TRUE(s->new_keyframe);
  EXPECT_FALSE(s->inlier_points_C.empty());
  // And the odometry tracks in the new scene from there.
  const auto [lb1, rb1] = Frame(scene_b, 1);
  s = vo.Process(lb1, rb1);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->mode, OdometryMode::kTracked) << s->egomotion.message;
  EXPECT_NEAR(s->egomotion.T_C_Cref.translation().x(), -kStepM, 0.005);
}

TEST(StereoOdometry, BlankFramesAreLostAndKeepTheKeyframe) {
  const cv::Mat scene = testing::RandomTexture(480, 240, 43);
  StereoOdometry vo(MakeRig(), OdometryOptions{});
  for (int k = 0; k < 3; ++k) {
    const auto [l, r] = Frame(scene, k);
    ASSERT_TRUE(vo.Process(l, r).ok());
  }
  const cv::Mat black = cv::Mat::zeros(240, 320, CV_8UC1);
  for (int k = 3; k < 6; ++k) {
    auto s = vo.Process(black, black);
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->mode, OdometryMode::kLost);
    EXPECT_FALSE(s->new_keyframe);
  }
  // After the gap, the motion prediction over the lost frames brings the
  // matching back onto the keyframe: 6 frames of 0.05 m.
  const auto [l, r] = Frame(scene, 6);
  auto s = vo.Process(l, r);
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s->mode == OdometryMode::kTracked || s->mode == OdometryMode::kRelocalised) << ToString(s->mode);
  EXPECT_EQ(s->keyframe_id, 0);
  EXPECT_NEAR(s->egomotion.T_C_Cref.translation().x(), -6 * kStepM, 0.03);
}

}  // namespace
}  // namespace asv::vision
