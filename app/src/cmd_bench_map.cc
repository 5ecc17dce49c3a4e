// `asv bench map [--json] [--stride S] [--repetitions N]`: the voxel grid side by
// side with OctoMap on the same depth-camera cloud (see
// bench/include/asv/bench/map_bench.h). --json prints one object:
// {"asv_ms", "octomap_ms", "speedup", "points", ...} for the cloud (full by default).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "asv/bench/map_bench.h"
#include "command.h"
#include "json_text.h"

namespace asv::app {
namespace {

struct BenchMapArgs {
  std::string scene = "indoor";
  int stride = 1;
  int repetitions = 5;
  bool json = false;
};

int Run(const BenchMapArgs& a) {
  auto f = bench::MeasureMap(a.scene, a.stride, a.repetitions);
  if (!f.ok()) return ReportStatus("bench map", f.status());
  nlohmann::json j;
  j["asv_ms"] = f->asv_ms;
  j["octomap_ms"] = f->octomap_ms;
  j["speedup"] = f->speedup;
  j["points"] = f->points;
  j["asv_distance_field_ms"] = f->asv_esdf_ms;
  j["asv_endpoint_mpts_per_s"] = f->asv_endpoint_mpts;
  j["octomap_endpoint_mpts_per_s"] = f->octomap_endpoint_mpts;
  j["distance_query_ns"] = f->query_ns;
  j["bytes_per_cube"] = f->bytes_per_cube;
  j["bytes_per_cube_with_halo"] = f->bytes_per_cube_with_halo;
  j["cubes"] = f->cubes;
  j["cubes_with_halo"] = f->cubes_with_halo;
  j["scratch_bytes"] = f->scratch_bytes;
  j["asv_memory_bytes"] = f->asv_bytes;
  j["octomap_memory_bytes"] = f->octomap_bytes;
  j["repetitions"] = f->repetitions;
  j["stride"] = a.stride;
  j["scene"] = a.scene;
  if (a.json) {
    std::printf("%s\n", JsonText(j).c_str());
    return 0;
  }
  std::printf("voxel grid vs OctoMap, %s depth cloud, stride %d: %zu points, 0.1 m, rays to 10 m\n",
              a.scene.c_str(), a.stride, f->points);
  std::printf("  insert with ray casting: asv %.2f ms, octomap %.2f ms, speedup %.1fx\n", f->asv_ms, f->octomap_ms,
              f->speedup);
  std::printf("  distance-field update after it: %.2f ms\n", f->asv_esdf_ms);
  std::printf("  endpoints only: asv %.1f M points/s, octomap %.1f M points/s\n", f->asv_endpoint_mpts,
              f->octomap_endpoint_mpts);
  std::printf("  DistanceToObstacle: %.1f ns per query\n", f->query_ns);
  std::printf("  memory: %.2f bytes per allocated cube after the insert (%zu cubes); %.2f with the distance halo "
              "(%zu cubes, %zu bytes; octomap %zu bytes); %zu bytes of reusable scratch\n",
              f->bytes_per_cube, f->cubes, f->bytes_per_cube_with_halo, f->cubes_with_halo, f->asv_bytes,
              f->octomap_bytes, f->scratch_bytes);
  return 0;
}

}  // namespace

void AddBenchMapCommand(CLI::App& root, CommandTable& table) {
  CLI::App* group = FindOrAddSubcommand(root, "bench", "Benchmarks");
  CLI::App* sub = group->add_subcommand("map", "Voxel grid vs OctoMap: insertion, endpoint updates, queries, memory");
  auto a = std::make_shared<BenchMapArgs>();
  sub->add_option("--stride", a->stride, "pixel stride of the depth cloud (1: 752 x 480, 4: 188 x 120)")
      ->capture_default_str();
  sub->add_option("--scene", a->scene, "depth cloud: indoor (indoor-test1, rays 1.5-5 m) or plant (plant-HH, rays 8-9.5 m)")
      ->check(CLI::IsMember({"indoor", "plant"}))
      ->capture_default_str();
  sub->add_option("--repetitions", a->repetitions, "runs per figure (medians)")->capture_default_str();
  sub->add_flag("--json", a->json, "print one JSON object");
  table.Add(sub, [a] { return Run(*a); });
}

}  // namespace asv::app
