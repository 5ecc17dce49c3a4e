// The closed loop with vision in the loop (issue 7, acceptance 1 vision part
// and 5): the first seconds of indoor-test1 with --perception vision --pose vo,
// twice with one seed. The full missions are in scripts/acceptance-run.sh
// (vision part); this short version checks that the loop (render on the main
// thread, VO, mapping cloud and map insertion on the worker) is deterministic.
// It also checks the closed loop's VO configuration at wall-vi's scan standoff.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "asv/core/io.h"
#include "asv/core/scenario_catalog.h"
#include "asv/render/stereo_renderer.h"
#include "asv/vision/pose_source.h"
#include "closed_loop.h"
#include "run_events.h"

namespace asv::app {
namespace {

namespace fs = std::filesystem;

fs::path TestDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("asv_closed_loop_vision_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// indoor-test1 seed 2 with --perception vision --pose vo into `out`, quiet.
ClosedLoopOptions VisionOptions(const fs::path& out) {
  ClosedLoopOptions o;
  auto sc = ResolveScenario("indoor-test1");
  EXPECT_TRUE(sc.ok()) << sc.status().message();
  if (sc.ok()) o.scenario = *sc;
  o.seed = 2;
  o.perception = PerceptionMode::kVision;
  o.pose = PoseMode::kVo;
  o.out_dir = out;
  o.print = false;
  return o;
}

ClosedLoopResult RunVision(const fs::path& out) {
  ClosedLoopOptions o = VisionOptions(out);
  // 3 s (45 camera frames, a few seconds of wall clock): the turn to face the
  // first segment, with VO, the mapping cloud and map insertion on every frame.
  o.max_sim_time_s = 3.0;
  auto r = RunClosedLoop(o);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? *r : ClosedLoopResult{};
}

TEST(ClosedLoopVision, SameSeedGivesIdenticalTrajectoriesMapAndReport) {
  const fs::path a = TestDir("a"), b = TestDir("b");
  RunVision(a);
  RunVision(b);
  EXPECT_EQ(*ReadFile(a / "trajectory_gt.tum"), *ReadFile(b / "trajectory_gt.tum"));
  EXPECT_EQ(*ReadFile(a / "trajectory_est.tum"), *ReadFile(b / "trajectory_est.tum"));
  EXPECT_EQ(*ReadFile(a / "cloud.pcd"), *ReadFile(b / "cloud.pcd"));
  auto ra = nlohmann::json::parse(*ReadFile(a / "report.json"));
  auto rb = nlohmann::json::parse(*ReadFile(b / "report.json"));
  for (const char* wall : {"wall_s", "realtime_factor", "tp_s", "tr_s", "tm_s", "tpp_s", "stage_wall_s",
                           "vo_ms_median", "vo_ms_p95"}) {
    ra.erase(wall);
    rb.erase(wall);
  }
  EXPECT_EQ(ra, rb);
  fs::remove_all(a);
  fs::remove_all(b);
}

// A 1 s camera blackout in flight (indoor-test1 seed 2, from 8 s): with the
// IMU the inertial propagation carries the pose through it (position sigma
// below VoPoseSourceOptions::max_inertial_position_sigma_m, 0.05 m), so the
// executive does not brake for it and the estimate ends the blackout within
// 0.05 m of the truth (the replay acceptance's bound for a 1 s gap). Without
// the IMU the same blackout is a degraded pose: brake and hover.
TEST(ClosedLoopVision, TheImuCarriesTheFlightThroughAShortBlackoutWithoutABrake) {
  for (const bool imu : {true, false}) {
    const fs::path out = TestDir(imu ? "blackout_imu" : "blackout_noimu");
    ClosedLoopOptions o = VisionOptions(out);
    o.imu = imu;
    o.faults.push_back(sim::SensorFault{sim::SensorFaultKind::kCameraBlackout, 8.0, 1.0});
    o.max_sim_time_s = 10.0;
    auto r = RunClosedLoop(o);
    ASSERT_TRUE(r.ok()) << r.status().message();
    const auto events = test_events::ReadEvents(out / "events.jsonl");
    const auto degraded = test_events::EventsOfType(events, "pose_degraded");
    const auto ended = test_events::EventsOfType(events, "fault_end");
    ASSERT_EQ(ended.size(), 1u);
    if (imu) {
      EXPECT_TRUE(degraded.empty()) << degraded.front().dump();
      EXPECT_LT(ended.front().value("est_error_m", 1.0), 0.05);
    } else {
      ASSERT_FALSE(degraded.empty());
      EXPECT_GE(degraded.front().value("t", 0.0), 8.0);
    }
    fs::remove_all(out);
  }
}

// wall-vi scans its brick surface (the plane x = 4.0 m) at 0.50 m on the VO
// estimate, which can bring the vehicle a few centimetres closer (seed 1 came
// to 0.461 m, where 192 px of disparity range no longer reach: f b / 0.461 m =
// 192.3 px, and the VO stayed lost). Here the rig descends 5 mm per frame
// (0.075 m/s at 15 Hz, the scan's pace) for 2 s at 0.40 m from the face
// (222 px of disparity), rendered as in a vision run. The closed loop's VO
// must keep at most 3 of the 29 frames after the first degraded and end within
// 5 mm of the truth besides the 5 mm per degraded frame that the held pose
// misses (of 0.145 m of motion); with the former 192 px range every frame is
// degraded. Why 3: at 0.40 m the view holds about two bricks, whose smooth
// faces give FAST only the mortar corners (25 to 35 features a frame), and the
// first frames re-initialise before a link reaches the 10 inliers the
// egomotion needs (2 of 29 now); the rest are tracked with 10 to 16 inliers.
struct WallTrack {
  int degraded = 0;
  double end_error_m = 0.0;
};

// max_disparity_px <= 0: the closed loop's range for wall-vi.
WallTrack TrackWallAt(double standoff_m, double max_disparity_px) {
  auto sc = ResolveScenario("wall-vi");
  EXPECT_TRUE(sc.ok()) << sc.status().message();
  render::RenderOptions ropt;
  ropt.seed = 1;
  auto renderer = render::StereoRenderer::Create(*sc, ropt);
  EXPECT_TRUE(renderer.ok()) << renderer.status().message();
  if (!renderer.ok()) return {};
  const auto pose_at = [&](int k) {
    return PoseFromYaw(Eigen::Vector3d(4.0 - standoff_m, 3.0, 1.65 - 0.005 * k), 0.0);
  };
  vision::VoPoseSourceOptions vo = ClosedLoopVoOptions(*sc, StereoRig::Default(), pose_at(0));
  if (max_disparity_px > 0) {
    vo.odometry.stereo.max_disparity_px = max_disparity_px;
    vo.odometry.circular.max_disparity_px = max_disparity_px;
  }
  vision::VoPoseSource source(StereoRig::Default(), vo);
  WallTrack out;
  constexpr int kFrames = 30;
  for (int k = 0; k < kFrames; ++k) {
    auto img = (*renderer)->Render(pose_at(k), /*with_depth=*/false);
    EXPECT_TRUE(img.ok()) << img.status().message();
    if (!img.ok()) return {};
    vision::PoseSourceInput in;
    in.t_ns = static_cast<SimTimeNs>(k) * 66'666'667;
    in.left = img->left;
    in.right = img->right;
    auto est = source.Update(in);
    EXPECT_TRUE(est.ok()) << est.status().message();
    if (!est.ok()) return {};
    if (k > 0 && est->degraded) ++out.degraded;
    if (k == kFrames - 1) out.end_error_m = (est->T_W_B.translation() - pose_at(k).translation()).norm();
  }
  return out;
}

TEST(ClosedLoopVision, DisparityRangeReachesTheMissionsNearestSurface) {
  const StereoRig rig = StereoRig::Default();
  // Inspect and GoTo missions: 192 px (0.46 m, the indoor target's wall).
  for (const char* name : {"indoor-test1", "indoor-test2"}) {
    auto sc = ResolveScenario(name);
    ASSERT_TRUE(sc.ok());
    const auto vo = ClosedLoopVoOptions(*sc, rig, Transform::Identity());
    EXPECT_EQ(vo.odometry.stereo.max_disparity_px, 192.0) << name;
    EXPECT_EQ(vo.odometry.circular.max_disparity_px, 192.0) << name;
  }
  // wall-vi scans at 0.50 m: the range reaches 0.35 m (f b / 0.35 m = 253 px, to 256).
  auto sc = ResolveScenario("wall-vi");
  ASSERT_TRUE(sc.ok());
  const auto vo = ClosedLoopVoOptions(*sc, rig, Transform::Identity());
  EXPECT_EQ(vo.odometry.stereo.max_disparity_px, 256.0);
  EXPECT_LE(rig.camera.fx * rig.baseline_m / vo.odometry.stereo.max_disparity_px, 0.35);
}

TEST(ClosedLoopVision, VoTracksTheScanSurfaceInsideTheStandoff) {
  const WallTrack ok = TrackWallAt(0.40, 0.0);
  EXPECT_LE(ok.degraded, 3);
  EXPECT_LT(ok.end_error_m, 0.005 * ok.degraded + 0.005);
  const WallTrack short_range = TrackWallAt(0.40, 192.0);
  EXPECT_GT(short_range.degraded, 20) << "a 192 px range should not reach the wall at 0.40 m";
  std::printf("wall at 0.40 m: degraded %d / 29, end error %.4f m; with 192 px: degraded %d, end error %.3f m\n",
              ok.degraded, ok.end_error_m, short_range.degraded, short_range.end_error_m);
}

}  // namespace
}  // namespace asv::app
