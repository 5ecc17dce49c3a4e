// Golden camera frames of the default closed-loop run (issue 7, acceptance 5):
// `asv run` on indoor-test1, seed 1 (oracle perception, mocap pose, the
// defaults) keeps the left camera image at fixed simulated times, and each is
// compared with tests/golden/closed_loop/indoor-test1_seed1_t<ms>.png. The
// frames depend on the whole loop (plan, trajectory, controllers, dynamics) as
// well as the renderer, so a change of any of them that moves the vehicle
// shows here. Pass: PSNR >= 40 dB and at most 0.1 % of the pixels off by more
// than 8 grey levels, as in RenderGolden: the same build reproduces the run bit
// for bit (determinism, acceptance 5), and the margin absorbs last-bit
// differences of another llvmpipe / compiler, but not a pose that moved by a
// pixel's worth (about 1 mm at 1 m for a 752-pixel, 50 deg camera).
// The run stops just after the last golden time. Regenerate on purpose with
// ASV_UPDATE_GOLDEN=1 (tests/golden/README.md).
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/scenario_catalog.h"
#include "closed_loop.h"

namespace asv::app {
namespace {

namespace fs = std::filesystem;

// PSNR (dB) of a against b, 8-bit images of one size.
double Psnr(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  diff.convertTo(diff, CV_64F);
  const double mse = cv::mean(diff.mul(diff))[0];
  return mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : 99.0;
}

// Fraction of the pixels of a and b (8-bit, one size) that differ by more than `levels`.
double FractionOff(const cv::Mat& a, const cv::Mat& b, int levels) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::countNonZero(diff > levels) / static_cast<double>(diff.total());
}

TEST(ClosedLoopGoldenFrames, DefaultRunCameraFramesMatchTheGoldenImages) {
  // Early in the first path (near the start, facing crate_a) and twice in
  // flight across the room (the run lasts about 40 s).
  const std::vector<double> times_s = {2.0, 12.0, 24.0};
  auto sc = ResolveScenario("indoor-test1");
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  ClosedLoopOptions o;
  o.scenario = *sc;
  o.seed = 1;
  o.out_dir = fs::temp_directory_path() / ("asv_closed_loop_golden_" + std::to_string(::getpid()));
  fs::remove_all(o.out_dir);
  o.print = false;
  o.capture_times_s = times_s;
  o.max_sim_time_s = times_s.back() + 0.1;
  auto r = RunClosedLoop(o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->frames.size(), times_s.size());
  for (size_t i = 0; i < times_s.size(); ++i) {
    // The first camera tick at or after the time: within one 15 Hz period.
    EXPECT_GE(r->frames[i].t_s, times_s[i] - 1e-9);
    EXPECT_LT(r->frames[i].t_s, times_s[i] + 1.0 / 15.0 + 1e-9);
    EXPECT_TRUE(fs::exists(o.out_dir / "frames" / fmt::format("left_{:06d}.png", std::llround(r->frames[i].t_s * 1e3))));
  }
  // The vehicle moves between the frames, or the test would not see the loop:
  // most pixels change by more than the tolerance below.
  EXPECT_GT(FractionOff(r->frames[0].left, r->frames[2].left, 8), 0.5);

  const bool update = std::getenv("ASV_UPDATE_GOLDEN") != nullptr;
  const fs::path dir = fs::path(ASV_SOURCE_DIR) / "tests" / "golden" / "closed_loop";
  for (size_t i = 0; i < times_s.size(); ++i) {
    const cv::Mat& img = r->frames[i].left;
    const fs::path file = dir / fmt::format("indoor-test1_seed1_t{:05d}.png", std::llround(times_s[i] * 1e3));
    if (update) {
      fs::create_directories(dir);
      ASSERT_TRUE(cv::imwrite(file.string(), img)) << file;
      continue;
    }
    const cv::Mat golden = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(golden.empty()) << "missing golden " << file << " (ASV_UPDATE_GOLDEN=1 writes it)";
    ASSERT_EQ(golden.type(), CV_8UC1);
    ASSERT_EQ(golden.size(), img.size());
    // A textured view of the room, or the comparison proves nothing.
    cv::Scalar mean, stddev;
    cv::meanStdDev(golden, mean, stddev);
    EXPECT_GT(mean[0], 40.0) << file;
    EXPECT_GT(stddev[0], 10.0) << file;
    EXPECT_GE(Psnr(img, golden), 40.0) << file;
    EXPECT_LE(FractionOff(img, golden, 8), 0.001) << file;
  }
  fs::remove_all(o.out_dir);
  if (update) GTEST_SKIP() << "golden frames written to " << dir;
}

}  // namespace
}  // namespace asv::app
