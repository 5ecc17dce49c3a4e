#include "asv/datasets/trajectory.h"

#include <gtest/gtest.h>

#include "asv/core/random.h"
#include "test_util.h"

namespace asv::datasets {
namespace {

using testing::TempDir;
using testing::WriteText;

Trajectory RandomTrajectory(std::uint64_t seed, int n) {
  RandomStream rng(seed);
  Trajectory t;
  double time = 1403715273.262143;  // EuRoC-like epoch seconds
  for (int i = 0; i < n; ++i) {
    time += rng.Uniform(0.01, 0.1);
    const Eigen::Vector3d axis = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    t.Add(time, MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0, M_PI), axis)),
                              Eigen::Vector3d(rng.Uniform(-50, 50), rng.Uniform(-50, 50), rng.Uniform(-5, 5))));
  }
  return t;
}

TEST(TumTrajectory, WriteThenReadRoundTrips) {
  TempDir tmp;
  const Trajectory t = RandomTrajectory(3, 50);
  const auto path = tmp.path() / "traj.tum";
  ASSERT_TRUE(WriteTumTrajectory(path, t).ok());
  auto back = ReadTumTrajectory(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), t.size());
  EXPECT_TRUE(back->has_timestamps);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(back->t_s[i], t.t_s[i]);  // shortest round-trip decimals: exact
    // Rotation through a quaternion and back: rounding only (1e-15 relative).
    EXPECT_LT((back->T_W_B[i].matrix() - t.T_W_B[i].matrix()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(TumTrajectory, ReadsCommentsAndBlankLinesAndNormalisesQuaternions) {
  TempDir tmp;
  const auto path = tmp.path() / "t.txt";
  WriteText(path, "# timestamp tx ty tz qx qy qz qw\n\n1.0 1 2 3 0 0 0 1\n  2.5\t4 5 6 0 0 0.7071068 0.7071068\n");
  auto t = ReadTumTrajectory(path);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->size(), 2u);
  EXPECT_DOUBLE_EQ(t->t_s[1], 2.5);
  EXPECT_NEAR(YawOf(t->T_W_B[1]), M_PI / 2, 1e-7);
  EXPECT_DOUBLE_EQ(t->T_W_B[1].translation().y(), 5.0);
}

TEST(TumTrajectory, MalformedLinesNameFileAndLine) {
  TempDir tmp;
  const auto path = tmp.path() / "bad.tum";
  const std::string head = "# t x y z qx qy qz qw\n1.0 1 2 3 0 0 0 1\n";
  struct Case {
    std::string line;
    std::string what;
  };
  for (const Case& c : {Case{"2.0 1 2 3 0 0 1\n", "expected 8 values"},
                        Case{"2.0 1 2 nan 0 0 0 1\n", "column 4"},
                        Case{"2.0 1 2 3 0 0 0 2\n", "quaternion norm"},
                        Case{"0.5 1 2 3 0 0 0 1\n", "must not decrease"}}) {
    WriteText(path, head + c.line);
    auto t = ReadTumTrajectory(path);
    ASSERT_FALSE(t.ok()) << c.line;
    EXPECT_EQ(t.status().code(), StatusCode::kInvalidInput);
    EXPECT_NE(t.status().message().find(path.string() + ":3:"), std::string::npos) << t.status().message();
    EXPECT_NE(t.status().message().find(c.what), std::string::npos) << t.status().message();
  }
  WriteText(path, "# only a comment\n");
  EXPECT_FALSE(ReadTumTrajectory(path).ok());
  EXPECT_EQ(ReadTumTrajectory(tmp.path() / "missing.tum").status().code(), StatusCode::kNotFound);
}

TEST(TumTrajectory, ARepeatedStampKeepsTheFirstPoseAndIsCounted) {
  TempDir tmp;
  const auto path = tmp.path() / "dup.tum";
  WriteText(path, "1.0 1 0 0 0 0 0 1\n2.0 2 0 0 0 0 0 1\n2.0 9 9 9 0 0 0 1\n3.0 3 0 0 0 0 0 1\n");
  auto t = ReadTumTrajectory(path);
  ASSERT_TRUE(t.ok()) << t.status().message();
  ASSERT_EQ(t->size(), 3u);
  EXPECT_EQ(t->duplicate_stamps_dropped, 1u);
  EXPECT_EQ(t->T_W_B[1].translation().x(), 2.0);
  EXPECT_EQ(t->t_s[2], 3.0);
}

TEST(KittiPoses, WriteThenReadRoundTripsByIndex) {
  TempDir tmp;
  const Trajectory t = RandomTrajectory(5, 20);
  const auto path = tmp.path() / "00.txt";
  ASSERT_TRUE(WriteKittiPoses(path, t).ok());
  auto back = ReadKittiPoses(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), 20u);
  EXPECT_FALSE(back->has_timestamps);
  EXPECT_EQ(back->t_s[7], 7.0);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(back->T_W_B[i].matrix(), t.T_W_B[i].matrix());
}

TEST(KittiPoses, MalformedLinesNameFileAndLine) {
  TempDir tmp;
  const auto path = tmp.path() / "00.txt";
  WriteText(path, "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
  auto t = ReadKittiPoses(path);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find(path.string() + ":2:"), std::string::npos) << t.status().message();
  WriteText(path, "1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 1 0 0 0 0 1 0\n");
  t = ReadKittiPoses(path);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find(":2: the 3 x 3 part is not a rotation"), std::string::npos)
      << t.status().message();
}

TEST(EurocTrajectory, ReadsGroundTruthCsvInSeconds) {
  TempDir tmp;
  const auto path = tmp.path() / "data.csv";
  WriteText(path,
            "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []\n"
            "1403715273262142976,0.878612,2.142470,0.947262,0.060514,-0.828459,-0.058956,-0.553641\n"
            "1403715273267142912,0.878635,2.142478,0.947286,0.060570,-0.828500,-0.058906,-0.553580\n");
  auto t = ReadEurocTrajectory(path);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->size(), 2u);
  EXPECT_NEAR(t->t_s[1] - t->t_s[0], 0.004999936, 1e-6);
  EXPECT_DOUBLE_EQ(t->T_W_B[0].translation().y(), 2.142470);
}

TEST(InterpolatePose, LinearInPositionSlerpInRotationWithTolerances) {
  std::vector<PoseStamped> poses = {{1'000'000'000, PoseFromYaw(Eigen::Vector3d(0, 0, 0), 0.0)},
                                    {1'100'000'000, PoseFromYaw(Eigen::Vector3d(1, 2, 0), 0.2)},
                                    {2'000'000'000, PoseFromYaw(Eigen::Vector3d(1, 2, 0), 0.2)}};
  auto m = InterpolatePose(poses, 1'025'000'000);
  ASSERT_TRUE(m.has_value());
  EXPECT_LT((m->translation() - Eigen::Vector3d(0.25, 0.5, 0)).norm(), 1e-12);
  EXPECT_NEAR(YawOf(*m), 0.05, 1e-12);
  auto exact = InterpolatePose(poses, 1'100'000'000);
  ASSERT_TRUE(exact.has_value());
  EXPECT_TRUE(exact->isApprox(poses[1].T_W_B));
  // Within 20 ms outside the samples: the end pose; farther: none.
  EXPECT_TRUE(InterpolatePose(poses, 985'000'000).has_value());
  EXPECT_FALSE(InterpolatePose(poses, 970'000'000).has_value());
  EXPECT_TRUE(InterpolatePose(poses, 2'015'000'000).has_value());
  EXPECT_FALSE(InterpolatePose(poses, 2'030'000'000).has_value());
  // Neighbours 0.9 s apart are more than the 0.5 s gap.
  EXPECT_FALSE(InterpolatePose(poses, 1'500'000'000).has_value());
  EXPECT_TRUE(InterpolatePose(poses, 1'500'000'000, 20'000'000, 1'000'000'000).has_value());
  EXPECT_FALSE(InterpolatePose({}, 0).has_value());
}

}  // namespace
}  // namespace asv::datasets
