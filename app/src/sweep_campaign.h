// A campaign of closed-loop runs (`asv sweep`, ARCHITECTURE.md): the campaign
// file, the list of runs it stands for, and their assignment to shards.
//
// Campaign file (YAML; every key but `scenarios` and `seeds` optional):
//   scenarios: [indoor-test2, wall-pi]   # catalogue names or YAML paths (relative
//                                        # to the campaign file's folder)
//   seeds: 1-3                           # "A-B" ranges and single seeds: 1-3,7 or [1, 5-6]
//   perception: oracle                   # or [oracle, vision]   (default oracle)
//   pose: mocap                          # or [mocap, vo]; default: vo with vision,
//                                        # mocap with the oracle; oracle x vo is left out
//   faults: [none, "blackout:20:3"]      # fault variants; one variant joins faults
//                                        # with '+' ("blackout:5:1+blackout:30:2")
//   options:                             # `asv run` options for every run
//     max_time: 30                       # --max-time, simulated s
//     imu: false                         # --no-imu
//     stereo_cloud: false                # --no-stereo-cloud
//     unknown_space: false               # --unknown-space false
// The runs are the product scenarios x perception x pose x faults x seeds, in
// that nesting order. A run's id depends only on its own parameters:
// <scenario name>-<perception>-<pose>[-<fault variant>]-s<seed>, made a file name
// (SafeFileName), so adding a seed or a scenario never renames another run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "asv/core/status.h"

namespace asv::app {

// Options applied to every run of a campaign (`options:` in the file).
struct CampaignRunOptions {
  std::optional<double> max_time_s;  // simulated seconds, (0, kMaxSimTimeS]
  bool imu = true;
  bool stereo_cloud = true;
  std::optional<bool> unknown_space;
};

struct CampaignRun {
  std::string id;
  std::string scenario;  // catalogue name or absolute YAML path, as `asv run` takes it
  std::string scenario_name;
  std::uint64_t seed = 1;
  std::string perception, pose;  // "oracle" / "vision", "mocap" / "vo"
  std::vector<std::string> faults;  // `--fault` texts, one per fault of the variant
  // Expected cost, relative: the run's simulated time limit (s) times
  // kVisionCostFactor for vision runs. Only its ratios matter (shard balance).
  double cost = 0.0;
};

// A vision run costs this many oracle runs of the same simulated length: the
// vision loop renders and matches a stereo pair per camera frame (the oracle
// does neither); about the ratio of the two loops' realtime factors
// (bench/RESULTS.md, "Campaigns"). Only the balance of shards depends on it.
inline constexpr double kVisionCostFactor = 70.0;
// Upper bounds that keep a campaign file from naming an unbounded amount of work.
inline constexpr std::size_t kMaxCampaignRuns = 100000;
inline constexpr std::uint64_t kMaxSeedRangeLength = 100000;

struct Campaign {
  std::string file;  // for messages
  std::vector<CampaignRun> runs;  // in the file's nesting order, ids unique
  CampaignRunOptions options;
};

// The campaign file at `path`. InvalidInput naming the file, line and key for
// anything wrong (unknown key, unknown scenario, bad seed range, a fault beyond
// a run's time limit, two runs with the same id, no runs at all).
Result<Campaign> LoadCampaign(const std::filesystem::path& path);
// The same from text; `name` stands for the file in messages, relative scenario
// paths are taken from `base_dir`.
Result<Campaign> ParseCampaign(const std::string& text, const std::string& name,
                               const std::filesystem::path& base_dir);

// "1-3,7" or "5": ascending ranges and single seeds, each term "A" or "A-B"
// with A <= B; duplicates are refused. InvalidInput says which term is wrong.
Result<std::vector<std::uint64_t>> ParseSeedTerms(std::string_view text);

// `asv run`'s arguments for the run (after the program name, "run" first),
// writing to out_dir; `force` adds --force (replace a stale folder).
std::vector<std::string> RunArguments(const CampaignRun& run, const CampaignRunOptions& options,
                                      const std::filesystem::path& out_dir, bool force);

// The campaign as JSON text (campaign.json in the sweep's folder): run ids and
// parameters, one object per run in campaign order. Deterministic.
std::string CampaignJson(const Campaign& c);

}  // namespace asv::app
