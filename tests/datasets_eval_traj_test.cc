// `asv eval traj` end to end: the command line reproduces the evo tool's
// published figures and reports bad input with exit code 2 naming file and line.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;

const std::string kTraj = std::string(ASV_SHARED_DATA_DIR) + "/trajectories/";

using RunResult = asv::testing::CliResult;

class EvalTraj : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("asv_eval_traj_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult Run(const std::string& args) { return asv::testing::RunAsv("eval traj " + args); }
  fs::path dir_;
};

// Figures from evo (../shared/data/README.md). 1e-6: see
// datasets/src/trajectory_metrics_test.cc; the JSON prints doubles in full.
TEST_F(EvalTraj, ReproducesEvoOnKitti00OrbSlam2) {
  const RunResult r = Run("--gt " + kTraj + "KITTI_00_gt.txt --est " + kTraj +
                          "KITTI_00_ORB.txt --format kitti --align se3 --rpe-delta 10 --rpe-unit m");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["alignment"], "se3");
  EXPECT_DOUBLE_EQ(j["scale"].get<double>(), 1.0);
  EXPECT_EQ(j["n_matched"], 4541);
  EXPECT_NEAR(j["ate"]["rmse"].get<double>(), 1.3034497146, 1e-6);
  EXPECT_NEAR(j["ate"]["mean"].get<double>(), 1.1569971, 1e-6);
  EXPECT_NEAR(j["ate"]["max"].get<double>(), 3.5879491, 1e-6);
  EXPECT_NEAR(j["ate"]["min"].get<double>(), 0.0693132, 1e-6);
  EXPECT_EQ(j["ate"]["n"], 4541);
  EXPECT_NEAR(j["rpe"]["rmse"].get<double>(), 0.22626134, 1e-6);
  EXPECT_EQ(j["rpe"]["n"], 353);
  // Auto-detected format (12 values a line) gives the same result.
  const RunResult autodetect = Run("--gt " + kTraj + "KITTI_00_gt.txt --est " + kTraj +
                                   "KITTI_00_ORB.txt --rpe-delta 10 --rpe-unit m");
  ASSERT_EQ(autodetect.exit_code, 0) << autodetect.err;
  EXPECT_EQ(nlohmann::json::parse(autodetect.out)["format"]["gt"], "kitti");
  EXPECT_EQ(nlohmann::json::parse(autodetect.out)["ate"], j["ate"]);
}

TEST_F(EvalTraj, TumFilesWithTimeAssociationAndSim3) {
  // Reference at 20 Hz on a circle of radius 2 m; estimate at 10 Hz, half scale,
  // shifted by 4 ms: every estimate pose associates (within 10 ms), sim3 recovers
  // scale 2 and the ATE is zero up to the printed digits (1e-12 m).
  std::ofstream gt(dir_ / "gt.tum"), est(dir_ / "est.tum");
  gt.precision(17);
  est.precision(17);
  for (int i = 0; i < 200; ++i) {
    const double t = 0.05 * i, a = 0.2 * t;
    gt << t << " " << 2 * std::cos(a) << " " << 2 * std::sin(a) << " " << 0.1 * t << " 0 0 0 1\n";
    if (i % 2 == 0) {
      est << t + 0.004 << " " << std::cos(a) << " " << std::sin(a) << " " << 0.05 * t << " 0 0 0 1\n";
    }
  }
  gt.close();
  est.close();
  const RunResult r = Run("--gt " + (dir_ / "gt.tum").string() + " --est " + (dir_ / "est.tum").string() +
                          " --format tum --align sim3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["n_matched"], 100);
  EXPECT_NEAR(j["scale"].get<double>(), 2.0, 1e-9);
  EXPECT_LT(j["ate"]["max"].get<double>(), 1e-9);
  EXPECT_EQ(j["rpe"]["n"], 99);  // consecutive pairs at delta 1 frame
}

TEST_F(EvalTraj, BadFilesExitTwoNamingFileAndLine) {
  std::ofstream(dir_ / "bad.tum") << "# t x y z qx qy qz qw\n0 0 0 0 0 0 0 1\n1 0 0 zero 0 0 0 1\n";
  const std::string bad = (dir_ / "bad.tum").string();
  RunResult r = Run("--gt " + bad + " --est " + bad + " --format tum");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad + ":3:"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  r = Run("--gt " + (dir_ / "missing.tum").string() + " --est " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.tum"), std::string::npos) << r.err;

  // KITTI ground truth against a shorter estimate: no association by index.
  std::ofstream(dir_ / "short.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n";
  r = Run("--gt " + kTraj + "KITTI_00_gt.txt --est " + (dir_ / "short.txt").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("same number of poses"), std::string::npos) << r.err;

  r = Run("--gt " + bad + " --est " + bad + " --align affine");
  EXPECT_EQ(r.exit_code, 2);

  // An RPE delta longer than the whole trajectory (3.7 km) has no pairs.
  r = Run("--gt " + kTraj + "KITTI_00_gt.txt --est " + kTraj + "KITTI_00_ORB.txt --rpe-delta 10000 --rpe-unit m");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no pose pairs"), std::string::npos) << r.err;
}

// An estimate with one repeated time stamp (as real estimators write after a
// relocalisation) is evaluated as evo evaluates it: the first pose of the
// stamp is associated, the repeat is left out and counted.
TEST_F(EvalTraj, ARepeatedEstimateStampIsDroppedNotRefused) {
  std::ofstream(dir_ / "gt.tum") << "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n3 3 0 0 0 0 0 1\n";
  std::ofstream(dir_ / "est.tum") << "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n1 5 5 5 0 0 0 1\n2 2 0 0 0 0 0 1\n"
                                     "3 3 0 0 0 0 0 1\n";
  const RunResult r = Run("--gt " + (dir_ / "gt.tum").string() + " --est " + (dir_ / "est.tum").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["n_matched"].get<int>(), 4);
  EXPECT_EQ(j["duplicate_stamps_dropped"]["est"].get<int>(), 1);
  EXPECT_NEAR(j["ate"]["rmse"].get<double>(), 0.0, 1e-9);  // the repeat (5, 5, 5) is not used
}

}  // namespace
