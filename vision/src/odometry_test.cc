// Keyframe stereo odometry on a synthetic fronto-parallel textured plane:
// constant lateral motion is tracked, and a frame of an unrelated scene (the
// keyframe cannot be found in it) re-initialises the keyframe instead of
// leaving the odometry lost for good.
#include "asv/vision/odometry.h"

#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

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
    if (s->window.ran()) ++ran;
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
  EXPECT_EQ(s->mode, OdometryMode::kReinitialised) << s->egomotion.message;
  EXPECT_TRUE(s->new_keyframe);
  EXPECT_FALSE(s->inlier_points_C.empty());
  // And the odometry tracks in the new scene from there.
  const auto [lb1, rb1] = Frame(scene_b, 1);
  s = vo.Process(lb1, rb1);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->mode, OdometryMode::kTracked) << s->egomotion.message;
  EXPECT_NEAR(s->egomotion.T_C_Cref.translation().x(), -kStepM, 0.005);
}

// DropKeyframe is the caller's restart, not a failure of the frame: the next
// textured frame is kInitialised (as the first one), not kReinitialised.
TEST(StereoOdometry, AfterDropKeyframeTheNextFrameIsInitialisedNotReinitialised) {
  const cv::Mat scene = testing::RandomTexture(480, 240, 44);
  StereoOdometry vo(MakeRig(), OdometryOptions{});
  for (int k = 0; k < 3; ++k) {
    const auto [l, r] = Frame(scene, k);
    ASSERT_TRUE(vo.Process(l, r).ok());
  }
  vo.DropKeyframe();
  EXPECT_FALSE(vo.has_keyframe());
  const auto [l, r] = Frame(scene, 3);
  auto s = vo.Process(l, r);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->mode, OdometryMode::kInitialised) << ToString(s->mode);
  EXPECT_TRUE(s->new_keyframe);
  EXPECT_EQ(s->new_keyframe_id, 1);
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

// A keyframe whose points came from its inlier tracks has none on the part of
// the view that entered with it; relocalisation into that part completes the
// keyframe's points from its stored features. Frame 1 moves 100 px (1.67 m)
// and becomes the keyframe (keyframe_max_frames = 1; its points only on the
// 220 px it shares with frame 0); frame 2 jumps 220 px further (too far for
// tracking), leaving only frame 1's new 100 px strip in view.
TEST(StereoOdometry, RelocalisesIntoThePartOfATracksOnlyKeyframeWithoutTracks) {
  const cv::Mat texture = testing::RandomTexture(800, 240, 45);
  auto frame = [&](double shift_px) {
    const cv::Mat l = testing::Shift(texture, 40.0 + shift_px, 0.0)(cv::Rect(0, 0, 320, 240)).clone();
    const cv::Mat r = testing::Shift(texture, 40.0 + shift_px + kDisparity, 0.0)(cv::Rect(0, 0, 320, 240)).clone();
    return std::make_pair(l, r);
  };
  OdometryOptions o;
  o.keyframe_points_from_tracks = true;
  o.keyframe_max_frames = 1;
  o.gate_m_per_frame = 100.0;  // the jump is not a plausible flight: no gate
  o.gate_deg_per_frame = 180.0;
  StereoOdometry vo(MakeRig(), o);
  const double shifts_px[] = {0.0, 100.0, 320.0};
  for (int k = 0; k < 3; ++k) {
    const auto [l, r] = frame(shifts_px[k]);
    auto s = vo.Process(l, r);
    ASSERT_TRUE(s.ok()) << s.status().message();
    if (k == 1) {
      ASSERT_EQ(s->mode, OdometryMode::kTracked) << s->egomotion.message;
      ASSERT_TRUE(s->new_keyframe);
    }
    if (k == 2) {
      ASSERT_EQ(s->mode, OdometryMode::kRelocalised) << s->egomotion.message;
      EXPECT_EQ(s->keyframe_id, 1);
      // 220 px at 5 m and fx 300 px is 3.67 m; the 6 px disparities give a
      // few per cent of depth, hence of this translation (10 % as above).
      EXPECT_NEAR(s->egomotion.T_C_Cref.translation().x(), -220.0 * kDepth / kFx, 0.37);
      EXPECT_LT(RadToDeg(RotationAngle(s->egomotion.T_C_Cref)), 1.0);
    }
  }
}

// The plane z = kDepth of the reference left camera seen by a camera at
// T_C_Cref (p_C = T_C_Cref p_Cref): the plane-induced homography
// K (R + t n^T / d) K^-1 of the reference view, which is exact for a plane.
// `texture` holds the reference view with a margin of (80, 60) px.
cv::Mat PlaneView(const cv::Mat& texture, const StereoRig& rig, const Transform& T_C_Cref) {
  Eigen::Matrix3d K;
  K << rig.camera.fx, 0, rig.camera.cx, 0, rig.camera.fy, rig.camera.cy, 0, 0, 1;
  const Eigen::Matrix3d H = K *
                            (T_C_Cref.linear() + T_C_Cref.translation() * Eigen::RowVector3d(0, 0, 1.0 / kDepth)) *
                            K.inverse();
  Eigen::Matrix3d from_texture;
  from_texture << 1, 0, -80, 0, 1, -60, 0, 0, 1;
  const Eigen::Matrix3d M = H * from_texture;
  cv::Mat Mcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Mcv.at<double>(r, c) = M(r, c);
  }
  cv::Mat out;
  cv::warpPerspective(texture, out, Mcv, cv::Size(rig.camera.width, rig.camera.height), cv::INTER_LINEAR,
                      cv::BORDER_REPLICATE);
  return out;
}

// Yaw on the spot, 2 deg per frame, facing the textured plane (the turns of
// indoor-test1's flights): the rotation since the keyframe, not the inlier
// count, starts a new keyframe once it exceeds keyframe_max_rotation_deg.
// Frame 3 has turned 6 deg (> 5 deg) and becomes the keyframe; frames 4 and 5
// are measured against it. Without the rotation rule the plane keeps enough
// inliers for the first keyframe to serve all 6 frames.
TEST(StereoOdometry, RotationFromTheKeyframeStartsANewKeyframe) {
  const StereoRig rig = MakeRig();
  const cv::Mat texture = testing::RandomTexture(480, 360, 44);
  constexpr double kStepDeg = 2.0;
  const Transform T_Cr_Cl = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-kBaseline, 0, 0));
  auto frame = [&](int k) {
    const Transform T_C_Cref = MakeTransform(
        Eigen::Matrix3d(Eigen::AngleAxisd(DegToRad(kStepDeg * k), Eigen::Vector3d::UnitY())), Eigen::Vector3d::Zero());
    return std::make_pair(PlaneView(texture, rig, T_C_Cref), PlaneView(texture, rig, T_Cr_Cl * T_C_Cref));
  };
  for (const double max_rotation_deg : {5.0, 1000.0}) {
    OdometryOptions o;
    o.keyframe_max_rotation_deg = max_rotation_deg;
    StereoOdometry vo(rig, o);
    Transform T_Ckf_C0 = Transform::Identity();  // keyframe relative to frame 0
    int keyframes = 0;
    for (int k = 0; k < 6; ++k) {
      const auto [l, r] = frame(k);
      auto s = vo.Process(l, r);
      ASSERT_TRUE(s.ok()) << s.status().message();
      if (k == 0) continue;
      ASSERT_EQ(s->mode, OdometryMode::kTracked) << k << " " << s->egomotion.message;
      // Chained through the keyframes, the yaw stays on the truth: 0.05 deg
      // per frame is 0.26 px at the image edge (sub-pixel matching noise).
      const Transform T_C_C0 = s->egomotion.T_C_Cref * T_Ckf_C0;
      EXPECT_NEAR(RadToDeg(RotationAngle(T_C_C0)), kStepDeg * k, 0.05 * k) << k;
      if (s->new_keyframe) {
        ++keyframes;
        T_Ckf_C0 = T_C_C0;
        if (max_rotation_deg < 100) {
          EXPECT_EQ(k, 3) << "the first frame turned more than 5 deg";
        }
      }
    }
    EXPECT_EQ(keyframes, max_rotation_deg < 100 ? 1 : 0) << max_rotation_deg;
  }
}

// Driving towards the textured plane at 0.1 m per frame (2 % of its 5 m depth
// per frame): the move since the keyframe relative to the points' depth, not
// the inlier count, starts a new keyframe once it exceeds
// keyframe_max_scale_change. Frame 3 has moved 6 % (> 5 %) and becomes the
// keyframe; with the bound off, the first keyframe serves all 4 frames.
TEST(StereoOdometry, MovingTowardsTheSceneStartsANewKeyframe) {
  const StereoRig rig = MakeRig();
  const cv::Mat texture = testing::RandomTexture(480, 360, 45);
  constexpr double kForwardM = 0.1;
  const Transform T_Cr_Cl = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-kBaseline, 0, 0));
  auto frame = [&](int k) {
    const Transform T_C_Cref = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -kForwardM * k));
    return std::make_pair(PlaneView(texture, rig, T_C_Cref), PlaneView(texture, rig, T_Cr_Cl * T_C_Cref));
  };
  for (const double max_scale_change : {0.05, 0.0}) {
    OdometryOptions o;
    o.keyframe_max_scale_change = max_scale_change;
    StereoOdometry vo(rig, o);
    double z_kf = 0.0;  // the keyframe's travel from frame 0, metres
    std::vector<int> keyframes;
    for (int k = 0; k < 4; ++k) {
      const auto [l, r] = frame(k);
      auto s = vo.Process(l, r);
      ASSERT_TRUE(s.ok()) << s.status().message();
      if (k == 0) continue;
      ASSERT_EQ(s->mode, OdometryMode::kTracked) << k << " " << s->egomotion.message;
      const double z = z_kf - s->egomotion.T_C_Cref.translation().z();
      EXPECT_NEAR(z, kForwardM * k, 0.01 * k) << k;
      if (s->new_keyframe) {
        keyframes.push_back(k);
        z_kf = z;
      }
    }
    EXPECT_EQ(keyframes, max_scale_change > 0 ? std::vector<int>{3} : std::vector<int>{}) << max_scale_change;
  }
}

// A camera turning 0.5 deg per frame about its vertical axis pitches by 5 deg
// in one frame (a brake): the constant-velocity prediction is 5 deg off,
// beyond the 3 deg per frame gate, and the frame is not tracked; given the
// camera's rotation since the last frame (a gyroscope's), the prediction
// holds it and the frame is tracked, on the true rotation.
TEST(StereoOdometry, ARotationPriorTracksASuddenPitch) {
  const StereoRig rig = MakeRig();
  const cv::Mat texture = testing::RandomTexture(480, 360, 45);
  const Transform T_Cr_Cl = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-kBaseline, 0, 0));
  auto rotation = [](int k) {  // R_C_Cref of frame k
    const double pitch_deg = k >= 5 ? 5.0 : 0.0;
    return Eigen::Matrix3d(Eigen::AngleAxisd(DegToRad(pitch_deg), Eigen::Vector3d::UnitX()) *
                           Eigen::AngleAxisd(DegToRad(0.5 * k), Eigen::Vector3d::UnitY()));
  };
  for (const bool with_prior : {false, true}) {
    StereoOdometry vo(rig, OdometryOptions{});
    Transform T_Ckf_C0 = Transform::Identity();
    for (int k = 0; k <= 5; ++k) {
      const Transform T_C_C0 = MakeTransform(rotation(k), Eigen::Vector3d::Zero());
      std::optional<Eigen::Matrix3d> prior;
      if (with_prior && k > 0) prior = rotation(k) * rotation(k - 1).transpose();
      auto s = vo.Process(PlaneView(texture, rig, T_C_C0), PlaneView(texture, rig, T_Cr_Cl * T_C_C0), prior);
      ASSERT_TRUE(s.ok()) << s.status().message();
      if (k == 0) continue;
      if (k < 5 || with_prior) {
        ASSERT_EQ(s->mode, OdometryMode::kTracked) << k << " " << s->egomotion.message;
        const Transform err = (s->egomotion.T_C_Cref * T_Ckf_C0) * T_C_C0.inverse();
        EXPECT_LT(RadToDeg(RotationAngle(err)), 0.1) << k;
        if (s->new_keyframe) T_Ckf_C0 = s->egomotion.T_C_Cref * T_Ckf_C0;
      } else {
        EXPECT_NE(s->mode, OdometryMode::kTracked) << "the 5 deg pitch passed the gate without a prior";
      }
    }
  }
}

}  // namespace
}  // namespace asv::vision
