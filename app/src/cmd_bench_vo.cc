// `asv bench vo [--json] [--scenario S] [--frames N] [--seed N]`: times one full
// VO step (extraction, matching, triangulation, egomotion, filter) per rendered
// 752 x 480 pair. With --json prints one object:
// {"vo_ms_median": ..., "vo_ms_p95": ..., ...}.
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "asv/bench/vo_bench.h"
#include "command.h"
#include "json_text.h"

namespace asv::app {

void AddBenchVoCommand(CLI::App& root, CommandTable& table) {
  CLI::App* bench = FindOrAddSubcommand(root, "bench", "Benchmarks");
  auto opt = std::make_shared<bench::VoBenchOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* sub = bench->add_subcommand("vo", "Time the stereo VO step on a rendered sequence");
  sub->add_flag("--json", *json, "Print one JSON object");
  sub->add_option("--scenario", opt->scenario, "Scenario name or YAML path")->capture_default_str();
  sub->add_option("--frames", opt->frames, "Frames to render and time")->capture_default_str();
  sub->add_option("--seed", opt->seed, "Render and RANSAC seed")->capture_default_str();
  sub->add_option("--window-keyframes", opt->window_keyframes,
                  "Keyframes of the sliding-window refinement (>= 2: on; 0: off; -1: the default, off)")
      ->capture_default_str();
  table.Add(sub, [opt, json] {
    auto seq = bench::RenderVoBenchSequence(*opt);
    if (!seq.ok()) return ReportStatus("bench vo", seq.status());
    const bench::VoBenchResult r = bench::TimeVo(*seq, opt->seed, opt->window_keyframes);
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
    j["scenario"] = opt->scenario;
    j["renderer"] = r.renderer;
    if (*json) {
      std::printf("%s\n", JsonText(j).c_str());
    } else {
      std::printf("vo step over %d frames of %s: median %.2f ms, p95 %.2f ms (features %.2f, matching %.2f, "
                  "egomotion %.2f, filter %.3f ms), inliers %.0f\n",
                  r.frames, opt->scenario.c_str(), r.vo_ms_median, r.vo_ms_p95, r.features_ms_median,
                  r.matching_ms_median, r.egomotion_ms_median, r.filter_ms_median, r.inliers_median);
    }
    return 0;
  });
}

}  // namespace asv::app
