// Stereo front end speed (budget: feature extraction of one
// 752 x 480 pair plus circular matching in about 5 ms on one core), side by side
// with OpenCV's ORB + brute-force Hamming matcher on the same images.
// Data: the first frames of EuRoC V1_01 (../shared/data), rectified once with
// the sequence's own calibration.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/check.h"
#include "asv/datasets/euroc.h"
#include "asv/vision/circular_matcher.h"
#include "asv/vision/dataset_calibration.h"
#include "asv/vision/features.h"
#include "asv/vision/rectification.h"
#include "asv/vision/stereo_cloud.h"
#include "asv/vision/stereo_matcher.h"

namespace {

namespace fs = std::filesystem;
using namespace asv::vision;

struct Frames {
  std::vector<cv::Mat> left, right;  // rectified, frames 0 and 1 of V1_01_first10
  cv::Mat raw_left, raw_right;       // frame 0, raw
  std::unique_ptr<Rectifier> rectifier;
};

// ../shared/data next to the repository (the build's ASV_SHARED_DATA_DIR, as the
// tests use it), or the environment's $ASV_SHARED_DATA_DIR.
fs::path SharedData() {
  if (const char* env = std::getenv("ASV_SHARED_DATA_DIR")) return env;
  return ASV_SHARED_DATA_DIR;
}

// Loaded by each benchmark before its timing loop (no shared state).
// OpenCV runs on one thread (the budget is for one core, and Google Benchmark's
// CPU time counts the calling thread only).
Frames LoadFrames() {
  cv::setNumThreads(1);
  Frames f;
  {
    const fs::path mav0 = SharedData() / "euroc/V1_01_first10/mav0";
    auto c0 = asv::datasets::ReadEurocCameraYaml(mav0 / "cam0/sensor.yaml");
    auto c1 = asv::datasets::ReadEurocCameraYaml(mav0 / "cam1/sensor.yaml");
    ASV_CHECK(c0.ok() && c1.ok(), "EuRoC sensor.yaml");
    auto v0 = FromDatasetCalibration(*c0, "cam0");
    auto v1 = FromDatasetCalibration(*c1, "cam1");
    ASV_CHECK(v0.ok() && v1.ok(), "EuRoC calibration");
    auto r = Rectifier::Create(StereoCalibration{*v0, *v1});
    ASV_CHECK(r.ok(), r.status().message());
    f.rectifier = std::make_unique<Rectifier>(std::move(r).value());
    std::vector<fs::path> names;
    for (const auto& e : fs::directory_iterator(mav0 / "cam0/data")) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    for (int i = 0; i < 2; ++i) {
      cv::Mat l = cv::imread((mav0 / "cam0/data" / names[i * 5]).string(), cv::IMREAD_GRAYSCALE);
      cv::Mat rr = cv::imread((mav0 / "cam1/data" / names[i * 5]).string(), cv::IMREAD_GRAYSCALE);
      ASV_CHECK(!l.empty() && !rr.empty(), "EuRoC image");
      if (i == 0) {
        f.raw_left = l;
        f.raw_right = rr;
      }
      cv::Mat rl, rrr;
      ASV_CHECK(f.rectifier->Rectify(l, rr, &rl, &rrr).ok(), "rectify");
      f.left.push_back(rl.clone());
      f.right.push_back(rrr.clone());
    }
  }
  return f;
}

void BM_Rectify(benchmark::State& state) {
  const Frames f = LoadFrames();
  cv::Mat l, r;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.rectifier->Rectify(f.raw_left, f.raw_right, &l, &r).ok());
  }
}
BENCHMARK(BM_Rectify)->Unit(benchmark::kMillisecond);

void BM_ExtractStereoFeatures(benchmark::State& state) {
  const Frames f = LoadFrames();
  std::size_t n = 0;
  for (auto _ : state) {
    auto s = ExtractStereoFeatures(f.left[1], f.right[1], FeatureOptions{});
    n = s->left.features.size() + s->right.features.size();
    benchmark::DoNotOptimize(s);
  }
  state.counters["features"] = static_cast<double>(n);
}
BENCHMARK(BM_ExtractStereoFeatures)->Unit(benchmark::kMillisecond);

void BM_MatchCircular(benchmark::State& state) {
  const Frames f = LoadFrames();
  const auto prev = *ExtractStereoFeatures(f.left[0], f.right[0], FeatureOptions{});
  const auto cur = *ExtractStereoFeatures(f.left[1], f.right[1], FeatureOptions{});
  std::size_t n = 0;
  for (auto _ : state) {
    const auto q = MatchCircular(prev, cur, CircularMatchOptions{});
    n = q.size();
    benchmark::DoNotOptimize(q.data());
  }
  state.counters["quads"] = static_cast<double>(n);
}
BENCHMARK(BM_MatchCircular)->Unit(benchmark::kMillisecond);

// The front end of one VO step: extract the current pair, close circles with the
// previous pair's features (computed in the previous step).
void BM_FrontEndStep(benchmark::State& state) {
  const Frames f = LoadFrames();
  const auto prev = *ExtractStereoFeatures(f.left[0], f.right[0], FeatureOptions{});
  std::size_t n = 0;
  for (auto _ : state) {
    const auto cur = ExtractStereoFeatures(f.left[1], f.right[1], FeatureOptions{});
    const auto q = MatchCircular(prev, *cur, CircularMatchOptions{});
    n = q.size();
    benchmark::DoNotOptimize(q.data());
  }
  state.counters["quads"] = static_cast<double>(n);
}
BENCHMARK(BM_FrontEndStep)->Unit(benchmark::kMillisecond);

void BM_MatchStereoDense(benchmark::State& state) {
  const Frames f = LoadFrames();
  const auto s = *ExtractStereoFeatures(f.left[1], f.right[1], FeatureOptions{});
  StereoMatchOptions o;
  o.max_disparity_px = 64.0;
  std::size_t n = 0;
  for (auto _ : state) {
    const auto m = MatchStereo(s, o);
    n = m.size();
    benchmark::DoNotOptimize(m.data());
  }
  state.counters["matches"] = static_cast<double>(n);
}
BENCHMARK(BM_MatchStereoDense)->Unit(benchmark::kMillisecond);

// The closed loop's mapping cloud (StereoBM at half resolution) on a real
// pair, without (0) and with (1) the left-right consistency check, whose
// mirrored second matching is the price of dropping unconfirmed disparities.
void BM_StereoCloud(benchmark::State& state) {
  const Frames f = LoadFrames();
  StereoCloudOptions o;
  o.lr_check_px = state.range(0) ? 1 : -1;
  StereoCloudBuilder builder(f.rectifier->rig(), o);
  std::size_t n = 0;
  for (auto _ : state) {
    auto c = builder.Compute(f.left[1], f.right[1]);
    ASV_CHECK(c.ok(), "stereo cloud");
    n = c->points_C.size();
    benchmark::DoNotOptimize(c->points_C.data());
  }
  state.counters["points"] = static_cast<double>(n);
}
BENCHMARK(BM_StereoCloud)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Peer: OpenCV ORB (500 features per image) on both images of both frames'
// current pair, and brute-force Hamming matching with cross-check for the two
// matchings a circular step needs at least (cur-left/cur-right, prev-left/cur-left).
void BM_OpenCvOrbBruteForce(benchmark::State& state) {
  const Frames f = LoadFrames();
  auto orb = cv::ORB::create(500);
  cv::BFMatcher bf(cv::NORM_HAMMING, /*crossCheck=*/true);
  std::vector<cv::KeyPoint> kp0;
  cv::Mat d0;
  orb->detectAndCompute(f.left[0], cv::noArray(), kp0, d0);
  std::size_t n = 0;
  for (auto _ : state) {
    std::vector<cv::KeyPoint> kl, kr;
    cv::Mat dl, dr;
    orb->detectAndCompute(f.left[1], cv::noArray(), kl, dl);
    orb->detectAndCompute(f.right[1], cv::noArray(), kr, dr);
    std::vector<cv::DMatch> stereo, temporal;
    bf.match(dl, dr, stereo);
    bf.match(d0, dl, temporal);
    n = stereo.size() + temporal.size();
    benchmark::DoNotOptimize(stereo.data());
  }
  state.counters["matches"] = static_cast<double>(n);
}
BENCHMARK(BM_OpenCvOrbBruteForce)->Unit(benchmark::kMillisecond);

}  // namespace
