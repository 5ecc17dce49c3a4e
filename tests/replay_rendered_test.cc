// `asv replay` on sequences rendered by `asv render` (issue 3, acceptance 4 and
// 6, shortened for ctest; the 60 s figures are in bench/RESULTS.md):
//  4. drift on a rendered indoor-test1 flight: end-point translational drift at
//     most 1 % of the distance travelled, unaligned from the known start pose;
//  6. one second of blank frames in the middle: no crash, the gap is flagged
//     degraded, and the pose after recovery is within 0.2 m of the truth.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/pose.h"
#include "asv/core/time.h"
#include "asv/datasets/euroc.h"
#include "asv/datasets/trajectory.h"

namespace {

namespace fs = std::filesystem;

fs::path MakeTempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("asv_replay_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int RunAsv(const std::string& args, const fs::path& log) {
  const std::string cmd = "LP_NUM_THREADS=1 " + std::string(ASV_BINARY) + " " + args + " > " + log.string() +
                          ".stdout 2> " + log.string() + ".stderr";
  return std::system(cmd.c_str());
}

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

struct FrameRow {
  double t_s;
  std::string mode;
  bool degraded;
};

std::vector<FrameRow> ReadFramesCsv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<FrameRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string t, mode, deg;
    std::getline(ss, t, ',');
    std::getline(ss, mode, ',');
    std::getline(ss, deg, ',');
    rows.push_back({std::stod(t), mode, deg == "1"});
  }
  return rows;
}

// One 6 s indoor-test1 flight rendered once for both tests (rendering takes
// most of their time). Under ctest each test runs in its own process, so the
// fixture ReplayRendered.RenderSequence (tests/CMakeLists.txt) renders it once
// into ASV_REPLAY_RENDERED_DIR/seq; run directly, the binary renders it here.
class ReplayRendered : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* shared = std::getenv("ASV_REPLAY_RENDERED_DIR");
    if (shared && fs::is_directory(fs::path(shared) / "seq")) {
      dir_ = new fs::path(shared);
      owned_ = false;
      render_status_ = 0;
      return;
    }
    dir_ = new fs::path(MakeTempDir("rendered"));
    owned_ = true;
    render_status_ = RunAsv("render indoor-test1 --out " + (*dir_ / "seq").string() + " --duration 6", *dir_ / "render");
  }
  static void TearDownTestSuite() {
    if (owned_) fs::remove_all(*dir_);
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path* dir_;
  static bool owned_;
  static int render_status_;
};
fs::path* ReplayRendered::dir_ = nullptr;
bool ReplayRendered::owned_ = false;
int ReplayRendered::render_status_ = -1;

TEST_F(ReplayRendered, IndoorFlightDriftsAtMostOnePercentOfDistance) {
  ASSERT_EQ(render_status_, 0);
  const fs::path tmp = MakeTempDir("drift");
  ASSERT_EQ(RunAsv("replay " + (*dir_ / "seq").string() + " --out " + (tmp / "out").string(), tmp / "replay"), 0);
  const nlohmann::json m = ReadJson(tmp / "out" / "metrics.json");
  ASSERT_TRUE(m.contains("end_drift_pct")) << m.dump();
  // 6 s at 0.3 m/s is about 1.8 m. Drift per distance is a rate, so the 60 s
  // target of 1 % applies unchanged to the shorter flight.
  EXPECT_GT(m["path_length_m"].get<double>(), 1.0);
  EXPECT_LE(m["end_drift_pct"].get<double>(), 1.0) << m.dump();
  // Rotational drift: the 0.01 deg/m target is for 60 s flights (met there,
  // 0.0076 deg/m; bench/RESULTS.md). Over 1.8 m it is the end rotation of a
  // few keyframe links of 0.02 deg rms each (the links' measured yaw noise
  // up to 8 deg of turn), 0.011 deg/m here; 0.04 deg/m leaves room for that
  // noise and still fails the keyframe policy without the rotation rule,
  // whose links over 20 deg drift 0.053 deg/m on this flight.
  EXPECT_LE(m["rot_drift_deg_per_m"].get<double>(), 0.04) << m.dump();
  EXPECT_EQ(m["vo_failures"].get<int>(), 0);
  EXPECT_EQ(m["skipped_frames"].get<int>(), 0);
  fs::remove_all(tmp);
}

TEST_F(ReplayRendered, OneSecondOfBlankFramesIsFlaggedAndRecovered) {
  ASSERT_EQ(render_status_, 0);
  const fs::path tmp = MakeTempDir("blank");
  const fs::path seq = tmp / "seq";
  fs::copy(*dir_ / "seq", seq, fs::copy_options::recursive);
  auto read = asv::datasets::ReadEuroc(seq);
  ASSERT_TRUE(read.ok()) << read.status().message();
  const auto& frames = read->frames;
  ASSERT_GE(frames.size(), 80u);
  // Frames 40..54: one second at 15 Hz replaced by black images in both cameras.
  const int gap_begin = 40, gap_end = 55;
  const cv::Mat black = cv::Mat::zeros(480, 752, CV_8UC1);
  for (int i = gap_begin; i < gap_end; ++i) {
    ASSERT_TRUE(cv::imwrite(frames[i].left.string(), black));
    ASSERT_TRUE(cv::imwrite(frames[i].right.string(), black));
  }
  ASSERT_EQ(RunAsv("replay " + seq.string() + " --out " + (tmp / "out").string(), tmp / "replay"), 0);
  const std::vector<FrameRow> rows = ReadFramesCsv(tmp / "out" / "frames.csv");
  ASSERT_EQ(rows.size(), frames.size());
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    const bool in_gap = i >= gap_begin && i < gap_end;
    EXPECT_EQ(rows[i].degraded, in_gap) << i << " " << rows[i].mode;
  }
  // Recovery measures against the last keyframe before the gap: circular
  // tracking around the constant-velocity prediction, or descriptor
  // relocalisation when the prediction is too far off.
  EXPECT_TRUE(rows[gap_end].mode == "tracked" || rows[gap_end].mode == "relocalised") << rows[gap_end].mode;
  const nlohmann::json m = ReadJson(tmp / "out" / "metrics.json");
  EXPECT_EQ(m["vo_failures"].get<int>(), gap_end - gap_begin);

  auto est = asv::datasets::ReadTumTrajectory(tmp / "out" / "trajectory.tum");
  ASSERT_TRUE(est.ok());
  const auto& gt = read->ground_truth;
  auto truth_at = [&](double t_s) {
    for (const auto& g : gt) {
      if (std::abs(asv::NsToSeconds(g.t_ns) - t_s) < 1e-6) return g.T_W_B;
    }
    ADD_FAILURE() << "no ground truth at " << t_s;
    return asv::Transform::Identity();
  };
  // The bound: within 0.2 m of the truth after recovery, at the first
  // recovered frame and at every later one.
  for (std::size_t i = gap_end; i < est->size(); ++i) {
    const double err = (est->T_W_B[i].translation() - truth_at(est->t_s[i]).translation()).norm();
    EXPECT_LT(err, 0.2) << i;
  }
  fs::remove_all(tmp);
}

}  // namespace
