// Google Benchmark of one full VO step: a VoPoseSource
// update (extraction, matching, triangulation, egomotion, filter) per rendered
// 752 x 480 pair of indoor-test1's default flight. Frames are rendered before
// timing; each benchmark iteration is one frame, cycling through the sequence
// with a fresh pose source per pass (the first, initialising frame of a pass is
// excluded by PauseTiming).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "asv/bench/vo_bench.h"

namespace {

// Renders the sequence (not timed: called before the benchmark loop; with a
// fixed iteration count each benchmark function runs once).
asv::bench::VoBenchSequence RenderOrExit() {
  auto s = asv::bench::RenderVoBenchSequence(asv::bench::VoBenchOptions{});
  if (!s.ok()) {
    std::fprintf(stderr, "vo bench: %s\n", s.status().message().c_str());
    std::exit(2);
  }
  return std::move(s).value();
}

void BM_VoStep(benchmark::State& state) {
  const asv::bench::VoBenchSequence seq = RenderOrExit();
  std::unique_ptr<asv::vision::VoPoseSource> vo;
  std::size_t i = 0;
  for (auto _ : state) {
    if (vo == nullptr || i == seq.frames.size()) {
      state.PauseTiming();
      asv::vision::VoPoseSourceOptions o;
      o.T_W_B_initial = *seq.frames.front().T_W_B_true;
      vo = std::make_unique<asv::vision::VoPoseSource>(seq.rig, o);
      (void)vo->Update(seq.frames.front());
      i = 1;
      state.ResumeTiming();
    }
    auto e = vo->Update(seq.frames[i++]);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_VoStep)->Unit(benchmark::kMillisecond)->Iterations(3 * 59);

// The same pass as `asv bench vo`: per-frame median and p95 as counters.
void BM_VoSequence(benchmark::State& state) {
  const asv::bench::VoBenchSequence seq = RenderOrExit();
  asv::bench::VoBenchResult r;
  for (auto _ : state) r = asv::bench::TimeVo(seq, 1);
  state.counters["vo_ms_median"] = r.vo_ms_median;
  state.counters["vo_ms_p95"] = r.vo_ms_p95;
  state.counters["inliers_median"] = r.inliers_median;
}
BENCHMARK(BM_VoSequence)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
