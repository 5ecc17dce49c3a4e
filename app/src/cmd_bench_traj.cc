// `asv bench traj [--json] [--repetitions N]`: build time of the quintic
// trajectory supervisor (bench/traj_timing.h). Targets: per_segment_us <= 2,
// waypoints20_us <= 50.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "asv/bench/traj_timing.h"
#include "command.h"
#include "json_text.h"

namespace asv::app {

void AddBenchTrajCommand(CLI::App& root, CommandTable& table) {
  CLI::App* bench = FindOrAddSubcommand(root, "bench", "Benchmarks");
  CLI::App* sub = bench->add_subcommand("traj", "Quintic trajectory build time");
  auto json = std::make_shared<bool>(false);
  auto reps = std::make_shared<int>(2000);
  auto seed = std::make_shared<std::uint64_t>(42);
  sub->add_flag("--json", *json, "print one JSON object");
  sub->add_option("--repetitions", *reps, "builds per figure (median)")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--seed", *seed, "seed of the random waypoint sets")->capture_default_str();
  table.Add(sub, [json, reps, seed] {
    const bench::TrajTiming t = bench::MeasureTrajTiming(*reps, *seed);
    if (*json) {
      nlohmann::json j = {{"per_segment_us", t.per_segment_us},
                          {"waypoints20_us", t.waypoints20_us},
                          {"repetitions", t.repetitions},
                          {"target_per_segment_us", 2.0},
                          {"target_waypoints20_us", 50.0}};
      std::printf("%s\n", JsonText(j).c_str());
    } else {
      std::printf("quintic build: %.3f us per segment (target <= 2), %.2f us for 20 waypoints (target <= 50), "
                  "median of %d\n", t.per_segment_us, t.waypoints20_us, t.repetitions);
    }
    return t.per_segment_us <= 2.0 && t.waypoints20_us <= 50.0 ? 0 : 1;
  });
}

}  // namespace asv::app
