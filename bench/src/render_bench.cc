#include "asv/bench/render_bench.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>

#include <fmt/format.h>

#include "asv/render/default_flight.h"

namespace asv::bench {

namespace {

bool WriteAll(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

bool ReadAll(int fd, void* data, std::size_t n) {
  auto* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

// The child's loop: reports set-up (ok flag, renderer text), then renders one
// pair per 'r' byte and answers with its wall time in seconds; exits on 'q' or EOF.
[[noreturn]] void ChildMain(int in, int out, const Scenario& sc, const render::RenderOptions& options,
                            const std::vector<Transform>& poses) {
  auto r = render::StereoRenderer::Create(sc, options);
  const std::uint8_t ok = r.ok() ? 1 : 0;
  const std::string text = r.ok() ? (*r)->Description() : r.status().message();
  const auto len = static_cast<std::uint32_t>(text.size());
  if (!WriteAll(out, &ok, 1) || !WriteAll(out, &len, 4) || !WriteAll(out, text.data(), len) || !ok) ::_exit(1);
  std::size_t i = 0;
  char cmd = 0;
  while (ReadAll(in, &cmd, 1) && cmd == 'r') {
    const auto t0 = std::chrono::steady_clock::now();
    auto img = (*r)->Render(poses[i++ % poses.size()], true);
    const double dt = img.ok() ? std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() : -1.0;
    if (!WriteAll(out, &dt, sizeof(dt))) break;
  }
  ::_exit(0);
}

}  // namespace

Status RenderBenchOptions::Validate() const {
  if (threads < 0 || threads > 32) return Status::InvalidInput(fmt::format("--threads must be in [0, 32], got {}", threads));
  if (pairs < 1) return Status::InvalidInput(fmt::format("--pairs must be >= 1, got {}", pairs));
  if (warmup_pairs < 0) return Status::InvalidInput("warm-up pairs must be >= 0");
  return Status::Ok();
}

Result<std::vector<Transform>> BenchPoses(const Scenario& scenario) {
  auto flight = render::DefaultFlight(scenario, 60.0, 15.0);
  if (!flight.ok()) return flight.status();
  std::vector<Transform> poses;
  for (const auto& [t, T] : *flight) poses.push_back(T);
  return poses;
}

Result<RenderBenchResult> MeasureRenderPairs(const Scenario& scenario, const RenderBenchOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  auto poses = BenchPoses(scenario);
  if (!poses.ok()) return poses.status();
  render::RenderOptions ro;
  ro.threads = options.threads;
  auto r = render::StereoRenderer::Create(scenario, ro);
  if (!r.ok()) return r.status();
  std::size_t i = 0;
  for (int k = 0; k < options.warmup_pairs; ++k) {
    auto img = (*r)->Render((*poses)[i++ % poses->size()], true);
    if (!img.ok()) return img.status();
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < options.pairs; ++k) {
    auto img = (*r)->Render((*poses)[i++ % poses->size()], true);
    if (!img.ok()) return img.status();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RenderBenchResult res;
  res.pairs = options.pairs;
  res.threads = options.threads;
  res.pairs_per_s = options.pairs / s;
  res.ms_per_pair = 1000.0 * s / options.pairs;
  res.renderer = (*r)->Description();
  return res;
}

Result<std::unique_ptr<RenderWorker>> RenderWorker::Start(const Scenario& scenario,
                                                          const render::RenderOptions& options,
                                                          std::vector<Transform> poses) {
  ASV_RETURN_IF_ERROR(options.Validate());
  if (poses.empty()) return Status::InvalidInput("RenderWorker needs at least one pose");
  int down[2], up[2];
  if (::pipe(down) != 0) return Status::IoError(std::string("pipe: ") + std::strerror(errno));
  if (::pipe(up) != 0) {
    ::close(down[0]);
    ::close(down[1]);
    return Status::IoError(std::string("pipe: ") + std::strerror(errno));
  }
  const pid_t pid = ::fork();
  if (pid < 0) return Status::IoError(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(down[1]);
    ::close(up[0]);
    ChildMain(down[0], up[1], scenario, options, poses);
  }
  ::close(down[0]);
  ::close(up[1]);
  std::unique_ptr<RenderWorker> w(new RenderWorker());
  w->pid_ = pid;
  w->to_child_ = down[1];
  w->from_child_ = up[0];
  std::uint8_t ok = 0;
  std::uint32_t len = 0;
  if (!ReadAll(w->from_child_, &ok, 1) || !ReadAll(w->from_child_, &len, 4) || len > 65536) {
    return Status::IoError("render worker process died during set-up");
  }
  std::string text(len, '\0');
  if (!ReadAll(w->from_child_, text.data(), len)) return Status::IoError("render worker process died during set-up");
  if (!ok) return Status::IoError("render worker: " + text);
  w->renderer_ = text;
  return w;
}

Result<double> RenderWorker::RenderNext() {
  const char cmd = 'r';
  double dt = -1.0;
  if (!WriteAll(to_child_, &cmd, 1) || !ReadAll(from_child_, &dt, sizeof(dt))) {
    return Status::IoError("render worker process stopped");
  }
  if (dt < 0) return Status::Failed("render worker: rendering failed");
  return dt;
}

RenderWorker::~RenderWorker() {
  if (to_child_ >= 0) {
    const char q = 'q';
    WriteAll(to_child_, &q, 1);
    ::close(to_child_);
  }
  if (from_child_ >= 0) ::close(from_child_);
  if (pid_ > 0) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

}  // namespace asv::bench
