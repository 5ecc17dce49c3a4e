#include "asv/datasets/trajectory_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "asv/core/random.h"

namespace asv::datasets {
namespace {

const std::string kTrajDir = std::string(ASV_SHARED_DATA_DIR) + "/trajectories/";

// A smooth 3D loop with changing orientation, sampled at 10 Hz.
Trajectory MakeLoop(int n) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double s = 0.1 * i;
    const Eigen::Vector3d p(3.0 * std::cos(0.3 * s), 2.0 * std::sin(0.3 * s), 0.5 * std::sin(0.7 * s));
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * s, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.1 * std::sin(s), Eigen::Vector3d::UnitX()));
    t.Add(s, MakeTransform(q, p));
  }
  return t;
}

Trajectory Transformed(const Trajectory& in, const Transform& T, double scale) {
  Trajectory out = in;
  for (auto& pose : out.T_W_B) {
    Transform p = Transform::Identity();
    p.linear() = T.linear() * pose.linear();
    p.translation() = scale * (T.linear() * pose.translation()) + T.translation();
    pose = p;
  }
  return out;
}

// evo's published figures for ORB-SLAM2 on KITTI 00 (../shared/data/README.md):
// `evo_ape kitti KITTI_00_gt.txt KITTI_00_ORB.txt -a` and
// `evo_rpe kitti ... --delta 10 --delta_unit m`. The figures are printed with
// 7 to 10 digits, so 1e-6 is the agreement the issue asks for and the printing
// allows; it is far below any real algorithmic difference (a different pair
// selection or alignment changes them in the 3rd digit).
TEST(TrajectoryMetrics, ReproducesEvoApeAndRpeOnKitti00OrbSlam2) {
  auto gt = ReadKittiPoses(kTrajDir + "KITTI_00_gt.txt");
  auto est = ReadKittiPoses(kTrajDir + "KITTI_00_ORB.txt");
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  ASSERT_EQ(gt->size(), 4541u);
  TrajectoryEvalOptions o;
  o.alignment = Alignment::kSe3;
  o.rpe.delta = 10.0;
  o.rpe.unit = RpeUnit::kMeters;
  auto ev = EvaluateTrajectory(*gt, *est, o);
  ASSERT_TRUE(ev.ok()) << ev.status().ToString();
  EXPECT_EQ(ev->n_matched, 4541u);
  EXPECT_NEAR(ev->ate_m.rmse, 1.3034497146, 1e-6);
  EXPECT_NEAR(ev->ate_m.mean, 1.1569971, 1e-6);
  EXPECT_NEAR(ev->ate_m.max, 3.5879491, 1e-6);
  EXPECT_NEAR(ev->ate_m.min, 0.0693132, 1e-6);
  EXPECT_EQ(ev->ate_m.n, 4541u);
  EXPECT_DOUBLE_EQ(ev->T_ref_est.scale, 1.0);
  ASSERT_TRUE(ev->has_rpe);
  EXPECT_EQ(ev->rpe.trans_m.n, 353u);
  EXPECT_NEAR(ev->rpe.trans_m.rmse, 0.22626134, 1e-6);

  // evo's RPE takes no alignment: the unaligned estimate gives the same figure
  // (a rigid motion of the whole estimate leaves relative poses unchanged).
  o.alignment = Alignment::kNone;
  auto raw = EvaluateTrajectory(*gt, *est, o);
  ASSERT_TRUE(raw.ok());
  EXPECT_NEAR(raw->rpe.trans_m.rmse, 0.22626134, 1e-6);
  EXPECT_GT(raw->ate_m.rmse, ev->ate_m.rmse);  // alignment minimises the ATE
}

TEST(TrajectoryMetrics, PureTranslationOffsetGivesZeroAteAfterSe3Alignment) {
  const Trajectory ref = MakeLoop(200);
  const Trajectory est = Transformed(ref, MakeTransform(Eigen::Quaterniond::Identity(), {1.5, -2.0, 0.7}), 1.0);
  TrajectoryEvalOptions o;
  o.rpe.delta = 5;
  auto ev = EvaluateTrajectory(ref, est, o);
  ASSERT_TRUE(ev.ok()) << ev.status().ToString();
  // Exact up to rounding of coordinates of a few metres (1e-15 relative).
  EXPECT_LT(ev->ate_m.max, 1e-9);
  EXPECT_LT(ev->rpe.trans_m.max, 1e-9);
  EXPECT_NEAR(ev->T_ref_est.t.x(), -1.5, 1e-9);
  // Without alignment the ATE is the offset itself, on every pose.
  o.alignment = Alignment::kNone;
  auto raw = EvaluateTrajectory(ref, est, o);
  ASSERT_TRUE(raw.ok());
  const double offset = Eigen::Vector3d(1.5, -2.0, 0.7).norm();
  EXPECT_NEAR(raw->ate_m.min, offset, 1e-9);
  EXPECT_NEAR(raw->ate_m.max, offset, 1e-9);
}

TEST(TrajectoryMetrics, Sim3RecoversAKnownScaleAndRotationOverSeededNoise) {
  const Trajectory ref = MakeLoop(300);
  const Transform T = MakeTransform(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 3).normalized())), {4.0, -1.0, 2.0});
  const double scale = 0.37;  // est = scale-ambiguous monocular-like copy
  // The estimate maps into the reference by x_ref = T^-1 (x_est): build est from ref.
  Trajectory est = Transformed(ref, T, scale);
  RandomStream rng(42);
  for (auto& pose : est.T_W_B) {
    pose.translation() += Eigen::Vector3d(rng.Normal(0, 1e-3), rng.Normal(0, 1e-3), rng.Normal(0, 1e-3));
  }
  TrajectoryEvalOptions o;
  o.alignment = Alignment::kSim3;
  o.rpe.delta = 10;
  auto ev = EvaluateTrajectory(ref, est, o);
  ASSERT_TRUE(ev.ok()) << ev.status().ToString();
  // 1 mm noise on est positions of ~1 m spread (after scale) moves the
  // least-squares scale by about 1e-3 / (spread * sqrt(n)) ~ 1e-4 relative.
  EXPECT_NEAR(ev->T_ref_est.scale, 1.0 / scale, 1e-3 / scale);
  // Residual ATE: the noise scaled back to the reference, 1e-3 / 0.37 * sqrt(3) ~ 4.7 mm rms.
  EXPECT_LT(ev->ate_m.rmse, 8e-3);
  EXPECT_GT(ev->ate_m.rmse, 2e-3);
  // se3 cannot absorb the scale: large ATE.
  o.alignment = Alignment::kSe3;
  auto se3 = EvaluateTrajectory(ref, est, o);
  ASSERT_TRUE(se3.ok());
  EXPECT_GT(se3->ate_m.rmse, 0.5);
  EXPECT_DOUBLE_EQ(se3->T_ref_est.scale, 1.0);
}

TEST(TrajectoryMetrics, RpeOfAConstantDriftIsTheDriftPerPair) {
  // Reference: straight line along x at 1 m per pose. Estimate: 2 % longer steps.
  Trajectory ref, est;
  for (int i = 0; i <= 100; ++i) {
    ref.Add(i, MakeTransform(Eigen::Quaterniond::Identity(), {1.0 * i, 0, 0}));
    est.Add(i, MakeTransform(Eigen::Quaterniond::Identity(), {1.02 * i, 0, 0}));
  }
  RpeOptions o;
  o.unit = RpeUnit::kFrames;
  o.delta = 10;
  auto rpe = ComputeRpe(ref.T_W_B, est.T_W_B, o);
  ASSERT_TRUE(rpe.ok()) << rpe.status().ToString();
  // Frames 0, 10, ..., 100: 10 consecutive pairs, each 10 m with 0.2 m error.
  EXPECT_EQ(rpe->trans_m.n, 10u);
  EXPECT_NEAR(rpe->trans_m.min, 0.2, 1e-9);
  EXPECT_NEAR(rpe->trans_m.max, 0.2, 1e-9);
  EXPECT_NEAR(rpe->trans_pct.mean, 2.0, 1e-9);
  EXPECT_NEAR(rpe->rot_deg.max, 0.0, 1e-6);

  // Metres along the estimate: the path reaches 10 m first at pose 10
  // (10 * 1.02 = 10.2 m), then every 10 poses again: ids 10, 20, ..., 100.
  o.unit = RpeUnit::kMeters;
  o.delta = 10.0;
  auto by_m = ComputeRpe(ref.T_W_B, est.T_W_B, o);
  ASSERT_TRUE(by_m.ok());
  EXPECT_EQ(by_m->trans_m.n, 9u);
  EXPECT_EQ(by_m->pairs.front(), std::make_pair(std::size_t{10}, std::size_t{20}));
  EXPECT_NEAR(by_m->trans_m.rmse, 0.2, 1e-9);
  // Along the reference the first id is also pose 10 (exactly 10 m).
  o.pairs_from_reference = true;
  auto by_ref = ComputeRpe(ref.T_W_B, est.T_W_B, o);
  ASSERT_TRUE(by_ref.ok());
  EXPECT_EQ(by_ref->trans_m.n, 9u);

  // A constant yaw drift of 0.5 deg per step: rotation error 5 deg per 10 frames.
  Trajectory yaw = ref;
  for (int i = 0; i <= 100; ++i) yaw.T_W_B[i] = PoseFromYaw(ref.T_W_B[i].translation(), DegToRad(0.5 * i));
  o = RpeOptions{};
  o.delta = 10;
  auto rot = ComputeRpe(ref.T_W_B, yaw.T_W_B, o);
  ASSERT_TRUE(rot.ok());
  EXPECT_NEAR(rot->rot_deg.mean, 5.0, 1e-6);
}

TEST(TrajectoryMetrics, AssociatesByNearestTimeWithinTheLimit) {
  Trajectory ref, est;
  for (int i = 0; i < 100; ++i) ref.Add(0.01 * i, Transform::Identity());  // 100 Hz
  for (int i = 0; i < 10; ++i) est.Add(0.1 * i + 0.003, Transform::Identity());  // 10 Hz, 3 ms late
  auto a = AssociateTrajectories(ref, est, 0.004);
  ASSERT_TRUE(a.ok());
  ASSERT_EQ(a->size(), 10u);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(a->est_index[k], k);
    EXPECT_EQ(a->ref_index[k], 10 * k);
  }
  // 3 ms late does not pass a 2 ms limit.
  EXPECT_FALSE(AssociateTrajectories(ref, est, 0.002).ok());
  // Without time stamps, pairing is by index and needs equal lengths.
  ref.has_timestamps = false;
  auto bad = AssociateTrajectories(ref, est, 0.01);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("same number of poses"), std::string::npos);
}

TEST(TrajectoryMetrics, StatisticsFollowNumpyConventions) {
  const ErrorStats s = ComputeErrorStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(s.median, 2.5);  // even count: mean of the middle two
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population deviation
}

TEST(TrajectoryMetrics, RejectsDegenerateInput) {
  Trajectory one;
  one.Add(0.0, Transform::Identity());
  TrajectoryEvalOptions o;
  EXPECT_FALSE(EvaluateTrajectory(one, one, o).ok());  // too few poses to align
  o.rpe.delta = 2.5;  // frames must be an integer
  EXPECT_FALSE(o.Validate().ok());
  const Trajectory ref = MakeLoop(20);
  TrajectoryEvalOptions far;
  far.rpe.delta = 1000;  // no pair reaches 1000 frames: ATE still, no RPE
  auto ev = EvaluateTrajectory(ref, ref, far);
  ASSERT_TRUE(ev.ok()) << ev.status().ToString();
  EXPECT_EQ(ev->ate_m.n, 20u);
  EXPECT_FALSE(ev->has_rpe);
  EXPECT_NE(ev->rpe_status.message().find("no pose pairs"), std::string::npos);
}

}  // namespace
// A straight drive along x in steps of step_m; the estimate's translation
// scaled by `scale` and its yaw drifting by yaw_rad_per_m.
std::pair<std::vector<Transform>, std::vector<Transform>> StraightDrive(int n, double step_m, double scale,
                                                                        double yaw_rad_per_m) {
  std::vector<Transform> ref, est;
  for (int i = 0; i < n; ++i) {
    const double x = step_m * i;
    ref.push_back(MakeTransform(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, 0, 0)));
    est.push_back(MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad_per_m * x, Eigen::Vector3d::UnitZ())),
                                Eigen::Vector3d(scale * x, 0, 0)));
  }
  return {ref, est};
}

TEST(KittiSegmentErrors, AScaleErrorOfTwoPercentIsTwoPercentOverTheBenchmarksLengths) {
  // 249 m in 1 m steps: the 100 and 200 m segments fit. A segment ends at the
  // first frame beyond L (the devkit's rule), 1 m past it here, so the error
  // per metre of L is 2 % * (L + 1) / L: between 2.0 and 2.02 %.
  const auto [ref, est] = StraightDrive(250, 1.0, 1.02, 0.0);
  const KittiSegmentErrors e = ComputeKittiSegmentErrors(ref, est);
  EXPECT_EQ(e.lengths_m, (std::vector<double>{100, 200, 300, 400, 500, 600, 700, 800}));
  EXPECT_EQ(e.segments, (250u - 101u) + (250u - 201u));
  EXPECT_GT(e.t_rel_pct, 2.0);
  EXPECT_LT(e.t_rel_pct, 2.02);
  EXPECT_NEAR(e.r_rel_deg_per_100m, 0.0, 1e-9);
}

TEST(KittiSegmentErrors, ShortSequencesUseTenMetreSegmentsFromEveryFrame) {
  // 59.5 m in 0.5 m steps: 10 m segments end 10.5 m on, so the frames 0..98
  // start one (99 segments); a yaw drift of 0.01 rad/m gives 0.105 rad per
  // segment, 0.0105 rad per metre of L.
  const auto [ref, est] = StraightDrive(120, 0.5, 1.0, 0.01);
  const KittiSegmentErrors e = ComputeKittiSegmentErrors(ref, est);
  EXPECT_EQ(e.lengths_m, std::vector<double>{10.0});
  EXPECT_EQ(e.segments, 99u);
  EXPECT_NEAR(e.r_rel_deg_per_100m, RadToDeg(0.0105 * 100.0), 1e-6);
  // No frame: no segment, zero means.
  const KittiSegmentErrors none = ComputeKittiSegmentErrors({}, {});
  EXPECT_EQ(none.segments, 0u);
  EXPECT_EQ(none.t_rel_pct, 0.0);
}

}  // namespace asv::datasets
