// `asv bench paper` (app/src/bench_paper.h): the campaign, the tables in the
// paper's layout with ours beside the paper's figures, the trend checks, and
// the command on a reduced campaign (seeds 1-2, oracle).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench_paper.h"
#include "cli_runner.h"

namespace asv::app {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json Report(double te, double tr, int nr, bool success = true) {
  return {{"success", success}, {"tp_s", 0.01}, {"tr_s", tr}, {"te_s", te}, {"lp_m", 10.0}, {"nr", nr},
          {"n_brake", 0},       {"n_escape", 0}, {"tm_s", 0.2}, {"tpp_s", 0.3}};
}

const json& Table(const json& res, const std::string& id) {
  for (const json& t : res["tables"]) {
    if (t["id"] == id) return t;
  }
  static const json kNull;
  return kNull;
}

const json& Row(const json& table, const std::string& metric) {
  for (const json& r : table["rows"]) {
    if (r["metric"] == metric) return r;
  }
  static const json kNull;
  return kNull;
}

// Synthetic reports: Nr higher with the short horizon for LL/LH but not for
// HL/HH; Te higher with the short horizon for both pairs.
std::map<std::string, std::vector<json>> Synthetic() {
  std::map<std::string, std::vector<json>> r;
  r["plant-LL"] = {Report(300, 0.1, 2), Report(310, 0.1, 4)};
  r["plant-LH"] = {Report(200, 0.1, 1), Report(210, 0.1, 1)};
  r["plant-HL"] = {Report(700, 0.1, 2), Report(720, 0.1, 2)};
  r["plant-HH"] = {Report(690, 0.1, 3), Report(695, 0.1, 3), Report(9999, 50, 99, false)};
  r["indoor-test1"] = {Report(60, 0.5, 3), Report(64, 0.7, 5)};
  r["indoor-test2"] = {Report(50, 0.1, 1)};
  r["wall-pi"] = {Report(80, 0, 0)};
  return r;
}

TEST(BenchPaper, TablesHaveThePapersLayoutWithOursBesideThePapersFigures) {
  const json res = PaperResults(Synthetic());
  ASSERT_EQ(res["tables"].size(), 3u);
  const json& t1 = Table(res, "table1");
  EXPECT_EQ(t1["stats"], json({"mean", "std", "max", "min"}));
  EXPECT_EQ(t1["columns"][0]["name"], "Test 1");
  const json& te = Row(t1, "Te")["cells"][0];  // Test 1: Te 60 and 64
  EXPECT_DOUBLE_EQ(te[0]["ours"].get<double>(), 62.0);
  EXPECT_NEAR(te[1]["ours"].get<double>(), std::sqrt(8.0), 1e-12);  // sample STD
  EXPECT_DOUBLE_EQ(te[2]["ours"].get<double>(), 64.0);
  EXPECT_DOUBLE_EQ(te[3]["ours"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(te[0]["paper"].get<double>(), 60.5);
  EXPECT_DOUBLE_EQ(te[1]["paper"].get<double>(), 10.12);
  const json& t2 = Table(res, "table2");
  EXPECT_EQ(t2["stats"], json({"mean", "std"}));
  EXPECT_EQ(t2["columns"][3]["runs"], 3);  // HH: the failed run is counted as flown...
  EXPECT_EQ(t2["columns"][3]["successes"], 2);
  EXPECT_DOUBLE_EQ(Row(t2, "Te")["cells"][3][0]["ours"].get<double>(), 692.5);  // ...but not in the statistics
  EXPECT_DOUBLE_EQ(Row(t2, "Nr")["cells"][1][0]["paper"].get<double>(), 0.3);
  const json& t3 = Table(res, "table3");
  // Table 3's Tp is Tm + Tpp per run; wall-vi has no run: empty cells.
  EXPECT_DOUBLE_EQ(Row(t3, "Tp")["cells"][0][0]["ours"].get<double>(), 0.5);
  EXPECT_TRUE(Row(t3, "Tp")["cells"][1][0]["ours"].is_null());
  EXPECT_DOUBLE_EQ(Row(t3, "Tp")["cells"][1][0]["paper"].get<double>(), 0.734);

  const std::string md = PaperMarkdown(res, {"context line"}, {{"plant-HH-oracle-mocap-s3", "failed: x"}});
  EXPECT_NE(md.find("context line\n"), std::string::npos);
  EXPECT_NE(md.find("|  | Test 1 Mean | Test 1 STD | Test 1 Max | Test 1 Min | Test 2 Mean | Test 2 STD | Test 2 Max | "
                    "Test 2 Min |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"),
            std::string::npos);
  EXPECT_NE(md.find("| Te | 62 (60.5) | 2.828 (10.12) | 64 (75) | 60 (42) | 50 (49.9) | 0 (8.18) | 50 (60) | 50 (40) |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("|  | LL Mean | LL STD | LH Mean | LH STD | HL Mean | HL STD | HH Mean | HH STD |"), std::string::npos);
  EXPECT_NE(md.find("| Tp | 0.5 (0.798) |"), std::string::npos);
  EXPECT_NE(md.find("| Tp | 0.5 (0.798) | 0 (0.012) | 0.5 (0.019) | 0.5 (0.009) | - (0.734) |"), std::string::npos);
  EXPECT_NE(md.find("| plant-HH-oracle-mocap-s3 | failed: x |"), std::string::npos);
}

TEST(BenchPaper, TrendsAreCheckedOnOurFiguresAndOnThePapers) {
  const json res = PaperResults(Synthetic());
  const json& tr = res["trends"];
  ASSERT_EQ(tr.size(), 6u);
  // Nr: LL 3 > LH 1 but HL 2 < HH 3 -> not held; the paper's 0.9 > 0.3, 3.4 > 2.5 -> held.
  EXPECT_EQ(tr[0]["held"], false);
  EXPECT_EQ(tr[0]["held_in_paper"], true);
  EXPECT_NE(tr[0]["ours"].get<std::string>().find("Nr(HL) 2 vs Nr(HH) 3"), std::string::npos) << tr[0]["ours"];
  // Te: 305 > 205 and 710 > 692.5 -> held; the paper's HL 718.57 < HH 720.45 -> not held.
  EXPECT_EQ(tr[1]["held"], true);
  EXPECT_EQ(tr[1]["held_in_paper"], false);
  // Tr / Te: at most 0.6 / 62 (under 1 %) -> held; the paper's at most 1.01 % -> held.
  EXPECT_EQ(tr[2]["held"], true);
  EXPECT_EQ(tr[2]["held_in_paper"], true);
  EXPECT_EQ(tr[3]["held"], true);  // no brakes or escapes in the plant
  EXPECT_EQ(tr[4]["held"], true);  // Test 1: Tr 0.6 > 0.1 and Te 62 > 50
  // A plant run with a brake breaks the plant claim; Tr over 5 % of Te breaks the Tr claim.
  auto r = Synthetic();
  r["plant-LL"][0]["n_brake"] = 1;
  r["indoor-test2"] = {Report(50, 3.0, 1)};
  const json res2 = PaperResults(r);
  EXPECT_EQ(res2["trends"][3]["held"], false);
  EXPECT_EQ(res2["trends"][2]["held"], false);
  EXPECT_EQ(res2["trends"][4]["held"], false);  // Tr(Test 1) 0.6 < Tr(Test 2) 3
  // Without plant runs the plant claims cannot be checked.
  r.erase("plant-LL");
  EXPECT_TRUE(PaperResults(r)["trends"][0]["held"].is_null());
}

TEST(BenchPaper, TheCampaignFliesTheChosenPerceptionIndoorsAndAtTheWallAndTheOracleInThePlant) {
  auto seeds = ParsePaperSeeds("3");
  ASSERT_TRUE(seeds.ok());
  EXPECT_EQ(*seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(*ParsePaperSeeds("2,5-6"), (std::vector<std::uint64_t>{2, 5, 6}));
  for (const char* bad : {"0", "1001", "x", "3-1", ""}) {
    const auto s = ParsePaperSeeds(bad);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.status().message().find("--seeds"), std::string::npos);
  }
  auto c = PaperCampaign({"vision", {1, 2}});
  ASSERT_TRUE(c.ok()) << c.status().message();
  ASSERT_EQ(c->runs.size(), 16u);
  std::map<std::string, int> modes;
  for (const auto& r : c->runs) ++modes[r.scenario_name + " " + r.perception + "/" + r.pose];
  EXPECT_EQ(modes["indoor-test1 vision/vo"], 2);
  EXPECT_EQ(modes["wall-vi vision/vo"], 2);
  EXPECT_EQ(modes["plant-HH oracle/mocap"], 2);
  EXPECT_EQ(modes.size(), 8u);
  EXPECT_FALSE(PaperCampaign({"lidar", {1}}).ok());
  EXPECT_FALSE(PaperCampaign({"oracle", {}}).ok());
}

// The reduced campaign through the program: the files, the layout, trend
// verdicts consistent with the tables' figures, a rerun that resumes.
TEST(BenchPaperCli, ReducedOracleCampaignWritesTheTablesChecksTheTrendsAndResumes) {
  const fs::path dir = fs::temp_directory_path() / ("asv_bench_paper_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto bad = testing::RunAsv("bench paper --seeds 1-2 --perception lidar --out " + dir.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--perception lidar"), std::string::npos) << bad.err;
  EXPECT_EQ(testing::RunAsv("bench paper --seeds 0 --out " + dir.string()).exit_code, 2);
  EXPECT_FALSE(fs::exists(dir));

  const auto run = testing::RunAsv("bench paper --seeds 1-2 --jobs 2 --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output();
  const json res = json::parse(testing::Slurp(dir / "paper.json"));
  const std::string md = testing::Slurp(dir / "paper.md");
  EXPECT_EQ(run.out, md);
  EXPECT_EQ(res["campaign"]["runs"], 16);
  for (const char* title : {"## Table 1.", "## Table 2.", "## Table 3.", "## The paper's trends, checked"}) {
    EXPECT_NE(md.find(title), std::string::npos) << title;
  }
  for (const json& t : res["tables"]) {
    for (const json& c : t["columns"]) EXPECT_EQ(c["runs"], 2) << t["id"] << " " << c["name"];
    for (const json& r : t["rows"]) {
      EXPECT_EQ(r["cells"].size(), t["columns"].size());
      EXPECT_EQ(r["cells"][0].size(), t["stats"].size());
    }
  }
  // Each verdict follows from the tables' means (recomputed here).
  auto mean = [&](const std::string& id, int col, const std::string& metric) {
    return Row(Table(res, id), metric)["cells"][col][0]["ours"].get<double>();
  };
  const json& tr = res["trends"];
  EXPECT_EQ(tr[0]["held"].get<bool>(),
            mean("table2", 0, "Nr") > mean("table2", 1, "Nr") && mean("table2", 2, "Nr") > mean("table2", 3, "Nr"));
  EXPECT_EQ(tr[1]["held"].get<bool>(),
            mean("table2", 0, "Te") > mean("table2", 1, "Te") && mean("table2", 2, "Te") > mean("table2", 3, "Te"));
  bool small = true;
  for (int c = 0; c < 4; ++c) small = small && mean("table2", c, "Tr") < 0.05 * mean("table2", c, "Te");
  for (int c = 0; c < 2; ++c) small = small && mean("table1", c, "Tr") < 0.05 * mean("table1", c, "Te");
  EXPECT_EQ(tr[2]["held"].get<bool>(), small);
  const bool no_reaction = mean("table2", 0, "brakes") + mean("table2", 1, "brakes") + mean("table2", 2, "brakes") +
                               mean("table2", 3, "brakes") + mean("table2", 0, "escapes") +
                               mean("table2", 1, "escapes") + mean("table2", 2, "escapes") +
                               mean("table2", 3, "escapes") == 0;
  EXPECT_EQ(tr[3]["held"].get<bool>(), no_reaction);
  EXPECT_NE(md.find(tr[0]["held"].get<bool>() ? "- **held**: A short visibility horizon (15 m)"
                                              : "- **NOT held**: A short visibility horizon (15 m)"),
            std::string::npos);

  // A rerun finds every run complete and only rewrites the tables.
  const auto t0 = std::chrono::steady_clock::now();
  const auto again = testing::RunAsv("bench paper --seeds 1-2 --jobs 2 --out " + dir.string());
  ASSERT_EQ(again.exit_code, 0) << again.output();
  EXPECT_NE(again.err.find("16 complete already"), std::string::npos) << again.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  EXPECT_EQ(json::parse(testing::Slurp(dir / "paper.json"))["tables"], res["tables"]);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace asv::app
