// Issue 3, acceptance 5: `asv calibrate` on OpenCV's chessboard sample pairs
// against the sample's own result, and `asv eval stereo` end to end; bad input
// exits with 2, names the file, and leaves nothing behind.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "asv/datasets/euroc.h"

#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;
const std::string kData = ASV_SHARED_DATA_DIR;

using RunResult = asv::testing::CliResult;

class StereoCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("asv_stereo_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult Run(const std::string& args) { return asv::testing::RunAsv(args); }
  fs::path dir_;
};

TEST_F(StereoCli, CalibrateMatchesOpenCvSampleFocalLengthAndStereoRms) {
  const fs::path out = dir_ / "calib";
  const RunResult r = Run("calibrate --list " + kData + "/opencv_calib/stereo_calib.xml --board 9x6 --square 0.025 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::printf("%s", r.out.c_str());
  auto cam0 = asv::datasets::ReadEurocCameraYaml(out / "cam0" / "sensor.yaml");
  auto cam1 = asv::datasets::ReadEurocCameraYaml(out / "cam1" / "sensor.yaml");
  ASSERT_TRUE(cam0.ok()) << cam0.status().ToString();
  ASSERT_TRUE(cam1.ok()) << cam1.status().ToString();
  // The OpenCV sample's own left calibration (FIX_ASPECT_RATIO): fx = 535.9157.
  EXPECT_NEAR(cam0->camera.fx, 535.9157, 0.01 * 535.9157);
  EXPECT_NEAR(cam0->camera.fx, cam0->camera.fy, 1e-6);  // fixed aspect ratio
  EXPECT_EQ(cam0->camera.width, 640);
  EXPECT_EQ(cam0->distortion_model, "radial-tangential");
  EXPECT_TRUE(cam0->T_B_S.isApprox(asv::Transform::Identity()));
  // The right camera sits to the right of the left one (+x of cam0 = body): a
  // few centimetres for this small rig.
  const Eigen::Vector3d t_B_C1 = cam1->T_B_S.translation();
  EXPECT_GT(t_B_C1.x(), 0.02);
  EXPECT_LT(t_B_C1.norm(), 0.3);
  const auto pos = r.out.find("rms stereo: ");
  ASSERT_NE(pos, std::string::npos);
  const double rms = std::stod(r.out.substr(pos + 12));
  EXPECT_LT(rms, 0.5);
}

TEST_F(StereoCli, CalibrateReportsMissingFilesWithExitCode2AndWritesNothing) {
  const fs::path out = dir_ / "calib";
  RunResult r = Run("calibrate --list " + (dir_ / "nope.xml").string() + " --board 9x6 --square 0.025 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.xml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));

  // A list naming a missing image.
  std::ofstream(dir_ / "list.xml") << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n"
                                      "\"missing_left.jpg\"\n\"missing_right.jpg\"\n</imagelist>\n</opencv_storage>\n";
  r = Run("calibrate --list " + (dir_ / "list.xml").string() + " --board 9x6 --square 0.025 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing_left.jpg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));

  // A board size that is in none of the images.
  fs::copy(kData + "/opencv_calib/left01.jpg", dir_ / "l.jpg");
  fs::copy(kData + "/opencv_calib/right01.jpg", dir_ / "r.jpg");
  std::ofstream(dir_ / "list2.xml") << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n"
                                       "\"l.jpg\"\n\"r.jpg\"\n</imagelist>\n</opencv_storage>\n";
  r = Run("calibrate --list " + (dir_ / "list2.xml").string() + " --board 5x4 --square 0.025 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("l.jpg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(StereoCli, EvalStereoReproducesTsukubaAlg117AndRunsTheSparseMatcher) {
  const std::string d = kData + "/middlebury/tsukuba/";
  RunResult r = Run("eval stereo --gt " + d + "groundtruth.png --gt-scale 16 --mask " + d +
                    "nonocc.png --disparity " + d + "alg117.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["pct_bad_1px"].get<double>(), 2.09, 0.005);

  r = Run("eval stereo --left " + d + "im3.png --right " + d + "im4.png --gt " + d +
          "groundtruth.png --gt-scale 16 --mask " + d + "nonocc.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_GE(j["matches"].get<int>(), 300);
  EXPECT_GT(j["n"].get<int>(), 0);
  EXPECT_LE(j["pct_bad_1px"].get<double>(), 3.0);

  r = Run("eval stereo --left " + d + "im3.png --right " + d + "missing.png --gt " + d +
          "groundtruth.png --gt-scale 16");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;
}

}  // namespace
