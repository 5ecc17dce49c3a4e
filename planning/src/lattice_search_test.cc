#include "asv/planning/lattice_search.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_worlds.h"

namespace asv::planning {
namespace {

using testing::Box;
using testing::BoxWorld;
using V = Eigen::Vector3d;

double Length(const std::vector<V>& pts) {
  double l = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) l += (pts[i] - pts[i - 1]).norm();
  return l;
}

// A 20 x 20 x 6 m room with a wall across it (x = 9..11) leaving a gap at y > 16.
struct WallWorld {
  WallWorld() : world(Box(0, 0, 0, 20, 20, 6)) {
    world.AddBox(V(9, 0, 0), V(11, 16, 6));
    checker = std::make_unique<ClearanceValidityChecker>(&world, world.Bounds(), ValidityOptions{});
  }
  BoxWorld world;
  std::unique_ptr<ClearanceValidityChecker> checker;
};

TEST(LazyThetaStar, FindsAnAnyAnglePathAroundAWallCloseToTheOptimum) {
  WallWorld w;
  LatticeSearchOptions o;
  o.spacing_m = 0.5;
  const LatticeSearchResult r = LazyThetaStar(*w.checker, V(2, 2, 3), V(18, 2, 3), o);
  ASSERT_EQ(r.status, LatticeSearchStatus::kFound);
  EXPECT_EQ(r.points.front(), V(2, 2, 3));
  EXPECT_EQ(r.points.back(), V(18, 2, 3));
  for (std::size_t i = 0; i + 1 < r.points.size(); ++i) {
    EXPECT_TRUE(w.checker->MotionValid(r.points[i], r.points[i + 1])) << "segment " << i;
  }
  // The optimum wraps the wall's top edges at the 0.369 m clearance: 34.13 m
  // (refine_rrt_test.cc). Bends only at lattice points within a spacing of the
  // inflated edges: each of the two corners costs at most about 2 spacings of
  // detour, so within 34.13 + 2 m; a 26-connected grid path (no any-angle
  // shortcuts) would be about 8 % longer (the 45-degree legs).
  EXPECT_GT(Length(r.points), 34.10);
  EXPECT_LT(Length(r.points), 34.13 + 2.0);
  // Any-angle: a handful of bends, not one vertex per lattice step.
  EXPECT_LE(r.points.size(), 8u);
}

TEST(LazyThetaStar, IsDeterministicAndWeightingBoundsTheLength) {
  WallWorld w;
  LatticeSearchOptions o;
  o.spacing_m = 0.5;
  const LatticeSearchResult a = LazyThetaStar(*w.checker, V(2, 2, 3), V(18, 2, 3), o);
  const LatticeSearchResult b = LazyThetaStar(*w.checker, V(2, 2, 3), V(18, 2, 3), o);
  ASSERT_EQ(a.status, LatticeSearchStatus::kFound);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.expanded, b.expanded);
  o.heuristic_weight = 2.0;
  const LatticeSearchResult c = LazyThetaStar(*w.checker, V(2, 2, 3), V(18, 2, 3), o);
  ASSERT_EQ(c.status, LatticeSearchStatus::kFound);
  // Weighted A* returns at most w times the unweighted search's length and
  // expands no more nodes here (a straight-line heuristic pulls it to the gap).
  EXPECT_LE(Length(c.points), 2.0 * Length(a.points));
  EXPECT_LE(c.expanded, a.expanded);
}

TEST(LazyThetaStar, ReportsNoPathStoppedAndInvalidInput) {
  BoxWorld world(Box(0, 0, 0, 10, 10, 3));
  world.AddBox(V(6, 0, 0), V(7, 10, 3));  // closes the goal's side completely
  ClearanceValidityChecker checker(&world, world.Bounds(), ValidityOptions{});
  LatticeSearchOptions o;
  o.spacing_m = 0.5;
  const LatticeSearchResult none = LazyThetaStar(checker, V(2, 5, 1.5), V(9, 5, 1.5), o);
  EXPECT_EQ(none.status, LatticeSearchStatus::kNoPath);
  EXPECT_TRUE(none.points.empty());
  EXPECT_GT(none.expanded, 100u);  // it searched the start's side before giving up
  o.max_expansions = 5;
  const LatticeSearchResult capped = LazyThetaStar(checker, V(2, 5, 1.5), V(9, 5, 1.5), o);
  EXPECT_EQ(capped.status, LatticeSearchStatus::kStopped);
  EXPECT_EQ(capped.expanded, 5u);
  o.max_expansions = 0;
  std::atomic<bool> cancel{true};
  StopCondition cancelled;
  cancelled.WithCancelFlag(&cancel);
  EXPECT_EQ(LazyThetaStar(checker, V(2, 5, 1.5), V(9, 5, 1.5), o, cancelled).status,
            LatticeSearchStatus::kStopped);
  EXPECT_EQ(LazyThetaStar(checker, V(6.5, 5, 1.5), V(2, 5, 1.5), o).status,
            LatticeSearchStatus::kInvalidInput);  // start inside the wall
  o.spacing_m = 0.0;
  EXPECT_EQ(LazyThetaStar(checker, V(2, 5, 1.5), V(4, 5, 1.5), o).status,
            LatticeSearchStatus::kInvalidInput);
  o.spacing_m = 1e-9;  // more than 2^20 lattice points along an axis
  EXPECT_EQ(LazyThetaStar(checker, V(2, 5, 1.5), V(4, 5, 1.5), o).status,
            LatticeSearchStatus::kInvalidInput);
}

}  // namespace
}  // namespace asv::planning
