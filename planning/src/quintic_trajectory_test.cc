#include "asv/planning/quintic_trajectory.h"

#include <cmath>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/core/random.h"

namespace asv::planning {
namespace {

std::vector<Eigen::Vector3d> RandomPath(RandomStream& rng, int n) {
  std::vector<Eigen::Vector3d> pts;
  Eigen::Vector3d p(0, 0, 1);
  pts.push_back(p);
  for (int i = 1; i < n; ++i) {
    // Segments 0.1 to 3 m in random directions: short and sharp turns included.
    Eigen::Vector3d d(rng.Normal(), rng.Normal(), 0.3 * rng.Normal());
    p += d.normalized() * rng.Uniform(0.1, 3.0);
    pts.push_back(p);
  }
  return pts;
}

// Acceptance 1: p, v, a continuous at every waypoint (checked numerically from
// both sides) and speed never more than 1 % over the segment's ms.
TEST(QuinticTrajectory, ContinuousAndWithinSegmentSpeed) {
  RandomStream rng(DeriveSeed(7, "quintic-test"));
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + static_cast<int>(rng.UniformInt(0, 12));
    const auto pts = RandomPath(rng, n);
    std::vector<double> ms, yaws;
    for (int i = 0; i + 1 < n; ++i) ms.push_back(rng.Uniform(0.1, 0.5));
    for (int i = 0; i < n; ++i) yaws.push_back(rng.Uniform(-M_PI, M_PI));
    TrajectoryOptions opt;
    opt.max_acc_mps2 = rng.Uniform(0.2, 1.0);
    auto tr = QuinticTrajectory::Build(pts, yaws, ms, opt);
    ASSERT_TRUE(tr.ok()) << tr.status().ToString();
    ASSERT_EQ(tr->NumSegments(), n - 1);
    // Rest to rest.
    EXPECT_LT(tr->Sample(0).v_W.norm(), 1e-12);
    EXPECT_LT(tr->Sample(tr->Duration()).v_W.norm(), 1e-9);
    EXPECT_LT(tr->Sample(tr->Duration()).a_W.norm(), 1e-9);
    for (int k = 1; k < tr->NumSegments(); ++k) {
      const double tk = tr->SegmentStartTime(k);
      // Passes through the waypoint exactly (closed-form boundary conditions).
      EXPECT_LT((tr->Sample(tk).p_W - pts[static_cast<size_t>(k)]).norm(), 1e-9);
      // One-sided values 1e-7 s either side: a continuous p, v, a differs by at
      // most (rate of change) * 2e-7, i.e. well under 1e-5 for rates below 50
      // (jerk stays under a few m/s^3 here); a jump would be >= 1e-3.
      const double e = 1e-7;
      const Reference l = tr->Sample(tk - e), r = tr->Sample(tk + e);
      EXPECT_LT((l.p_W - r.p_W).norm(), 1e-5) << "trial " << trial << " knot " << k;
      EXPECT_LT((l.v_W - r.v_W).norm(), 1e-5) << "trial " << trial << " knot " << k;
      EXPECT_LT((l.a_W - r.a_W).norm(), 1e-5) << "trial " << trial << " knot " << k;
      EXPECT_LT(std::abs(l.yaw_rate - r.yaw_rate), 1e-5);
    }
    // Dense check (1 kHz) of the speed against the segment's ms, and of the
    // acceleration against max_acc, both with the 1 % of the acceptance.
    for (double t = 0; t <= tr->Duration(); t += 1e-3) {
      const Reference ref = tr->Sample(t);
      const double lim = tr->SegmentMaxSpeed(tr->SegmentAt(t));
      ASSERT_LE(ref.v_W.norm(), 1.01 * lim) << "trial " << trial << " t " << t;
      ASSERT_LE(ref.a_W.norm(), 1.01 * opt.max_acc_mps2) << "trial " << trial << " t " << t;
      ASSERT_LE(std::abs(ref.yaw_rate), 1.01 * opt.max_yaw_rate);
    }
  }
}

TEST(QuinticTrajectory, StraightLineReachesSpeedAndTakesLimitedTime) {
  TrajectoryOptions opt;
  opt.max_speed_mps = 0.5;
  opt.max_acc_mps2 = 1.0;
  auto tr = QuinticTrajectory::Build({{0, 0, 0}, {10, 0, 0}}, {}, {}, opt);
  ASSERT_TRUE(tr.ok());
  // Rest-to-rest quintic: peak speed 1.875 L / T, so T = 1.875 * 10 / 0.5 = 37.5 s
  // at the limit (0.5 % margin: 37.69 s).
  EXPECT_NEAR(tr->Duration(), 37.5 / 0.995, 0.05);
  EXPECT_NEAR(tr->Sample(tr->Duration() / 2).v_W.x(), 0.5 * 0.995, 1e-3);
  // Stays on the line.
  for (double t = 0; t < tr->Duration(); t += 0.5) EXPECT_NEAR(tr->Sample(t).p_W.y(), 0.0, 1e-12);
}

TEST(QuinticTrajectory, StartsFromCurrentStateWithoutJump) {
  TrajectoryStart s;
  s.p_W = {1, 2, 1};
  s.v_W = {0.2, -0.1, 0.05};
  s.a_W = {0.1, 0.2, 0.0};
  s.yaw_rad = 0.3;
  s.yaw_rate = 0.1;
  TrajectoryOptions opt;
  auto tr = QuinticTrajectory::Build({{3, 2, 1}, {3, 4, 1}}, {0.0, 1.0}, {}, opt, s);
  ASSERT_TRUE(tr.ok());
  const Reference r0 = tr->Sample(0.0);
  EXPECT_LT((r0.p_W - s.p_W).norm(), 1e-12);
  EXPECT_LT((r0.v_W - s.v_W).norm(), 1e-12);
  EXPECT_LT((r0.a_W - s.a_W).norm(), 1e-12);
  EXPECT_NEAR(r0.yaw_rad, 0.3, 1e-12);
  EXPECT_NEAR(r0.yaw_rate, 0.1, 1e-12);
  EXPECT_EQ(tr->NumSegments(), 2);
  EXPECT_LT((tr->Sample(tr->Duration()).p_W - Eigen::Vector3d(3, 4, 1)).norm(), 1e-9);
}

TEST(QuinticTrajectory, YawTakesTheShortestWayAround) {
  TrajectoryOptions opt;
  auto tr = QuinticTrajectory::Build({{0, 0, 0}, {0.01, 0, 0}}, {DegToRad(170), DegToRad(-170)}, {}, opt);
  ASSERT_TRUE(tr.ok());
  // Through 180 deg (20 deg of turn), never through 0 deg (340 deg of turn).
  for (double t = 0; t <= tr->Duration(); t += 0.01)
    EXPECT_GE(std::abs(tr->Sample(t).yaw_rad), DegToRad(170) - 1e-9);
  // Yaw-limited duration: 1.875 * (20 deg) / 0.5 rad/s = 1.31 s.
  EXPECT_NEAR(tr->Duration(), 1.875 * DegToRad(20) / 0.5 / 0.995, 0.02);
}

TEST(QuinticTrajectory, SampleAtRateIncludesEnd) {
  TrajectoryOptions opt;
  auto tr = QuinticTrajectory::Build({{0, 0, 0}, {1, 0, 0}}, {}, {}, opt);
  ASSERT_TRUE(tr.ok());
  const auto s = tr->SampleAtRate(100.0);
  ASSERT_GE(s.size(), 2u);
  EXPECT_NEAR(s[1].t_s - s[0].t_s, 0.01, 1e-12);
  EXPECT_NEAR(s.back().t_s, tr->Duration(), 1e-12);
  EXPECT_LT((s.back().ref.p_W - Eigen::Vector3d(1, 0, 0)).norm(), 1e-9);
}

TEST(QuinticTrajectory, RejectsBadInput) {
  TrajectoryOptions opt;
  EXPECT_FALSE(QuinticTrajectory::Build({{0, 0, 0}}, {}, {}, opt).ok());
  EXPECT_FALSE(QuinticTrajectory::Build({{0, 0, 0}, {1, 0, 0}}, {0.0}, {}, opt).ok());
  EXPECT_FALSE(QuinticTrajectory::Build({{0, 0, 0}, {1, 0, 0}}, {}, {0.1, 0.2}, opt).ok());
  EXPECT_FALSE(QuinticTrajectory::Build({{0, 0, 0}, {NAN, 0, 0}}, {}, {}, opt).ok());
  EXPECT_FALSE(QuinticTrajectory::Build({{0, 0, 0}, {1, 0, 0}}, {}, {-1.0}, opt).ok());
  opt.max_acc_mps2 = 0;
  EXPECT_FALSE(QuinticTrajectory::Build({{0, 0, 0}, {1, 0, 0}}, {}, {}, opt).ok());
}

}  // namespace
}  // namespace asv::planning
