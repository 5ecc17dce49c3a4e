// The campaign file, run ids, shard assignment and the scheduler environment
// of `asv sweep` (app/src/sweep_campaign.h, sweep_shard.h).
#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sweep_campaign.h"
#include "sweep_shard.h"

namespace asv::app {
namespace {

Result<Campaign> Parse(const std::string& text) { return ParseCampaign(text, "c.yaml", "/tmp"); }

std::string ErrorOf(const std::string& text) {
  auto c = Parse(text);
  return c.ok() ? std::string("(accepted)") : c.status().message();
}

TEST(SweepCampaign, TheSmallestCampaignIsTwoScenariosTimesThreeSeedsWithStableIds) {
  auto c = Parse("scenarios: [indoor-test2, wall-pi]\nseeds: 1-3\nperception: oracle\npose: mocap\n");
  ASSERT_TRUE(c.ok()) << c.status().message();
  std::vector<std::string> ids;
  for (const CampaignRun& r : c->runs) ids.push_back(r.id);
  EXPECT_EQ(ids, std::vector<std::string>({"indoor-test2-oracle-mocap-s1", "indoor-test2-oracle-mocap-s2",
                                           "indoor-test2-oracle-mocap-s3", "wall-pi-oracle-mocap-s1",
                                           "wall-pi-oracle-mocap-s2", "wall-pi-oracle-mocap-s3"}));
  // Adding a seed and a scenario keeps every existing run's id.
  auto more = Parse("scenarios: [plant-LL, indoor-test2, wall-pi]\nseeds: [1-3, 9]\nperception: oracle\n");
  ASSERT_TRUE(more.ok()) << more.status().message();
  std::set<std::string> more_ids;
  for (const CampaignRun& r : more->runs) more_ids.insert(r.id);
  EXPECT_EQ(more_ids.size(), 12u);
  for (const std::string& id : ids) EXPECT_TRUE(more_ids.count(id)) << id;
}

TEST(SweepCampaign, ModesCrossWithoutOracleVoAndFaultsAndOptionsReachTheRunArguments) {
  auto c = Parse(
      "scenarios: [indoor-test2]\nseeds: 4\nperception: [oracle, vision]\npose: [mocap, vo]\n"
      "faults: [none, \"blackout:5:1+blackout:9:2\"]\n"
      "options: {max_time: 30, imu: false, unknown_space: false}\n");
  ASSERT_TRUE(c.ok()) << c.status().message();
  ASSERT_EQ(c->runs.size(), 6u);  // (oracle/mocap, vision/mocap, vision/vo) x 2 fault variants
  const CampaignRun& r = c->runs[5];
  EXPECT_EQ(r.id, "indoor-test2-vision-vo-blackout_5_1_blackout_9_2-s4");
  EXPECT_EQ(r.faults, std::vector<std::string>({"blackout:5:1", "blackout:9:2"}));
  EXPECT_DOUBLE_EQ(r.cost, c->runs[0].cost * kVisionCostFactor);
  const std::vector<std::string> want = {"run", "indoor-test2", "--seed", "4", "--perception", "vision", "--pose",
                                         "vo", "--out", "/o/x", "--quiet", "--fault", "blackout:5:1", "--fault",
                                         "blackout:9:2", "--max-time", "30", "--no-imu", "--unknown-space", "false"};
  EXPECT_EQ(RunArguments(r, c->options, "/o/x", false), want);
  EXPECT_EQ(RunArguments(c->runs[0], c->options, "/o/y", true)[11], "--force");
}

TEST(SweepCampaign, BadCampaignsAreRefusedNamingTheFileAndTheProblem) {
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: 1-3\nseed: 4\n").find("c.yaml:3"), std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: 3-1\n").find("ends before it starts"), std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: 1-3,2\n").find("seed 2 is given twice"), std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: x\n").find("'x' is not a seed"), std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [no-such-scenario]\nseeds: 1\n").find("no-such-scenario"), std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: 1\npose: vo\n").find("vo needs perception vision"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: 1\nperception: lidar\n").find("perception"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: 1\noptions: {max_time: 10}\nfaults: [\"blackout:20:1\"]\n")
                .find("blackout:20:1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: 1\noptions: {max_time: -1}\n").find("max_time"),
            std::string::npos);
  EXPECT_NE(ErrorOf("seeds: 1\n").find("scenarios"), std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\n").find("seeds"), std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2, indoor-test2]\nseeds: 1\n").find("two runs have the id"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scenarios: [indoor-test2]\nseeds: 0-100000\n").find("more than"), std::string::npos);
}

TEST(SweepShard, EveryRunIsInExactlyOneShardAndShardCostsDifferByAtMostTheLargestRun) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> cost(1.0, 50.0);
  std::vector<CampaignRun> runs(37);
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i].cost = i % 5 == 0 ? cost(rng) * kVisionCostFactor : cost(rng);
  const double largest = std::max_element(runs.begin(), runs.end(), [](auto& a, auto& b) {
                           return a.cost < b.cost;
                         })->cost;
  for (int n : {1, 2, 3, 5, 40}) {
    const auto shards = AssignShards(runs, n);
    ASSERT_EQ(shards.size(), static_cast<std::size_t>(n));
    std::vector<int> seen(runs.size(), 0);
    std::vector<double> load;
    for (const auto& s : shards) {
      double l = 0;
      for (std::size_t i : s) {
        ++seen[i];
        l += runs[i].cost;
      }
      EXPECT_TRUE(std::is_sorted(s.begin(), s.end()));
      load.push_back(l);
    }
    for (int k : seen) EXPECT_EQ(k, 1);
    EXPECT_LE(*std::max_element(load.begin(), load.end()) - *std::min_element(load.begin(), load.end()),
              largest + 1e-9)
        << n << " shards";
    EXPECT_EQ(AssignShards(runs, n), shards);  // a function of the runs and the count
  }
}

TEST(SweepShard, TheShardComesFromTheFlagSlurmOrAnIndexedJob) {
  auto s = ParseShard("2/3");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 3);
  for (const char* bad : {"3/3", "1", "a/2", "-1/2", "0/0", "1/2/3", ""}) {
    auto b = ParseShard(bad);
    ASSERT_FALSE(b.ok()) << bad;
    EXPECT_NE(b.status().message().find("--shard"), std::string::npos);
  }
  std::map<std::string, std::string> env;
  auto get = [&](const char* n) -> const char* {
    auto it = env.find(n);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  auto none = ShardFromEnvironment(get, std::nullopt);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->count, 1);
  env = {{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "1"}};
  auto slurm = ShardFromEnvironment(get, std::nullopt);
  ASSERT_TRUE(slurm.ok()) << slurm.status().message();
  EXPECT_EQ(slurm->index, 2);
  EXPECT_EQ(slurm->count, 3);
  env.erase("SLURM_ARRAY_TASK_MIN");
  EXPECT_FALSE(ShardFromEnvironment(get, std::nullopt).ok());  // 3 is not below 3
  env = {{"SLURM_ARRAY_TASK_ID", "0"}};
  EXPECT_NE(ShardFromEnvironment(get, std::nullopt).status().message().find("SLURM_ARRAY_TASK_COUNT"),
            std::string::npos);
  env = {{"JOB_COMPLETION_INDEX", "4"}};
  EXPECT_NE(ShardFromEnvironment(get, std::nullopt).status().message().find("--shards"), std::string::npos);
  auto k8s = ShardFromEnvironment(get, 5);
  ASSERT_TRUE(k8s.ok());
  EXPECT_EQ(k8s->index, 4);
  EXPECT_EQ(k8s->source, "JOB_COMPLETION_INDEX");
  env = {{"JOB_COMPLETION_INDEX", "x"}};
  EXPECT_NE(ShardFromEnvironment(get, 5).status().message().find("JOB_COMPLETION_INDEX='x'"), std::string::npos);
}

}  // namespace
}  // namespace asv::app
