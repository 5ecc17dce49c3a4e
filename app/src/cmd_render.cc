// `asv render SCENARIO --out DIR [--frames N | --duration S] [--trajectory FILE.tum]
//  [--seed N] [--noise SIGMA] [--threads N] [--rate HZ] [--no-imu]`: renders a
// stereo sequence of a scenario and writes it in the EuRoC ASL layout (cam0,
// cam1, depth0 16-bit mm, state_groundtruth_estimate0, imu0).
// Without --trajectory the body flies render::DefaultFlight at the camera rate,
// and imu0 holds the simulated IMU (sim/imu_model.h, seed DeriveSeed(seed,
// "imu"), EuRoC noise densities) on the same flight sampled at the IMU rate;
// with --trajectory there is no imu0 (a TUM file's poses are too sparse to
// differentiate twice).
// Output is staged and moved into place at the end: a failure leaves nothing.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "asv/core/io.h"
#include "asv/core/scenario_catalog.h"
#include "asv/core/time.h"
#include "asv/core/random.h"
#include "asv/datasets/euroc.h"
#include "asv/datasets/euroc_imu.h"
#include "asv/datasets/trajectory.h"
#include "asv/render/default_flight.h"
#include "asv/render/stereo_renderer.h"
#include "asv/sim/imu_model.h"
#include "command.h"

namespace asv::app {

namespace {

// The most frames one render writes (two 752 x 480 PNGs and a depth image
// each, about 0.5 MB): 20,000 frames are 22 min of flight at 15 Hz, about 10 GB.
constexpr int kMaxRenderFrames = 20000;

struct RenderArgs {
  std::string scenario;
  std::string out;
  bool force = false;
  std::optional<int> frames;
  std::optional<double> duration_s;
  std::string trajectory;
  std::uint64_t seed = 1;
  double noise = 0.0;
  int threads = 1;
  double rate_hz = 15.0;
  bool no_imu = false;
};

struct Frame {
  SimTimeNs t = 0;
  Transform T_W_B;
};

Result<std::vector<Frame>> Poses(const Scenario& sc, const RenderArgs& a) {
  std::vector<Frame> frames;
  if (!a.trajectory.empty()) {
    auto traj = datasets::ReadTumTrajectory(a.trajectory);
    if (!traj.ok()) return traj.status();
    if (traj->empty()) return Status::InvalidInput(a.trajectory + ": the trajectory has no poses");
    const double t0 = traj->t_s.front();
    for (std::size_t i = 0; i < traj->size(); ++i) {
      if (a.frames && static_cast<int>(frames.size()) >= *a.frames) break;
      if (a.duration_s && traj->t_s[i] - t0 > *a.duration_s + 1e-9) break;
      if (!IsValidTransform(traj->T_W_B[i], 1e-6)) {
        return Status::InvalidInput(fmt::format("{}: pose {} is not a rigid transform", a.trajectory, i + 1));
      }
      frames.push_back({SecondsToNs(traj->t_s[i]), traj->T_W_B[i]});
    }
    return frames;
  }
  render::FlightOptions fo;
  fo.rate_hz = a.rate_hz;
  const double n_frames = a.frames ? *a.frames : std::floor((a.duration_s ? *a.duration_s : 10.0) * a.rate_hz + 1e-9);
  if (n_frames > kMaxRenderFrames) {
    return Status::InvalidInput(fmt::format("--duration {} s at {} Hz is {:.0f} frames; at most {} frames", *a.duration_s,
                                            a.rate_hz, n_frames, kMaxRenderFrames));
  }
  const int n = static_cast<int>(n_frames);
  if (n < 1) return Status::InvalidInput(fmt::format("--duration {} s gives no frame at {} Hz", *a.duration_s, a.rate_hz));
  fo.duration_s = n / a.rate_hz;
  auto flight = render::DefaultFlight(sc, fo);
  if (!flight.ok()) return flight.status();
  for (const auto& s : *flight) frames.push_back({s.t, s.T_W_B});
  frames.resize(std::min<std::size_t>(frames.size(), static_cast<std::size_t>(n)));
  return frames;
}

// The IMU on the default flight of `duration_s` seconds: the flight sampled at
// the IMU rate, velocities by central differences, so a reading's
// acceleration is the mean over its interval.
Result<std::vector<ImuSample>> FlightImu(const Scenario& sc, double duration_s, const sim::ImuModelOptions& io) {
  render::FlightOptions fo;
  fo.rate_hz = io.noise.rate_hz;
  fo.duration_s = duration_s + 2.0 / io.noise.rate_hz;  // one sample beyond the end for the differences
  auto flight = render::DefaultFlight(sc, fo);
  if (!flight.ok()) return flight.status();
  const auto& f = *flight;
  const double dt = 1.0 / io.noise.rate_hz;
  auto state = [&](std::size_t k) {
    VehicleState s;
    s.t = f[k].t;
    s.T_W_B = f[k].T_W_B;
    const std::size_t lo = k > 0 ? k - 1 : 0, hi = std::min(k + 1, f.size() - 1);
    s.v_W = (f[hi].T_W_B.translation() - f[lo].T_W_B.translation()) / (static_cast<double>(hi - lo) * dt);
    return s;
  };
  std::vector<ImuSample> out;
  if (f.size() < 3) return out;
  sim::ImuModel imu(io, state(0));
  for (std::size_t k = 1; k + 1 < f.size() && NsToSeconds(f[k].t) <= duration_s + 1e-9; ++k) {
    out.push_back(imu.Sample(state(k)));
  }
  return out;
}

Status RunRender(const RenderArgs& a) {
  if (a.frames && *a.frames < 1) return Status::InvalidInput(fmt::format("--frames must be >= 1, got {}", *a.frames));
  if (a.duration_s && !(*a.duration_s > 0)) {
    return Status::InvalidInput(fmt::format("--duration must be positive, got {}", *a.duration_s));
  }
  if (!(a.rate_hz > 0 && a.rate_hz <= 1000)) {
    return Status::InvalidInput(fmt::format("--rate must be in (0, 1000] Hz, got {}", a.rate_hz));
  }
  if (a.out.empty()) return Status::InvalidInput("--out is required");
  auto sc = ResolveScenario(a.scenario);
  if (!sc.ok()) return sc.status();
  render::RenderOptions ro;
  ro.seed = a.seed;
  ro.noise_stddev = a.noise;
  ro.threads = a.threads;
  ASV_RETURN_IF_ERROR(ro.Validate());
  auto poses = Poses(*sc, a);
  if (!poses.ok()) return poses.status();
  if (poses->empty()) return Status::InvalidInput("no frame to render");

  std::vector<std::filesystem::path> inputs = {a.trajectory};
  std::error_code ec;
  if (std::filesystem::exists(a.scenario, ec)) inputs.push_back(a.scenario);
  auto staged = StagedDirectory::Create(a.out, a.force, inputs);
  if (!staged.ok()) return staged.status();
  auto renderer = render::StereoRenderer::Create(*sc, ro);
  if (!renderer.ok()) return renderer.status();
  auto writer = datasets::EurocWriter::Create(staged->path(), ro.rig, a.rate_hz);
  if (!writer.ok()) return writer.status();
  for (std::size_t i = 0; i < poses->size(); ++i) {
    const Frame& f = (*poses)[i];
    auto img = (*renderer)->Render(f.T_W_B, true, i);
    if (!img.ok()) return img.status();
    ASV_RETURN_IF_ERROR(writer->Add(f.t, img->left, img->right, img->depth_m, f.T_W_B));
  }
  ASV_RETURN_IF_ERROR(writer->Finish());
  std::size_t n_imu = 0;
  if (a.trajectory.empty() && !a.no_imu) {
    sim::ImuModelOptions io;
    io.seed = DeriveSeed(a.seed, "imu");
    auto samples = FlightImu(*sc, NsToSeconds(poses->back().t), io);
    if (!samples.ok()) return samples.status();
    ASV_RETURN_IF_ERROR(datasets::WriteEurocImu(staged->path(), *samples, io.noise));
    n_imu = samples->size();
  }
  ASV_RETURN_IF_ERROR(staged->Commit());
  std::printf("asv render: %zu stereo frames and %zu IMU samples of %s written to %s\n", poses->size(), n_imu,
              sc->name.c_str(), (std::filesystem::path(a.out) / "mav0").string().c_str());
  return Status::Ok();
}

}  // namespace

void AddRenderCommand(CLI::App& root, CommandTable& table) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = root.add_subcommand("render", "Render a stereo sequence of a scenario (EuRoC ASL layout)");
  sub->add_option("scenario", args->scenario, "Scenario name (asv scenarios) or YAML file")->required();
  sub->add_option("--out", args->out, "Output folder (gets mav0/...)")->required();
  sub->add_flag("--force", args->force, "Replace an existing output folder");
  auto* frames = sub->add_option("--frames", args->frames, "Number of frames (default: 10 s of flight; at most 20000)")
                     ->check(CLI::Range(1, kMaxRenderFrames));
  sub->add_option("--duration", args->duration_s, "Seconds of flight to render")->excludes(frames);
  sub->add_option("--trajectory", args->trajectory, "TUM body trajectory to render (t x y z qx qy qz qw)");
  sub->add_option("--seed", args->seed, "Seed of textures and image noise");
  sub->add_option("--noise", args->noise, "Gaussian image noise, grey levels (default 0)")->check(CLI::Range(0.0, 255.0));
  sub->add_option("--threads", args->threads, "llvmpipe rasterizer threads (default 1)")->check(CLI::Range(1, 64));
  sub->add_option("--rate", args->rate_hz, "Camera rate of the default flight, Hz (default 15)");
  sub->add_flag("--no-imu", args->no_imu, "Do not write mav0/imu0 (the simulated IMU of the default flight)");
  table.Add(sub, [args] { return ReportStatus("render", RunRender(*args)); });
}

}  // namespace asv::app
