// `asv sweep` and `asv sweep merge` through the program: sharded sweeps merge to
// the unsharded sweep's summary, a rerun redoes only unfinished runs, bad input
// exits 2 and leaves nothing behind.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace asv::testing {
namespace {

namespace fs = std::filesystem;

// Two scenarios x two seeds, oracle and mocap, 15 simulated seconds each (the
// missions end at the limit: a run is about half a second of wall clock).
constexpr char kCampaign[] =
    "scenarios: [indoor-test2, wall-pi]\nseeds: 1-2\nperception: oracle\npose: mocap\noptions: {max_time: 15}\n";
const char* kRuns[] = {"indoor-test2-oracle-mocap-s1", "indoor-test2-oracle-mocap-s2", "wall-pi-oracle-mocap-s1",
                       "wall-pi-oracle-mocap-s2"};

class SweepCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("asv_sweep_cli_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    std::ofstream(*root_ / "c.yaml") << kCampaign;
    whole_ = RunAsv("sweep " + (*root_ / "c.yaml").string() + " --out " + (*root_ / "whole").string() + " --jobs 2");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static fs::path Root() { return *root_; }
  static std::string Campaign() { return (*root_ / "c.yaml").string(); }

  static fs::path* root_;
  static CliResult whole_;
};
fs::path* SweepCli::root_ = nullptr;
CliResult SweepCli::whole_;

// summary.json without the wall-clock metrics (sweep_merge.h).
nlohmann::json SimulatedSummary(const fs::path& file) {
  nlohmann::json s = nlohmann::json::parse(Slurp(file));
  for (auto& g : s["groups"]) {
    for (const auto& name : s["wall_clock_metrics"]) g["metrics"].erase(name.get<std::string>());
  }
  return s;
}

TEST_F(SweepCli, EachRunLandsInItsFolderWithEverythingAsvRunWrites) {
  ASSERT_EQ(whole_.exit_code, 0) << whole_.output();
  EXPECT_NE(whole_.err.find("4/4 runs done"), std::string::npos) << whole_.err;
  for (const char* id : kRuns) {
    for (const char* f : {"report.json", "events.jsonl", "trajectory_gt.tum", "trajectory_est.tum", "map.bt",
                          "cloud.pcd", "topdown.png", "report.html"}) {
      EXPECT_TRUE(fs::exists(Root() / "whole" / id / f)) << id << "/" << f;
    }
  }
}

TEST_F(SweepCli, ThreeShardsMergedEqualTheUnshardedSweep) {
  ASSERT_EQ(whole_.exit_code, 0) << whole_.output();
  std::string dirs;
  for (int i = 0; i < 3; ++i) {
    const fs::path d = Root() / ("shard" + std::to_string(i));
    auto r = RunAsv("sweep " + Campaign() + " --out " + d.string() + " --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.exit_code, 0) << r.output();
    dirs += " " + d.string();
  }
  auto a = RunAsv("sweep merge " + (Root() / "whole").string() + " --out " + (Root() / "sum_whole").string());
  auto b = RunAsv("sweep merge" + dirs + " --out " + (Root() / "sum_shards").string());
  ASSERT_EQ(a.exit_code, 0) << a.output();
  ASSERT_EQ(b.exit_code, 0) << b.output();
  const auto sa = SimulatedSummary(Root() / "sum_whole" / "summary.json");
  const auto sb = SimulatedSummary(Root() / "sum_shards" / "summary.json");
  EXPECT_EQ(sa, sb);
  ASSERT_EQ(sa["groups"].size(), 2u);
  EXPECT_EQ(sa["groups"][0]["scenario"], "indoor-test2");
  EXPECT_EQ(sa["groups"][0]["runs"], 2);
  EXPECT_NEAR(sa["groups"][0]["metrics"]["te_s"]["max"].get<double>(), 15.0, 0.011);  // one control step
  EXPECT_EQ(sa["failing_runs"].size(), 4u);  // every mission stops at its 15 s limit
  EXPECT_NE(Slurp(Root() / "sum_whole" / "summary.md").find("| te_s | 2 |"), std::string::npos);
}

TEST_F(SweepCli, ARerunRedoesOnlyTheRunsWithoutACompleteReport) {
  ASSERT_EQ(whole_.exit_code, 0) << whole_.output();
  const fs::path w = Root() / "resume";
  fs::remove_all(w);
  fs::copy(Root() / "whole", w, fs::copy_options::recursive);
  const std::string kept = Slurp(w / kRuns[0] / "report.json");
  fs::remove_all(w / kRuns[1]);                       // never finished
  fs::create_directories(w / (std::string(".") + kRuns[1] + ".tmp-99999"));  // its killed staging folder
  std::string interrupted = Slurp(w / kRuns[2] / "report.json");
  const auto at = interrupted.find("\"status\": \"");
  ASSERT_NE(at, std::string::npos);
  interrupted.insert(at + 11, "interrupted\", \"was\": \"");
  std::ofstream(w / kRuns[2] / "report.json") << interrupted;
  auto r = RunAsv("sweep " + Campaign() + " --out " + w.string());
  ASSERT_EQ(r.exit_code, 0) << r.output();
  EXPECT_NE(r.err.find("2 complete already, 2 to run"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(w / kRuns[0] / "report.json"), kept);
  EXPECT_FALSE(fs::exists(w / (std::string(".") + kRuns[1] + ".tmp-99999")));
  for (const char* id : kRuns) {
    const auto rep = nlohmann::json::parse(Slurp(w / id / "report.json"));
    EXPECT_NE(rep["status"], "interrupted") << id;
  }
  auto again = RunAsv("sweep " + Campaign() + " --out " + w.string());
  EXPECT_NE(again.err.find("4 complete already, 0 to run"), std::string::npos) << again.err;
}

TEST_F(SweepCli, BadInputExitsTwoNamingTheProblemAndLeavesNothing) {
  const fs::path out = Root() / "bad";
  auto missing = RunAsv("sweep " + (Root() / "nope.yaml").string() + " --out " + out.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos) << missing.err;
  auto shard = RunAsv("sweep " + Campaign() + " --out " + out.string() + " --shard 3/3");
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.err.find("--shard"), std::string::npos) << shard.err;
  auto jobs = RunAsv("sweep " + Campaign() + " --out " + out.string() + " --jobs 0");
  EXPECT_EQ(jobs.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
  std::ofstream(Root() / "other.yaml") << "scenarios: [indoor-test2]\nseeds: 7\n";
  auto other = RunAsv("sweep " + (Root() / "other.yaml").string() + " --out " + (Root() / "whole").string());
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("another campaign"), std::string::npos) << other.err;
  EXPECT_FALSE(fs::exists(Root() / "whole" / "indoor-test2-oracle-mocap-s7"));
  fs::create_directories(Root() / "empty");
  auto merge = RunAsv("sweep merge " + (Root() / "empty").string() + " --out " + (Root() / "sum_empty").string());
  EXPECT_EQ(merge.exit_code, 2);
  EXPECT_NE(merge.err.find("no complete run report"), std::string::npos) << merge.err;
  EXPECT_FALSE(fs::exists(Root() / "sum_empty"));
  auto no_dir = RunAsv("sweep merge " + (Root() / "absent").string() + " --out " + (Root() / "sum_x").string());
  EXPECT_EQ(no_dir.exit_code, 2);
  EXPECT_NE(no_dir.err.find("absent"), std::string::npos) << no_dir.err;
}

}  // namespace
}  // namespace asv::testing
