// Pose sources: VO + Kalman filter on synthetic images of a textured plane
// (exact homographies from a known rig and trajectory), and the mocap noise.
#include "asv/vision/pose_source.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "asv/core/random.h"

namespace asv::vision {
namespace {

// A fronto-parallel textured plane at depth kPlaneZ in front of the first left
// camera (frame P = C at t = 0), rendered into any camera pose by homography.
constexpr double kPlaneZ = 3.0;        // metres
constexpr double kTexelM = 0.003;      // metres per texture pixel
constexpr int kTexSize = 2400;         // texels: a 7.2 m square plane

cv::Mat MakeTexture(std::uint64_t seed) {
  RandomStream rng(seed);
  cv::Mat tex(kTexSize, kTexSize, CV_8UC1);
  for (int y = 0; y < kTexSize; ++y)
    for (int x = 0; x < kTexSize; ++x) tex.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(rng.UniformInt(0, 255));
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 1.5);
  cv::normalize(tex, tex, 0, 255, cv::NORM_MINMAX);
  return tex;
}

// Image of the plane seen by a camera with pose T_C_P (plane frame into camera).
cv::Mat Render(const cv::Mat& tex, const PinholeCamera& k, const Transform& T_C_P) {
  const Eigen::Matrix3d R = T_C_P.linear();
  Eigen::Matrix3d M;
  M.col(0) = R.col(0);
  M.col(1) = R.col(1);
  M.col(2) = R.col(2) * kPlaneZ + T_C_P.translation();
  Eigen::Matrix3d A;
  A << kTexelM, 0, -kTexSize / 2.0 * kTexelM, 0, kTexelM, -kTexSize / 2.0 * kTexelM, 0, 0, 1;
  const Eigen::Matrix3d H = k.K() * M * A;  // texture pixel -> image pixel
  cv::Mat Hcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  cv::Mat out;
  cv::warpPerspective(tex, out, Hcv, cv::Size(k.width, k.height), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  return out;
}

// Body trajectory: sideways and slightly forward with a slow yaw, starting at
// identity (so the body frame at t = 0 is the world frame).
Transform TruePose(double t) {
  return PoseFromYaw(Eigen::Vector3d(0.05 * t, -0.2 * t, 0.02 * t), DegToRad(3.0) * t);
}

PoseSourceInput MakeInput(const cv::Mat& tex, const StereoRig& rig, double t, bool blank) {
  PoseSourceInput in;
  in.t_ns = SecondsToNs(t);
  in.T_W_B_true = TruePose(t);
  if (blank) {
    in.left = cv::Mat::zeros(rig.camera.height, rig.camera.width, CV_8UC1);
    in.right = in.left.clone();
    return in;
  }
  const Transform T_W_C0 = TruePose(0.0) * rig.T_B_C0;  // plane frame P
  const Transform T_C_P = (*in.T_W_B_true * rig.T_B_C0).inverse() * T_W_C0;
  const Transform T_C1_C = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-rig.baseline_m, 0, 0));
  in.left = Render(tex, rig.camera, T_C_P);
  in.right = Render(tex, rig.camera, T_C1_C * T_C_P);
  return in;
}

TEST(VoPoseSource, TracksASyntheticPlaneAndFlagsBlankFramesAsDegraded) {
  const StereoRig rig = StereoRig::Default();
  const cv::Mat tex = MakeTexture(3);
  VoPoseSourceOptions o;
  VoPoseSource vo(rig, o);
  const double dt = 1.0 / 15.0;
  int degraded = 0;
  for (int k = 0; k < 40; ++k) {
    const double t = k * dt;
    const bool blank = k >= 15 && k < 20;  // a third of a second without images
    auto est = vo.Update(MakeInput(tex, rig, t, blank));
    ASSERT_TRUE(est.ok()) << est.status().message();
    const double err = (est->T_W_B.translation() - TruePose(t).translation()).norm();
    if (blank) {
      EXPECT_TRUE(est->degraded) << k;
      EXPECT_EQ(est->mode, "lost");
      ++degraded;
    } else {
      EXPECT_FALSE(est->degraded) << k << " " << est->mode;
      // Exact images of a plane at 3 m: the error is sub-pixel feature noise
      // (~0.1 px at f = 806 px, 3 m: a fraction of a mm per frame) accumulated
      // over keyframes; 1 cm bounds it with margin.
      EXPECT_LT(err, 0.01) << k << " " << est->mode;
      EXPECT_LT(RadToDeg(RotationAngle(est->T_W_B.inverse() * TruePose(t))), 0.2) << k;
      EXPECT_FALSE(est->points_W.empty());
      // Triangulated inliers lie on the plane (world x = 3 m ahead of the start).
      int off_plane = 0;
      for (const auto& p : est->points_W) off_plane += std::abs(p.x() - kPlaneZ) > 0.1 ? 1 : 0;
      // A stereo mismatch repeated identically at both frames of a circle is
      // consistent with the motion and cannot be rejected by it; a few per cent
      // of such points are allowed (the grid's inlier counts filter them).
      EXPECT_LE(off_plane, static_cast<int>(est->points_W.size()) / 50)
          << k << " " << est->mode << " of " << est->points_W.size();
    }
  }
  EXPECT_EQ(degraded, 5);
  EXPECT_EQ(vo.vo_failures(), 5);
}

TEST(VoPoseSource, HoldWhenLostKeepsTheLastEstimateThroughAGapAndRecoversAfterIt) {
  const StereoRig rig = StereoRig::Default();
  const cv::Mat tex = MakeTexture(3);
  VoPoseSourceOptions o;
  o.hold_when_lost = true;
  VoPoseSource vo(rig, o);
  const double dt = 1.0 / 15.0;
  Transform last_good = Transform::Identity();
  double worst_after = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double t = k * dt;
    const bool blank = k >= 15 && k < 20;
    auto est = vo.Update(MakeInput(tex, rig, t, blank));
    ASSERT_TRUE(est.ok()) << est.status().message();
    if (blank) {
      ASSERT_TRUE(est->degraded);
      // No constant-velocity extrapolation: the pose is the last good one.
      EXPECT_LT((est->T_W_B.translation() - last_good.translation()).norm(), 1e-9) << k;
      EXPECT_LT(RotationAngle(est->T_W_B.inverse() * last_good), 1e-9) << k;
      continue;
    }
    EXPECT_FALSE(est->degraded) << k << " " << est->mode;
    last_good = est->T_W_B;
    // After the gap the measurement against the keyframe is absolute, so the
    // estimate is back on the truth (the vehicle moved 0.07 m during the gap);
    // 1 cm as in the test above, from the second frame after the gap on (the
    // first one is pulled back from the held pose by the filter's gain).
    if (k >= 21) worst_after = std::max(worst_after, (est->T_W_B.translation() - TruePose(t).translation()).norm());
  }
  EXPECT_LT(worst_after, 0.01);
}

// The motion gate on a keyframe that measures consistently but wrongly: from
// frame 1 on the images are rendered 0.15 m to the side of the true pose (as
// if the keyframe's points had been matched one texture period off), beyond
// the gate's 1 m/s * dt + 0.05 m = 0.117 m. The odometry's own prediction gate
// is opened wide here (1 m per frame), as it is after two re-initialisations in
// a row (the velocity is then unknown and not gated: the closed loop's case), so
// it tracks them against the first keyframe with many inliers, consistently.
// The keyframe policy's move bound (keyframe_max_scale_change) is off so that
// the wrong keyframe stays. The pose source's gate rejects them; after
// max_consecutive_rejections the keyframe is dropped, a new one starts at the
// held estimate, and the estimate follows the motion again (offset by the
// jump it never took).
struct GateRun {
  int rejected = 0;
  int degraded_from_5 = 0;
  double motion_err_m = 0.0;  // error of the motion from frame 10 to 39
};

GateRun RunJump(int max_consecutive_rejections, double keyframe_max_scale_change = 0.0) {
  const StereoRig rig = StereoRig::Default();
  const cv::Mat tex = MakeTexture(3);
  VoPoseSourceOptions o;
  o.hold_when_lost = true;
  o.max_speed_mps = 1.0;
  o.max_rate_rad_s = 1.0;
  o.max_consecutive_rejections = max_consecutive_rejections;
  o.odometry.gate_m_per_frame = 1.0;
  o.odometry.keyframe_max_scale_change = keyframe_max_scale_change;
  VoPoseSource vo(rig, o);
  const double dt = 1.0 / 15.0;
  const Transform jump = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, -0.15, 0.0));
  GateRun out;
  Transform est10 = Transform::Identity();
  for (int k = 0; k < 40; ++k) {
    const double t = k * dt;
    PoseSourceInput in = MakeInput(tex, rig, t, false);
    if (k >= 1) {
      // Render at the shifted pose: the scene appears 0.15 m to the side.
      const Transform T_W_C0 = TruePose(0.0) * rig.T_B_C0;
      const Transform T_C_P = (jump * TruePose(t) * rig.T_B_C0).inverse() * T_W_C0;
      const Transform T_C1_C = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-rig.baseline_m, 0, 0));
      in.left = Render(tex, rig.camera, T_C_P);
      in.right = Render(tex, rig.camera, T_C1_C * T_C_P);
    }
    auto est = vo.Update(in);
    EXPECT_TRUE(est.ok()) << est.status().message();
    if (!est.ok()) return out;
    if (est->mode == "rejected") ++out.rejected;
    if (k == 10) est10 = est->T_W_B;
    if (k >= 5 && est->degraded) ++out.degraded_from_5;
    if (k == 39) {
      const Eigen::Vector3d moved_est = est->T_W_B.translation() - est10.translation();
      const Eigen::Vector3d moved_true = TruePose(t).translation() - TruePose(10 * dt).translation();
      out.motion_err_m = (moved_est - moved_true).norm();
    }
  }
  return out;
}

TEST(VoPoseSource, PersistentGateRejectionsReanchorTheKeyframeAtTheHeldEstimate) {
  const GateRun on = RunJump(3);
  EXPECT_EQ(on.rejected, 3);
  // Frame 4 re-initialises (degraded); from 5 on every frame is tracked.
  EXPECT_EQ(on.degraded_from_5, 0);
  // 0.40 m of true motion over frames 10-39, tracked as in the tests above.
  EXPECT_LT(on.motion_err_m, 0.01);
  // Without it every frame is rejected until the keyframe policy happens to
  // replace the keyframe: here the 7 deg rotation rule at frame 37 (3 deg/s);
  // the closed loop's vehicle hovers on a rejected pose and never turns so far.
  const GateRun off = RunJump(0);
  EXPECT_GE(off.rejected, 30);
  // The odometry's own keyframe policy (keyframe_max_scale_change, off above)
  // replaces the keyframe at the jumped frame already: the jump is large
  // against the scene's depth. The new keyframe is anchored at the held
  // estimate, so only that frame is rejected and the motion is followed again.
  const GateRun policy = RunJump(0, OdometryOptions{}.keyframe_max_scale_change);
  EXPECT_EQ(policy.rejected, 1);
  EXPECT_EQ(policy.degraded_from_5, 0);
  EXPECT_LT(policy.motion_err_m, 0.01);
}

// Noise-free IMU samples of TruePose at 200 Hz with t in (t0, t1]: constant
// world velocity and yaw rate, so the specific force is gravity's reaction.
std::vector<ImuSample> TrueImu(double t0, double t1) {
  std::vector<ImuSample> out;
  for (long k = std::lround(t0 * 200.0) + 1; k <= std::lround(t1 * 200.0); ++k) {
    ImuSample s;
    s.t = k * 5'000'000;
    s.gyro_B = Eigen::Vector3d(0, 0, DegToRad(3.0));
    s.accel_B = Eigen::Vector3d(0, 0, kGravityMps2);
    out.push_back(s);
  }
  return out;
}

TEST(VoPoseSource, WithTheImuAOneSecondGapIsInertialUsableAndClose) {
  const StereoRig rig = StereoRig::Default();
  const cv::Mat tex = MakeTexture(3);
  VoPoseSourceOptions o;
  o.hold_when_lost = true;  // ignored by the inertial filter
  VoPoseSource vo(rig, o);
  const double dt = 1.0 / 15.0;
  double worst_gap = 0.0;
  for (int k = 0; k < 45; ++k) {
    const double t = k * dt;
    const bool blank = k >= 15 && k < 30;  // one second
    PoseSourceInput in = MakeInput(tex, rig, t, blank);
    in.imu = TrueImu(k == 0 ? t : (k - 1) * dt, t);
    auto est = vo.Update(in);
    ASSERT_TRUE(est.ok()) << est.status().message();
    EXPECT_EQ(vo.inertial(), k >= 1);  // the first frame carries no sample
    const double err = (est->T_W_B.translation() - TruePose(t).translation()).norm();
    if (blank) {
      EXPECT_TRUE(est->degraded) << k;
      EXPECT_TRUE(est->inertial_only) << k;
      EXPECT_TRUE(est->usable_for_control) << k;
      EXPECT_EQ(est->status, PoseStatus::kLost);
      worst_gap = std::max(worst_gap, err);
    } else {
      EXPECT_FALSE(est->degraded) << k << " " << est->mode;
      EXPECT_FALSE(est->inertial_only);
      EXPECT_TRUE(est->usable_for_control);
      EXPECT_LT(err, 0.01) << k << " " << est->mode;
    }
  }
  // The vehicle moves 0.21 m during the gap; the noise-free IMU carries the
  // estimate with the velocity the filter had (known to mm/s after 1 s of
  // fixes): within 2 cm, where holding the pose would be 0.21 m off.
  EXPECT_LT(worst_gap, 0.02);
  EXPECT_EQ(vo.vo_failures(), 15);
}

TEST(VoPoseSource, WithoutImuSamplesTheConstantVelocityFilterIsUnchanged) {
  const StereoRig rig = StereoRig::Default();
  const cv::Mat tex = MakeTexture(3);
  VoPoseSourceOptions on, off;
  on.hold_when_lost = off.hold_when_lost = true;
  off.use_imu = false;
  VoPoseSource a(rig, on), b(rig, off);
  for (int k = 0; k < 25; ++k) {
    const double t = k / 15.0;
    PoseSourceInput in = MakeInput(tex, rig, t, k >= 10 && k < 14);
    auto ea = a.Update(in);
    in.imu = TrueImu(k == 0 ? t : (k - 1) / 15.0, t);  // ignored with use_imu = false
    auto eb = b.Update(in);
    ASSERT_TRUE(ea.ok() && eb.ok());
    EXPECT_TRUE(ea->T_W_B.matrix() == eb->T_W_B.matrix()) << k;
    EXPECT_EQ(ea->covariance, eb->covariance);
    EXPECT_EQ(ea->degraded, eb->degraded);
    EXPECT_FALSE(ea->inertial_only);
    EXPECT_EQ(ea->usable_for_control, !ea->degraded);
  }
  EXPECT_FALSE(a.inertial());
  EXPECT_FALSE(b.inertial());
}

TEST(VoPoseSource, AnUnrelatedFrameReinitialisesAndCountsAsAFailure) {
  const StereoRig rig = StereoRig::Default();
  const cv::Mat tex_a = MakeTexture(3), tex_b = MakeTexture(11);
  VoPoseSource vo(rig, VoPoseSourceOptions{});
  std::vector<PoseStatus> status;
  for (int k = 0; k < 16; ++k) {
    auto est = vo.Update(MakeInput(k < 10 ? tex_a : tex_b, rig, k / 15.0, false));
    ASSERT_TRUE(est.ok());
    status.push_back(est->status);
  }
  EXPECT_EQ(status[0], PoseStatus::kInitialised);
  for (int k = 1; k < 10; ++k) EXPECT_EQ(status[k], PoseStatus::kTracked) << k;
  // Another texture: tracking and relocalisation fail, a new keyframe starts.
  EXPECT_EQ(status[10], PoseStatus::kReinitialised);
  for (int k = 11; k < 16; ++k) EXPECT_EQ(status[k], PoseStatus::kTracked) << k;
  EXPECT_EQ(vo.vo_failures(), 1);
}

TEST(MocapPoseSource, NoiseHasTheConfiguredStatisticsAndRepeatsWithTheSeed) {
  MocapPoseSourceOptions o;
  o.seed = 42;
  o.position_sigma_m = 0.01;
  o.rotation_sigma_rad = 0.005;
  MocapPoseSource a(o), b(o);
  const Transform T = PoseFromYaw({1, 2, 3}, 0.7);
  const int n = 20000;
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero(), sum_p2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_r2 = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    PoseSourceInput in;
    in.t_ns = i;
    in.T_W_B_true = T;
    const auto ea = a.Update(in);
    const auto eb = b.Update(in);
    ASSERT_TRUE(ea.ok());
    ASSERT_TRUE(ea->T_W_B.isApprox(eb->T_W_B, 0.0));
    const Eigen::Vector3d dp = ea->T_W_B.translation() - T.translation();
    const Eigen::Vector3d dr = QuatLog(Eigen::Quaterniond(Eigen::Matrix3d(T.linear())).conjugate() *
                                       Eigen::Quaterniond(Eigen::Matrix3d(ea->T_W_B.linear())));
    sum_p += dp;
    sum_p2 += dp.cwiseProduct(dp);
    sum_r2 += dr.cwiseProduct(dr);
  }
  // Standard error of the mean: sigma / sqrt(n) = 7e-5 m; of the variance
  // estimate: sigma^2 sqrt(2 / n) = 1 %. Bounds at about 4 standard errors.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sum_p[i] / n, 0.0, 3e-4);
    EXPECT_NEAR(std::sqrt(sum_p2[i] / n), 0.01, 0.01 * 0.03);
    EXPECT_NEAR(std::sqrt(sum_r2[i] / n), 0.005, 0.005 * 0.03);
  }
  // A different seed gives a different stream.
  o.seed = 43;
  MocapPoseSource c(o);
  PoseSourceInput in;
  in.T_W_B_true = T;
  MocapPoseSource d(MocapPoseSourceOptions{.seed = 42, .position_sigma_m = 0.01, .rotation_sigma_rad = 0.005});
  EXPECT_FALSE(c.Update(in)->T_W_B.isApprox(d.Update(in)->T_W_B, 1e-12));
}

TEST(MocapPoseSource, FrameWithoutGroundTruthIsInvalidInput) {
  MocapPoseSource m(MocapPoseSourceOptions{});
  const auto r = m.Update(PoseSourceInput{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
}

TEST(MakePoseSource, BuildsBothByNameAndRejectsOthers) {
  const StereoRig rig = StereoRig::Default();
  auto vo = MakePoseSource("vo", rig, VoPoseSourceOptions{}, MocapPoseSourceOptions{});
  ASSERT_TRUE(vo.ok());
  EXPECT_EQ((*vo)->name(), "vo");
  auto mc = MakePoseSource("mocap", rig, VoPoseSourceOptions{}, MocapPoseSourceOptions{});
  ASSERT_TRUE(mc.ok());
  EXPECT_EQ((*mc)->name(), "mocap");
  EXPECT_FALSE(MakePoseSource("gps", rig, VoPoseSourceOptions{}, MocapPoseSourceOptions{}).ok());
}

}  // namespace
}  // namespace asv::vision
