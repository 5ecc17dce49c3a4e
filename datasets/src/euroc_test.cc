#include "asv/datasets/euroc.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/random.h"
#include "test_util.h"

namespace asv::datasets {
namespace {

using testing::TempDir;
using testing::WriteText;

const std::string kEuroc = std::string(ASV_SHARED_DATA_DIR) + "/euroc/V1_01_first10";

// A non-trivial rig: rotated and offset left camera (the writer must carry
// T_BS of both cameras, not assume identity).
StereoRig TestRig() {
  StereoRig rig = StereoRig::Default();
  rig.camera.fx = 401.123456789;
  rig.camera.fy = 402.987654321;
  rig.camera.cx = 375.5;
  rig.camera.cy = 239.25;
  rig.baseline_m = 0.1234;
  rig.T_B_C0 = MakeTransform(ForwardCameraRotation(), Eigen::Vector3d(0.12, -0.03, 0.05)) *
               MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX())),
                             Eigen::Vector3d::Zero());
  return rig;
}

TEST(EurocWriter, WriteThenReadRoundTripsTimestampsPosesIntrinsicsAndTbs) {
  TempDir tmp;
  const StereoRig rig = TestRig();
  auto writer = EurocWriter::Create(tmp.path(), rig, 15.0);
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  RandomStream rng(7);
  std::vector<SimTimeNs> times;
  std::vector<Transform> poses;
  const cv::Size size(rig.camera.width, rig.camera.height);
  cv::Mat left(size, CV_8UC1), right(size, CV_8UC1), depth(size, CV_32FC1);
  for (int i = 0; i < 4; ++i) {
    cv::randu(left, 0, 255);
    cv::randu(right, 0, 255);
    depth.setTo(1.0 + 0.5 * i);
    depth.at<float>(0, 0) = 0.0f;  // no depth stays 0
    const SimTimeNs t = 1'403'715'273'262'142'976 + i * 66'666'667;
    const Transform T = MakeTransform(
        Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(-3, 3), Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 1).normalized())),
        Eigen::Vector3d(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(0, 5)));
    ASSERT_TRUE(writer->Add(t, left, right, depth, T).ok());
    times.push_back(t);
    poses.push_back(T);
  }
  ASSERT_TRUE(writer->Finish().ok());

  auto seq = ReadEuroc(tmp.path());
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  ASSERT_EQ(seq->frames.size(), 4u);
  ASSERT_EQ(seq->ground_truth.size(), 4u);
  ASSERT_EQ(seq->depth.size(), 4u);
  EXPECT_EQ(seq->unmatched_left, 0);
  // Numbers are printed as shortest round-trip decimals, so they come back
  // exactly; 1e-9 allows only the quaternion conversion of the rotation.
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(seq->frames[i].t_ns, times[i]);
    EXPECT_EQ(seq->ground_truth[i].t_ns, times[i]);
    EXPECT_TRUE(seq->ground_truth[i].T_W_B.matrix().isApprox(poses[i].matrix(), 1e-9))
        << seq->ground_truth[i].T_W_B.matrix() << "\nvs\n" << poses[i].matrix();
  }
  EXPECT_EQ(seq->cam0.camera.fx, rig.camera.fx);
  EXPECT_EQ(seq->cam0.camera.fy, rig.camera.fy);
  EXPECT_EQ(seq->cam0.camera.cx, rig.camera.cx);
  EXPECT_EQ(seq->cam0.camera.cy, rig.camera.cy);
  EXPECT_EQ(seq->cam1.camera.width, 752);
  EXPECT_EQ(seq->cam1.camera.height, 480);
  EXPECT_EQ(seq->cam0.rate_hz, 15.0);
  EXPECT_EQ(seq->cam0.distortion_model, "radial-tangential");
  EXPECT_LT((seq->cam0.T_B_S.matrix() - rig.T_B_C0.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((seq->cam1.T_B_S.matrix() - rig.T_B_C1().matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(seq->BaselineM(), 0.1234, 1e-12);

  // Images: identical pixels; depth back in metres at 1 mm resolution.
  cv::Mat img;
  ASSERT_TRUE(LoadGrayImage(seq->frames[3].left, &img).ok());
  EXPECT_EQ(cv::norm(img, left, cv::NORM_INF), 0.0);
  ASSERT_TRUE(LoadGrayImage(seq->frames[3].right, &img).ok());
  EXPECT_EQ(cv::norm(img, right, cv::NORM_INF), 0.0);
  cv::Mat z;
  ASSERT_TRUE(LoadDepthImage(seq->depth[3].path, &z).ok());
  EXPECT_FLOAT_EQ(z.at<float>(10, 10), 2.5f);
  EXPECT_EQ(z.at<float>(0, 0), 0.0f);
}

TEST(EurocWriter, WithoutDepthWritesNoDepthFolderAndRejectsBadFrames) {
  TempDir tmp;
  const StereoRig rig = TestRig();
  auto writer = EurocWriter::Create(tmp.path(), rig, 15.0);
  ASSERT_TRUE(writer.ok());
  const cv::Mat img(rig.camera.height, rig.camera.width, CV_8UC1, cv::Scalar(100));
  ASSERT_TRUE(writer->Add(100, img, img, cv::Mat(), Transform::Identity()).ok());
  EXPECT_FALSE(writer->Add(100, img, img, cv::Mat(), Transform::Identity()).ok());  // time must increase
  EXPECT_FALSE(writer->Add(200, img(cv::Rect(0, 0, 10, 10)), img, cv::Mat(), Transform::Identity()).ok());
  ASSERT_TRUE(writer->Finish().ok());
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "mav0" / "depth0"));
  auto seq = ReadEuroc(tmp.path() / "mav0");  // mav0 itself works too
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  EXPECT_EQ(seq->frames.size(), 1u);
  EXPECT_TRUE(seq->depth.empty());
}

// TUM-VI's EuRoC-like export has its motion capture poses in mav0/mocap0
// (no state_groundtruth_estimate0): they are the ground truth.
TEST(EurocReader, TumViMocapFolderGivesTheGroundTruth) {
  TempDir tmp;
  const StereoRig rig = TestRig();
  auto writer = EurocWriter::Create(tmp.path(), rig, 20.0);
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  const cv::Mat img(rig.camera.height, rig.camera.width, CV_8UC1, cv::Scalar(100));
  const Transform T = MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
                                    Eigen::Vector3d(1, 2, 3));
  ASSERT_TRUE(writer->Add(1'000'000'000, img, img, cv::Mat(), T).ok());
  ASSERT_TRUE(writer->Add(1'050'000'000, img, img, cv::Mat(), T).ok());
  ASSERT_TRUE(writer->Finish().ok());
  const auto mav0 = tmp.path() / "mav0";
  std::filesystem::rename(mav0 / "state_groundtruth_estimate0", mav0 / "mocap0");
  auto seq = ReadEuroc(tmp.path());
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  ASSERT_EQ(seq->ground_truth.size(), 2u);
  EXPECT_TRUE(seq->ground_truth[1].T_W_B.isApprox(T, 1e-9));
}

TEST(EurocReader, ReadsTheRealV101Files) {
  auto seq = ReadEuroc(kEuroc);
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  EXPECT_EQ(seq->format, "euroc");
  EXPECT_FALSE(seq->rectified);
  ASSERT_EQ(seq->frames.size(), 10u);
  EXPECT_EQ(seq->frames[0].t_ns, 1403715273262142976);
  EXPECT_EQ(seq->frames[9].t_ns, 1403715273712143104);
  EXPECT_EQ(seq->frames[0].left.filename(), "1403715273262142976.png");
  EXPECT_NE(seq->frames[0].left, seq->frames[0].right);
  // Values exactly as printed in cam0/sensor.yaml and cam1/sensor.yaml.
  EXPECT_DOUBLE_EQ(seq->cam0.camera.fx, 458.654);
  EXPECT_DOUBLE_EQ(seq->cam0.camera.fy, 457.296);
  EXPECT_DOUBLE_EQ(seq->cam0.camera.cx, 367.215);
  EXPECT_DOUBLE_EQ(seq->cam0.camera.cy, 248.375);
  EXPECT_DOUBLE_EQ(seq->cam1.camera.fx, 457.587);
  EXPECT_EQ(seq->cam0.camera.width, 752);
  EXPECT_EQ(seq->cam0.camera.height, 480);
  EXPECT_DOUBLE_EQ(seq->cam0.rate_hz, 20.0);
  EXPECT_EQ(seq->cam0.distortion_model, "radial-tangential");
  ASSERT_EQ(seq->cam0.distortion.size(), 4u);
  EXPECT_DOUBLE_EQ(seq->cam0.distortion[0], -0.28340811);
  EXPECT_DOUBLE_EQ(seq->cam0.distortion[3], 1.76187114e-05);
  EXPECT_DOUBLE_EQ(seq->cam1.distortion[2], -0.00010473);
  EXPECT_DOUBLE_EQ(seq->cam0.T_B_S.matrix()(0, 1), -0.999880929698);
  EXPECT_DOUBLE_EQ(seq->cam0.T_B_S.matrix()(1, 3), -0.064676986768);
  EXPECT_DOUBLE_EQ(seq->cam1.T_B_S.matrix()(1, 3), 0.0453689425024);
  // The VI-Sensor's stereo baseline is about 11 cm.
  EXPECT_NEAR(seq->BaselineM(), 0.110, 0.002);
  EXPECT_TRUE(seq->ground_truth.empty());  // the excerpt has no ground truth
  cv::Mat img;
  ASSERT_TRUE(LoadGrayImage(seq->frames[5].right, &img).ok());
  EXPECT_EQ(img.cols, 752);
  EXPECT_EQ(img.rows, 480);
  EXPECT_EQ(img.type(), CV_8UC1);
}

TEST(EurocReader, MatchesLeftAndRightByTimestampAndReportsMissingImagesPerFrame) {
  TempDir tmp;
  const StereoRig rig = TestRig();
  auto writer = EurocWriter::Create(tmp.path(), rig, 15.0);
  ASSERT_TRUE(writer.ok());
  const cv::Mat img(rig.camera.height, rig.camera.width, CV_8UC1, cv::Scalar(100));
  for (int i = 1; i <= 3; ++i) ASSERT_TRUE(writer->Add(i * 1000, img, img, cv::Mat(), Transform::Identity()).ok());
  ASSERT_TRUE(writer->Finish().ok());
  const auto mav0 = tmp.path() / "mav0";
  // cam1 lacks 2000 and has an extra 4000; frame 3000's left image is deleted.
  WriteText(mav0 / "cam1" / "data.csv", "#timestamp [ns],filename\n1000,1000.png\n3000,3000.png\n4000,4000.png\n");
  std::filesystem::remove(mav0 / "cam0" / "data" / "3000.png");
  WriteText(mav0 / "cam0" / "data" / "1000.png", "not a png");
  auto seq = ReadEuroc(tmp.path());
  ASSERT_TRUE(seq.ok()) << seq.status().ToString();
  ASSERT_EQ(seq->frames.size(), 2u);
  EXPECT_EQ(seq->frames[0].t_ns, 1000);
  EXPECT_EQ(seq->frames[1].t_ns, 3000);
  EXPECT_EQ(seq->unmatched_left, 1);
  EXPECT_EQ(seq->unmatched_right, 1);
  cv::Mat out;
  const Status corrupt = LoadGrayImage(seq->frames[0].left, &out);
  EXPECT_EQ(corrupt.code(), StatusCode::kIoError);
  EXPECT_NE(corrupt.message().find("1000.png"), std::string::npos);
  const Status missing = LoadGrayImage(seq->frames[1].left, &out);
  EXPECT_EQ(missing.code(), StatusCode::kNotFound);
  EXPECT_NE(missing.message().find("3000.png"), std::string::npos);
  EXPECT_TRUE(LoadGrayImage(seq->frames[1].right, &out).ok());
}

TEST(EurocReader, MalformedFilesGiveErrorsNamingFileAndLine) {
  TempDir tmp;
  const StereoRig rig = TestRig();
  auto writer = EurocWriter::Create(tmp.path(), rig, 15.0);
  ASSERT_TRUE(writer.ok());
  const cv::Mat img(rig.camera.height, rig.camera.width, CV_8UC1, cv::Scalar(100));
  ASSERT_TRUE(writer->Add(1000, img, img, cv::Mat(), Transform::Identity()).ok());
  ASSERT_TRUE(writer->Finish().ok());
  const auto mav0 = tmp.path() / "mav0";
  const auto csv = mav0 / "cam0" / "data.csv";
  WriteText(csv, "#timestamp [ns],filename\n1000,1000.png\nabc,2000.png\n");
  auto bad = ReadEuroc(tmp.path());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(bad.status().message().find(csv.string() + ":3:"), std::string::npos) << bad.status().message();
  WriteText(csv, "#timestamp [ns],filename\n1000,1000.png\n");

  const auto yaml = mav0 / "cam1" / "sensor.yaml";
  WriteText(yaml,
            "%YAML:1.0\nsensor_type: camera\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
            "rate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\nintrinsics: [458.6, 457.2, x, 248.3]\n"
            "distortion_model: radial-tangential\ndistortion_coefficients: [0, 0, 0, 0]\n");
  bad = ReadEuroc(tmp.path());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find(yaml.string() + ":10:"), std::string::npos) << bad.status().message();

  WriteText(yaml, "%YAML:1.0\nsensor_type: camera\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1, 0, 0]\n");
  bad = ReadEuroc(tmp.path());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find(yaml.string() + ":6:"), std::string::npos) << bad.status().message();
  EXPECT_NE(bad.status().message().find("T_BS"), std::string::npos) << bad.status().message();
  std::filesystem::remove(yaml);
  bad = ReadEuroc(tmp.path());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kNotFound);
  EXPECT_NE(bad.status().message().find("sensor.yaml"), std::string::npos);

  const auto gt = mav0 / "state_groundtruth_estimate0" / "data.csv";
  WriteText(gt, "#timestamp, p, q\n1000,0,0,0,1,0,0,0\n2000,0,0,0,2,0,0,0\n");
  auto gt_read = ReadEurocGroundTruth(gt);
  ASSERT_FALSE(gt_read.ok());
  EXPECT_NE(gt_read.status().message().find(gt.string() + ":3:"), std::string::npos) << gt_read.status().message();
  EXPECT_NE(gt_read.status().message().find("quaternion"), std::string::npos);
}

TEST(EurocReader, TheTextParsersAreWhatTheFileReadersRun) {
  const std::filesystem::path yaml_path = std::filesystem::path(kEuroc) / "mav0" / "cam0" / "sensor.yaml";
  auto from_file = ReadEurocCameraYaml(yaml_path);
  ASSERT_TRUE(from_file.ok()) << from_file.status().ToString();
  std::ifstream in(yaml_path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto from_text = ParseEurocCameraYaml(text, "cam0.yaml");
  ASSERT_TRUE(from_text.ok()) << from_text.status().ToString();
  EXPECT_DOUBLE_EQ(from_text->camera.fx, from_file->camera.fx);
  EXPECT_EQ(from_text->distortion, from_file->distortion);
  EXPECT_TRUE(from_text->T_B_S.isApprox(from_file->T_B_S, 0.0));
  auto bad_yaml = ParseEurocCameraYaml(text.substr(0, text.find("intrinsics")) + "intrinsics: [1, 2]\n", "c.yaml");
  ASSERT_FALSE(bad_yaml.ok());
  EXPECT_NE(bad_yaml.status().message().find("c.yaml:"), std::string::npos) << bad_yaml.status().message();

  auto list = ParseEurocImageCsv("#timestamp [ns],filename\n10,a.png\n\n20, b.png\n", "l.csv");
  ASSERT_TRUE(list.ok()) << list.status().ToString();
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[1].t_ns, 20);
  EXPECT_EQ((*list)[1].file_name, "b.png");
  EXPECT_EQ((*list)[1].line, 4);
  const std::pair<std::string, std::string> bad[] = {{"10,a.png\n10,b.png\n", "l.csv:2: time stamps must increase"},
                                                     {"10,../../etc/passwd\n", "l.csv:1: '../../etc/passwd' is not"},
                                                     {"-5,a.png\n", "l.csv:1: '-5' is not a time stamp"},
                                                     {"10\n", "l.csv:1: expected 'timestamp,filename'"}};
  for (const auto& [csv, message] : bad) {
    auto r = ParseEurocImageCsv(csv, "l.csv");
    ASSERT_FALSE(r.ok()) << csv;
    EXPECT_NE(r.status().message().find(message), std::string::npos) << r.status().message();
  }
}

}  // namespace
}  // namespace asv::datasets
