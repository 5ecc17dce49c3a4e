// Rectification from a real EuRoC calibration (sensor.yaml: intrinsics,
// radial-tangential distortion, T_BS of both cameras): after rectification,
// corresponding features of the left and right image lie on the same row.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "asv/datasets/euroc.h"
#include "asv/vision/circular_matcher.h"
#include "asv/vision/dataset_calibration.h"
#include "asv/vision/features.h"
#include "asv/vision/rectification.h"

namespace asv::vision {
namespace {

namespace fs = std::filesystem;

// Median |v_left - v_right| of wide-baseline descriptor matches (no epipolar
// prior), restricted to horizontal offsets a stereo pair can have.
double MedianRowOffset(const cv::Mat& l, const cv::Mat& r, std::size_t* n) {
  auto fl = ExtractFeatures(l, FeatureOptions{});
  auto fr = ExtractFeatures(r, FeatureOptions{});
  EXPECT_TRUE(fl.ok() && fr.ok());
  DescriptorMatchOptions o;
  o.min_ratio = 1.3;
  std::vector<double> dv;
  for (const FeatureMatch& m : MatchDescriptors(*fl, *fr, o)) {
    const double du = m.uv_a.x() - m.uv_b.x();
    if (du < 0.0 || du > 120.0 || std::abs(m.uv_a.y() - m.uv_b.y()) > 20.0) continue;
    dv.push_back(std::abs(m.uv_a.y() - m.uv_b.y()));
  }
  *n = dv.size();
  if (dv.empty()) return 1e9;
  std::nth_element(dv.begin(), dv.begin() + dv.size() / 2, dv.end());
  return dv[dv.size() / 2];
}

TEST(EurocRectification, PutsCorrespondingFeaturesOnTheSameRow) {
  const fs::path mav0 = fs::path(ASV_SHARED_DATA_DIR) / "euroc/V1_01_first10/mav0";
  auto c0 = datasets::ReadEurocCameraYaml(mav0 / "cam0/sensor.yaml");
  auto c1 = datasets::ReadEurocCameraYaml(mav0 / "cam1/sensor.yaml");
  ASSERT_TRUE(c0.ok() && c1.ok());
  auto v0 = FromDatasetCalibration(*c0, "cam0");
  auto v1 = FromDatasetCalibration(*c1, "cam1");
  ASSERT_TRUE(v0.ok() && v1.ok()) << v0.status().ToString() << v1.status().ToString();
  auto rect = Rectifier::Create(StereoCalibration{*v0, *v1});
  ASSERT_TRUE(rect.ok()) << rect.status().ToString();
  EXPECT_FALSE(rect->is_identity());
  // EuRoC's VI-sensor baseline is about 0.11 m.
  EXPECT_NEAR(rect->rig().baseline_m, 0.11, 0.005);
  std::vector<fs::path> names;
  for (const auto& e : fs::directory_iterator(mav0 / "cam0/data")) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  ASSERT_FALSE(names.empty());
  const cv::Mat raw_l = cv::imread((mav0 / "cam0/data" / names[0]).string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat raw_r = cv::imread((mav0 / "cam1/data" / names[0]).string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(raw_l.empty() || raw_r.empty());
  cv::Mat l, r;
  ASSERT_TRUE(rect->Rectify(raw_l, raw_r, &l, &r).ok());
  std::size_t n_raw = 0, n_rect = 0;
  const double raw_dv = MedianRowOffset(raw_l, raw_r, &n_raw);
  const double rect_dv = MedianRowOffset(l, r, &n_rect);
  std::printf("median row offset: raw %.2f px (%zu matches), rectified %.2f px (%zu matches)\n",
              raw_dv, n_raw, rect_dv, n_rect);
  ASSERT_GT(n_rect, 50u);
  // Features are integer corners refined to sub-pixel: half a pixel bounds the
  // median row error of a correct rectification.
  EXPECT_LT(rect_dv, 0.5);
  // The raw pair is not row-aligned (about 13 px here): the check is not vacuous.
  EXPECT_GT(raw_dv, 2.0);
}

}  // namespace
}  // namespace asv::vision
