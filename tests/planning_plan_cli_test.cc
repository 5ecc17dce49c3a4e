// `asv plan` end to end (issue 5, acceptance 5 and the JSON contract): runs the
// built binary on indoor-test1 and on a small YAML world written by the test.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "asv/core/io.h"
#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;

using asv::testing::CliResult;
using asv::testing::RunAsv;

nlohmann::json Parse(const CliResult& r) {
  return nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
}

TEST(PlanCli, IndoorTest1GivesAnExactPathWithCostTermsAndSegmentConstraints) {
  const CliResult r =
      RunAsv("plan indoor-test1 --from 0.4,0.4,0.5,0 --to 3.8,3.5,0.5,90 --timeout 0.2 --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = Parse(r);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  EXPECT_EQ(j["status"], "exact");
  const auto& path = j["path"];
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR(path.front()["x"].get<double>(), 0.4, 1e-9);
  EXPECT_NEAR(path.back()["y"].get<double>(), 3.5, 1e-9);
  EXPECT_NEAR(path.back()["yaw_deg"].get<double>(), 90.0, 1e-9);
  // The total is the weighted sum of the terms (equation (1)).
  const auto& c = j["cost"];
  const auto& w = j["weights"];
  const double sum = c["length"].get<double>() * w["length"].get<double>() +
                     c["angular"].get<double>() * w["angular"].get<double>() +
                     c["waypoints"].get<double>() * w["waypoints"].get<double>() +
                     c["obstacle"].get<double>() * w["obstacle"].get<double>() +
                     c["unknown"].get<double>() * w["unknown"].get<double>();
  EXPECT_NEAR(c["total"].get<double>(), sum, 1e-9);
  // At least the straight-line distance.
  EXPECT_GE(c["length"].get<double>(), std::hypot(3.4, 3.1) - 1e-9);
  ASSERT_EQ(j["segment_constraints"].size(), path.size() - 1);
  for (const auto& s : j["segment_constraints"]) {
    EXPECT_GT(s["min_distance_m"].get<double>(), 0.0);
    EXPECT_LE(s["max_speed_mps"].get<double>(), 0.3 + 1e-12);  // the scenario's range
  }
  EXPECT_GE(j["time_to_first_solution_s"].get<double>(), 0.0);
  EXPECT_LE(j["time_to_first_solution_s"].get<double>(), j["total_time_s"].get<double>());
}

TEST(PlanCli, StartInsideAnObstacleOrGoalOutsideTheBoundsIsAStatusNotACrash) {
  // (1.5, 1.2, 0.5) is inside crate_a.
  CliResult r = RunAsv("plan indoor-test1 --from 1.5,1.2,0.5,0 --to 3.8,3.5,0.5,90 --timeout 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Parse(r)["status"], "invalid_start");
  r = RunAsv("plan indoor-test1 --from 0.4,0.4,0.5,0 --to 5,3.5,0.5,90 --timeout 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Parse(r)["status"], "invalid_goal");
  r = RunAsv("plan indoor-test1 --from 0.4,0.4,0.5,0 --to 1.2,2.8,0.9,0 --timeout 0.1");  // in pipe_a
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Parse(r)["status"], "invalid_goal");
  r = RunAsv("plan indoor-test1 --from 0.4,0.4 --to 3.8,3.5,0.5,90");
  EXPECT_EQ(r.exit_code, 2);
  r = RunAsv("plan no-such-scenario --from 0.4,0.4,0.5,0 --to 3.8,3.5,0.5,90");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(PlanCli, UnreachableGoalGivesTheClosestPartialPath) {
  // A 6 x 4 x 3 m room split by a full-height wall at x = 3.6..4.0: the goal
  // (5, 2, 1.5) cannot be reached from (1, 2, 1.5).
  const fs::path dir = fs::temp_directory_path() / ("asv_plan_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path yaml = dir / "split.yaml";
  ASSERT_TRUE(asv::WriteFileAtomic(yaml, R"(name: split-room
description: "two closed rooms"
bounds: {min: [0, 0, 0], max: [6, 4, 3]}
objects:
  - {name: wall, type: box, center: [3.8, 2, 1.5], size: [0.4, 4.2, 3.2]}
mission:
  task: goto
  start: [1, 2, 1.5, 0]
  target: [5, 2, 1.5, 0]
  speed: {min_mps: 0.1, max_mps: 0.3}
)")
                  .ok());
  const CliResult r = RunAsv("plan " + yaml.string() + " --from 1,2,1.5,0 --to 5,2,1.5,0 --timeout 0.1");
  fs::remove_all(dir);
  ASSERT_EQ(r.exit_code, 1) << r.out;
  const nlohmann::json j = Parse(r);
  EXPECT_EQ(j["status"], "partial");
  ASSERT_GE(j["path"].size(), 2u);
  const auto& last = j["path"].back();
  // The closest valid point is at the clearance before the wall (x <= 3.6 - 0.369
  // with the grid's centre-to-centre distances, up to a cube); 0.1 s of tree growth
  // in this small room reaches within 0.5 m of it.
  const double x = last["x"].get<double>();
  EXPECT_LE(x, 3.6 - 0.369 + 0.1);
  EXPECT_GE(x, 3.6 - 0.369 - 0.5);
}

}  // namespace
