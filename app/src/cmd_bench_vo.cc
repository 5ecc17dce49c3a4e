// `asv bench vo [--json] [--scenario S] [--frames N] [--seed N]`: times one full
// VO step (extraction, matching, triangulation, egomotion, filter) per rendered
// 752 x 480 pair. With `--dataset DIR [--format euroc|kitti]` the pairs are a
// recorded sequence's instead (read and rectified before timing, at most
// --frames of them, the constant-velocity filter: no IMU), and OpenCV runs on
// one thread. With --json prints one object:
// {"vo_ms_median": ..., "vo_ms_p95": ..., ...}.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "asv/bench/vo_bench.h"
#include "command.h"
#include "json_text.h"
#include "replay_pipeline.h"

namespace asv::app {

namespace {

// The frames of a recorded sequence, rectified, as the bench's input.
Result<bench::VoBenchSequence> LoadDatasetSequence(const std::string& dir, const std::string& format, int frames) {
  ReplayOptions o;
  o.dataset = dir;
  o.format = format.empty() ? (std::filesystem::is_directory(std::filesystem::path(dir) / "image_0") ? "kitti" : "euroc")
                            : format;
  if (o.format != "euroc" && o.format != "kitti") {
    return Status::InvalidInput(fmt::format("--format must be euroc or kitti, got '{}'", o.format));
  }
  o.use_imu = false;
  auto in = OpenReplayDataset(o);
  if (!in.ok()) return in.status();
  bench::VoBenchSequence seq;
  seq.rig = in->rect.rig();
  seq.renderer = fmt::format("dataset {} ({})", dir, o.format);
  const std::size_t n = frames > 0 ? std::min<std::size_t>(frames, in->seq.frames.size()) : in->seq.frames.size();
  for (std::size_t i = 0; i < n; ++i) {
    const datasets::StereoFrame& f = in->seq.frames[i];
    cv::Mat l, r;
    vision::PoseSourceInput p;
    p.t_ns = f.t_ns;
    ASV_RETURN_IF_ERROR(datasets::LoadGrayImage(f.left, &l));
    ASV_RETURN_IF_ERROR(datasets::LoadGrayImage(f.right, &r));
    ASV_RETURN_IF_ERROR(in->rect.Rectify(l, r, &p.left, &p.right));
    p.T_W_B_true = datasets::InterpolatePose(in->seq.ground_truth, f.t_ns);
    seq.frames.push_back(std::move(p));
  }
  return seq;
}

}  // namespace

void AddBenchVoCommand(CLI::App& root, CommandTable& table) {
  CLI::App* bench = FindOrAddSubcommand(root, "bench", "Benchmarks");
  auto opt = std::make_shared<bench::VoBenchOptions>();
  auto json = std::make_shared<bool>(false);
  auto dataset = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>();
  CLI::App* sub = bench->add_subcommand("vo", "Time the stereo VO step on a rendered sequence");
  sub->add_flag("--json", *json, "Print one JSON object");
  sub->add_option("--scenario", opt->scenario, "Scenario name or YAML path")->capture_default_str();
  sub->add_option("--frames", opt->frames, "Frames to render and time (with --dataset: at most this many; 0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--dataset", *dataset, "Time a recorded sequence instead (EuRoC: holding mav0/; KITTI: sequences/NN)");
  sub->add_option("--format", *format, "The dataset's format: euroc or kitti (default: kitti when DIR/image_0 exists)");
  sub->add_option("--seed", opt->seed, "Render and RANSAC seed")->capture_default_str();
  sub->add_option("--window-keyframes", opt->window_keyframes,
                  "Keyframes of the sliding-window refinement (>= 2: on; 0: off; -1: the default, off)")
      ->capture_default_str();
  table.Add(sub, [opt, json, dataset, format, sub] {
    const bool recorded = !dataset->empty();
    if (recorded && sub->count("--frames") == 0) opt->frames = 0;
    auto seq = recorded ? LoadDatasetSequence(*dataset, *format, opt->frames) : bench::RenderVoBenchSequence(*opt);
    if (!seq.ok()) return ReportStatus("bench vo", seq.status());
    const int saved_threads = cv::getNumThreads();
    if (recorded) cv::setNumThreads(1);
    const bench::VoBenchResult r = bench::TimeVo(*seq, opt->seed, opt->window_keyframes);
    cv::setNumThreads(saved_threads);
    nlohmann::json j;
    j["vo_ms_median"] = r.vo_ms_median;
    j["vo_ms_p95"] = r.vo_ms_p95;
    j["vo_ms_max"] = r.vo_ms_max;
    j["window_runs"] = r.window_runs;
    j["window_ms_median"] = r.window_ms_median;
    j["window_ms_max"] = r.window_ms_max;
    j["features_ms_median"] = r.features_ms_median;
    j["matching_ms_median"] = r.matching_ms_median;
    j["egomotion_ms_median"] = r.egomotion_ms_median;
    j["filter_ms_median"] = r.filter_ms_median;
    j["inliers_median"] = r.inliers_median;
    j["features_ms_p95"] = r.features_ms_p95;
    j["matching_ms_p95"] = r.matching_ms_p95;
    j["egomotion_ms_p95"] = r.egomotion_ms_p95;
    j["tail_features_ms"] = r.tail_features_ms;
    j["tail_matching_ms"] = r.tail_matching_ms;
    j["tail_egomotion_ms"] = r.tail_egomotion_ms;
    j["vo_cpu_ms_median"] = r.vo_cpu_ms_median;
    j["vo_cpu_ms_p95"] = r.vo_cpu_ms_p95;
    j["vo_failures"] = r.vo_failures;
    j["frames"] = r.frames;
    if (recorded) {
      j["dataset"] = *dataset;
    } else {
      j["scenario"] = opt->scenario;
    }
    j["renderer"] = r.renderer;
    if (*json) {
      std::printf("%s\n", JsonText(j).c_str());
    } else {
      std::printf("vo step over %d frames of %s: median %.2f ms, p95 %.2f ms (features %.2f, matching %.2f, "
                  "egomotion %.2f, filter %.3f ms), inliers %.0f\n",
                  r.frames, recorded ? dataset->c_str() : opt->scenario.c_str(), r.vo_ms_median, r.vo_ms_p95, r.features_ms_median,
                  r.matching_ms_median, r.egomotion_ms_median, r.filter_ms_median, r.inliers_median);
    }
    return 0;
  });
}

}  // namespace asv::app
