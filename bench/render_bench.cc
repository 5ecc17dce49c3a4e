// Render speed: one stereo pair with depth read-back at
// 752 x 480 for indoor-test1 along its default flight, with 1 and 2 llvmpipe
// threads. Targets: >= 40 pairs/s with one thread, >= 60 with two. Each thread
// count runs in its own forked process (llvmpipe reads LP_NUM_THREADS once per
// process); the time per iteration is the child's wall time of the pair.
// Run: build-*/bench/asv_bench_render [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include "asv/bench/render_bench.h"
#include "asv/core/scenario_catalog.h"

namespace {

void BM_RenderStereoPairWithDepth(benchmark::State& state) {
  auto sc = asv::ResolveScenario("indoor-test1");
  if (!sc.ok()) {
    state.SkipWithError(sc.status().message().c_str());
    return;
  }
  auto poses = asv::bench::BenchPoses(*sc);
  if (!poses.ok()) {
    state.SkipWithError(poses.status().message().c_str());
    return;
  }
  asv::render::RenderOptions ro;
  ro.threads = static_cast<int>(state.range(0));
  auto worker = asv::bench::RenderWorker::Start(*sc, ro, *poses);
  if (!worker.ok()) {
    state.SkipWithError(worker.status().message().c_str());
    return;
  }
  for (int k = 0; k < 10; ++k) (void)(*worker)->RenderNext();  // warm-up
  for (auto _ : state) {
    auto dt = (*worker)->RenderNext();
    if (!dt.ok()) {
      state.SkipWithError(dt.status().message().c_str());
      return;
    }
    state.SetIterationTime(*dt);
  }
  state.counters["pairs_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel((*worker)->renderer());
}

BENCHMARK(BM_RenderStereoPairWithDepth)->Arg(1)->Arg(2)->ArgName("threads")->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
