// Sliding-window refinement on a synthetic scene: five keyframes along a
// curved path looking at points 2-8 m ahead, observed in both images with
// seeded 0.2 px noise; the window poses (all but the fixed first) are
// perturbed by centimetres and tenths of a degree, the points by their stereo
// triangulation error, and the refinement must bring the poses back.
#include "asv/vision/window_refinement.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "asv/core/random.h"

namespace asv::vision {
namespace {

StereoRig Rig() {
  StereoRig rig;
  rig.camera.fx = rig.camera.fy = 806.0;
  rig.camera.cx = 375.5;
  rig.camera.cy = 239.5;
  rig.camera.width = 752;
  rig.camera.height = 480;
  rig.baseline_m = 0.11;
  return rig;
}

Transform Rot(const Eigen::Vector3d& axis, double deg, const Eigen::Vector3d& t) {
  return MakeTransform(Eigen::AngleAxisd(DegToRad(deg), axis.normalized()).toRotationMatrix(), t);
}

struct Scene {
  std::vector<Transform> T_Ck_W_true;
  WindowProblem problem;
};

// Keyframe k moved 0.25 m right and 0.1 m forward per keyframe and yawed 2 deg;
// 300 points in W; every point seen in every keyframe where it projects.
Scene MakeScene(std::uint64_t seed) {
  const StereoRig rig = Rig();
  RandomStream rng(seed);
  Scene s;
  for (int k = 0; k < 5; ++k) {
    const Transform T_W_Ck = Rot(Eigen::Vector3d::UnitY(), 2.0 * k, Eigen::Vector3d(0.25 * k, 0.0, 0.1 * k));
    s.T_Ck_W_true.push_back(T_W_Ck.inverse());
  }
  std::vector<Eigen::Vector3d> points_true;
  for (int i = 0; i < 300; ++i) {
    const double z = rng.Uniform(2.0, 8.0);
    points_true.emplace_back(rng.Uniform(-0.5, 0.5) * z + 0.5, rng.Uniform(-0.3, 0.3) * z, z);
  }
  const Eigen::Vector3d b(rig.baseline_m, 0, 0);
  std::vector<bool> initialised(points_true.size(), false);
  s.problem.points_W.resize(points_true.size());
  for (int k = 0; k < 5; ++k) {
    for (std::size_t i = 0; i < points_true.size(); ++i) {
      const Eigen::Vector3d p_C = s.T_Ck_W_true[k] * points_true[i];
      const auto l = rig.camera.Project(p_C), r = rig.camera.Project(p_C - b);
      if (!l || !r || !rig.camera.InImage(*l) || !rig.camera.InImage(*r)) continue;
      WindowObservation o;
      o.keyframe = k;
      o.point = static_cast<int>(i);
      o.left = *l + Eigen::Vector2d(rng.Normal(0, 0.2), rng.Normal(0, 0.2));
      o.right = Eigen::Vector2d(r->x() + rng.Normal(0, 0.2), o.left.y());
      o.has_right = true;
      s.problem.observations.push_back(o);
      if (!initialised[i]) {
        // Initial point: triangulated from its first noisy stereo observation.
        const double d = o.left.x() - o.right.x();
        s.problem.points_W[i] = s.T_Ck_W_true[k].inverse() * rig.camera.Backproject(o.left, rig.DepthAt(d));
        initialised[i] = true;
      }
    }
  }
  s.problem.T_Ck_W = s.T_Ck_W_true;
  return s;
}

double TranslationError(const Transform& a, const Transform& b) {
  return (a.inverse().translation() - b.inverse().translation()).norm();
}
double RotationErrorDeg(const Transform& a, const Transform& b) { return RadToDeg(RotationAngle(a.inverse() * b)); }

TEST(WindowRefinement, ReducesThePoseErrorOfAPerturbedWindow) {
  Scene s = MakeScene(7);
  RandomStream rng(11);
  double before_m = 0, before_deg = 0;
  for (int k = 1; k < 5; ++k) {
    const Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
    const Transform d = Rot(axis, 0.5, Eigen::Vector3d(rng.Normal(0, 0.02), rng.Normal(0, 0.02), rng.Normal(0, 0.02)));
    s.problem.T_Ck_W[k] = d * s.T_Ck_W_true[k];
    before_m = std::max(before_m, TranslationError(s.problem.T_Ck_W[k], s.T_Ck_W_true[k]));
    before_deg = std::max(before_deg, RotationErrorDeg(s.problem.T_Ck_W[k], s.T_Ck_W_true[k]));
  }
  const WindowRefinementSummary sum = RefineWindow(Rig(), WindowRefinementOptions{}, &s.problem);
  ASSERT_TRUE(sum.ran()) << ToString(sum.status);
  EXPECT_GT(sum.num_points, 200);  // of 300: some leave the view after one keyframe
  EXPECT_LT(sum.final_rms_px, sum.initial_rms_px);
  // The fixed keyframe is untouched.
  EXPECT_LT(TranslationError(s.problem.T_Ck_W[0], s.T_Ck_W_true[0]), 1e-12);
  for (int k = 1; k < 5; ++k) {
    const double em = TranslationError(s.problem.T_Ck_W[k], s.T_Ck_W_true[k]);
    const double edeg = RotationErrorDeg(s.problem.T_Ck_W[k], s.T_Ck_W_true[k]);
    // With 0.2 px noise over ~300 points per keyframe in both images the pose
    // is determined to well below a millimetre and 0.01 deg; 3 mm and
    // 0.03 deg leave room for the points' own error (their depth is only
    // known from the same noisy observations), and the perturbation was up to
    // centimetres and 0.5 deg, so the bound still needs a tenfold reduction.
    EXPECT_LT(em, 0.003) << "keyframe " << k;
    EXPECT_LT(edeg, 0.03) << "keyframe " << k;
  }
  EXPECT_GT(before_m, 0.01);
  EXPECT_NEAR(before_deg, 0.5, 1e-6);
}

TEST(WindowRefinement, ASingleKeyframeOrNoSharedPointDoesNotRun) {
  Scene s = MakeScene(3);
  WindowProblem one;
  one.T_Ck_W = {s.T_Ck_W_true[0]};
  one.points_W = s.problem.points_W;
  for (const auto& o : s.problem.observations) {
    if (o.keyframe == 0) one.observations.push_back(o);
  }
  EXPECT_EQ(RefineWindow(Rig(), WindowRefinementOptions{}, &one).status, WindowRefinementStatus::kTooFewKeyframes);
  // Two keyframes, but every observation from the first: no point relates them.
  WindowProblem two = one;
  two.T_Ck_W.push_back(s.T_Ck_W_true[1]);
  const Transform kf1_before = two.T_Ck_W[1];
  EXPECT_EQ(RefineWindow(Rig(), WindowRefinementOptions{}, &two).status, WindowRefinementStatus::kNoSharedPoint);
  EXPECT_EQ(two.T_Ck_W[1].matrix(), kf1_before.matrix());  // untouched
  WindowRefinementOptions o;
  o.max_iterations = 0;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace asv::vision
