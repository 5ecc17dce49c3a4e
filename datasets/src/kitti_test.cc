#include "asv/datasets/kitti.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/datasets/trajectory.h"
#include "test_util.h"

namespace asv::datasets {
namespace {

using testing::TempDir;
using testing::WriteText;

// KITTI 00's own calibration (rectified cameras 0..3; baseline 0.54 m).
const char* kCalib =
    "P0: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 0.000000000000e+00 0.000000000000e+00 "
    "7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 "
    "1.000000000000e+00 0.000000000000e+00\n"
    "P1: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.861448000000e+02 0.000000000000e+00 "
    "7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 "
    "1.000000000000e+00 0.000000000000e+00\n"
    "P2: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 4.538225000000e+01 0.000000000000e+00 "
    "7.188560000000e+02 1.852157000000e+02 -1.130887000000e-01 0.000000000000e+00 0.000000000000e+00 "
    "1.000000000000e+00 3.779761000000e-03\n"
    "P3: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.372877000000e+02 0.000000000000e+00 "
    "7.188560000000e+02 1.852157000000e+02 2.369057000000e+00 0.000000000000e+00 0.000000000000e+00 "
    "1.000000000000e+00 4.915215000000e-03\n"
    "Tr: 4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02 "
    "-7.210626507497e-03 8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02 "
    "9.999738645903e-01 4.859485810390e-04 -7.206933692422e-03 -2.921968648686e-01\n";

// Writes <root>/sequences/07 with three frames of size 64 x 32 and, optionally, poses.
std::filesystem::path WriteFixture(const std::filesystem::path& root, bool with_poses) {
  const auto seq = root / "sequences" / "07";
  std::filesystem::create_directories(seq / "image_0");
  std::filesystem::create_directories(seq / "image_1");
  for (int i = 0; i < 3; ++i) {
    const cv::Mat l(32, 64, CV_8UC1, cv::Scalar(10 * i)), r(32, 64, CV_8UC1, cv::Scalar(10 * i + 5));
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    cv::imwrite((seq / "image_0" / name).string(), l);
    cv::imwrite((seq / "image_1" / name).string(), r);
  }
  WriteText(seq / "calib.txt", kCalib);
  WriteText(seq / "times.txt", "0.000000e+00\n1.036224e-01\n2.072449e-01\n");
  if (with_poses) {
    WriteText(root / "poses" / "07.txt",
              "1 0 0 0 0 1 0 0 0 0 1 0\n"
              "1 0 0 0.1 0 1 0 0 0 0 1 0.8\n"
              "0 -1 0 0.2 1 0 0 0 0 0 1 1.7\n");
  }
  return seq;
}

TEST(KittiReader, ReadsCalibrationTimesImagesAndPoses) {
  TempDir tmp;
  const auto seq_dir = WriteFixture(tmp.path(), true);
  auto seq = ReadKittiOdometry(seq_dir);
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  EXPECT_EQ(seq->format, "kitti");
  EXPECT_TRUE(seq->rectified);
  ASSERT_EQ(seq->frames.size(), 3u);
  EXPECT_EQ(seq->frames[1].t_ns, 103'622'400);
  EXPECT_EQ(seq->frames[2].left, seq_dir / "image_0" / "000002.png");
  EXPECT_EQ(seq->frames[2].right, seq_dir / "image_1" / "000002.png");
  EXPECT_DOUBLE_EQ(seq->cam0.camera.fx, 718.856);
  EXPECT_DOUBLE_EQ(seq->cam0.camera.cx, 607.1928);
  EXPECT_DOUBLE_EQ(seq->cam0.camera.cy, 185.2157);
  EXPECT_EQ(seq->cam0.camera.width, 64);
  EXPECT_EQ(seq->cam0.camera.height, 32);
  EXPECT_EQ(seq->cam0.distortion_model, "none");
  // baseline = 386.1448 / 718.856 = 0.537165 m (KITTI's 0.54 m rig).
  EXPECT_NEAR(seq->BaselineM(), 386.1448 / 718.856, 1e-12);
  EXPECT_NEAR(seq->cam1.T_B_S.translation().x(), 0.537165, 1e-6);
  // Rate from the time stamps: 2 intervals over 0.2072449 s.
  EXPECT_NEAR(seq->cam0.rate_hz, 2.0 / 0.2072449, 1e-9);
  ASSERT_EQ(seq->ground_truth.size(), 3u);
  EXPECT_EQ(seq->ground_truth[2].t_ns, seq->frames[2].t_ns);
  EXPECT_DOUBLE_EQ(seq->ground_truth[2].T_W_B.translation().z(), 1.7);
  EXPECT_DOUBLE_EQ(seq->ground_truth[2].T_W_B.linear()(1, 0), 1.0);
  cv::Mat img;
  ASSERT_TRUE(LoadGrayImage(seq->frames[2].right, &img).ok());
  EXPECT_EQ(img.at<std::uint8_t>(0, 0), 25);
}

TEST(KittiReader, GroundTruthIsOptionalAndMustMatchTheFrameCount) {
  TempDir tmp;
  const auto seq_dir = WriteFixture(tmp.path(), false);
  auto seq = ReadKittiOdometry(seq_dir);
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  EXPECT_TRUE(seq->ground_truth.empty());
  WriteText(tmp.path() / "poses" / "07.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n");
  auto bad = ReadKittiOdometry(seq_dir);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("1 poses for 3 frames"), std::string::npos) << bad.status().message();
}

TEST(KittiReader, MalformedCalibrationAndTimesNameFileAndLine) {
  TempDir tmp;
  const auto seq_dir = WriteFixture(tmp.path(), false);
  WriteText(seq_dir / "calib.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nP1: 1 0 0 -0.5 0 1 0 0 0 0 1\n");
  auto bad = ReadKittiOdometry(seq_dir);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find((seq_dir / "calib.txt").string() + ":2:"), std::string::npos)
      << bad.status().message();
  WriteText(seq_dir / "calib.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  bad = ReadKittiOdometry(seq_dir);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("P1"), std::string::npos);
  WriteText(seq_dir / "calib.txt", kCalib);
  WriteText(seq_dir / "times.txt", "0.0\n0.1\nzero point two\n");
  bad = ReadKittiOdometry(seq_dir);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find((seq_dir / "times.txt").string() + ":3:"), std::string::npos)
      << bad.status().message();
  std::filesystem::remove_all(seq_dir / "image_1");
  bad = ReadKittiOdometry(seq_dir);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kNotFound);
}

}  // namespace
// Some releases and tools write calib.txt as bare rows (P0..P3 in order),
// and some sequences come without times.txt: the reader takes both, and a
// colour PNG is read as grey.
TEST(KittiReader, UnlabelledCalibrationRowsMissingTimesAndColourImages) {
  TempDir tmp;
  const auto seq_dir = WriteFixture(tmp.path(), true);
  std::string bare;
  const std::string calib(kCalib);
  for (std::size_t pos = 0; pos < calib.size();) {
    const std::size_t end = calib.find('\n', pos);
    const std::string row = calib.substr(pos, end - pos);
    pos = end + 1;
    if (row.rfind("Tr:", 0) != 0) bare += row.substr(row.find(':') + 2) + "\n";
  }
  WriteText(seq_dir / "calib.txt", bare);
  std::filesystem::remove(seq_dir / "times.txt");
  cv::imwrite((seq_dir / "image_0" / "000001.png").string(), cv::Mat(32, 64, CV_8UC3, cv::Scalar(10, 10, 10)));
  auto seq = ReadKittiOdometry(seq_dir);
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  EXPECT_TRUE(seq->times_assumed);
  ASSERT_EQ(seq->frames.size(), 3u);
  EXPECT_EQ(seq->frames[2].t_ns, 200'000'000);  // 10 Hz
  EXPECT_NEAR(seq->BaselineM(), 386.1448 / 718.856, 1e-9);
  ASSERT_EQ(seq->ground_truth.size(), 3u);
  cv::Mat grey;
  ASSERT_TRUE(LoadGrayImage(seq->frames[1].left, &grey).ok());
  EXPECT_EQ(grey.type(), CV_8UC1);

  // Labelled and unlabelled rows mixed, or a fifth bare row: refused, naming the line.
  WriteText(seq_dir / "calib.txt", std::string(kCalib).substr(0, std::string(kCalib).find("P2:")) +
                                       bare.substr(0, bare.find('\n') + 1));
  auto mixed = ReadKittiCalibration(seq_dir / "calib.txt");
  ASSERT_FALSE(mixed.ok());
  EXPECT_NE(mixed.status().message().find("calib.txt:3:"), std::string::npos) << mixed.status().message();
  WriteText(seq_dir / "calib.txt", bare + bare.substr(0, bare.find('\n') + 1));
  auto five = ReadKittiCalibration(seq_dir / "calib.txt");
  ASSERT_FALSE(five.ok());
  EXPECT_NE(five.status().message().find("calib.txt:5:"), std::string::npos) << five.status().message();
}

}  // namespace asv::datasets
