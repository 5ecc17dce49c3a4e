// Renderer behaviour against the pinhole model and analytic depth (issue 2,
// "Tests": projection within 0.5 px, depth within 1 mm median / 5 mm max up to
// 10 m, determinism).
#include "asv/render/stereo_renderer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "asv/core/random.h"

namespace asv::render {
namespace {

Material White() {
  Material m;
  m.kind = MaterialKind::kSolid;
  m.color = Eigen::Vector3d(1, 1, 1);
  return m;
}

Scenario EmptyScenario() {
  Scenario sc;
  sc.name = "test";
  sc.bounds.min = Eigen::Vector3d(-100, -100, -100);
  sc.bounds.max = Eigen::Vector3d(100, 100, 100);
  sc.ambient = 1.0;  // shade = 1 everywhere: solid white renders as 255
  return sc;
}

// A square facing the camera (normal along the optical axis), side `size_m`,
// centred at p_W. With the camera yawed only, PlaneAxes gives edges along the
// image axes.
SceneObject FacingSquare(const Transform& T_W_C, const Eigen::Vector3d& p_W, double size_m) {
  SceneObject o;
  o.name = "marker";
  o.shape.type = ShapeType::kPlane;
  o.shape.center = p_W;
  o.shape.size = Eigen::Vector3d(size_m, size_m, 0);
  o.shape.normal = -T_W_C.linear().col(2);
  o.material = White();
  return o;
}

RenderOptions SmallTextures() {
  RenderOptions o;
  o.texture_size = 256;  // fast set-up; the behaviour tested does not depend on it
  return o;
}

TEST(StereoRenderer, MarkersLandOnThePinholeProjectionInBothCameras) {
  const RenderOptions opt = SmallTextures();
  const PinholeCamera& cam = opt.rig.camera;
  const Transform T_W_B = PoseFromYaw(Eigen::Vector3d(1.0, -2.0, 1.5), 0.4);
  const Transform T_W_C0 = T_W_B * opt.rig.T_B_C0;
  Scenario sc = EmptyScenario();
  // One marker per cell of a 5 x 4 grid, at a seeded random pixel and depth.
  constexpr int kCols = 5, kRows = 4;
  const double cw = cam.width / double(kCols), ch = cam.height / double(kRows);
  RandomStream rng(42);
  std::vector<Eigen::Vector3d> points_W;
  std::vector<double> sizes_m;
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) {
      const double z = rng.Uniform(1.0, 8.0);
      // 10 to 14 px wide in the left image. Each marker is searched within
      // +-25 px of its projection in each image; with this seed no other marker
      // (shifted by its own disparity, <= 89 px at 1 m) falls in that window.
      const Eigen::Vector2d uv((c + rng.Uniform(0.35, 0.65)) * cw, (r + rng.Uniform(0.3, 0.7)) * ch);
      const Eigen::Vector3d p_W = T_W_C0 * cam.Backproject(uv, z);
      points_W.push_back(p_W);
      sizes_m.push_back(rng.Uniform(10.0, 14.0) * z / cam.fx);
      sc.objects.push_back(FacingSquare(T_W_C0, p_W, sizes_m.back()));
    }
  }
  auto renderer = StereoRenderer::Create(sc, opt);
  ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
  auto img = (*renderer)->Render(T_W_B, false);
  ASSERT_TRUE(img.ok()) << img.status().ToString();

  // Two checks per marker. (1) Its rasterised square covers exactly the pixel
  // centres inside the projected square [u -+ w/2] x [v -+ w/2] (edges more
  // than 0.01 px from a pixel centre; llvmpipe snaps vertices to 1/256 px), so
  // the projection is right to better than 0.01 px. (2) The centroid of the
  // covered pixels, the marker's measured position, lies within 0.5 px of the
  // pinhole projection on each axis (each edge is quantised by < 1 px).
  const Transform T_W_C1 = T_W_B * opt.rig.T_B_C1();
  int edges_checked = 0;
  for (int camera = 0; camera < 2; ++camera) {
    const cv::Mat& im = camera == 0 ? img->left : img->right;
    const Transform T_C_W = (camera == 0 ? T_W_C0 : T_W_C1).inverse();
    for (int k = 0; k < kRows * kCols; ++k) {
      const Eigen::Vector3d p_C = T_C_W * points_W[k];
      const Eigen::Vector2d uv = *cam.Project(p_C);
      const double half_px = 0.5 * sizes_m[k] * cam.fx / p_C.z();
      double sx = 0, sy = 0, n = 0;
      int x0 = cam.width, x1 = -1, y0 = cam.height, y1 = -1;
      for (int y = std::max(0, int(uv.y()) - 25); y <= std::min(cam.height - 1, int(uv.y()) + 25); ++y) {
        for (int x = std::max(0, int(uv.x()) - 25); x <= std::min(cam.width - 1, int(uv.x()) + 25); ++x) {
          if (im.at<unsigned char>(y, x) > 127) {
            sx += x;
            sy += y;
            n += 1;
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
          }
        }
      }
      ASSERT_GT(n, 50) << "marker " << k << " not found in camera " << camera;
      const double edges[4] = {uv.x() - half_px, uv.x() + half_px, uv.y() - half_px, uv.y() + half_px};
      const int first_last[4] = {x0, x1 + 1, y0, y1 + 1};  // covered centres in [edge0, edge1)
      for (int e = 0; e < 4; ++e) {
        if (std::abs(edges[e] - std::round(edges[e])) < 0.01) continue;
        EXPECT_EQ(first_last[e], static_cast<int>(std::ceil(edges[e])))
            << "camera " << camera << " marker " << k << " edge " << e << " at " << edges[e];
        ++edges_checked;
      }
      EXPECT_LE(std::abs(sx / n - uv.x()), 0.5) << "camera " << camera << " marker " << k;
      EXPECT_LE(std::abs(sy / n - uv.y()), 0.5) << "camera " << camera << " marker " << k;
    }
  }
  EXPECT_GT(edges_checked, 140);  // of 160: only edges at a pixel centre are skipped
}

// Depth of every covered pixel against the analytic depth of the plane
// n . p_C = n . c_C along the pixel's ray ((u - cx) / fx, (v - cy) / fy, 1).
void ExpectPlaneDepth(double z_m, double tilt_rad) {
  const RenderOptions opt = SmallTextures();
  const PinholeCamera& cam = opt.rig.camera;
  const Transform T_W_B = PoseFromYaw(Eigen::Vector3d(3.0, 2.0, 1.0), -0.7);
  const Transform T_W_C = T_W_B * opt.rig.T_B_C0;
  // Plane normal in camera frame: the optical axis tilted about the camera y axis.
  const Eigen::Vector3d n_C(std::sin(tilt_rad), 0.0, -std::cos(tilt_rad));
  const Eigen::Vector3d c_C(0, 0, z_m);
  Scenario sc = EmptyScenario();
  SceneObject wall;
  wall.name = "wall";
  wall.shape.type = ShapeType::kPlane;
  wall.shape.center = T_W_C * c_C;
  wall.shape.normal = T_W_C.linear() * n_C;
  wall.shape.size = Eigen::Vector3d(6.0 * z_m, 6.0 * z_m, 0);
  wall.material.kind = MaterialKind::kConcrete;
  sc.objects.push_back(wall);
  auto renderer = StereoRenderer::Create(sc, opt);
  ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
  auto img = (*renderer)->Render(T_W_B, true);
  ASSERT_TRUE(img.ok());
  ASSERT_EQ(img->depth_m.type(), CV_32FC1);
  std::vector<double> err;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double z_true = n_C.dot(c_C) / n_C.dot(ray);
      if (z_true <= 0 || z_true > 10.0) continue;  // the requirement holds up to 10 m
      const float z = img->depth_m.at<float>(v, u);
      ASSERT_GT(z, 0.f) << "no depth at " << u << "," << v;
      err.push_back(std::abs(z - z_true));
    }
  }
  ASSERT_GT(err.size(), 1000u);
  std::sort(err.begin(), err.end());
  EXPECT_LE(err[err.size() / 2], 1e-3) << "median depth error at z = " << z_m;
  EXPECT_LE(err.back(), 5e-3) << "max depth error at z = " << z_m;
}

TEST(StereoRenderer, FrontoParallelPlaneDepthIsExactToAMillimetreUpTo10m) {
  for (double z : {0.3, 1.0, 2.5, 5.0, 10.0}) ExpectPlaneDepth(z, 0.0);
}

TEST(StereoRenderer, TiltedPlaneDepthFollowsTheRayIntersection) {
  for (double z : {1.0, 4.0, 8.0}) ExpectPlaneDepth(z, DegToRad(40.0));
}

TEST(StereoRenderer, EmptySpaceReadsZeroDepthAndBlack) {
  auto renderer = StereoRenderer::Create(EmptyScenario(), SmallTextures());
  ASSERT_TRUE(renderer.ok());
  auto img = (*renderer)->Render(Transform::Identity());
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(cv::countNonZero(img->left), 0);
  EXPECT_EQ(cv::countNonZero(img->depth_m), 0);
}

Scenario TexturedRoom() {
  Scenario sc = EmptyScenario();
  sc.ambient = 0.4;
  const MaterialKind kinds[] = {MaterialKind::kConcrete, MaterialKind::kBrick, MaterialKind::kRust,
                                MaterialKind::kPaintedMetal, MaterialKind::kNoise};
  for (int i = 0; i < 5; ++i) {
    SceneObject o;
    o.name = "box" + std::to_string(i);
    o.shape.type = ShapeType::kBox;
    o.shape.center = Eigen::Vector3d(3.0, -2.0 + i, 0.0);
    o.shape.size = Eigen::Vector3d(0.8, 0.8, 2.0);
    o.shape.yaw_rad = 0.3 * i;
    o.material.kind = kinds[i];
    o.material.texture_scale_m = 0.5;
    sc.objects.push_back(o);
  }
  return sc;
}

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(StereoRenderer, SameFrameTwiceAndSameSeedGiveBitIdenticalImages) {
  RenderOptions opt = SmallTextures();
  opt.noise_stddev = 2.0;
  auto a = StereoRenderer::Create(TexturedRoom(), opt);
  auto b = StereoRenderer::Create(TexturedRoom(), opt);
  ASSERT_TRUE(a.ok() && b.ok());
  const Transform T = PoseFromYaw(Eigen::Vector3d(0, 0, 0.2), 0.1);
  auto i1 = (*a)->Render(T, true, 7);
  auto i2 = (*a)->Render(T, true, 7);
  auto i3 = (*b)->Render(T, true, 7);
  ASSERT_TRUE(i1.ok() && i2.ok() && i3.ok());
  EXPECT_GT(cv::countNonZero(i1->left), i1->left.total() / 4) << "the boxes should fill the view";
  for (const auto* other : {&*i2, &*i3}) {
    EXPECT_TRUE(Identical(i1->left, other->left));
    EXPECT_TRUE(Identical(i1->right, other->right));
    EXPECT_TRUE(Identical(i1->depth_m, other->depth_m));
  }
  // Another noise key changes the noise only: images differ, by about the noise.
  auto i4 = (*a)->Render(T, true, 8);
  ASSERT_TRUE(i4.ok());
  EXPECT_FALSE(Identical(i1->left, i4->left));
  EXPECT_TRUE(Identical(i1->depth_m, i4->depth_m));
  cv::Mat diff;
  cv::absdiff(i1->left, i4->left, diff);
  EXPECT_LT(cv::mean(diff)[0], 4.0);  // |N(0, 2) - N(0, 2)| has mean 2.26
}

TEST(StereoRenderer, SeedChangesTheTextures) {
  RenderOptions o1 = SmallTextures(), o2 = SmallTextures();
  o2.seed = 2;
  auto a = StereoRenderer::Create(TexturedRoom(), o1);
  auto b = StereoRenderer::Create(TexturedRoom(), o2);
  ASSERT_TRUE(a.ok() && b.ok());
  const Transform T = PoseFromYaw(Eigen::Vector3d(0, 0, 0.2), 0.1);
  auto i1 = (*a)->Render(T), i2 = (*b)->Render(T);
  ASSERT_TRUE(i1.ok() && i2.ok());
  EXPECT_FALSE(Identical(i1->left, i2->left));
  EXPECT_TRUE(Identical(i1->depth_m, i2->depth_m));  // same geometry
}

TEST(StereoRenderer, HiddenPopUpObjectDisappearsFromImageAndDepth) {
  Scenario sc = TexturedRoom();
  sc.objects[2].popup_ttc_s = 2.0;  // starts hidden
  auto r = StereoRenderer::Create(sc, SmallTextures());
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE((*r)->IsObjectVisible(2));
  EXPECT_TRUE((*r)->IsObjectVisible(1));
  // Looking straight at box 2 (at y = 0) from 3 m.
  const Transform T = PoseFromYaw(Eigen::Vector3d(0, 0, 0), 0.0);
  auto hidden = (*r)->Render(T);
  (*r)->SetObjectVisible(2, true);
  auto shown = (*r)->Render(T);
  ASSERT_TRUE(hidden.ok() && shown.ok());
  const int cu = 375, cv_ = 239;  // image centre
  EXPECT_EQ(hidden->depth_m.at<float>(cv_, cu), 0.f);
  // Box 2 is 0.8 m wide, yawed 0.6 rad, centred 3 m ahead: its front corner is
  // 3 - 0.4 * (cos 0.6 + sin 0.6) = 2.44 m away, its centre 3 m.
  EXPECT_GT(shown->depth_m.at<float>(cv_, cu), 2.4f);
  EXPECT_LT(shown->depth_m.at<float>(cv_, cu), 3.0f);
}

TEST(StereoRenderer, RejectsBadOptionsAndPoses) {
  RenderOptions o;
  o.near_m = 0;
  EXPECT_FALSE(StereoRenderer::Create(EmptyScenario(), o).ok());
  o = RenderOptions();
  o.texture_size = 100;
  EXPECT_FALSE(StereoRenderer::Create(EmptyScenario(), o).ok());
  auto r = StereoRenderer::Create(EmptyScenario(), SmallTextures());
  ASSERT_TRUE(r.ok());
  Transform bad = Transform::Identity();
  bad.linear() *= 2.0;
  EXPECT_EQ((*r)->Render(bad).status().code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace asv::render
