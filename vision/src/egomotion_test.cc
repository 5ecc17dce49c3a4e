// Egomotion on synthetic correspondences from a known rig (analytic truth).
#include "asv/vision/egomotion.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "asv/core/random.h"

namespace asv::vision {
namespace {

struct Scene {
  std::vector<MotionCorrespondence> corr;
  std::set<int> outliers;
};

// Points uniformly in the view of the reference camera at depth 2..10 m, seen
// after the motion T_C_Cref with Gaussian pixel noise; a fraction replaced by
// observations displaced by 20..80 px (gross outliers).
Scene MakeScene(const StereoRig& rig, const Transform& T_C_Cref, int n, double noise_px,
                double outlier_fraction, std::uint64_t seed) {
  RandomStream rng(seed);
  Scene s;
  const PinholeCamera& k = rig.camera;
  while (static_cast<int>(s.corr.size()) < n) {
    const Eigen::Vector2d uv(rng.Uniform(20, k.width - 20), rng.Uniform(20, k.height - 20));
    const Eigen::Vector3d p_ref = k.Backproject(uv, rng.Uniform(2.0, 10.0));
    const Eigen::Vector3d p = T_C_Cref * p_ref;
    if (p.z() < 0.5) continue;
    Eigen::Vector2d l(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
    Eigen::Vector2d r(k.fx * (p.x() - rig.baseline_m) / p.z() + k.cx, l.y());
    if (!k.InImage(l) || !k.InImage(r)) continue;
    const Eigen::Vector2d nl(rng.Normal(0, noise_px), rng.Normal(0, noise_px));
    l += nl;
    r += Eigen::Vector2d(rng.Normal(0, noise_px), nl.y());  // rectified: same row noise
    if (rng.Uniform() < outlier_fraction) {
      const double a = rng.Uniform(0, 2 * M_PI), m = rng.Uniform(20, 80);
      const Eigen::Vector2d d(m * std::cos(a), m * std::sin(a));
      l += d;
      r += d;
      s.outliers.insert(static_cast<int>(s.corr.size()));
    }
    s.corr.push_back({p_ref, l, r});
  }
  return s;
}

Transform TestMotion() {
  // 6 deg about a tilted axis, 0.25 m mostly forward: a fast frame-to-frame step.
  return MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(6.0), Eigen::Vector3d(0.3, 1.0, 0.2).normalized())),
                       Eigen::Vector3d(0.05, -0.03, -0.25));
}

double RotErrDeg(const Transform& a, const Transform& b) { return RadToDeg(RotationAngle(a.inverse() * b)); }

TEST(Egomotion, RansacWithPlantedOutliersRecoversTheMotion) {
  const StereoRig rig = StereoRig::Default();
  const Transform T_true = TestMotion();
  const Scene s = MakeScene(rig, T_true, 200, 0.3, 0.3, 7);
  ASSERT_GT(s.outliers.size(), 40u);
  EgomotionOptions o;
  o.seed = 3;
  const EgomotionSummary r = EstimateEgomotion(s.corr, rig, o);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  // 0.3 px noise over ~140 inliers at f ~ 806 px: rotation precision is about
  // 0.3 / 806 / sqrt(140) rad ~ 0.002 deg and translation a few mm at 2..10 m
  // depth; the bounds are 10x that.
  EXPECT_LT(RotErrDeg(r.T_C_Cref, T_true), 0.05);
  EXPECT_LT((r.T_C_Cref.translation() - T_true.translation()).norm(), 0.01);
  // No planted outlier (>= 20 px off) survives a 2 px threshold, and almost all
  // true inliers (3-sigma noise is 0.9 px < 2 px) are kept.
  for (int i : r.inliers) EXPECT_EQ(s.outliers.count(i), 0u) << i;
  const int true_inliers = static_cast<int>(s.corr.size() - s.outliers.size());
  EXPECT_GE(r.num_inliers, true_inliers * 97 / 100);
  EXPECT_GT(r.ransac_iterations, 0);
  EXPECT_LT(r.final_rms_px, 0.6);
}

TEST(Egomotion, SameSeedGivesTheSameEstimate) {
  const StereoRig rig = StereoRig::Default();
  const Scene s = MakeScene(rig, TestMotion(), 150, 0.3, 0.4, 11);
  EgomotionOptions o;
  o.seed = 99;
  const EgomotionSummary a = EstimateEgomotion(s.corr, rig, o);
  const EgomotionSummary b = EstimateEgomotion(s.corr, rig, o);
  ASSERT_TRUE(a.IsUsable());
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.ransac_iterations, b.ransac_iterations);
  EXPECT_TRUE(a.T_C_Cref.isApprox(b.T_C_Cref, 0.0));
}

TEST(Egomotion, RefinementConvergesFromAPerturbedStart) {
  const StereoRig rig = StereoRig::Default();
  const Transform T_true = TestMotion();
  const Scene s = MakeScene(rig, T_true, 100, 0.0, 0.0, 5);
  std::vector<int> all(s.corr.size());
  for (int i = 0; i < static_cast<int>(all.size()); ++i) all[i] = i;
  // 3 deg and 8 cm away from the truth: beyond RANSAC's residual error by far.
  const Transform start =
      MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(3.0), Eigen::Vector3d::UnitX())),
                    Eigen::Vector3d(0.05, 0.04, -0.05)) * T_true;
  EgomotionOptions o;
  o.max_refine_iterations = 50;
  EgomotionSummary r;
  RefineEgomotion(s.corr, all, rig, o, start, &r);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_GT(r.initial_rms_px, 10.0);
  // Noise-free data: the minimum is the truth up to solver tolerance.
  EXPECT_LT(r.final_rms_px, 1e-5);
  EXPECT_LT(RotErrDeg(r.T_C_Cref, T_true), 1e-5);
  EXPECT_LT((r.T_C_Cref.translation() - T_true.translation()).norm(), 1e-6);
}

// The refinement's objective: sum over both images of Ceres's HuberLoss of the
// squared reprojection error, halved.
double HuberCost(const std::vector<MotionCorrespondence>& c, const StereoRig& rig, const Transform& T,
                 double h) {
  double cost = 0.0;
  for (const MotionCorrespondence& m : c) {
    const Eigen::Vector2d e = ReprojectionErrors(m, rig, T);
    for (double r : {e.x(), e.y()}) cost += 0.5 * (r <= h ? r * r : 2.0 * h * r - h * h);
  }
  return cost;
}

TEST(Egomotion, RefinementEndsAtAMinimumOfTheRobustCostWithOutliersAmongTheInliers) {
  // Noisy observations with 10 % gross outliers all passed as inliers, from a
  // start 1 deg and 4 cm off: the Huber loss keeps the outliers from
  // dominating, and no small step from the result
  // (0.01 mrad, 0.01 mm along each axis, both signs) lowers the cost.
  const StereoRig rig = StereoRig::Default();
  const Transform T_true = TestMotion();
  const Scene s = MakeScene(rig, T_true, 150, 0.5, 0.1, 31);
  std::vector<int> all(s.corr.size());
  for (int i = 0; i < static_cast<int>(all.size()); ++i) all[i] = i;
  const Transform start =
      MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(1.0), Eigen::Vector3d::UnitY())),
                    Eigen::Vector3d(0.02, -0.01, 0.03)) * T_true;
  EgomotionOptions o;
  EgomotionSummary r;
  RefineEgomotion(s.corr, all, rig, o, start, &r);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_EQ(r.termination, EgomotionTermination::kConverged);
  EXPECT_LT(RotErrDeg(r.T_C_Cref, T_true), 0.5);
  EXPECT_LT((r.T_C_Cref.translation() - T_true.translation()).norm(), 0.02);
  const double cost = HuberCost(s.corr, rig, r.T_C_Cref, o.huber_px);
  for (int axis = 0; axis < 6; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector3d w = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
      (axis < 3 ? w : t)[axis % 3] = sign * 1e-5;
      const Transform step = MakeTransform(Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())), t);
      EXPECT_GE(HuberCost(s.corr, rig, (axis < 3 ? step : MakeTransform(Eigen::Matrix3d::Identity(), t)) * r.T_C_Cref,
                          o.huber_px),
                cost * (1.0 - 1e-9))
          << "axis " << axis << " sign " << sign;
    }
  }
}

TEST(Egomotion, CovarianceBoundsTheActualError) {
  // Over seeded noisy scenes the normalised error xi^T Sigma^-1 xi is
  // chi-square with 6 dof (mean 6) when the covariance is right; its average
  // over 30 scenes must lie within a loose factor of that.
  const StereoRig rig = StereoRig::Default();
  const Transform T_true = TestMotion();
  EgomotionOptions o;
  o.pixel_sigma_px = 0.5;
  double sum = 0.0;
  const int trials = 30;
  for (int k = 0; k < trials; ++k) {
    const Scene s = MakeScene(rig, T_true, 120, 0.5, 0.0, 100 + k);
    const EgomotionSummary r = EstimateEgomotion(s.corr, rig, o);
    ASSERT_TRUE(r.IsUsable());
    // Left perturbation: T_est = Exp(xi) T_true.
    const Transform D = r.T_C_Cref * T_true.inverse();
    Eigen::Matrix<double, 6, 1> xi;
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(D.linear()));
    xi.head<3>() = aa.axis() * aa.angle();
    xi.tail<3>() = D.translation();
    sum += xi.dot(r.covariance.ldlt().solve(xi));
  }
  const double mean = sum / trials;
  EXPECT_GT(mean, 6.0 / 3.0);
  EXPECT_LT(mean, 6.0 * 3.0);
}

TEST(Egomotion, InliersAreTheCorrespondencesWithinTheThresholdOfTheReturnedMotion) {
  // Noisy scenes with gross outliers: the returned inlier set is exactly the
  // correspondences whose reprojection error under the returned motion is
  // below inlier_threshold_px in both images (the motion was refined on the
  // set it admits, not on the set of an earlier estimate).
  const StereoRig rig = StereoRig::Default();
  const Transform T_true = TestMotion();
  EgomotionOptions o;
  for (int k = 0; k < 20; ++k) {
    const Scene s = MakeScene(rig, T_true, 150, 0.9, 0.2, 200 + k);
    const EgomotionSummary r = EstimateEgomotion(s.corr, rig, o);
    ASSERT_TRUE(r.IsUsable()) << r.message;
    std::vector<int> within;
    for (int i = 0; i < static_cast<int>(s.corr.size()); ++i) {
      if (ReprojectionErrors(s.corr[i], rig, r.T_C_Cref).maxCoeff() < o.inlier_threshold_px) within.push_back(i);
    }
    EXPECT_EQ(r.inliers, within) << "scene " << k;
  }
}

TEST(Egomotion, TooFewCorrespondencesIsNotUsable) {
  const StereoRig rig = StereoRig::Default();
  const Scene s = MakeScene(rig, TestMotion(), 2, 0.0, 0.0, 1);
  const EgomotionSummary r = EstimateEgomotion(s.corr, rig, EgomotionOptions{});
  EXPECT_FALSE(r.IsUsable());
  EXPECT_EQ(r.termination, EgomotionTermination::kTooFewCorrespondences);
}

TEST(Egomotion, PureOutliersAreRejected) {
  const StereoRig rig = StereoRig::Default();
  const Scene s = MakeScene(rig, TestMotion(), 60, 0.3, 1.0, 21);
  // Scramble the 3D points against the observations: no consistent motion.
  std::vector<MotionCorrespondence> c = s.corr;
  RandomStream rng(4);
  for (auto& x : c) x.p_ref = rig.camera.Backproject({rng.Uniform(0, 752), rng.Uniform(0, 480)}, rng.Uniform(2, 10));
  EgomotionOptions o;
  o.min_inliers = 15;
  const EgomotionSummary r = EstimateEgomotion(c, rig, o);
  EXPECT_FALSE(r.IsUsable());
  EXPECT_EQ(r.termination, EgomotionTermination::kTooFewInliers);
}

}  // namespace
}  // namespace asv::vision
