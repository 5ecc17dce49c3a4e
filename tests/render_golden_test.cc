// Golden-image regression of the renderer (issue 2, "Tests"): three fixed views
// of indoor-test1 against tests/golden/indoor-test1_view<k>.png. Pass: PSNR >=
// 40 dB and at most 0.1 % of the pixels off by more than 8 grey levels, which
// absorbs last-bit differences of another llvmpipe/LLVM build but not a changed
// texture, light, camera model or scene. Regenerate on purpose with
// ASV_UPDATE_GOLDEN=1 (see tests/golden/README.md).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/scenario_catalog.h"
#include "asv/render/stereo_renderer.h"

namespace asv {
namespace {

namespace fs = std::filesystem;

struct View {
  const char* name;
  Eigen::Vector3d p_W;
  double yaw_deg;
};

// From the mission start across the room, from the south-east corner towards
// crate_b and the pipe, and from the north wall back over the shelf.
const View kViews[] = {{"indoor-test1_view0", {0.40, 0.40, 0.50}, 45.0},
                       {"indoor-test1_view1", {3.60, 0.40, 1.20}, 135.0},
                       {"indoor-test1_view2", {2.20, 3.80, 1.60}, -120.0}};

TEST(RenderGolden, IndoorTest1ViewsMatchTheGoldenImages) {
  auto sc = ResolveScenario("indoor-test1");
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  render::RenderOptions opt;  // defaults: 752 x 480 rig, seed 1, no noise
  auto renderer = render::StereoRenderer::Create(*sc, opt);
  ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
  const bool update = std::getenv("ASV_UPDATE_GOLDEN") != nullptr;
  const fs::path dir = fs::path(ASV_SOURCE_DIR) / "tests" / "golden";
  for (const View& v : kViews) {
    auto img = (*renderer)->Render(PoseFromYaw(v.p_W, DegToRad(v.yaw_deg)), false);
    ASSERT_TRUE(img.ok()) << img.status().ToString();
    const fs::path file = dir / (std::string(v.name) + ".png");
    if (update) {
      ASSERT_TRUE(cv::imwrite(file.string(), img->left)) << file;
      continue;
    }
    const cv::Mat golden = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(golden.empty()) << "missing golden " << file << " (ASV_UPDATE_GOLDEN=1 writes it)";
    ASSERT_EQ(golden.type(), CV_8UC1);
    ASSERT_EQ(golden.size(), img->left.size());
    // The view must show textured surfaces, or the comparison proves nothing.
    cv::Scalar mean, stddev;
    cv::meanStdDev(golden, mean, stddev);
    EXPECT_GT(mean[0], 40.0) << v.name;
    EXPECT_GT(stddev[0], 10.0) << v.name;
    EXPECT_EQ(cv::countNonZero(golden == 0), 0) << v.name << ": every pixel of the room view sees a surface";

    cv::Mat diff;
    cv::absdiff(img->left, golden, diff);
    diff.convertTo(diff, CV_64F);
    const double mse = cv::mean(diff.mul(diff))[0];
    const double psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : 99.0;
    const double off = cv::countNonZero(diff > 8.0) / static_cast<double>(diff.total());
    EXPECT_GE(psnr, 40.0) << v.name;
    EXPECT_LE(off, 0.001) << v.name;
  }
  if (update) GTEST_SKIP() << "golden images written to " << dir;
}

}  // namespace
}  // namespace asv
