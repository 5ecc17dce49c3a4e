#include "sweep_shard.h"

#include <algorithm>
#include <charconv>
#include <numeric>

#include <fmt/format.h>

namespace asv::app {

namespace {

// A decimal integer in [0, kMaxShards]; nullopt for anything else.
std::optional<int> SmallInt(std::string_view text) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || v < 0 || v > kMaxShards) return std::nullopt;
  return v;
}

Status CheckIndex(const ShardSpec& s, const std::string& what) {
  if (s.count < 1) return Status::InvalidInput(fmt::format("{}: the shard count must be at least 1", what));
  if (s.index >= s.count) {
    return Status::InvalidInput(fmt::format("{}: shard {} is not below the count {}", what, s.index, s.count));
  }
  return Status::Ok();
}

}  // namespace

Result<ShardSpec> ParseShard(std::string_view text) {
  const auto slash = text.find('/');
  const auto i = SmallInt(text.substr(0, slash));
  const auto n = slash == std::string_view::npos ? std::nullopt : SmallInt(text.substr(slash + 1));
  if (!i || !n) {
    return Status::InvalidInput(
        fmt::format("--shard: '{}' is not i/N (two integers, 0 <= i < N <= {})", text, kMaxShards));
  }
  ShardSpec s{*i, *n, "--shard"};
  ASV_RETURN_IF_ERROR(CheckIndex(s, "--shard"));
  return s;
}

Result<ShardSpec> ShardFromEnvironment(const std::function<const char*(const char*)>& env,
                                       std::optional<int> shards_flag) {
  auto read = [&](const char* name) -> Result<std::optional<int>> {
    const char* v = env(name);
    if (v == nullptr) return std::optional<int>();
    auto x = SmallInt(v);
    if (!x) return Status::InvalidInput(fmt::format("{}='{}' is not an integer in [0, {}]", name, v, kMaxShards));
    return std::optional<int>(*x);
  };
  auto task = read("SLURM_ARRAY_TASK_ID");
  if (!task.ok()) return task.status();
  if (task->has_value()) {
    auto count = read("SLURM_ARRAY_TASK_COUNT");
    auto min = read("SLURM_ARRAY_TASK_MIN");
    if (!count.ok()) return count.status();
    if (!min.ok()) return min.status();
    if (!count->has_value()) return Status::InvalidInput("SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT");
    const int base = min->value_or(0);
    if (**task < base) return Status::InvalidInput("SLURM_ARRAY_TASK_ID is below SLURM_ARRAY_TASK_MIN");
    ShardSpec s{**task - base, **count, "SLURM_ARRAY_TASK_ID"};
    ASV_RETURN_IF_ERROR(CheckIndex(s, "SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT"));
    return s;
  }
  auto index = read("JOB_COMPLETION_INDEX");
  if (!index.ok()) return index.status();
  if (index->has_value()) {
    if (!shards_flag) return Status::InvalidInput("JOB_COMPLETION_INDEX is set: give the shard count with --shards N");
    ShardSpec s{**index, *shards_flag, "JOB_COMPLETION_INDEX"};
    ASV_RETURN_IF_ERROR(CheckIndex(s, "JOB_COMPLETION_INDEX / --shards"));
    return s;
  }
  return ShardSpec{};
}

std::vector<std::vector<std::size_t>> AssignShards(const std::vector<CampaignRun>& runs, int count) {
  std::vector<std::vector<std::size_t>> shards(static_cast<std::size_t>(std::max(1, count)));
  std::vector<std::size_t> order(runs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return runs[a].cost > runs[b].cost; });
  std::vector<double> load(shards.size(), 0.0);
  for (std::size_t i : order) {
    const auto k = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    shards[k].push_back(i);
    load[k] += runs[i].cost;
  }
  for (auto& s : shards) std::sort(s.begin(), s.end());
  return shards;
}

}  // namespace asv::app
