// End-to-end closed-loop missions (issue 7 acceptance, short ctest versions;
// the full seed matrix is scripts/acceptance-run.sh). Each test runs `asv run`
// in-process with the oracle perception and mocap pose, which keeps it to a
// few seconds of wall clock.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "asv/core/io.h"
#include "asv/core/scenario_catalog.h"
#include "asv/executive/command_script.h"
#include "closed_loop.h"
#include "run_events.h"

namespace asv::app {
namespace {

namespace fs = std::filesystem;

fs::path TestDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("asv_closed_loop_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

nlohmann::json ReadJson(const fs::path& p) {
  auto text = ReadFile(p);
  EXPECT_TRUE(text.ok()) << p;
  return text.ok() ? nlohmann::json::parse(*text) : nlohmann::json();
}

using test_events::ReadEvents;

int CountType(const std::vector<nlohmann::json>& ev, const std::string& type) {
  int n = 0;
  for (const auto& e : ev) n += e["type"] == type;
  return n;
}

ClosedLoopResult RunMission(const std::string& scenario, std::uint64_t seed, const fs::path& out,
                     const std::string& commands = "") {
  ClosedLoopOptions o;
  auto sc = ResolveScenario(scenario);
  EXPECT_TRUE(sc.ok()) << sc.status().message();
  o.scenario = *sc;
  o.seed = seed;
  o.out_dir = out;
  o.print = false;
  if (!commands.empty()) {
    auto c = executive::ParseCommandScript(commands, "test-commands");
    EXPECT_TRUE(c.ok()) << c.status().message();
    o.commands = *c;
  }
  auto r = RunClosedLoop(o);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? *r : ClosedLoopResult{};
}

TEST(ClosedLoopRun, DefaultMissionInspectsTheTargetWithoutCollision) {
  const fs::path out = TestDir("default");
  ClosedLoopResult r = RunMission("indoor-test1", 1, out);
  EXPECT_EQ(r.status, MissionStatus::kSucceeded) << r.message;
  nlohmann::json rep = ReadJson(out / "report.json");
  EXPECT_EQ(rep["collisions"], 0);
  // The plan supervisor accepts the goal within its 0.15 m tolerance; the
  // vehicle then hovers on it under the position controller.
  EXPECT_LT(rep["goal_error_m"].get<double>(), 0.15);
  EXPECT_LT(rep["goal_yaw_error_deg"].get<double>(), 10.0);
  EXPECT_GT(rep["min_clearance_m"].get<double>(), 0.0);
  for (const char* f : {"trajectory_gt.tum", "trajectory_est.tum", "events.jsonl", "map.bt", "cloud.pcd", "topdown.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  auto ev = ReadEvents(out / "events.jsonl");
  EXPECT_GE(CountType(ev, "macro_start"), 2);  // move_to, observe
  EXPECT_EQ(CountType(ev, "macro_start"), CountType(ev, "macro_end"));
  fs::remove_all(out);
}

TEST(ClosedLoopRun, SameSeedGivesIdenticalTrajectoriesAndReport) {
  const fs::path a = TestDir("det_a"), b = TestDir("det_b");
  RunMission("indoor-test1", 2, a);
  RunMission("indoor-test1", 2, b);
  EXPECT_EQ(*ReadFile(a / "trajectory_gt.tum"), *ReadFile(b / "trajectory_gt.tum"));
  EXPECT_EQ(*ReadFile(a / "trajectory_est.tum"), *ReadFile(b / "trajectory_est.tum"));
  nlohmann::json ra = ReadJson(a / "report.json"), rb = ReadJson(b / "report.json");
  for (const char* wall : {"wall_s", "realtime_factor", "tp_s", "tr_s", "tm_s", "tpp_s", "stage_wall_s"}) {
    ra.erase(wall);
    rb.erase(wall);
  }
  EXPECT_EQ(ra, rb);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(ClosedLoopRun, MixedInitiativeSuspendResumeTeleopEndsWithTheMissionDone) {
  const fs::path out = TestDir("mixed");
  ClosedLoopResult r = RunMission("indoor-test1", 1, out,
                           "5 suspend\n8 resume\n12 teleop on\n12.5 teleop vel 0.1 0 0 0\n"
                           "14 teleop vel 0 0.1 0 0\n15.5 teleop vel 0 0 0 0\n16 teleop off\n");
  EXPECT_EQ(r.status, MissionStatus::kSucceeded) << r.message;
  auto ev = ReadEvents(out / "events.jsonl");
  EXPECT_EQ(CountType(ev, "suspended"), 1);
  EXPECT_EQ(CountType(ev, "resumed"), 1);
  EXPECT_EQ(CountType(ev, "teleop_on"), 1);
  EXPECT_EQ(CountType(ev, "teleop_off"), 1);
  EXPECT_EQ(CountType(ev, "user_command"), 7);
  EXPECT_GE(CountType(ev, "task_replan"), 2);  // after resume and after teleop off
  fs::remove_all(out);
}

struct PopupCase {
  const char* scenario;
  const char* reaction;  // event expected
};

// For gtest's messages (and so ctest's names) instead of a byte dump.
void PrintTo(const PopupCase& c, std::ostream* os) { *os << c.scenario; }

class ClosedLoopPopup : public ::testing::TestWithParam<PopupCase> {};

TEST_P(ClosedLoopPopup, ReactsByTimeToCollisionWithoutCollision) {
  const PopupCase c = GetParam();
  const fs::path out = TestDir(c.scenario);
  ClosedLoopResult r = RunMission(c.scenario, 1, out);
  EXPECT_EQ(r.status, MissionStatus::kSucceeded) << r.message;
  nlohmann::json rep = ReadJson(out / "report.json");
  EXPECT_EQ(rep["collisions"], 0);
  auto ev = ReadEvents(out / "events.jsonl");
  EXPECT_EQ(CountType(ev, "popup"), 1);
  // The first reaction after the pop-up is the one the policy prescribes.
  std::string first;
  for (const auto& e : ev) {
    if (e["type"] == "obstacle_on_path") {
      first = e["reaction"];
      break;
    }
  }
  EXPECT_EQ(first, c.reaction);
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Policy, ClosedLoopPopup,
                         ::testing::Values(PopupCase{"indoor-popup-brake", "brake"},
                                           PopupCase{"indoor-popup-escape", "escape"},
                                           PopupCase{"indoor-popup-replan", "replan"}),
                         [](const auto& info) { return std::string(info.param.reaction); });

// An unreachable goal is bad input: refused before the flight, with a message
// naming the scenario and the object, and nothing written.
TEST(ClosedLoopRun, TargetInsideAnObstacleIsBadInputNamingTheObjectWithNoOutput) {
  auto sc = ResolveScenario("indoor-test1");
  ASSERT_TRUE(sc.ok());
  sc->mission.target.p = Eigen::Vector3d(1.5, 1.2, 0.5);  // inside crate_a
  ClosedLoopOptions o;
  o.scenario = *sc;
  o.scenario_source = "indoor-test1";
  o.out_dir = TestDir("inside");
  o.print = false;
  o.max_sim_time_s = 60;
  auto r = RunClosedLoop(o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(r.status().message().find("indoor-test1: target (1.50, 1.20, 0.50) is inside object 'crate_a'"),
            std::string::npos)
      << r.status().message();
  EXPECT_FALSE(fs::exists(o.out_dir));
}

TEST(ClosedLoopRun, MalformedCommandsFileIsBadInputNamingFileAndLineWithNoOutput) {
  const fs::path dir = TestDir("badcmd");
  fs::create_directories(dir);
  const fs::path cmds = dir / "cmds.txt";
  std::ofstream(cmds) << "1 suspend\n2 goto 1 2\n";
  const fs::path out = dir / "out";
  const std::string cmd = std::string(ASV_BINARY) + " run indoor-test1 --quiet --commands " + cmds.string() +
                          " --out " + out.string() + " 2> " + (dir / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string err = *ReadFile(dir / "err.txt");
  EXPECT_NE(err.find("cmds.txt:2"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

// A user's earlier results are never replaced unless asked: an existing
// --out folder is refused (exit 2, the message names it and --force) and
// left exactly as it was.
TEST(ClosedLoopRun, ExistingOutputFolderIsRefusedWithoutForce) {
  const fs::path dir = TestDir("exists");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "mine.txt") << "keep";
  const std::string cmd = std::string(ASV_BINARY) + " run indoor-test1 --quiet --max-time 1 --out " + out.string() +
                          " 2> " + (dir / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string err = *ReadFile(dir / "err.txt");
  EXPECT_NE(err.find(out.string()), std::string::npos) << err;
  EXPECT_NE(err.find("--force"), std::string::npos) << err;
  EXPECT_EQ(*ReadFile(out / "mine.txt"), "keep");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace asv::app
