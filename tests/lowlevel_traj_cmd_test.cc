// `asv traj` and `asv bench traj` through the real binary (command-line contract).
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace {

using CmdResult = asv::testing::CliResult;
using asv::testing::RunAsv;

TEST(LowlevelTrajCommand, PrintsReferencesAsCsv) {
  const CmdResult r = RunAsv("traj --waypoints \"0,0,1;2,0,1;2,2,1.5\" --max-speed 0.3 --max-acc 0.5 --rate 50");
  ASSERT_EQ(r.exit_code, 0);
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    std::string f;
    while (std::getline(ls, f, ',')) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 12u);
    rows.push_back(v);
  }
  ASSERT_GT(rows.size(), 100u);
  EXPECT_NEAR(rows[1][0] - rows[0][0], 0.02, 1e-9);  // 50 Hz
  // Rest to rest, ends at the last waypoint (values printed with 6 decimals).
  EXPECT_NEAR(rows.front()[1], 0.0, 1e-6);
  EXPECT_NEAR(rows.back()[1], 2.0, 1e-5);
  EXPECT_NEAR(rows.back()[2], 2.0, 1e-5);
  EXPECT_NEAR(rows.back()[3], 1.5, 1e-5);
  for (const auto& v : rows) EXPECT_LE(std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6]), 0.3 * 1.01);
}

TEST(LowlevelTrajCommand, MalformedWaypointsExitTwo) {
  EXPECT_EQ(RunAsv("traj --waypoints \"0,0,1;1,x,1\"").exit_code, 2);
  EXPECT_EQ(RunAsv("traj --waypoints \"0,0,1\"").exit_code, 2);
  EXPECT_EQ(RunAsv("traj --waypoints \"0,0,1;1,1\"").exit_code, 2);
}

TEST(LowlevelTrajCommand, BenchPrintsJson) {
  const CmdResult r = RunAsv("bench traj --json --repetitions 50");
  EXPECT_NE(r.out.find("\"per_segment_us\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"waypoints20_us\""), std::string::npos) << r.out;
}

}  // namespace
