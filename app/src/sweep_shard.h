// Which runs of a campaign one `asv sweep` process does: the shard i of N
// (0 <= i < N), from --shard i/N or from a scheduler's environment, and the
// assignment of runs to shards.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "asv/core/status.h"
#include "sweep_campaign.h"

namespace asv::app {

// The most shards a campaign may be cut into.
inline constexpr int kMaxShards = 100000;

struct ShardSpec {
  int index = 0;
  int count = 1;
  std::string source = "single";  // "--shard", "SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX", "single"
};

// "i/N" with 0 <= i < N <= kMaxShards; InvalidInput naming --shard otherwise.
Result<ShardSpec> ParseShard(std::string_view text);

// The shard when --shard is not given, from the environment (`env` returns a
// variable's value or nullptr):
// - Slurm job arrays: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, the index
//   taken from SLURM_ARRAY_TASK_MIN when set (an array 1-3 is shards 0..2);
// - Kubernetes Indexed Jobs: JOB_COMPLETION_INDEX, the count from `shards_flag`
//   (--shards N, the Job's completions), required there;
// - neither: the whole campaign (shard 0 of 1).
// Malformed or inconsistent values are InvalidInput naming the variable.
Result<ShardSpec> ShardFromEnvironment(const std::function<const char*(const char*)>& env,
                                       std::optional<int> shards_flag);

// Indices into `runs` per shard (count lists, each ascending). Longest
// expected cost first, each run to the shard with the least cost so far (ties:
// the lower shard; equal costs: campaign order), so shard costs differ by at
// most the largest run's cost. Depends only on the runs and `count`.
std::vector<std::vector<std::size_t>> AssignShards(const std::vector<CampaignRun>& runs, int count);

}  // namespace asv::app
