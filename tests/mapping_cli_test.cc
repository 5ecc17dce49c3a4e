// `asv map build` end to end (issue 4, items 6 and acceptance 5): outputs on a
// real cloud, exit 2 naming the file on bad input with nothing left behind, and
// NaN / inf points skipped and counted.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "asv/core/io.h"
#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;

using RunResult = asv::testing::CliResult;
using asv::testing::RunAsv;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("asv_map_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(MapBuildCommand, WritesTheFourOutputsForTheBunny) {
  const fs::path dir = TempDir("bunny");
  const fs::path bunny = fs::path(ASV_SHARED_DATA_DIR) / "pcl" / "bun0.pcd";
  const RunResult r =
      RunAsv("map build --cloud " + bunny.string() + " --origin 0,0,1 --resolution 0.02 --out " + (dir / "m").string());
  ASSERT_EQ(r.exit_code, 0) << r.output();
  for (const char* f : {"map.bt", "map.ot", "cloud.pcd", "stats.json"}) EXPECT_TRUE(fs::exists(dir / "m" / f)) << f;
  auto text = asv::ReadFile(dir / "m" / "stats.json");
  ASSERT_TRUE(text.ok());
  const auto j = nlohmann::json::parse(*text);
  // --threshold defaults to 1 for this command: every hit cube is an obstacle;
  // PCL's VoxelGrid keeps 103 voxels of this cloud at 0.02 m.
  EXPECT_EQ(j["cubes_by_state"]["obstacle"].get<int>(), 103);
  EXPECT_EQ(j["cloud_pcd_points"].get<int>(), 103);
  EXPECT_GT(j["cubes_by_state"]["free"].get<int>(), 0);
  EXPECT_GT(j["memory_bytes"].get<int>(), 0);
  EXPECT_TRUE(j.contains("insert_ms"));
  fs::remove_all(dir);
}

TEST(MapBuildCommand, MissingAndTruncatedFilesExitTwoNamingTheFileAndLeaveNoOutput) {
  const fs::path dir = TempDir("bad");
  RunResult r = RunAsv("map build --cloud " + (dir / "absent.pcd").string() + " --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output().find("absent.pcd"), std::string::npos) << r.output();
  EXPECT_FALSE(fs::exists(dir / "o"));
  // The bunny cut in half (ASCII PCD with fewer points than its header says).
  auto bunny = asv::ReadFile(fs::path(ASV_SHARED_DATA_DIR) / "pcl" / "bun0.pcd");
  ASSERT_TRUE(bunny.ok());
  ASSERT_TRUE(asv::WriteFileAtomic(dir / "half.pcd", bunny->substr(0, bunny->size() / 2)).ok());
  r = RunAsv("map build --cloud " + (dir / "half.pcd").string() + " --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2) << r.output();
  EXPECT_NE(r.output().find("half.pcd"), std::string::npos) << r.output();
  EXPECT_FALSE(fs::exists(dir / "o"));
  ASSERT_TRUE(asv::WriteFileAtomic(dir / "cut.xyz", "0 0 1\n0 1 1\n1 1").ok());
  r = RunAsv("map build --cloud " + (dir / "cut.xyz").string() + " --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2) << r.output();
  EXPECT_NE(r.output().find("cut.xyz:3"), std::string::npos) << r.output();
  EXPECT_FALSE(fs::exists(dir / "o"));
  r = RunAsv("map build --cloud " + (dir / "cut.xyz").string() + " --resolution -1 --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2) << r.output();
  fs::remove_all(dir);
}

TEST(MapBuildCommand, NonFinitePointsAreSkippedAndCounted) {
  const fs::path dir = TempDir("nan");
  ASSERT_TRUE(asv::WriteFileAtomic(dir / "c.xyz", "1 0 0\nnan 0 0\n0 inf 1\n-inf 1 1\n0 2 0\n").ok());
  const RunResult r = RunAsv("map build --cloud " + (dir / "c.xyz").string() + " --out " + (dir / "o").string());
  ASSERT_EQ(r.exit_code, 0) << r.output();
  auto text = asv::ReadFile(dir / "o" / "stats.json");
  ASSERT_TRUE(text.ok());
  const auto j = nlohmann::json::parse(*text);
  EXPECT_EQ(j["points"].get<int>(), 5);
  EXPECT_EQ(j["skipped_nonfinite"].get<int>(), 3);
  EXPECT_EQ(j["cubes_by_state"]["obstacle"].get<int>(), 2);
  fs::remove_all(dir);
}

}  // namespace
