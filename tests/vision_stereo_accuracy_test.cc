// Issue 3, acceptance 1: sparse stereo on real pairs with ground truth
// (Middlebury v2 tsukuba / venus / teddy, KITTI 2012 000000), and the dense
// evaluator against the Middlebury benchmark's published numbers for alg117.
#include <gtest/gtest.h>

#include <algorithm>
#include <ostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "asv/vision/disparity_eval.h"
#include "asv/vision/features.h"
#include "asv/vision/stereo_matcher.h"

namespace asv::vision {
namespace {

const std::string kData = ASV_SHARED_DATA_DIR;

struct Pair {
  std::string name, left, right, gt, mask;
  double scale;
  double max_disparity_px;  // search range: the scene's largest true disparity + 10 %
};
// gtest prints the parameter beside the test name (and ctest's name): the pair's name.
void PrintTo(const Pair& p, std::ostream* os) { *os << p.name; }

// KITTI: no mask file; disp_occ itself marks the pixels with truth (0 = none).
const Pair kPairs[] = {
    {"tsukuba", "middlebury/tsukuba/im3.png", "middlebury/tsukuba/im4.png",
     "middlebury/tsukuba/groundtruth.png", "middlebury/tsukuba/nonocc.png", 16, 17.6},
    {"venus", "middlebury/venus/im2.ppm", "middlebury/venus/im6.ppm",
     "middlebury/venus/groundtruth.png", "middlebury/venus/nonocc.png", 8, 21.8},
    {"teddy", "middlebury/teddy/im2.png", "middlebury/teddy/im6.png",
     "middlebury/teddy/groundtruth.png", "middlebury/teddy/nonocc.png", 4, 65.0},
    // The same scenes over all pixels with truth, occluded ones included
    // (all.png): a match in an occluded region has no true partner.
    {"tsukuba_all", "middlebury/tsukuba/im3.png", "middlebury/tsukuba/im4.png",
     "middlebury/tsukuba/groundtruth.png", "middlebury/tsukuba/all.png", 16, 17.6},
    {"venus_all", "middlebury/venus/im2.ppm", "middlebury/venus/im6.ppm",
     "middlebury/venus/groundtruth.png", "middlebury/venus/all.png", 8, 21.8},
    {"teddy_all", "middlebury/teddy/im2.png", "middlebury/teddy/im6.png",
     "middlebury/teddy/groundtruth.png", "middlebury/teddy/all.png", 4, 65.0},
    {"kitti000000", "kitti_stereo_2012/colored_0/000000_10.png",
     "kitti_stereo_2012/colored_1/000000_10.png", "kitti_stereo_2012/disp_occ/000000_10.png", "",
     256, 256.0},
};

struct SparseResult {
  std::size_t matches = 0;
  DisparityErrorStats stats;
};

SparseResult RunSparse(const Pair& p) {
  const cv::Mat l = cv::imread(kData + "/" + p.left, cv::IMREAD_GRAYSCALE);
  const cv::Mat r = cv::imread(kData + "/" + p.right, cv::IMREAD_GRAYSCALE);
  DisparityTruth t;
  t.raw = cv::imread(kData + "/" + p.gt, cv::IMREAD_ANYDEPTH);
  t.scale = p.scale;
  if (!p.mask.empty()) t.mask = cv::imread(kData + "/" + p.mask, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(l.empty() || r.empty() || t.raw.empty()) << p.name;
  auto f = ExtractStereoFeatures(l, r, SparseEvalFeatureOptions());
  EXPECT_TRUE(f.ok()) << f.status().ToString();
  StereoMatchOptions o = SparseEvalMatchOptions();
  o.max_disparity_px = p.max_disparity_px;
  const auto matches = MatchStereo(*f, o);
  std::vector<SparseDisparity> s;
  for (const auto& m : matches) s.push_back({m.uv_left, m.disparity_px});
  auto stats = EvaluateSparseDisparity(s, t);
  EXPECT_TRUE(stats.ok());
  SparseResult out{matches.size(), *stats};
  std::printf("%s: %zu matches, %d with truth in the mask, %.2f %% > 1 px, %.2f %% > 2 px\n",
              p.name.c_str(), out.matches, out.stats.n, out.stats.pct_bad_1px, out.stats.pct_bad_2px);
  return out;
}

class SparseStereoAccuracy : public ::testing::TestWithParam<Pair> {};

// The target: at least 300 matches, at most 3 % off by more than 1 px on the
// pixels with truth in the mask (non-occluded, or all for the *_all pairs;
// KITTI's disp_occ includes occluded pixels).
TEST_P(SparseStereoAccuracy, AtLeast300MatchesAndAtMost3PercentOffByMoreThan1Px) {
  const SparseResult r = RunSparse(GetParam());
  EXPECT_GE(r.matches, 300u);
  EXPECT_GE(r.stats.n, 100);  // enough matches land on truth to make the rate meaningful
  EXPECT_LE(r.stats.pct_bad_1px, 3.0);
}

INSTANTIATE_TEST_SUITE_P(RealPairs, SparseStereoAccuracy, ::testing::ValuesIn(kPairs),
                         [](const auto& info) { return info.param.name; });

// Middlebury v2's published alg117 results (../shared/data/README.md); the
// numbers are printed with two decimals, so the evaluator must agree to 0.005.
struct Published {
  std::string scene;
  double scale, nonocc, all, disc;
};
void PrintTo(const Published& p, std::ostream* os) { *os << p.scene; }
class MiddleburyEvaluator : public ::testing::TestWithParam<Published> {};

TEST_P(MiddleburyEvaluator, ReproducesThePublishedAlg117Numbers) {
  const Published& p = GetParam();
  const std::string d = kData + "/middlebury/" + p.scene + "/";
  const cv::Mat gt = cv::imread(d + "groundtruth.png", cv::IMREAD_ANYDEPTH);
  const cv::Mat est = cv::imread(d + "alg117.png", cv::IMREAD_ANYDEPTH);
  ASSERT_FALSE(gt.empty() || est.empty());
  const std::pair<const char*, double> masks[] = {{"nonocc", p.nonocc}, {"all", p.all}, {"disc", p.disc}};
  for (const auto& [mask, expected] : masks) {
    DisparityTruth t{gt, p.scale, cv::imread(d + mask + ".png", cv::IMREAD_GRAYSCALE)};
    auto s = EvaluateDenseDisparity(est, p.scale, t);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_NEAR(s->pct_bad_1px, expected, 0.005) << p.scene << " " << mask;
  }
}

INSTANTIATE_TEST_SUITE_P(Alg117, MiddleburyEvaluator,
                         ::testing::Values(Published{"tsukuba", 16, 2.09, 2.33, 9.31},
                                           Published{"venus", 8, 0.21, 0.39, 2.62},
                                           Published{"teddy", 4, 2.99, 8.16, 9.62}),
                         [](const auto& info) { return info.param.scene; });

}  // namespace
}  // namespace asv::vision
