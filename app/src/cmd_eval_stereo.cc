// `asv eval stereo`: sparse stereo matches (or a given dense disparity image)
// against a ground-truth disparity image; JSON on stdout.
#include <cstdio>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "asv/vision/disparity_eval.h"
#include "asv/vision/features.h"
#include "asv/vision/stereo_matcher.h"
#include "command.h"
#include "json_text.h"

namespace asv::app {
namespace {

struct EvalStereoArgs {
  std::string left, right, gt, mask, disparity;
  double gt_scale = 1.0;
  double disparity_scale = 0.0;  // 0: same as gt_scale
  double max_disparity_px = 0.0;  // 0: from the ground truth's largest value
};

Result<cv::Mat> ReadImage(const std::string& path, int flags, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::NotFound(what + " " + path + ": no such file");
  }
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) return Status::InvalidInput(what + " " + path + ": not a readable image");
  return m;
}

int RunEvalStereo(const EvalStereoArgs& a) {
  const char* cmd = "eval stereo";
  // Ground truth and masks keep their bit depth (16-bit KITTI) as one channel.
  auto gt = ReadImage(a.gt, cv::IMREAD_ANYDEPTH, "ground truth");
  if (!gt.ok()) return ReportStatus(cmd, gt.status());
  vision::DisparityTruth truth;
  truth.raw = *gt;
  truth.scale = a.gt_scale;
  if (!a.mask.empty()) {
    auto mask = ReadImage(a.mask, cv::IMREAD_GRAYSCALE, "mask");
    if (!mask.ok()) return ReportStatus(cmd, mask.status());
    if (mask->size() != gt->size()) {
      return ReportStatus(cmd, Status::InvalidInput(fmt::format("mask {}: {} x {} pixels, the ground truth {} is {} x {}",
                                                                a.mask, mask->cols, mask->rows, a.gt, gt->cols,
                                                                gt->rows)));
    }
    truth.mask = *mask;
  }
  // Pixels with a true disparity (0 = unknown) that the mask counts: none is bad input.
  cv::Mat known;
  if (gt->channels() == 1) {
    known = *gt != 0;
    if (!truth.mask.empty()) known &= truth.mask == 255;
  }
  if (known.empty() || cv::countNonZero(known) == 0) {
    return ReportStatus(cmd, Status::InvalidInput(a.gt + ": no pixel has a ground-truth disparity" +
                                                  std::string(truth.mask.empty() ? "" : " inside the mask") +
                                                  " (0 means unknown), or the image is not one channel"));
  }
  if (Status s = truth.Validate(); !s.ok()) {
    return ReportStatus(cmd, Status::InvalidInput(a.gt + ": " + s.message()));
  }
  nlohmann::json out;
  Result<vision::DisparityErrorStats> stats = Status::Failed("not evaluated");
  if (!a.disparity.empty()) {
    auto est = ReadImage(a.disparity, cv::IMREAD_ANYDEPTH, "disparity");
    if (!est.ok()) return ReportStatus(cmd, est.status());
    const double scale = a.disparity_scale > 0.0 ? a.disparity_scale : a.gt_scale;
    stats = vision::EvaluateDenseDisparity(*est, scale, truth);
    if (!stats.ok()) {
      return ReportStatus(cmd, Status::InvalidInput(a.disparity + ": " + stats.status().message()));
    }
    out["mode"] = "dense";
  } else {
    if (a.left.empty() || a.right.empty()) {
      return ReportStatus(cmd, Status::InvalidInput("--left and --right are required without --disparity"));
    }
    auto left = ReadImage(a.left, cv::IMREAD_GRAYSCALE, "left image");
    if (!left.ok()) return ReportStatus(cmd, left.status());
    auto right = ReadImage(a.right, cv::IMREAD_GRAYSCALE, "right image");
    if (!right.ok()) return ReportStatus(cmd, right.status());
    if (left->size() != right->size() || left->size() != truth.raw.size()) {
      return ReportStatus(cmd, Status::InvalidInput(a.left + ", " + a.right + ", " + a.gt +
                                                    ": image sizes differ"));
    }
    vision::FeatureOptions fo = vision::SparseEvalFeatureOptions();
    auto features = vision::ExtractStereoFeatures(*left, *right, fo);
    if (!features.ok()) return ReportStatus(cmd, features.status());
    vision::StereoMatchOptions so = vision::SparseEvalMatchOptions();
    double max_d = a.max_disparity_px;
    if (!(max_d > 0.0)) {
      double mx = 0.0;
      cv::minMaxLoc(truth.raw, nullptr, &mx);
      // The search range covers the scene's largest true disparity plus 10 %.
      max_d = std::max(8.0, 1.1 * mx / truth.scale);
      out["max_disparity_from_gt"] = true;
    }
    so.max_disparity_px = max_d;
    const auto matches = vision::MatchStereo(*features, so);
    std::vector<vision::SparseDisparity> sparse;
    sparse.reserve(matches.size());
    for (const auto& m : matches) sparse.push_back({m.uv_left, m.disparity_px});
    stats = vision::EvaluateSparseDisparity(sparse, truth);
    if (!stats.ok()) return ReportStatus(cmd, stats.status());
    out["mode"] = "sparse";
    out["matches"] = matches.size();
    out["features_left"] = features->left.features.size();
    out["max_disparity_px"] = max_d;
  }
  out["n"] = stats->n;
  out["pct_bad_1px"] = stats->pct_bad_1px;
  out["pct_bad_2px"] = stats->pct_bad_2px;
  out["mean_abs_error_px"] = stats->mean_abs_error_px;
  std::printf("%s\n", JsonText(out, 2).c_str());
  return 0;
}

}  // namespace

void AddEvalStereoCommand(CLI::App& root, CommandTable& table) {
  CLI::App* eval = FindOrAddSubcommand(root, "eval", "Evaluate results against ground truth");
  CLI::App* sub = eval->add_subcommand(
      "stereo", "Sparse stereo matches (or a dense disparity image) against ground-truth disparity");
  auto args = std::make_shared<EvalStereoArgs>();
  sub->add_option("--left", args->left, "left rectified image");
  sub->add_option("--right", args->right, "right rectified image");
  sub->add_option("--gt", args->gt, "ground-truth disparity image (value / scale, 0 = unknown)")
      ->required();
  sub->add_option("--gt-scale", args->gt_scale, "ground-truth scale (Middlebury 16/8/4, KITTI 256)")
      ->required()
      ->check(CLI::Range(1e-3, 1e6));
  sub->add_option("--mask", args->mask, "evaluation mask: pixels with value 255 are counted");
  sub->add_option("--disparity", args->disparity, "dense disparity image to evaluate instead");
  sub->add_option("--disparity-scale", args->disparity_scale,
                  "scale of --disparity (default: the ground truth's)")
      ->check(CLI::Range(0.0, 1e6));
  sub->add_option("--max-disparity", args->max_disparity_px,
                  "sparse search range in pixels (default: from the ground truth)")
      ->check(CLI::Range(0.0, 4096.0));
  table.Add(sub, [args] { return RunEvalStereo(*args); });
}

}  // namespace asv::app
