// Acceptance 2 and 3 of issue 3 on real EuRoC V1_01 data, through `asv replay`:
//  2. wide-baseline recovery: a two-frame EuRoC folder built from pairs 0/1 (and
//     2/3) of ../shared/data/euroc/V1_01_pairs; the relative body pose must be
//     within 3 deg and 0.10 m of groundtruth.csv (relocalisation by descriptor
//     matching against the keyframe, then P3P RANSAC and refinement);
//  3. the static sequence V1_01_first10: estimated motion below 2 cm and 0.5 deg.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "asv/core/pose.h"
#include "asv/datasets/trajectory.h"

namespace {

namespace fs = std::filesystem;

const fs::path kPairs = fs::path(ASV_SHARED_DATA_DIR) / "euroc" / "V1_01_pairs";

struct GtRow {
  long long t_ns;
  asv::Transform T_W_B;
};

// groundtruth.csv: image, timestamp_ns, p_RS_R xyz, q_RS wxyz.
std::vector<GtRow> ReadPairsGroundTruth() {
  std::ifstream in(kPairs / "groundtruth.csv");
  std::vector<GtRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string tok;
    std::vector<double> v;
    long long t = 0;
    int col = 0;
    while (std::getline(ss, tok, ',')) {
      if (col == 1) t = std::stoll(tok);
      else if (col > 1) v.push_back(std::stod(tok));
      ++col;
    }
    rows.push_back({t, asv::MakeTransform(Eigen::Quaterniond(v[3], v[4], v[5], v[6]),
                                          Eigen::Vector3d(v[0], v[1], v[2]))});
  }
  return rows;
}

fs::path MakeTempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("asv_vo_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A EuRoC folder of two frames (pairs a then b), 50 ms apart, with ground truth.
fs::path BuildTwoFrameFolder(int a, int b, const std::vector<GtRow>& gt) {
  const fs::path root = MakeTempDir("pairs" + std::to_string(a) + std::to_string(b));
  const long long t[2] = {1'000'000'000LL, 1'050'000'000LL};
  const int idx[2] = {a, b};
  for (int cam = 0; cam < 2; ++cam) {
    const fs::path cdir = root / "mav0" / ("cam" + std::to_string(cam));
    fs::create_directories(cdir / "data");
    fs::copy_file(kPairs / (cam == 0 ? "sensorLeft.yaml" : "sensorRight.yaml"), cdir / "sensor.yaml");
    std::ofstream csv(cdir / "data.csv");
    csv << "#timestamp [ns],filename\n";
    for (int k = 0; k < 2; ++k) {
      const std::string name = std::to_string(t[k]) + ".png";
      fs::copy_file(kPairs / ((cam == 0 ? "left_img_" : "right_img_") + std::to_string(idx[k]) + ".png"),
                    cdir / "data" / name);
      csv << t[k] << "," << name << "\n";
    }
  }
  const fs::path gdir = root / "mav0" / "state_groundtruth_estimate0";
  fs::create_directories(gdir);
  std::ofstream g(gdir / "data.csv");
  g.precision(12);
  g << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []\n";
  for (int k = 0; k < 2; ++k) {
    const asv::Transform& T = gt[idx[k]].T_W_B;
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d p = T.translation();
    g << t[k] << "," << p.x() << "," << p.y() << "," << p.z() << "," << q.w() << "," << q.x() << ","
      << q.y() << "," << q.z() << "\n";
  }
  return root;
}

int RunReplay(const fs::path& dataset, const fs::path& out) {
  const std::string cmd = std::string(ASV_BINARY) + " replay " + dataset.string() + " --out " + out.string() +
                          " > " + (out.string() + ".stdout") + " 2> " + (out.string() + ".stderr");
  return std::system(cmd.c_str());
}

void CheckPair(int a, int b) {
  const std::vector<GtRow> gt = ReadPairsGroundTruth();
  ASSERT_EQ(gt.size(), 4u);
  const fs::path root = BuildTwoFrameFolder(a, b, gt);
  const fs::path out = root / "out";
  ASSERT_EQ(RunReplay(root, out), 0);
  auto est = asv::datasets::ReadTumTrajectory(out / "trajectory.tum");
  ASSERT_TRUE(est.ok()) << est.status().message();
  ASSERT_EQ(est->size(), 2u);
  const asv::Transform rel_est = est->T_W_B[0].inverse() * est->T_W_B[1];
  const asv::Transform rel_gt = gt[a].T_W_B.inverse() * gt[b].T_W_B;
  const asv::Transform err = rel_gt.inverse() * rel_est;
  // The tolerance: 3 deg and 0.10 m on a 15..38 deg, 0.3..0.4 m motion.
  std::printf("pair %d/%d: rotation error %.3f deg, translation error %.4f m\n", a, b,
              asv::RadToDeg(asv::RotationAngle(err)), (rel_est.translation() - rel_gt.translation()).norm());
  EXPECT_LT(asv::RadToDeg(asv::RotationAngle(err)), 3.0);
  EXPECT_LT((rel_est.translation() - rel_gt.translation()).norm(), 0.10);
  // The first pose is the ground truth's (known start).
  EXPECT_LT((est->T_W_B[0].translation() - gt[a].T_W_B.translation()).norm(), 1e-6);
  std::ifstream mf(out / "metrics.json");
  const nlohmann::json m = nlohmann::json::parse(mf);
  EXPECT_EQ(m["frames"].get<int>(), 2);
  EXPECT_EQ(m["vo_failures"].get<int>(), 0);
  fs::remove_all(root);
}

TEST(VisionVoEuroc, ReplayRecoversTheWideBaselineMotionOfPairs0And1) { CheckPair(0, 1); }
TEST(VisionVoEuroc, ReplayRecoversTheWideBaselineMotionOfPairs2And3) { CheckPair(2, 3); }

TEST(VisionVoEuroc, StaticSequenceReportsNoMotion) {
  const fs::path data = fs::path(ASV_SHARED_DATA_DIR) / "euroc" / "V1_01_first10";
  const fs::path tmp = MakeTempDir("static");
  ASSERT_EQ(RunReplay(data, tmp / "out"), 0);
  auto est = asv::datasets::ReadTumTrajectory(tmp / "out" / "trajectory.tum");
  ASSERT_TRUE(est.ok()) << est.status().message();
  ASSERT_EQ(est->size(), 10u);
  // The vehicle stands still: every pose stays within the 2 cm / 0.5 deg
  // of the first.
  for (std::size_t i = 1; i < est->size(); ++i) {
    const asv::Transform d = est->T_W_B[0].inverse() * est->T_W_B[i];
    EXPECT_LT(d.translation().norm(), 0.02) << i;
    EXPECT_LT(asv::RadToDeg(asv::RotationAngle(d)), 0.5) << i;
  }
  fs::remove_all(tmp);
}

}  // namespace
