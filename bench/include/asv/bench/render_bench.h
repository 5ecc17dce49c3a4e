// Render speed: stereo pairs with depth read-back per second
// at the rig's 752 x 480 for a scenario (indoor-test1), along its default
// flight. Shared by bench/render_bench.cc (Google Benchmark) and
// `asv bench render`.
//
// llvmpipe takes its thread count once per process (render/gl_context.h), so a
// measurement with a given thread count either runs in a process that has not
// made a GL context yet (MeasureRenderPairs) or in a forked child process
// (RenderWorker), which is how one benchmark program compares 1 and 2 threads.
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "asv/core/pose.h"
#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/render/stereo_renderer.h"

namespace asv::bench {

struct RenderBenchOptions {
  int threads = 1;       // llvmpipe threads
  int pairs = 200;       // timed stereo pairs
  int warmup_pairs = 10; // untimed, first (shader compilation, caches)
  Status Validate() const;
};

struct RenderBenchResult {
  double pairs_per_s = 0.0;
  double ms_per_pair = 0.0;
  int threads = 0;
  int pairs = 0;
  std::string renderer;  // GL_RENDERER / GL_VERSION
};

// Poses of the first 60 s of the scenario's default flight at 15 Hz: the
// frames the vision engineers render.
Result<std::vector<Transform>> BenchPoses(const Scenario& scenario);

// Renders `pairs` stereo pairs with depth in this process (wall clock).
// Precondition for the thread count to apply: no GL context made before.
Result<RenderBenchResult> MeasureRenderPairs(const Scenario& scenario, const RenderBenchOptions& options);

// A renderer in a forked child process with its own llvmpipe thread count.
// RenderNext() has the child render the next pose (cycling) and returns the
// child's wall time for it, seconds. Not thread-safe.
class RenderWorker {
 public:
  static Result<std::unique_ptr<RenderWorker>> Start(const Scenario& scenario, const render::RenderOptions& options,
                                                     std::vector<Transform> poses);
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  Result<double> RenderNext();
  const std::string& renderer() const { return renderer_; }

 private:
  RenderWorker() = default;
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
  std::string renderer_;
};

}  // namespace asv::bench
