// Google Benchmark program for the mapping module: the
// voxel grid side by side with OctoMap on the same depth-camera clouds of
// indoor-test1 (752 x 480 = ~361k points, and 4 x 4 subsampled = ~22k), at 0.1 m,
// rays to 10 m; endpoint-only updates; the nearest-obstacle query.
#include <benchmark/benchmark.h>

#include "asv/bench/map_bench.h"
#include "asv/core/random.h"
#include "asv/mapping/octomap_baseline.h"
#include "asv/mapping/voxel_grid.h"

namespace {

using namespace asv;

// Argument: 1 / 4 the indoor cloud at that pixel stride (rays 1.5-5 m), 11 / 14
// the plant cloud (rays 8-9.5 m, bench::MakePlantDepthCloud) at stride 1 / 4.
const bench::DepthCloud& Cloud(int arg) {
  static const bench::DepthCloud full = *bench::MakeIndoorDepthCloud(1, 10.0);
  static const bench::DepthCloud sub = *bench::MakeIndoorDepthCloud(4, 10.0);
  static const bench::DepthCloud plant_full = *bench::MakePlantDepthCloud(1, 10.0);
  static const bench::DepthCloud plant_sub = *bench::MakePlantDepthCloud(4, 10.0);
  switch (arg) {
    case 1: return full;
    case 4: return sub;
    case 11: return plant_full;
    default: return plant_sub;
  }
}

mapping::VoxelGridOptions Options(bool rays) {
  mapping::VoxelGridOptions o;
  o.resolution_m = 0.1;
  o.max_range_m = 10.0;
  o.ray_clearing = rays;
  o.update_distance_field = false;
  return o;
}

// Insert with free-space ray casting into a fresh grid (the distance field is
// deferred; BM_AsvInsertWithDistanceField includes it).
void BM_AsvInsertRays(benchmark::State& state) {
  const auto& c = Cloud(static_cast<int>(state.range(0)));
  mapping::InsertStats st;
  std::size_t cubes = 0;
  for (auto _ : state) {
    mapping::VoxelGrid g(Options(true));
    st = g.InsertPoints(c.points_W, c.origin_W, 0, 0.0);
    benchmark::DoNotOptimize(st);
    cubes = g.NumMapCubes();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.points_W.size()));
  state.counters["end_cubes"] = static_cast<double>(st.counted);  // one ray each
  state.counters["map_cubes"] = static_cast<double>(cubes);
}
BENCHMARK(BM_AsvInsertRays)->Arg(1)->Arg(4)->Arg(11)->Arg(14)->Unit(benchmark::kMillisecond);

void BM_AsvInsertWithDistanceField(benchmark::State& state) {
  const auto& c = Cloud(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    mapping::VoxelGridOptions o = Options(true);
    o.update_distance_field = true;
    o.hover_guard_m = -1;  // one insert makes obstacles (threshold 3 below would need 3 views)
    o.obstacle_threshold = 1;
    mapping::VoxelGrid g(o);
    benchmark::DoNotOptimize(g.InsertPoints(c.points_W, c.origin_W, 0, 0.0));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.points_W.size()));
}
BENCHMARK(BM_AsvInsertWithDistanceField)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_OctoMapInsertPointCloud(benchmark::State& state) {
  const auto& c = Cloud(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    mapping::OctoMapBaseline b(0.1, 10.0);
    benchmark::DoNotOptimize(b.InsertPointCloud(c.points_W, c.origin_W));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.points_W.size()));
}
BENCHMARK(BM_OctoMapInsertPointCloud)->Arg(1)->Arg(4)->Arg(11)->Arg(14)->Unit(benchmark::kMillisecond);

void BM_AsvEndpointsOnly(benchmark::State& state) {
  const auto& c = Cloud(1);
  for (auto _ : state) {
    mapping::VoxelGrid g(Options(false));
    benchmark::DoNotOptimize(g.InsertPoints(c.points_W, c.origin_W, 0, 0.0));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.points_W.size()));
}
BENCHMARK(BM_AsvEndpointsOnly)->Unit(benchmark::kMillisecond);

void BM_OctoMapUpdateNodeLoop(benchmark::State& state) {
  const auto& c = Cloud(1);
  for (auto _ : state) {
    mapping::OctoMapBaseline b(0.1, 10.0);
    benchmark::DoNotOptimize(b.UpdateEndpoints(c.points_W));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.points_W.size()));
}
BENCHMARK(BM_OctoMapUpdateNodeLoop)->Unit(benchmark::kMillisecond);

void BM_DistanceToObstacle(benchmark::State& state) {
  const auto& c = Cloud(4);
  mapping::VoxelGridOptions o = Options(true);
  o.update_distance_field = true;
  o.obstacle_threshold = 1;
  mapping::VoxelGrid grid(o);
  grid.InsertPoints(c.points_W, c.origin_W, 0, 0.0);
  const mapping::VoxelGrid* g = &grid;
  RandomStream rng(42);
  std::vector<Eigen::Vector3d> q(4096);
  for (auto& p : q) p = Eigen::Vector3d(rng.Uniform(0, 4), rng.Uniform(0, 4), rng.Uniform(0, 3));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(g->DistanceToObstacle(q[i++ & 4095]));
}
BENCHMARK(BM_DistanceToObstacle);

}  // namespace
