// The closed loop with vision in the loop (issue 7, acceptance 1 vision part
// and 5): the first seconds of indoor-test1 with --perception vision --pose vo,
// twice with one seed. The full missions are in scripts/acceptance-run.sh
// (vision part); this short version checks that the loop (render on the main
// thread, VO, mapping cloud and map insertion on the worker) is deterministic.
#include <unistd.h>

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "asv/core/io.h"
#include "asv/core/scenario_catalog.h"
#include "closed_loop.h"

namespace asv::app {
namespace {

namespace fs = std::filesystem;

fs::path TestDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("asv_closed_loop_vision_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

ClosedLoopResult RunVision(const fs::path& out) {
  ClosedLoopOptions o;
  auto sc = ResolveScenario("indoor-test1");
  EXPECT_TRUE(sc.ok()) << sc.status().message();
  o.scenario = *sc;
  o.seed = 2;
  o.perception = "vision";
  o.pose = "vo";
  o.out_dir = out;
  o.print = false;
  // 3 s (45 camera frames, a few seconds of wall clock): the turn to face the
  // first segment, with VO, the mapping cloud and map insertion on every frame.
  o.max_sim_time_s = 3.0;
  auto r = RunClosedLoop(o);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? *r : ClosedLoopResult{};
}

TEST(ClosedLoopVision, SameSeedGivesIdenticalTrajectoriesMapAndReport) {
  const fs::path a = TestDir("a"), b = TestDir("b");
  RunVision(a);
  RunVision(b);
  EXPECT_EQ(*ReadFile(a / "trajectory_gt.tum"), *ReadFile(b / "trajectory_gt.tum"));
  EXPECT_EQ(*ReadFile(a / "trajectory_est.tum"), *ReadFile(b / "trajectory_est.tum"));
  EXPECT_EQ(*ReadFile(a / "cloud.pcd"), *ReadFile(b / "cloud.pcd"));
  auto ra = nlohmann::json::parse(*ReadFile(a / "report.json"));
  auto rb = nlohmann::json::parse(*ReadFile(b / "report.json"));
  for (const char* wall : {"wall_s", "realtime_factor", "tp_s", "tr_s", "tm_s", "tpp_s", "stage_wall_s",
                           "vo_ms_median", "vo_ms_p95"}) {
    ra.erase(wall);
    rb.erase(wall);
  }
  EXPECT_EQ(ra, rb);
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
}  // namespace asv::app
