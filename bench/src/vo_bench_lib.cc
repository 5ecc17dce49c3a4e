// Shared VO timing code (see asv/bench/vo_bench.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include <fmt/format.h>

#include "asv/core/statistics.h"
#include "asv/bench/vo_bench.h"
#include "asv/core/scenario_catalog.h"
#include "asv/render/default_flight.h"
#include "asv/render/stereo_renderer.h"

namespace asv::bench {

Status VoBenchOptions::Validate() const {
  if (frames < 2) return Status::InvalidInput("vo bench: frames must be >= 2");
  if (!(rate_hz > 0)) return Status::InvalidInput("vo bench: rate_hz must be > 0");
  if (window_keyframes == 1 || window_keyframes < -1) {
    return Status::InvalidInput("vo bench: window_keyframes must be -1, 0 or >= 2");
  }
  return Status::Ok();
}

double SamplePercentile(std::vector<double> v, double p) { return Percentile(std::move(v), p); }

Result<VoBenchSequence> RenderVoBenchSequence(const VoBenchOptions& o) {
  ASV_RETURN_IF_ERROR(o.Validate());
  auto sc = ResolveScenario(o.scenario);
  if (!sc.ok()) return sc.status();
  auto flight = render::DefaultFlight(*sc, static_cast<double>(o.frames) / o.rate_hz, o.rate_hz);
  if (!flight.ok()) return flight.status();
  render::RenderOptions ro;
  ro.seed = o.seed;
  ro.threads = 1;
  auto renderer = render::StereoRenderer::Create(*sc, ro);
  if (!renderer.ok()) return renderer.status();
  VoBenchSequence seq;
  seq.rig = ro.rig;
  seq.renderer = (*renderer)->Description();
  const int n = std::min<int>(o.frames, static_cast<int>(flight->size()));
  for (int i = 0; i < n; ++i) {
    const auto& [t, T_W_B] = (*flight)[i];
    auto img = (*renderer)->Render(T_W_B, /*with_depth=*/false, static_cast<std::uint64_t>(i));
    if (!img.ok()) return img.status();
    vision::PoseSourceInput in;
    in.t_ns = t;
    in.left = img->left;
    in.right = img->right;
    in.T_W_B_true = T_W_B;
    seq.frames.push_back(std::move(in));
  }
  return seq;
}

namespace {

// CPU time consumed by the calling thread, milliseconds.
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

VoBenchResult TimeVo(const VoBenchSequence& seq, std::uint64_t seed, int window_keyframes) {
  using Clock = std::chrono::steady_clock;
  vision::VoPoseSourceOptions vo_opt;
  vo_opt.odometry.egomotion.seed = seed;
  if (window_keyframes == 0) {
    vo_opt.odometry.window_refinement = false;
  } else if (window_keyframes > 0) {
    vo_opt.odometry.window_refinement = true;
    vo_opt.odometry.window_keyframes = window_keyframes;
  }
  if (!seq.frames.empty() && seq.frames.front().T_W_B_true) vo_opt.T_W_B_initial = *seq.frames.front().T_W_B_true;
  vision::VoPoseSource vo(seq.rig, vo_opt);
  std::vector<double> total, cpu, feat, match, ego, filt, inl, win;
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const double c0 = ThreadCpuMs();
    const auto t0 = Clock::now();
    auto e = vo.Update(seq.frames[i]);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const double cpu_ms = ThreadCpuMs() - c0;
    if (!e.ok() || i == 0) continue;
    total.push_back(ms);
    cpu.push_back(cpu_ms);
    feat.push_back(e->timings.features_ms);
    match.push_back(e->timings.matching_ms);
    ego.push_back(e->timings.egomotion_ms);
    filt.push_back(e->timings.filter_ms);
    inl.push_back(e->stats.inliers);
    if (e->timings.window_ms > 0) win.push_back(e->timings.window_ms);
  }
  VoBenchResult r;
  r.frames = static_cast<int>(total.size());
  r.vo_ms_median = SamplePercentile(total, 0.5);
  r.vo_ms_p95 = SamplePercentile(total, 0.95);
  r.vo_ms_max = SamplePercentile(total, 1.0);
  r.features_ms_median = SamplePercentile(feat, 0.5);
  r.matching_ms_median = SamplePercentile(match, 0.5);
  r.egomotion_ms_median = SamplePercentile(ego, 0.5);
  r.filter_ms_median = SamplePercentile(filt, 0.5);
  r.inliers_median = SamplePercentile(inl, 0.5);
  r.features_ms_p95 = SamplePercentile(feat, 0.95);
  r.matching_ms_p95 = SamplePercentile(match, 0.95);
  r.egomotion_ms_p95 = SamplePercentile(ego, 0.95);
  std::vector<double> tf, tm, te;
  for (std::size_t k = 0; k < total.size(); ++k) {
    if (total[k] < r.vo_ms_p95) continue;
    tf.push_back(feat[k]);
    tm.push_back(match[k]);
    te.push_back(ego[k]);
  }
  if (!tf.empty()) {
    r.tail_features_ms = SamplePercentile(tf, 0.5);
    r.tail_matching_ms = SamplePercentile(tm, 0.5);
    r.tail_egomotion_ms = SamplePercentile(te, 0.5);
  }
  r.vo_cpu_ms_median = SamplePercentile(cpu, 0.5);
  r.vo_cpu_ms_p95 = SamplePercentile(cpu, 0.95);
  r.vo_failures = vo.vo_failures();
  r.window_runs = static_cast<int>(win.size());
  if (!win.empty()) {
    r.window_ms_median = SamplePercentile(win, 0.5);
    r.window_ms_max = SamplePercentile(win, 1.0);
  }
  r.renderer = seq.renderer;
  return r;
}

}  // namespace asv::bench
