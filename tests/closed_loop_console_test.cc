// The live side of `asv run`: events.jsonl as events occur (the same bytes as
// the file written at the end) and the --interactive console (answers, help,
// quit and the end of input end the run with its report).
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "closed_loop_console.h"
#include "closed_loop_report.h"

namespace asv::app {
namespace {

namespace fs = std::filesystem;
using testing::Slurp;

fs::path Scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("asv_console_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(EventStream, WritesEachEventAsItComesWithTheBytesOfTheFinalFile) {
  const fs::path d = Scratch("stream");
  executive::EventLog log;
  log.Emit(0, "macro_start").Add("action", std::string("TakeOff")).Add("action_id", std::int64_t{1});
  log.Emit(SecondsToNs(0.25), "brake").Add("speed", 0.3).Add("ok", true);
  EventStream s;
  ASSERT_TRUE(s.Open(d / "events.jsonl").ok());
  s.Append(log);
  const std::string first = Slurp(d / "events.jsonl");  // readable now: flushed per line
  EXPECT_EQ(first, EventsJsonl(log));
  log.Emit(SecondsToNs(1.5), "collision").Add("speed_mps", std::numeric_limits<double>::quiet_NaN());
  s.Append(log);
  s.Append(log);  // nothing new: nothing written
  const std::string all = Slurp(d / "events.jsonl");
  EXPECT_EQ(all, EventsJsonl(log));
  EXPECT_EQ(all.compare(0, first.size(), first), 0);
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 3);
  EXPECT_FALSE(EventStream().Open(d / "no" / "such" / "folder.jsonl").ok());
  fs::remove_all(d);
}

// Runs `asv run indoor-test2 --perception oracle --interactive` fed by the shell
// `feeder` (its stdout is the run's stdin); the console goes to console.txt.
int RunInteractive(const fs::path& d, const std::string& feeder) {
  const std::string cmd = "(" + feeder + ") | " + std::string(ASV_BINARY) +
                          " run indoor-test2 --perception oracle --interactive --quiet --max-time 60 --out " +
                          (d / "run").string() + " > " + (d / "console.txt").string() + " 2> " +
                          (d / "stderr.txt").string();
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(RunConsole, AnswersEachCommandWithTheSimulatedTimeAndQuitEndsTheRunWithItsReport) {
  const fs::path d = Scratch("quit");
  const std::string mid = (d / "mid.jsonl").string();
  // Typed once the loop runs (its first macro_start is in the live events.jsonl).
  const std::string live = d.string() + "/.run.tmp-*/events.jsonl";
  const int rc = RunInteractive(d, "echo help; until grep -qs macro_start " + live + "; do sleep 0.05; done; "
                                   "sleep 0.5; echo suspend; echo bogus; sleep 0.8; cat " + live + " > " + mid +
                                   "; echo quit; sleep 5");
  EXPECT_EQ(rc, 1) << Slurp(d / "stderr.txt");  // the goal was not reached: a failed mission, reported
  const std::string console = Slurp(d / "console.txt");
  EXPECT_NE(console.find("suspend | resume | abort"), std::string::npos) << console;
  const auto at = console.find("] suspend: accepted; task planner: suspended");
  ASSERT_NE(at, std::string::npos) << console;
  const double t_suspend = std::stod(console.substr(console.rfind('[', at) + 1));
  EXPECT_GE(t_suspend, 0.4) << console;  // real-time pacing: typed half a second in
  EXPECT_LT(t_suspend, 5.0) << console;
  EXPECT_NE(console.find("] bogus: rejected: "), std::string::npos) << console;
  const auto report = nlohmann::json::parse(Slurp(d / "run" / "report.json"));
  EXPECT_EQ(report["status"], "failed: ended from the console (quit)");
  // Ended by quit (typed about 1.3 s in), not by the end of input 5 s later.
  EXPECT_LT(report["te_s"].get<double>(), 3.5);
  // Mid-run, events.jsonl already held the suspend; the final file continues it.
  const std::string during = Slurp(mid), final_events = Slurp(d / "run" / "events.jsonl");
  EXPECT_NE(during.find("\"command\":\"suspend\""), std::string::npos) << during;
  EXPECT_EQ(final_events.compare(0, during.size(), during), 0);
  fs::remove_all(d);
}

TEST(RunConsole, TheEndOfInputEndsTheRunAfterTheLastCommand) {
  const fs::path d = Scratch("eof");
  EXPECT_EQ(RunInteractive(d, "echo abort"), 1) << Slurp(d / "stderr.txt");
  EXPECT_NE(Slurp(d / "console.txt").find("] abort: accepted; task planner: "), std::string::npos)
      << Slurp(d / "console.txt");
  const auto report = nlohmann::json::parse(Slurp(d / "run" / "report.json"));
  EXPECT_EQ(report["status"], "failed: ended from the console (end of input)");
  fs::remove_all(d);
}

}  // namespace
}  // namespace asv::app
