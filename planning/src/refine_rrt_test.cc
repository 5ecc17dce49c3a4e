#include "asv/planning/refine_rrt.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>

#include "test_worlds.h"

namespace asv::planning {
namespace {

using testing::Box;
using testing::BoxWorld;
using V = Eigen::Vector3d;

// A 20 x 20 x 6 m room with a wall across it (x = 9..11) leaving a gap at y > 16.
struct WallWorld {
  WallWorld() : world(Box(0, 0, 0, 20, 20, 6)) {
    world.AddBox(V(9, 0, 0), V(11, 16, 6));
    checker = std::make_unique<ClearanceValidityChecker>(&world, world.Bounds(), ValidityOptions{});
    CostOptions co;
    co.weights = CostWeights::LengthOnly();
    co.required_clearance_m = ValidityOptions{}.RequiredClearance();
    cost = std::make_unique<CostModel>(&world, co);
  }
  BoxWorld world;
  std::unique_ptr<ClearanceValidityChecker> checker;
  std::unique_ptr<CostModel> cost;
};

void ExpectValidPath(const ValidityChecker& c, const std::vector<V>& pts) {
  ASSERT_GE(pts.size(), 2u);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    EXPECT_TRUE(c.MotionValid(pts[i], pts[i + 1])) << "segment " << i;
  }
}

Waypoint W(double x, double y, double z, double yaw = 0.0) { return Waypoint{V(x, y, z), yaw}; }

TEST(RrtConnect, FindsAValidPathAroundAWallAndIsRepeatablePerSeed) {
  WallWorld w;
  auto solver = MakeRrtConnectSolver(w.checker.get());
  const SolveResult a = solver->Solve(V(2, 2, 3), V(18, 2, 3), StopCondition::Timeout(5.0), 11);
  ASSERT_EQ(a.status, SolveStatus::kExact) << a.message;
  ExpectValidPath(*w.checker, a.points);
  EXPECT_EQ(a.points.front(), V(2, 2, 3));
  EXPECT_EQ(a.points.back(), V(18, 2, 3));
  const SolveResult b = solver->Solve(V(2, 2, 3), V(18, 2, 3), StopCondition::Timeout(5.0), 11);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]);
}

TEST(RrtConnect, ReportsInvalidStartAndGoal) {
  WallWorld w;
  auto solver = MakeRrtConnectSolver(w.checker.get());
  EXPECT_EQ(solver->Solve(V(10, 5, 3), V(18, 2, 3), StopCondition::Timeout(1), 1).status,
            SolveStatus::kInvalidStart);
  EXPECT_EQ(solver->Solve(V(2, 2, 3), V(25, 2, 3), StopCondition::Timeout(1), 1).status,
            SolveStatus::kInvalidGoal);
  EXPECT_EQ(solver->Solve(V(2, 2, -1), V(18, 2, 3), StopCondition::Timeout(1), 1).status,
            SolveStatus::kInvalidStart);
}

TEST(RrtConnect, RespectsTheYawChangeLimitAtEveryWaypoint) {
  BoxWorld world(Box(0, 0, 0, 20, 20, 6));
  world.AddBox(V(9, 0, 0), V(11, 16, 6));
  ValidityOptions o;
  o.max_yaw_change_rad = 60.0 * std::numbers::pi / 180.0;
  ClearanceValidityChecker checker(&world, world.Bounds(), o);
  auto solver = MakeRrtConnectSolver(&checker);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const SolveResult r = solver->Solve(V(2, 2, 3), V(18, 2, 3), StopCondition::Timeout(5.0), seed);
    ASSERT_EQ(r.status, SolveStatus::kExact);
    EXPECT_TRUE(YawLimitOk(checker, r.points));
  }
}

TEST(RefineRrt, ReturnsClosestPartialPathWhenTheGoalIsUnreachable) {
  BoxWorld world(Box(0, 0, 0, 20, 20, 6));
  // The goal (18, 10, 3) sits in a closed cell x in [15.5, 20], walls 1 m thick.
  world.AddBox(V(14.5, 0, 0), V(15.5, 20, 6));
  ClearanceValidityChecker checker(&world, world.Bounds(), ValidityOptions{});
  CostOptions co;
  co.required_clearance_m = checker.required_clearance();
  CostModel cost(&world, co);
  auto solver = MakeRrtConnectSolver(&checker);
  const RefineResult r =
      RefineRrt(*solver, checker, cost, W(2, 10, 3), W(18, 10, 3), StopCondition::Timeout(0.05));
  EXPECT_EQ(r.summary.status, SolveStatus::kPartial);
  EXPECT_EQ(r.summary.termination, StopReason::kTimeout);
  ASSERT_GE(r.path.size(), 2u);
  ExpectValidPath(checker, Positions(r.path));
  // The best reachable point is at the clearance before the wall, x <= 14.5 -
  // 0.369 (3.869 m from the goal); a tree grown for 50 ms over 20 x 20 x 6 m gets
  // within about 1 m of it (the start is 16 m away).
  const double end_to_goal = (r.path.back().p - V(18, 10, 3)).norm();
  EXPECT_LT(end_to_goal, 5.0);
  EXPECT_GT(end_to_goal, 3.5 + 0.369 - 1e-6);
}

TEST(RefineRrt, StopsAtTheCostThresholdAfterTheFirstGoodEnoughPath) {
  WallWorld w;
  auto solver = MakeRrtConnectSolver(w.checker.get());
  StopCondition stop = StopCondition::Timeout(10.0);
  stop.WithCostThreshold(1e6);
  const RefineResult r = RefineRrt(*solver, *w.checker, *w.cost, W(2, 2, 3), W(18, 2, 3), stop);
  EXPECT_EQ(r.summary.status, SolveStatus::kExact);
  EXPECT_EQ(r.summary.termination, StopReason::kCostThreshold);
  EXPECT_EQ(r.summary.solves, 1);
}

TEST(RefineRrt, KeepsTheCheapestPathAndImprovesOnTheFirst) {
  WallWorld w;
  auto solver = MakeRrtConnectSolver(w.checker.get());
  RefineOptions ro;
  ro.seed = 3;
  ro.max_solves = 30;
  const RefineResult r =
      RefineRrt(*solver, *w.checker, *w.cost, W(2, 2, 3, 0.3), W(18, 2, 3, 1.0), StopCondition{}, ro);
  ASSERT_EQ(r.summary.status, SolveStatus::kExact);
  EXPECT_EQ(r.summary.solves, 30);
  EXPECT_LE(r.summary.cost.total, r.summary.first_solution_cost + 1e-12);
  ExpectValidPath(*w.checker, Positions(r.path));
  // The optimum wraps the wall's top edges (9, 16) and (11, 16) on circles of the
  // 0.369 m clearance: tangents from the endpoints (15.648 m each), 64.8 degree
  // arcs (0.417 m each) and the 2 m between: 34.13 m. No valid polyline is
  // shorter; 30 solves with shortcutting must come within 5 %.
  EXPECT_GT(r.summary.cost.length, 34.10);
  EXPECT_LT(r.summary.cost.length, 34.13 * 1.05);
  EXPECT_NEAR(r.path.front().yaw_rad, std::atan2(r.path[1].p.y() - 2, r.path[1].p.x() - 2), 1e-9);
  EXPECT_NEAR(r.path.back().yaw_rad, 1.0, 1e-12);
}

TEST(RefineRrt, IsCancellableFromAnotherThread) {
  BoxWorld world(Box(0, 0, 0, 20, 20, 6));
  world.AddBox(V(14.5, 0, 0), V(15.5, 20, 6));  // unreachable goal: it never finishes alone
  ClearanceValidityChecker checker(&world, world.Bounds(), ValidityOptions{});
  CostModel cost(&world, CostOptions{});
  auto solver = MakeRrtConnectSolver(&checker);
  std::atomic<bool> cancel{false};
  std::thread canceller([&cancel] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    cancel.store(true);
  });
  StopCondition stop;
  stop.WithCancelFlag(&cancel);
  const RefineResult r = RefineRrt(*solver, checker, cost, W(2, 10, 3), W(18, 10, 3), stop);
  canceller.join();
  EXPECT_EQ(r.summary.termination, StopReason::kCancelled);
  EXPECT_EQ(r.summary.status, SolveStatus::kPartial);

  std::stop_source source;
  source.request_stop();
  StopCondition by_token;
  by_token.WithStopToken(source.get_token());
  EXPECT_EQ(by_token.Check(), StopReason::kCancelled);
}

// A 20 x 20 x 3 m room, a wall x = 9..11 with a narrow gap (y 11.5..12.5, a
// corridor 0.262 m wide for the 0.369 m clearance) near the straight line from
// (2, 10) to (18, 10) and a wide one (y > 16) far from it. At x = 10 a path
// through the narrow gap has y in [11.869, 12.131], so it is at least
// 2 sqrt(8^2 + 1.869^2) = 16.431 m long; one through the wide gap has
// y >= 16.369, at least 2 sqrt(8^2 + 6.369^2) = 20.45 m. Shortcutting never
// moves a path from one gap to the other (the wall lies between).
struct TwoGapWorld {
  TwoGapWorld() : world(Box(0, 0, 0, 20, 20, 3)) {
    world.AddBox(V(9, 0, 0), V(11, 11.5, 3));
    world.AddBox(V(9, 12.5, 0), V(11, 16, 3));
    checker = std::make_unique<ClearanceValidityChecker>(&world, world.Bounds(), ValidityOptions{});
    CostOptions co;
    co.weights = CostWeights::LengthOnly();
    co.required_clearance_m = checker->required_clearance();
    cost = std::make_unique<CostModel>(&world, co);
  }
  RefineResult Plan(std::uint64_t seed, int lattice_passes) const {
    auto solver = MakeRrtConnectSolver(checker.get());
    RefineOptions ro;
    ro.seed = seed;
    ro.max_solves = 1;
    ro.lattice_passes = lattice_passes;
    return RefineRrt(*solver, *checker, *cost, W(2, 10, 1.5), W(18, 10, 1.5), StopCondition{}, ro);
  }
  BoxWorld world;
  std::unique_ptr<ClearanceValidityChecker> checker;
  std::unique_ptr<CostModel> cost;
};

TEST(RefineRrt, LatticePassesLeaveTheFirstPathsClassWhenACheaperOneExists) {
  const TwoGapWorld w;
  constexpr double kNarrowMin = 16.431, kWideMin = 20.45;
  int wide_without = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    // One solve and its shortcuts, no time budget: the iterations bound the call.
    const RefineResult rrt_only = w.Plan(seed, 0);
    ASSERT_EQ(rrt_only.summary.status, SolveStatus::kExact);
    EXPECT_EQ(rrt_only.summary.lattice_passes, 0);
    if (rrt_only.summary.cost.length >= kWideMin) ++wide_without;
    const RefineResult r = w.Plan(seed, 3);
    ASSERT_EQ(r.summary.status, SolveStatus::kExact);
    EXPECT_EQ(r.summary.solves, 1);
    EXPECT_GE(r.summary.lattice_paths, 1);
    ExpectValidPath(*w.checker, Positions(r.path));
    // Through the narrow gap, within 1 % of its lower bound.
    EXPECT_GT(r.summary.cost.length, kNarrowMin - 1e-9) << "seed " << seed;
    EXPECT_LT(r.summary.cost.length, kNarrowMin * 1.01) << "seed " << seed;
  }
  // The premise: RRT-Connect's first path takes the wide gap for most seeds and
  // shortcutting keeps it there.
  EXPECT_GE(wide_without, 3);
}

TEST(RefineRrt, LatticePathsRespectTheYawLimitAndTheStopConditions) {
  BoxWorld world(Box(0, 0, 0, 20, 20, 3));
  world.AddBox(V(9, 0, 0), V(11, 11.5, 3));
  world.AddBox(V(9, 12.5, 0), V(11, 16, 3));
  ValidityOptions vo;
  vo.max_yaw_change_rad = 30.0 * std::numbers::pi / 180.0;
  ClearanceValidityChecker checker(&world, world.Bounds(), vo);
  CostOptions co;  // the full cost of equation (1)
  co.required_clearance_m = checker.required_clearance();
  CostModel cost(&world, co);
  auto solver = MakeRrtConnectSolver(&checker);
  RefineOptions ro;
  ro.lattice_passes = 3;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ro.seed = seed;
    ro.max_solves = 2;
    const RefineResult r = RefineRrt(*solver, checker, cost, W(2, 10, 1.5), W(18, 10, 1.5), StopCondition{}, ro);
    ASSERT_EQ(r.summary.status, SolveStatus::kExact);
    EXPECT_TRUE(YawLimitOk(checker, Positions(r.path)));
    ExpectValidPath(checker, Positions(r.path));
    EXPECT_LE(r.summary.cost.total, r.summary.first_solution_cost + 1e-12);
  }
  // A cost threshold met by the first path ends the call before any pass.
  StopCondition stop;
  stop.WithCostThreshold(1e6);
  ro.max_solves = 0;
  const RefineResult r = RefineRrt(*solver, checker, cost, W(2, 10, 1.5), W(18, 10, 1.5), stop, ro);
  EXPECT_EQ(r.summary.termination, StopReason::kCostThreshold);
  EXPECT_EQ(r.summary.lattice_passes, 0);
  // An unreachable goal: no exact path, so no pass, and the partial path.
  BoxWorld closed(Box(0, 0, 0, 20, 20, 3));
  closed.AddBox(V(14.5, 0, 0), V(15.5, 20, 3));
  ClearanceValidityChecker closed_checker(&closed, closed.Bounds(), ValidityOptions{});
  auto closed_solver = MakeRrtConnectSolver(&closed_checker);
  const RefineResult p = RefineRrt(*closed_solver, closed_checker, cost, W(2, 10, 1.5), W(18, 10, 1.5),
                                   StopCondition::Timeout(0.02), ro);
  EXPECT_EQ(p.summary.status, SolveStatus::kPartial);
  EXPECT_EQ(p.summary.termination, StopReason::kTimeout);
  EXPECT_EQ(p.summary.lattice_passes, 0);
}

TEST(ShortcutPath, NeverRaisesTheCostAndKeepsEverySegmentValid) {
  WallWorld w;
  CostOptions co;  // the full cost of equation (1), with obstacle proximity
  co.required_clearance_m = w.checker->required_clearance();
  CostModel full(&w.world, co);
  auto solver = MakeRrtConnectSolver(w.checker.get());
  RandomStream rng(5);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const SolveResult r = solver->Solve(V(2, 2, 3), V(18, 2, 3), StopCondition::Timeout(5), seed);
    ASSERT_EQ(r.status, SolveStatus::kExact);
    const auto s = ShortcutPath(r.points, *w.checker, full, 200, rng, StopCondition{});
    EXPECT_LE(full.Evaluate(s).total, full.Evaluate(r.points).total + 1e-9);
    ExpectValidPath(*w.checker, s);
    EXPECT_EQ(s.front(), r.points.front());
    EXPECT_EQ(s.back(), r.points.back());
  }
}

}  // namespace
}  // namespace asv::planning
