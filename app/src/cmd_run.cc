// `asv run [SCENARIO] [--out DIR] [--seed N] [--commands FILE] [--interactive]
//          [--perception vision|oracle] [--pose vo|mocap] [--no-imu]
//          [--fault blackout:T:D]...`: a closed-loop mission (closed_loop.h).
// Without SCENARIO: indoor-test1 with its Inspect goal (`make demo`).
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "asv/core/interrupt.h"
#include "asv/core/io.h"
#include "asv/core/scenario_catalog.h"
#include "asv/core/time.h"
#include "asv/executive/command_script.h"
#include "asv/sim/sensor_faults.h"
#include "closed_loop.h"
#include "command.h"

namespace asv::app {

void AddRunCommand(CLI::App& root, CommandTable& table) {
  struct Args {
    std::string scenario = "indoor-test1";
    std::string out;
    bool force = false;
    std::uint64_t seed = 1;
    std::string commands;
    bool interactive = false;
    std::string perception = "vision";
    std::string pose;  // empty: vo with vision, mocap with the oracle
    double max_time_s = 0.0;
    bool quiet = false;
    std::vector<double> capture_s;
    bool no_stereo_cloud = false;
    bool unknown_space = true;
    bool no_imu = false;
    std::vector<std::string> faults;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = root.add_subcommand("run", "Closed-loop mission in a scenario (default: indoor-test1, Inspect)");
  sub->add_option("scenario", args->scenario, "scenario name (asv scenarios) or YAML path");
  sub->add_option("--out", args->out, "output folder (default out/<scenario>-<seed>)");
  sub->add_flag("--force", args->force, "replace an existing output folder");
  sub->add_option("--seed", args->seed, "master seed");
  sub->add_option("--commands", args->commands, "script of user commands: lines '<sim-time-s> <command> [args]'");
  sub->add_flag("--interactive", args->interactive, "read user commands from standard input (real-time pacing)");
  sub->add_option("--perception", args->perception, "vision (default: the rendered stereo rig) or oracle");
  sub->add_option("--pose", args->pose, "vo or mocap (default: vo with vision, mocap with the oracle)");
  sub->add_option("--max-time", args->max_time_s, "simulated time limit, s (default from the mission; at most 21600)")
      ->check(CLI::Range(0.0, kMaxSimTimeS));
  sub->add_flag("--quiet", args->quiet, "no per-action lines or summary");
  sub->add_flag("--no-stereo-cloud", args->no_stereo_cloud,
                "vision: map the VO inliers only (no block-matching mapping cloud)");
  sub->add_option("--unknown-space", args->unknown_space,
                  "vision: never-observed cubes are unknown (the planner's unknown cost), true or false");
  sub->add_flag("--no-imu", args->no_imu, "no IMU samples for the pose source (VO keeps its constant-velocity filter)");
  sub->add_option("--fault", args->faults,
                  "inject a sensor fault; blackout:T:D = black camera frames from simulated time T for D seconds "
                  "(repeatable)")
      ->allow_extra_args(false)
      ->take_all();
  sub->add_option("--capture-at", args->capture_s,
                  "simulated times (s, ascending, comma-separated): write the left camera frame of the first camera "
                  "tick at or after each to DIR/frames/left_<ms>.png")
      ->delimiter(',');
  table.Add(sub, [args] {
    auto sc = ResolveScenario(args->scenario);
    if (!sc.ok()) return ReportStatus("run", sc.status());
    ClosedLoopOptions o;
    o.scenario = *sc;
    o.scenario_source = args->scenario;
    o.seed = args->seed;
    auto perception = ParsePerceptionMode(args->perception);
    if (!perception.ok()) return ReportStatus("run", perception.status());
    o.perception = *perception;
    if (args->pose.empty()) {
      o.pose = o.perception == PerceptionMode::kOracle ? PoseMode::kMocap : PoseMode::kVo;
    } else {
      auto pose = ParsePoseMode(args->pose);
      if (!pose.ok()) return ReportStatus("run", pose.status());
      o.pose = *pose;
    }
    o.interactive = args->interactive;
    o.max_sim_time_s = args->max_time_s;
    o.print = !args->quiet;
    o.capture_times_s = args->capture_s;
    o.stereo_cloud = !args->no_stereo_cloud;
    o.unknown_space = args->unknown_space;
    o.imu = !args->no_imu;
    if (!args->commands.empty()) {
      auto cmds = executive::LoadCommandScript(args->commands);
      if (!cmds.ok()) return ReportStatus("run", cmds.status());
      for (const executive::UserCommand& c : *cmds) {
        if (NsToSeconds(c.t) > kMaxSimTimeS) {
          return ReportStatus("run", Status::InvalidInput(fmt::format(
                                         "{}:{}: time {:.0f} s is beyond the longest simulated run ({:.0f} s)",
                                         args->commands, c.line, NsToSeconds(c.t), kMaxSimTimeS)));
        }
      }
      o.commands = *cmds;
      o.input_paths.push_back(args->commands);
    }
    // A fault is checked against the run's limit (the mission's, or --max-time).
    for (const std::string& text : args->faults) {
      auto f = sim::ParseSensorFault(text, TimeLimitS(o));
      if (!f.ok()) return ReportStatus("run", Status::InvalidInput("--fault " + f.status().message()));
      o.faults.push_back(*f);
    }
    std::error_code ec;
    if (std::filesystem::exists(args->scenario, ec)) o.input_paths.push_back(args->scenario);
    o.force = args->force;
    // The scenario's name comes from a user's file: made a file name, never a path.
    o.out_dir = args->out.empty()
                    ? std::filesystem::path("out") / (SafeFileName(sc->name) + "-" + std::to_string(args->seed))
                    : std::filesystem::path(args->out);
    SetInterruptPolled(true);  // SIGINT / SIGTERM: the run stops at its next tick and writes its report
    auto r = RunClosedLoop(o);
    SetInterruptPolled(false);
    if (!r.ok()) return ReportStatus("run", r.status());
    // The report says whether the loop stopped for the signal: one that came
    // after the mission's last tick does not change its outcome.
    if (r->message == "interrupted") {
      std::fprintf(stderr, "asv run: interrupted (report in %s)\n", r->out_dir.c_str());
      return 1;
    }
    if (r->status != MissionStatus::kSucceeded) {
      std::fprintf(stderr, "asv run: mission failed: %s (report in %s)\n", r->message.c_str(), r->out_dir.c_str());
      return 1;
    }
    return 0;
  });
}

}  // namespace asv::app
