// `asv bench render [--json] [--threads N] [--pairs N] [--scenario S]`: stereo
// pairs with depth per second at 752 x 480 (bench/render_bench.h). Targets for
// indoor-test1: >= 40 pairs/s with one llvmpipe thread, >= 60 with two.
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "asv/bench/render_bench.h"
#include "asv/core/scenario_catalog.h"
#include "command.h"
#include "json_text.h"

namespace asv::app {

void AddBenchRenderCommand(CLI::App& root, CommandTable& table) {
  CLI::App* bench = FindOrAddSubcommand(root, "bench", "Benchmarks");
  CLI::App* sub = bench->add_subcommand("render", "Stereo render speed (pairs with depth per second)");
  auto json = std::make_shared<bool>(false);
  auto opt = std::make_shared<bench::RenderBenchOptions>();
  auto scenario = std::make_shared<std::string>("indoor-test1");
  sub->add_flag("--json", *json, "print one JSON object");
  sub->add_option("--threads", opt->threads, "llvmpipe threads")->capture_default_str();
  sub->add_option("--pairs", opt->pairs, "timed stereo pairs")->capture_default_str();
  sub->add_option("--scenario", *scenario, "scenario name or YAML file")->capture_default_str();
  table.Add(sub, [json, opt, scenario] {
    auto sc = ResolveScenario(*scenario);
    if (!sc.ok()) return ReportStatus("bench render", sc.status());
    auto r = bench::MeasureRenderPairs(*sc, *opt);
    if (!r.ok()) return ReportStatus("bench render", r.status());
    const double target = r->threads >= 2 ? 60.0 : 40.0;
    if (*json) {
      nlohmann::json j = {{"pairs_per_s", r->pairs_per_s}, {"threads", r->threads},
                          {"ms_per_pair", r->ms_per_pair}, {"pairs", r->pairs},
                          {"scenario", *scenario},         {"width", 752},
                          {"height", 480},                 {"target_pairs_per_s", target},
                          {"renderer", r->renderer}};
      std::printf("%s\n", JsonText(j).c_str());
    } else {
      std::printf("render %s: %.1f stereo pairs/s with depth (%.2f ms per pair), %d llvmpipe thread(s), "
                  "%d pairs; target >= %.0f; %s\n",
                  scenario->c_str(), r->pairs_per_s, r->ms_per_pair, r->threads, r->pairs, target,
                  r->renderer.c_str());
    }
    return 0;
  });
}

}  // namespace asv::app
