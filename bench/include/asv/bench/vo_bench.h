// Speed of one full VO step: feature extraction, stereo
// and circular matching, triangulation, egomotion and the Kalman filter, i.e.
// one VoPoseSource::Update on a rendered 752 x 480 rectified pair. Shared by
// bench/vo_bench.cc (Google Benchmark) and `asv bench vo`.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/core/time.h"
#include "asv/vision/pose_source.h"

namespace asv::bench {

struct VoBenchOptions {
  std::string scenario = "indoor-test1";  // catalogue name or YAML path
  int frames = 60;                        // rendered frames (at 15 Hz) to time
  double rate_hz = 15.0;
  std::uint64_t seed = 1;
  // Keyframes of the VO's sliding-window refinement: >= 2 on, 0 off, -1 the default (off).
  int window_keyframes = -1;
  Status Validate() const;
};

// The rendered input: frames of the scenario's default flight (render engineer's
// DefaultFlight), rendered once, before anything is timed.
struct VoBenchSequence {
  StereoRig rig;
  std::vector<vision::PoseSourceInput> frames;  // with T_W_B_true
  std::string renderer;                         // GL renderer description
};
Result<VoBenchSequence> RenderVoBenchSequence(const VoBenchOptions& options);

struct VoBenchResult {
  int frames = 0;
  double vo_ms_median = 0.0, vo_ms_p95 = 0.0, vo_ms_max = 0.0;
  double features_ms_median = 0.0, matching_ms_median = 0.0;
  double egomotion_ms_median = 0.0, filter_ms_median = 0.0;
  double inliers_median = 0.0;
  // Per-stage 95th percentiles, and the stage medians over the slowest 5 % of
  // frames (those at or above vo_ms_p95): which stage makes the tail.
  double features_ms_p95 = 0.0, matching_ms_p95 = 0.0, egomotion_ms_p95 = 0.0;
  double tail_features_ms = 0.0, tail_matching_ms = 0.0, tail_egomotion_ms = 0.0;
  // Thread CPU time of each Update (CLOCK_THREAD_CPUTIME_ID): on a shared,
  // loaded machine the wall-clock figures include time the thread waited for a
  // core; the CPU figures do not.
  double vo_cpu_ms_median = 0.0, vo_cpu_ms_p95 = 0.0;
  int vo_failures = 0;
  // Sliding-window refinement: frames it ran on and its median / max time there.
  int window_runs = 0;
  double window_ms_median = 0.0, window_ms_max = 0.0;
  std::string renderer;
};

// Runs a fresh VoPoseSource over the sequence, timing each Update (steady clock,
// this thread only). The first frame (initialisation, no motion) is not counted.
VoBenchResult TimeVo(const VoBenchSequence& sequence, std::uint64_t seed, int window_keyframes = -1);

// Median / percentile (linear interpolation) of a sample.
double SamplePercentile(std::vector<double> v, double p);

}  // namespace asv::bench
