// The replay pipeline (app/src/replay_pipeline.h) in-process on a rendered
// indoor-test1 flight with a simulated IMU (imu_from_flight.h) written as
// mav0/imu0: with and without the IMU, a one-second black gap bridged by the
// inertial propagation, the frames.csv status column, bad options and IMU files.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/scenario_catalog.h"
#include "asv/datasets/euroc.h"
#include "asv/datasets/euroc_imu.h"
#include "asv/datasets/trajectory.h"
#include "cli_runner.h"
#include "imu_from_flight.h"
#include "replay_pipeline.h"

namespace {

namespace fs = std::filesystem;
using asv::app::ReplayOptions;
using asv::app::ReplayStatus;
using asv::app::RunReplayPipeline;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("asv_replay_pipeline_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> StatusColumn(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    out.push_back(line.substr(line.rfind(',') + 1));
  }
  return out;
}

// Writes mav0/imu0 for a sequence `asv render` made of indoor-test1's default flight.
asv::Status WriteImu(const fs::path& seq, double duration_s, std::uint64_t seed) {
  auto sc = asv::ResolveScenario("indoor-test1");
  if (!sc.ok()) return sc.status();
  asv::testing::SimulatedImuOptions o;
  o.seed = seed;
  auto imu = asv::testing::ImuFromDefaultFlight(*sc, duration_s, o);
  if (!imu.ok()) return imu.status();
  return asv::datasets::WriteEurocImu(seq, *imu, o.noise);
}

class ReplayPipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(TempDir("seq"));
    const auto r = asv::testing::RunAsv("render indoor-test1 --out " + (*dir_ / "seq").string() + " --duration 6");
    render_ok_ = r.exit_code == 0;
    if (render_ok_) imu_ok_ = WriteImu(*dir_ / "seq", 6.0, 1).ok();
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static ReplayOptions Options(const fs::path& seq, const fs::path& out, bool use_imu) {
    ReplayOptions o;
    o.dataset = seq.string();
    o.out = out.string();
    o.use_imu = use_imu;
    return o;
  }
  static fs::path* dir_;
  static bool render_ok_, imu_ok_;
};
fs::path* ReplayPipeline::dir_ = nullptr;
bool ReplayPipeline::render_ok_ = false;
bool ReplayPipeline::imu_ok_ = false;

TEST_F(ReplayPipeline, SimulatedImuMatchesTheRenderedGroundTruth) {
  ASSERT_TRUE(render_ok_ && imu_ok_);
  // The IMU's flight must be the rendered one: integrate the noise-free
  // readings from the first ground-truth pose and compare over 1 s.
  auto seq = asv::datasets::ReadEuroc(*dir_ / "seq");
  ASSERT_TRUE(seq.ok());
  auto sc = asv::ResolveScenario("indoor-test1");
  ASSERT_TRUE(sc.ok());
  asv::testing::SimulatedImuOptions o;
  o.noisy = false;
  auto imu = asv::testing::ImuFromDefaultFlight(*sc, 6.0, o);
  ASSERT_TRUE(imu.ok());
  const auto& gt = seq->ground_truth;
  ASSERT_GE(gt.size(), 20u);
  const auto T0 = asv::datasets::InterpolatePose(gt, (*imu)[0].t - 5'000'000);
  const auto T1 = asv::datasets::InterpolatePose(gt, (*imu)[0].t);
  ASSERT_TRUE(T0 && T1);
  Eigen::Vector3d p = T1->translation(), v = (T1->translation() - T0->translation()) / 0.005;
  Eigen::Matrix3d R = T1->linear();
  const Eigen::Vector3d g(0, 0, -asv::kGravityMps2);
  for (std::size_t k = 1; k < imu->size() && (*imu)[k].t <= 1'000'000'000; ++k) {
    const double dt = asv::NsToSeconds((*imu)[k].t - (*imu)[k - 1].t);
    const Eigen::Vector3d a = R * (*imu)[k].accel_B + g;
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    R = R * asv::vision::QuatExp((*imu)[k].gyro_B * dt).toRotationMatrix();
    if ((*imu)[k].t % 200'000'000 == 0) {
      const auto T = asv::datasets::InterpolatePose(gt, (*imu)[k].t);
      ASSERT_TRUE(T.has_value());
      // The 15 Hz ground truth is interpolated linearly between frames: 1 cm.
      EXPECT_LT((T->translation() - p).norm(), 0.01) << (*imu)[k].t;
    }
  }
}

TEST_F(ReplayPipeline, WithAndWithoutImu) {
  ASSERT_TRUE(render_ok_ && imu_ok_);
  const fs::path tmp = TempDir("both");
  const auto with = RunReplayPipeline(Options(*dir_ / "seq", tmp / "imu", true));
  ASSERT_EQ(with.status, ReplayStatus::kCompleted) << with.error.message();
  const auto without = RunReplayPipeline(Options(*dir_ / "seq", tmp / "no-imu", false));
  ASSERT_EQ(without.status, ReplayStatus::kCompleted) << without.error.message();
  EXPECT_TRUE(with.used_imu);
  EXPECT_FALSE(without.used_imu);
  EXPECT_GT(with.metrics["imu_samples"].get<int>(), 1000);
  // Drift per distance on the 1.8 m flight: the 1 % bound of the VO alone
  // holds with the IMU too.
  EXPECT_LE(with.metrics["end_drift_pct"].get<double>(), 1.0) << with.metrics.dump();
  EXPECT_LE(without.metrics["end_drift_pct"].get<double>(), 1.0) << without.metrics.dump();
  EXPECT_EQ(with.metrics["vo_failures"].get<int>(), 0);
  // Every frame after the first is tracked (the first initialises).
  const auto status = StatusColumn(tmp / "imu" / "frames.csv");
  ASSERT_EQ(status.size(), static_cast<std::size_t>(with.frames));
  EXPECT_EQ(status[0], "initialised");
  for (std::size_t i = 1; i < status.size(); ++i) EXPECT_TRUE(status[i] == "tracked" || status[i] == "relocalised") << i;

  // Without the IMU the pipeline is the one of a sequence without imu0.
  const fs::path seq_no_imu = tmp / "seq-no-imu";
  fs::copy(*dir_ / "seq", seq_no_imu, fs::copy_options::recursive);
  fs::remove_all(seq_no_imu / "mav0" / "imu0");
  const auto plain = RunReplayPipeline(Options(seq_no_imu, tmp / "plain", true));
  ASSERT_EQ(plain.status, ReplayStatus::kCompleted);
  EXPECT_FALSE(plain.used_imu);
  EXPECT_EQ(asv::testing::Slurp(tmp / "plain" / "trajectory.tum"),
            asv::testing::Slurp(tmp / "no-imu" / "trajectory.tum"));
  fs::remove_all(tmp);
}

TEST_F(ReplayPipeline, OneSecondBlackGapIsBridgedByTheImu) {
  ASSERT_TRUE(render_ok_ && imu_ok_);
  const fs::path tmp = TempDir("gap");
  const fs::path seq = tmp / "seq";
  fs::copy(*dir_ / "seq", seq, fs::copy_options::recursive);
  auto read = asv::datasets::ReadEuroc(seq);
  ASSERT_TRUE(read.ok());
  const auto& frames = read->frames;
  ASSERT_GE(frames.size(), 80u);
  const int gap_begin = 40, gap_end = 55;  // one second at 15 Hz
  const cv::Mat black = cv::Mat::zeros(480, 752, CV_8UC1);
  for (int i = gap_begin; i < gap_end; ++i) {
    ASSERT_TRUE(cv::imwrite(frames[i].left.string(), black));
    ASSERT_TRUE(cv::imwrite(frames[i].right.string(), black));
  }
  const auto r = RunReplayPipeline(Options(seq, tmp / "out", true));
  ASSERT_EQ(r.status, ReplayStatus::kCompleted) << r.error.message();
  const auto status = StatusColumn(tmp / "out" / "frames.csv");
  ASSERT_EQ(status.size(), frames.size());
  for (int i = gap_begin; i < gap_end; ++i) EXPECT_EQ(status[i], "inertial") << i;
  EXPECT_TRUE(status[gap_end] == "tracked" || status[gap_end] == "relocalised") << status[gap_end];
  EXPECT_EQ(r.metrics["vo_failures"].get<int>(), gap_end - gap_begin);
  EXPECT_EQ(r.metrics["inertial_frames"].get<int>(), gap_end - gap_begin);
  EXPECT_EQ(r.metrics["status_counts"]["inertial"].get<int>(), gap_end - gap_begin);
  // The estimate at the last black frame, before VO returns: the IMU alone
  // over 1 s, within 5 cm of the truth.
  const auto truth = asv::datasets::InterpolatePose(read->ground_truth, frames[gap_end - 1].t_ns);
  ASSERT_TRUE(truth.has_value());
  const double err = (r.trajectory.T_W_B[gap_end - 1].translation() - truth->translation()).norm();
  const auto before = asv::datasets::InterpolatePose(read->ground_truth, frames[gap_begin - 1].t_ns);
  const double err_before = (r.trajectory.T_W_B[gap_begin - 1].translation() - before->translation()).norm();
  EXPECT_LT(err - err_before, 0.05) << "before " << err_before << " end of gap " << err;
  EXPECT_LT(err, 0.06);
  fs::remove_all(tmp);
}

TEST(ReplayPipelineOptions, ValidateAndBadImuFiles) {
  ReplayOptions o;
  EXPECT_FALSE(o.Validate().ok());  // no dataset, no out
  o.dataset = "x";
  o.out = "y";
  EXPECT_TRUE(o.Validate().ok());
  o.format = "tum";
  EXPECT_FALSE(o.Validate().ok());
  o.format = "euroc";
  o.window_keyframes = 1;
  EXPECT_FALSE(o.Validate().ok());
  o.window_keyframes = -1;
  o.max_frames = -1;
  EXPECT_FALSE(o.Validate().ok());
  const auto r = RunReplayPipeline(o);
  EXPECT_EQ(r.status, ReplayStatus::kInvalidInput);
  EXPECT_EQ(r.error.code(), asv::StatusCode::kInvalidInput);
}

TEST_F(ReplayPipeline, MalformedImuCsvIsBadInputNamingTheLine) {
  ASSERT_TRUE(render_ok_);
  const fs::path tmp = TempDir("badimu");
  const fs::path seq = tmp / "seq";
  fs::copy(*dir_ / "seq", seq, fs::copy_options::recursive);
  std::ofstream(seq / "mav0" / "imu0" / "data.csv", std::ios::app) << "12,0,0\n";
  auto o = Options(seq, tmp / "out", true);
  const auto r = RunReplayPipeline(o);
  EXPECT_EQ(r.status, ReplayStatus::kInvalidInput);
  EXPECT_NE(r.error.message().find("imu0/data.csv:"), std::string::npos) << r.error.message();
  EXPECT_FALSE(fs::exists(tmp / "out"));
  // --no-imu ignores the file.
  o.use_imu = false;
  EXPECT_EQ(RunReplayPipeline(o).status, ReplayStatus::kCompleted);
  fs::remove_all(tmp);
}

// Not a test: writes mav0/imu0 into the rendered sequence named by
// ASV_IMU_SEQUENCE (duration ASV_IMU_DURATION_S, default 60) for the
// measurements in bench/RESULTS.md. Run with --gtest_also_run_disabled_tests.
TEST(ReplayPipelineTool, DISABLED_WriteSimulatedImu) {
  const char* seq = std::getenv("ASV_IMU_SEQUENCE");
  ASSERT_NE(seq, nullptr);
  const char* dur = std::getenv("ASV_IMU_DURATION_S");
  const asv::Status s = WriteImu(seq, dur ? std::atof(dur) : 60.0, 1);
  ASSERT_TRUE(s.ok()) << s.message();
}

}  // namespace
