// Google Benchmark of the quintic trajectory supervisor's Build (targets:
// <= 2 us per segment, <= 50 us for 20 waypoints). Results: bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include "asv/bench/traj_timing.h"
#include "asv/planning/quintic_trajectory.h"

namespace {

void BM_QuinticBuild(benchmark::State& state) {
  const auto pts = asv::bench::RandomWaypoints(static_cast<int>(state.range(0)), 42);
  const asv::planning::TrajectoryOptions opt;
  for (auto _ : state) {
    auto tr = asv::planning::QuinticTrajectory::Build(pts, {}, {}, opt);
    benchmark::DoNotOptimize(tr);
  }
  state.counters["us_per_segment"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(state.range(0) - 1),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_QuinticBuild)->Arg(2)->Arg(20)->Arg(101)->Unit(benchmark::kMicrosecond);

void BM_QuinticSample(benchmark::State& state) {
  const auto pts = asv::bench::RandomWaypoints(20, 42);
  auto tr = asv::planning::QuinticTrajectory::Build(pts, {}, {}, {});
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tr->Sample(t));
    t += 0.01;
    if (t > tr->Duration()) t = 0.0;
  }
}
BENCHMARK(BM_QuinticSample);

}  // namespace
