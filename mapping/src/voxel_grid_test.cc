// Unit tests of the paper's grid rules (section 1.3), the sparse storage and the
// incremental distance field.
#include "asv/mapping/voxel_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include "asv/core/random.h"
#include "asv/core/scenario.h"
#include "surface.h"

namespace asv::mapping {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

VoxelGridOptions Opts() {
  VoxelGridOptions o;
  o.resolution_m = 0.1;
  o.obstacle_threshold = 3;
  return o;
}

const Vector3d kP(1.05, 2.05, 0.55);  // centre of cube (10, 20, 5)

TEST(VoxelGrid, FirstPointMakesCubeOccupiedAndThresholdMakesItObstacle) {
  VoxelGrid g(Opts());
  EXPECT_EQ(g.StateAt(kP), CellState::kFree);  // the paper: initially free
  g.InsertPoints({kP}, Vector3d(0, 0, 0), 0, 0.0);
  EXPECT_EQ(g.StateAt(kP), CellState::kOccupied);
  EXPECT_EQ(g.InliersAt(kP), 1);
  g.InsertPoints({kP}, Vector3d(0, 0.5, 0), 1, 0.5);
  EXPECT_EQ(g.StateAt(kP), CellState::kOccupied);
  const InsertStats st = g.InsertPoints({kP}, Vector3d(0, 1.0, 0), 2, 1.0);
  EXPECT_EQ(g.InliersAt(kP), 3);
  EXPECT_EQ(g.StateAt(kP), CellState::kObstacle);
  EXPECT_EQ(st.became_obstacle, 1u);
}

TEST(VoxelGrid, HoverGuardIgnoresPointsFromNearTheLastCameraPosition) {
  VoxelGrid g(Opts());  // guard 0.05 m
  const Vector3d o(0, 0, 0);
  for (int i = 0; i < 5; ++i) g.InsertPoints({kP}, o, i, 0.0);
  EXPECT_EQ(g.InliersAt(kP), 1);  // hovering: one inlier however many frames
  g.InsertPoints({kP}, o + Vector3d(0.03, 0, 0), 6, 0.03);  // within the guard (positions stored to 2 cm)
  EXPECT_EQ(g.InliersAt(kP), 1);
  g.InsertPoints({kP}, o + Vector3d(0.20, 0, 0), 7, 0.2);
  EXPECT_EQ(g.InliersAt(kP), 2);
  // Many points of one call in one cube share one origin: one inlier.
  g.InsertPoints({kP, kP + Vector3d(0.01, 0, 0), kP + Vector3d(0, 0.02, 0)}, Vector3d(0.5, 0, 0), 8, 0.5);
  EXPECT_EQ(g.InliersAt(kP), 3);
}

TEST(VoxelGrid, NegativeHoverGuardCountsEveryCall) {
  VoxelGridOptions o = Opts();
  o.hover_guard_m = -1.0;
  VoxelGrid g(o);
  for (int i = 0; i < 4; ++i) g.InsertPoints({kP}, Vector3d::Zero(), i, 0.0);
  EXPECT_EQ(g.InliersAt(kP), 4);
  EXPECT_EQ(g.StateAt(kP), CellState::kObstacle);
}

TEST(VoxelGrid, RaysMarkCrossedUnknownCubesFreeButNotBeyondTheEndpoint) {
  VoxelGridOptions o = Opts();
  o.initial_state = CellState::kUnknown;
  VoxelGrid g(o);
  const Vector3d origin(0.05, 0.05, 0.05), end(1.05, 0.05, 0.05);
  g.InsertPoints({end}, origin, 0, 0.0);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(g.StateAt(Vector3d(0.05 + 0.1 * i, 0.05, 0.05)), CellState::kFree) << i;
  EXPECT_EQ(g.StateAt(end), CellState::kOccupied);
  EXPECT_EQ(g.StateAt(Vector3d(1.15, 0.05, 0.05)), CellState::kUnknown);
  EXPECT_EQ(g.StateAt(Vector3d(0.55, 0.15, 0.05)), CellState::kUnknown);
  const auto n = g.CountByState();
  EXPECT_EQ(n[static_cast<int>(CellState::kFree)], 10u);
  EXPECT_EQ(n[static_cast<int>(CellState::kOccupied)], 1u);
}

TEST(VoxelGrid, RaysNeverClearObstaclesAndErodeOccupiedCubesOneInlierPerCall) {
  VoxelGrid g(Opts());
  const Vector3d wall(0.55, 0.05, 0.05), behind(1.55, 0.05, 0.05);
  // Make `wall` an obstacle (three distinct viewpoints) and `nearby` occupied twice.
  const Vector3d nearby(0.55, 0.35, 0.05);
  for (double y : {0.0, 0.3, 0.6}) g.InsertPoints({wall, nearby}, Vector3d(0.05, 0.05 + y, 0.05), 0, y);
  ASSERT_EQ(g.StateAt(wall), CellState::kObstacle);
  ASSERT_EQ(g.StateAt(nearby), CellState::kObstacle);
  // Many rays through the obstacle (one per call, from far-apart origins): it stays.
  for (int i = 0; i < 20; ++i) g.InsertPoints({behind}, Vector3d(0.05, 0.05, 0.05 + 0.001 * i), i, 0.0);
  EXPECT_EQ(g.StateAt(wall), CellState::kObstacle);
  // An occupied cube with 2 inliers: two calls whose rays cross it clear it.
  VoxelGrid h(Opts());
  h.InsertPoints({wall}, Vector3d(0.05, 0.05, 0.05), 0, 0.0);
  h.InsertPoints({wall}, Vector3d(0.05, 0.25, 0.05), 0, 0.0);
  ASSERT_EQ(h.InliersAt(wall), 2);
  // Ten rays in one call cross it: still one inlier lost.
  std::vector<Vector3d> many(10, behind);
  for (int i = 0; i < 10; ++i) many[i].y() += 0.001 * i;
  h.InsertPoints(many, Vector3d(0.05, 0.05, 0.05), 1, 0.0);
  EXPECT_EQ(h.InliersAt(wall), 1);
  EXPECT_EQ(h.StateAt(wall), CellState::kOccupied);
  // From the same viewpoint again (within the hovering guard): no new evidence.
  h.InsertPoints({behind}, Vector3d(0.05, 0.07, 0.05), 2, 0.0);
  EXPECT_EQ(h.InliersAt(wall), 1);
  // From a new one: the last inlier goes.
  h.InsertPoints({behind}, Vector3d(-0.45, 0.05, 0.05), 3, 0.0);
  EXPECT_EQ(h.InliersAt(wall), 0);
  EXPECT_EQ(h.StateAt(wall), CellState::kFree);
}

// A camera creeping past a surface at 1 cm per frame: each frame one point
// on the surface cube and one mismatch behind it (whose ray crosses the
// cube). Inliers count once per 5 cm of motion (the hovering guard); if every
// frame's ray took one away, the cube would never reach the threshold. Under
// the same guard for evidence against it, it becomes an obstacle.
TEST(VoxelGrid, ACreepingCameraDoesNotEraseTheSurfaceItSees) {
  VoxelGrid g(Opts());
  const Vector3d surface(1.05, 0.05, 0.05), behind(1.55, 0.05, 0.05);
  for (int i = 0; i < 40; ++i) {
    const Vector3d origin(0.05, 0.05 + 0.01 * i, 0.05);
    g.InsertPoints({surface}, origin, i, 0.01 * i);
    g.InsertPoints({behind + Vector3d(0, 0.01 * i, 0)}, origin, i, 0.01 * i);
  }
  EXPECT_EQ(g.StateAt(surface), CellState::kObstacle);
}

TEST(VoxelGrid, CubesHitInTheSameCallAreNotClearedByItsRays) {
  VoxelGrid g(Opts());
  const Vector3d near(0.55, 0.05, 0.05), far(1.55, 0.05, 0.05);
  g.InsertPoints({near, far}, Vector3d(0.05, 0.05, 0.05), 0, 0.0);
  EXPECT_EQ(g.InliersAt(near), 1);
  EXPECT_EQ(g.InliersAt(far), 1);
}

// A mismatch behind a surface the grid has evidence of (a stereo match on a
// repeated texture's neighbouring repeat): its ray ends at the surface and
// leaves the object's inside unknown. The ray's own end cube is marked as usual.
TEST(VoxelGrid, RaysEndAtACubeWithSurfaceEvidence) {
  VoxelGridOptions o = Opts();
  o.initial_state = CellState::kUnknown;
  const Vector3d origin(0.05, 0.05, 0.05), face(1.05, 0.05, 0.05), inside(1.45, 0.05, 0.05),
      behind(2.05, 0.05, 0.05);
  for (const bool stop : {true, false}) {
    o.rays_stop_at_surfaces = stop;
    VoxelGrid g(o);
    g.InsertPoints({face}, origin, 0, 0.0);  // the face: occupied, one inlier
    ASSERT_EQ(g.StateAt(face), CellState::kOccupied);
    g.InsertPoints({behind}, origin + Vector3d(0, 0, 0.01), 1, 0.0);  // within the guard: the face keeps it
    EXPECT_EQ(g.StateAt(Vector3d(0.55, 0.05, 0.05)), CellState::kFree);  // before the face: cleared
    EXPECT_EQ(g.StateAt(face), CellState::kOccupied);
    EXPECT_EQ(g.StateAt(inside), stop ? CellState::kUnknown : CellState::kFree) << stop;
    EXPECT_EQ(g.StateAt(behind), CellState::kOccupied);
  }
  // A ray that takes the face's last inlier (from a new viewpoint) goes on:
  // the evidence is gone.
  o.rays_stop_at_surfaces = true;
  VoxelGrid h(o);
  h.InsertPoints({face}, origin, 0, 0.0);
  h.InsertPoints({behind}, origin + Vector3d(-0.5, 0, 0), 1, 0.0);
  EXPECT_EQ(h.StateAt(face), CellState::kFree);
  EXPECT_EQ(h.StateAt(inside), CellState::kFree);
  // An obstacle ends every ray.
  VoxelGrid w(o);
  for (int i = 0; i < 3; ++i) w.InsertPoints({face}, origin + Vector3d(0, 0.2 * i, 0), i, 0.2 * i);
  ASSERT_EQ(w.StateAt(face), CellState::kObstacle);
  for (int i = 0; i < 5; ++i) w.InsertPoints({behind}, origin + Vector3d(-0.3 * i, 0, 0), 3 + i, 0.0);
  EXPECT_EQ(w.StateAt(inside), CellState::kUnknown);
}

// Free-space ray ends (a surface too far to place): the cubes before the end
// are observed free by the rays' rule, the end cube is left as it is, no
// inlier is counted anywhere, and surface evidence still ends the ray.
TEST(VoxelGrid, FreeRayEndsClearTheCubesBeforeThemAndPlaceNothing) {
  VoxelGridOptions o = Opts();
  o.initial_state = CellState::kUnknown;
  const Vector3d origin(0.05, 0.05, 0.05), end(1.05, 0.05, 0.05);
  VoxelGrid g(o);
  const InsertStats st = g.InsertPoints({}, origin, 0, 0.0, {end});
  EXPECT_EQ(st.counted, 0u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(g.StateAt(Vector3d(0.05 + 0.1 * i, 0.05, 0.05)), CellState::kFree) << i;
  EXPECT_EQ(g.StateAt(end), CellState::kUnknown);
  EXPECT_EQ(g.InliersAt(end), 0);
  const auto n = g.CountByState();
  EXPECT_EQ(n[static_cast<int>(CellState::kFree)], 10u);
  EXPECT_EQ(n[static_cast<int>(CellState::kOccupied)], 0u);
  EXPECT_EQ(n[static_cast<int>(CellState::kObstacle)], 0u);

  // A cube hit in the same call keeps its inlier; a face with evidence from
  // an earlier call ends the ray (the cubes behind it stay unknown).
  VoxelGrid h(o);
  const Vector3d hit(0.55, 0.05, 0.05), behind(0.85, 0.05, 0.05);
  h.InsertPoints({hit}, origin, 0, 0.0, {end});
  EXPECT_EQ(h.InliersAt(hit), 1);
  EXPECT_EQ(h.StateAt(behind), CellState::kUnknown);
  h.InsertPoints({}, origin + Vector3d(0, 0, 0.01), 1, 0.0, {end});  // within the hovering guard
  EXPECT_EQ(h.InliersAt(hit), 1);
  EXPECT_EQ(h.StateAt(behind), CellState::kUnknown);

  // Many ends in one cube are one ray; ends beyond max_range_m and non-finite
  // ends are skipped.
  o.max_range_m = 2.0;
  VoxelGrid k(o);
  std::vector<Vector3d> ends(50, end);
  for (int i = 0; i < 50; ++i) ends[i].y() += 0.001 * i;
  ends.push_back(Vector3d(3.05, 0.05, 0.05));
  ends.push_back(Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  k.InsertPoints({}, origin, 0, 0.0, ends);
  EXPECT_EQ(k.CountByState()[static_cast<int>(CellState::kFree)], 10u);
  EXPECT_EQ(k.StateAt(Vector3d(1.55, 0.05, 0.05)), CellState::kUnknown);
}

TEST(VoxelGrid, MarkTargetSetsTargetAndIgnoresTheOpticalRaysWhichDoNotBlock) {
  VoxelGridOptions o = Opts();
  o.hover_guard_m = -1;
  VoxelGrid g(o);
  const Vector3d target(2.05, 0.05, 0.05), blocker(1.05, 0.05, 0.05);
  for (int i = 0; i < 3; ++i) g.InsertPoints({blocker}, Vector3d(0.05, 0.05, 0.05), i, 0.0);
  ASSERT_EQ(g.StateAt(blocker), CellState::kObstacle);
  ASSERT_DOUBLE_EQ(g.DistanceToObstacle(blocker + Vector3d(0.3, 0, 0)), 0.3);
  g.MarkTarget(target, {Vector3d(0.05, 0.05, 0.05), Vector3d(2.05, 1.05, 0.05)});
  EXPECT_EQ(g.StateAt(target), CellState::kTarget);
  EXPECT_EQ(g.StateAt(blocker), CellState::kIgnored);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(g.StateAt(Vector3d(2.05, 0.15 + 0.1 * i, 0.05)), CellState::kIgnored);
  EXPECT_EQ(g.StateAt(Vector3d(2.15, 0.05, 0.05)), CellState::kFree);
  // Neither target nor ignored cubes block: no obstacle left in the map.
  EXPECT_DOUBLE_EQ(g.DistanceToObstacle(blocker), o.max_distance_m);
  EXPECT_TRUE(g.SegmentClear(Vector3d(0.05, 0.05, 0.05), target, 0.5));
}

TEST(VoxelGrid, VanishesCubesByTimeSinceTheirLastUpdate) {
  VoxelGridOptions o = Opts();
  o.vanish_time_s = 10.0;
  VoxelGrid g(o);
  const Vector3d a(1.05, 0.05, 0.05), b(1.05, 1.05, 0.05);
  g.InsertPoints({a}, Vector3d::Zero(), 0, 0.0);
  g.InsertPoints({b}, Vector3d::Zero(), SecondsToNs(8.0), 0.0);
  EXPECT_EQ(g.Vanish(SecondsToNs(9.0), 0.0), 0u);
  EXPECT_EQ(g.Vanish(SecondsToNs(12.0), 0.0), 1u);  // a is 12 s old, b 4 s
  EXPECT_EQ(g.StateAt(a), CellState::kFree);
  EXPECT_EQ(g.InliersAt(a), 0);
  EXPECT_EQ(g.StateAt(b), CellState::kOccupied);
  // A new observation refreshes the cube even when the hover guard rejects it.
  g.InsertPoints({b}, Vector3d::Zero(), SecondsToNs(15.0), 0.0);
  EXPECT_EQ(g.Vanish(SecondsToNs(20.0), 0.0), 0u);
}

TEST(VoxelGrid, VanishesObstaclesByDistanceTravelledAndUpdatesDistances) {
  VoxelGridOptions o = Opts();
  o.vanish_distance_m = 5.0;
  o.hover_guard_m = -1;
  VoxelGrid g(o);
  const Vector3d a(1.05, 0.05, 0.05);
  for (int i = 0; i < 3; ++i) g.InsertPoints({a}, Vector3d::Zero(), i, 1.0);
  ASSERT_EQ(g.StateAt(a), CellState::kObstacle);
  EXPECT_EQ(g.Vanish(100, 5.5), 0u);  // 4.5 m travelled since
  EXPECT_EQ(g.Vanish(100, 6.5), 1u);
  EXPECT_EQ(g.StateAt(a), CellState::kFree);
  EXPECT_DOUBLE_EQ(g.DistanceToObstacle(a), o.max_distance_m);
}

TEST(VoxelGrid, SkipsAndCountsNonFiniteAndOutOfRangePoints) {
  VoxelGrid g(Opts());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const InsertStats st = g.InsertPoints(
      {kP, Vector3d(nan, 0, 0), Vector3d(0, inf, 0), Vector3d(20, 0, 0), Vector3d(0, 0, -inf)}, Vector3d::Zero(), 0,
      0.0);
  EXPECT_EQ(st.points, 5u);
  EXPECT_EQ(st.skipped_nonfinite, 3u);
  EXPECT_EQ(st.skipped_range, 1u);  // 20 m > max_range_m 10
  EXPECT_EQ(st.counted, 1u);
  EXPECT_EQ(g.CountByState()[static_cast<int>(CellState::kOccupied)], 1u);
}

TEST(VoxelGrid, OptionsValidateRejectsBadValues) {
  EXPECT_TRUE(Opts().Validate().ok());
  VoxelGridOptions o = Opts();
  o.resolution_m = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = Opts();
  o.obstacle_threshold = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = Opts();
  o.initial_state = CellState::kObstacle;
  EXPECT_FALSE(o.Validate().ok());
  o = Opts();
  o.max_distance_m = -1.0;
  EXPECT_FALSE(o.Validate().ok());
  // Beyond 127 cubes the grid clamps (int8 offsets), and says so in options().
  o.max_distance_m = 20.0;
  EXPECT_TRUE(o.Validate().ok());
  EXPECT_DOUBLE_EQ(VoxelGrid(o).options().max_distance_m, 12.7);
}

TEST(VoxelGrid, CubeIndexingIsFloorOfPointOverResolution) {
  VoxelGrid g(Opts());
  EXPECT_EQ(g.CubeIndex(Vector3d(-0.01, 0.0, 0.199)), Vector3i(-1, 0, 1));
  EXPECT_TRUE(g.CubeCenter(Vector3i(-1, 0, 1)).isApprox(Vector3d(-0.05, 0.05, 0.15)));
}

TEST(VoxelGrid, SparseStorageCostsAtMost16BytesPerAllocatedCube) {
  VoxelGrid g(Opts());
  RandomStream rng(7);
  // Points scattered over a 100 x 100 x 50 m world (the plant's extent).
  std::vector<Vector3d> pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(rng.Uniform(0, 100), rng.Uniform(0, 100), rng.Uniform(0, 50));
  for (const Vector3d& p : pts) g.InsertPoints({p}, p + Vector3d(0.5, 0, 0), 0, 0.0);
  ASSERT_GT(g.NumCubes(), 0u);
  // Far below a dense 1000 x 1000 x 500 array (5e8 cubes).
  EXPECT_LT(g.NumCubes(), 5'000'000u);
  EXPECT_LE(static_cast<double>(g.MemoryBytes()) / static_cast<double>(g.NumCubes()), 16.0);
}

// Brute-force distance (centre to centre, saturated) for the random-world tests.
double BruteDistance(const std::set<std::tuple<int, int, int>>& obs, const Vector3i& q, double res, double max_d) {
  double best = max_d;
  for (const auto& [x, y, z] : obs) {
    best = std::min(best, (Vector3i(x, y, z) - q).cast<double>().norm() * res);
  }
  return best;
}

TEST(VoxelGrid, DistanceFieldMatchesBruteForceOnRandomWorldsWithinOneCube) {
  VoxelGridOptions o = Opts();
  o.max_distance_m = 1.0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    VoxelGrid g(o);
    RandomStream rng(seed);
    std::set<std::tuple<int, int, int>> obs;
    auto random_cube = [&] {
      return Vector3i(static_cast<int>(rng.UniformInt(-15, 15)), static_cast<int>(rng.UniformInt(-15, 15)),
                      static_cast<int>(rng.UniformInt(-15, 15)));
    };
    auto check = [&](const char* phase) {
      for (int k = 0; k < 300; ++k) {
        const Vector3d p(rng.Uniform(-2.2, 2.2), rng.Uniform(-2.2, 2.2), rng.Uniform(-2.2, 2.2));
        const double truth = BruteDistance(obs, g.CubeIndex(p), o.resolution_m, o.max_distance_m);
        // Site propagation over 26-neighbours is exact in almost all cubes; the
        // issue's bound is one cube.
        ASSERT_NEAR(g.DistanceToObstacle(p), truth, o.resolution_m + 1e-9) << phase << " seed " << seed;
      }
    };
    // Obstacles added in several batches (incremental lower waves).
    for (int batch = 0; batch < 3; ++batch) {
      std::vector<Vector3d> pts;
      for (int i = 0; i < 40; ++i) {
        const Vector3i c = random_cube();
        obs.insert({c.x(), c.y(), c.z()});
        pts.push_back(g.CubeCenter(c));
      }
      g.SetStates(pts, CellState::kObstacle);
      check("add");
    }
    // Remove half of them (raise waves), some one by one.
    std::vector<Vector3d> gone;
    int i = 0;
    for (auto it = obs.begin(); it != obs.end();) {
      if (i++ % 2 == 0) {
        gone.push_back(g.CubeCenter(Vector3i(std::get<0>(*it), std::get<1>(*it), std::get<2>(*it))));
        it = obs.erase(it);
      } else {
        ++it;
      }
    }
    for (std::size_t k = 0; k < 5; ++k) g.SetState(gone[k], CellState::kFree);
    g.SetStates(std::vector<Vector3d>(gone.begin() + 5, gone.end()), CellState::kFree);
    check("remove");
  }
}

TEST(VoxelGrid, DistanceHaloIsClippedToABoxAndCostsOnlyItsOffsets) {
  VoxelGridOptions o = Opts();
  o.max_distance_m = 1.0;
  o.distance_clip_min = Vector3d(0, 0, 0);
  o.distance_clip_max = Vector3d(3, 3, 3);
  VoxelGrid g(o);
  // A wall of obstacle cubes in the plane x = 1.05, 4 x 4 m (past the clip box in y, z).
  std::vector<Vector3d> wall;
  std::set<std::tuple<int, int, int>> obs;
  for (int j = -5; j < 35; ++j) {
    for (int k = -5; k < 35; ++k) {
      wall.push_back(g.CubeCenter(Vector3i(10, j, k)));
      obs.insert({10, j, k});
    }
  }
  g.SetStates(wall, CellState::kObstacle);
  RandomStream rng(11);
  for (int n = 0; n < 300; ++n) {
    const Vector3d p(rng.Uniform(0, 3), rng.Uniform(0, 3), rng.Uniform(0, 3));
    const double truth = BruteDistance(obs, g.CubeIndex(p), o.resolution_m, o.max_distance_m);
    ASSERT_NEAR(g.DistanceToObstacle(p), truth, o.resolution_m + 1e-9) << p.transpose();
  }
  // Outside the clip box the field is not kept: queries saturate even next to the wall.
  EXPECT_DOUBLE_EQ(g.DistanceToObstacle(Vector3d(1.25, 1.05, -0.25)), o.max_distance_m);
  EXPECT_NEAR(g.DistanceToObstacle(Vector3d(1.25, 1.05, 0.25)), 0.2, 1e-9);
  // Bricks of the halo (never observed) hold only their 3-byte offsets.
  ASSERT_LT(g.NumMapCubes(), g.NumCubes());
  const double halo = static_cast<double>(g.NumCubes() - g.NumMapCubes());
  // 15 bytes per observed-brick cube plus, per brick, its index, pointers and hash
  // slots (< 100 bytes, i.e. < 0.2 bytes per cube); 3 bytes per halo cube plus the
  // same; and a fixed 6 KB (the fresh-brick prototype) and the pending-change lists.
  EXPECT_LE(static_cast<double>(g.MemoryBytes()),
            15.2 * static_cast<double>(g.NumMapCubes()) + 3.2 * halo + 8192.0 + 4096.0 * 12.0);
}

TEST(VoxelGrid, SegmentClearAndFirstObstacleAlongAgainstAWall) {
  VoxelGrid g(Opts());
  std::vector<Vector3d> wall;
  for (int y = -10; y < 10; ++y)
    for (int z = 0; z < 10; ++z) wall.push_back(g.CubeCenter(Vector3i(20, y, z)));  // x in [2.0, 2.1)
  g.SetStates(wall, CellState::kObstacle);
  // Through the wall.
  EXPECT_FALSE(g.SegmentClear(Vector3d(0.05, 0.05, 0.45), Vector3d(4.05, 0.05, 0.45), 0.3));
  // Parallel to the wall, 1 m in front of it.
  EXPECT_TRUE(g.SegmentClear(Vector3d(1.05, -0.5, 0.45), Vector3d(1.05, 0.5, 0.45), 0.5));
  // 1 m away does not satisfy a 1.2 m clearance.
  EXPECT_FALSE(g.SegmentClear(Vector3d(1.05, -0.5, 0.45), Vector3d(1.05, 0.5, 0.45), 1.2));
  const auto hit = g.FirstObstacleAlong(
      {Vector3d(0.05, 3.05, 0.45), Vector3d(0.05, 0.05, 0.45), Vector3d(4.05, 0.05, 0.45)}, 0.3);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->segment, 1u);
  // First sample with a centre-to-centre clearance < 0.3 m: cube 18 (x in [1.8, 1.9)),
  // reached within half a cube of sampling step.
  EXPECT_NEAR(hit->q_obs.x(), 1.8, 0.05 + 1e-9);
  EXPECT_NEAR(hit->distance_along_m, 3.0 + hit->q_obs.x() - 0.05, 1e-9);
  EXPECT_FALSE(g.FirstObstacleAlong({Vector3d(1.05, -0.5, 0.45), Vector3d(1.05, 0.5, 0.45)}, 0.5).has_value());
}

TEST(VoxelGrid, DistanceToUnknownFindsTheNearestUnobservedCube) {
  VoxelGridOptions o = Opts();
  o.initial_state = CellState::kUnknown;
  VoxelGrid g(o);
  std::vector<Vector3d> free;
  for (int x = -5; x <= 5; ++x)
    for (int y = -5; y <= 5; ++y)
      for (int z = -5; z <= 5; ++z) free.push_back(g.CubeCenter(Vector3i(x, y, z)));
  g.SetStates(free, CellState::kFree);
  // The observed block spans cubes -5..5; from cube 0 the nearest unknown is 6 cubes away.
  EXPECT_NEAR(g.DistanceToUnknown(g.CubeCenter(Vector3i(0, 0, 0)), 1.0), 0.6, 1e-9);
  EXPECT_NEAR(g.DistanceToUnknown(g.CubeCenter(Vector3i(4, 0, 0)), 1.0), 0.2, 1e-9);
  EXPECT_NEAR(g.DistanceToUnknown(g.CubeCenter(Vector3i(0, 0, 0)), 0.4), 0.4, 1e-9);
}

// The surface distance measures from the query point to the obstacle cube's
// box: never more than the centre distance, and exact on a flat wall.
TEST(VoxelGrid, DistanceToObstacleSurfaceIsTheGapToTheNearestObstacleBox) {
  VoxelGrid g(Opts());
  std::vector<Vector3d> wall;
  for (int y = -10; y <= 10; ++y)
    for (int z = -10; z <= 10; ++z) wall.push_back(g.CubeCenter(Vector3i(10, y, z)));  // x in [1.0, 1.1)
  g.SetStates(wall, CellState::kObstacle);
  EXPECT_NEAR(g.DistanceToObstacleSurface(Vector3d(0.63, 0.0, 0.0)), 0.37, 1e-9);
  EXPECT_NEAR(g.DistanceToObstacleSurface(Vector3d(1.2, 0.01, 0.02)), 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(g.DistanceToObstacleSurface(Vector3d(1.05, 0.0, 0.0)), 0.0);
  RandomStream rng(3);
  for (int i = 0; i < 200; ++i) {
    const Vector3d p(rng.Uniform(-0.5, 0.95), rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5));
    EXPECT_NEAR(g.DistanceToObstacleSurface(p), 1.0 - p.x(), 1e-9);
    EXPECT_LE(g.DistanceToObstacleSurface(p), g.DistanceToObstacle(p) + 1e-9);
  }
}

TEST(RasterizeScenario, ObstacleCubesAreExactlyTheCubesTouchingTheSurfaces) {
  Scenario sc;
  sc.bounds.min = Vector3d(-1, -1, -1);
  sc.bounds.max = Vector3d(3, 3, 3);
  SceneObject box;
  box.shape.type = ShapeType::kBox;
  box.shape.center = Vector3d(1.0, 1.0, 1.0);
  box.shape.size = Vector3d(0.8, 0.6, 1.0);
  box.shape.yaw_rad = 0.3;
  SceneObject cyl;
  cyl.shape.type = ShapeType::kCylinder;
  cyl.shape.center = Vector3d(2.2, 2.2, 0.5);
  cyl.shape.radius = 0.3;
  cyl.shape.length = 1.0;
  sc.objects = {box, cyl};
  VoxelGrid g(Opts());
  ASSERT_TRUE(RasterizeScenario(sc, {}, &g).ok());
  std::size_t n = 0;
  g.ForEachCube([&](const CubeInfo& c) {
    ASSERT_EQ(c.state, CellState::kObstacle);
    const double sd = std::min(box.shape.SignedDistance(c.center), cyl.shape.SignedDistance(c.center));
    // A cube touching a surface has its centre within half a cube diagonal of it.
    EXPECT_LE(std::abs(sd), 0.05 * std::sqrt(3.0) + 1e-9);
    ++n;
  });
  EXPECT_GT(n, 100u);
  // Interior of the box is not marked (only surfaces), and distances follow the geometry.
  EXPECT_EQ(g.StateAt(box.shape.center), CellState::kFree);
  const Vector3d q(1.0, 1.0, 2.0);  // 0.5 m above the box top
  EXPECT_NEAR(g.DistanceToObstacle(q), 0.5, 0.1);
  // Horizon: only cubes within 0.5 m of the cylinder centre.
  VoxelGrid h(Opts());
  RasterizeOptions ro;
  ro.horizon_m = 0.5;
  ro.horizon_center_W = cyl.shape.center;
  ASSERT_TRUE(RasterizeScenario(sc, ro, &h).ok());
  h.ForEachCube([&](const CubeInfo& c) { EXPECT_LE((c.center - cyl.shape.center).norm(), 0.5 + 1e-9); });
  EXPECT_EQ(h.StateAt(box.shape.center + Vector3d(0, 0, 0.5)), CellState::kFree);
}

TEST(RasterizeScenario, ClipBoxBoundsTheWrittenCubes) {
  Scenario sc;
  sc.bounds.min = Vector3d(0, 0, 0);
  sc.bounds.max = Vector3d(2, 2, 2);
  SceneObject ground;
  ground.shape.type = ShapeType::kPlane;
  ground.shape.center = Vector3d(1, 1, 0);
  ground.shape.size = Vector3d(10, 10, 0);
  ground.shape.normal = Vector3d(0, 0, 1);
  sc.objects = {ground};
  VoxelGrid g(Opts());
  RasterizeOptions ro;
  ro.clip_min = Vector3d(-0.5, -0.5, -0.5);
  ro.clip_max = Vector3d(2.5, 2.5, 2.5);
  ASSERT_TRUE(RasterizeScenario(sc, ro, &g).ok());
  std::size_t n = 0;
  g.ForEachCube([&](const CubeInfo& c) {
    EXPECT_TRUE((c.center.array() >= -0.5).all() && (c.center.array() <= 2.5).all()) << c.center.transpose();
    ++n;
  });
  // The plane z = 0 lies on cube faces: both layers z in [-0.1, 0) and [0, 0.1), 30 x 30 cubes each.
  EXPECT_EQ(n, 2u * 30u * 30u);
  ro.clip_min = Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(RasterizeScenario(sc, ro, &g).ok());
}

TEST(RasterizeOptions, ValidateRejectsANonFiniteHorizon) {
  RasterizeOptions ro;
  EXPECT_TRUE(ro.Validate().ok());
  ro.horizon_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ro.Validate().code(), StatusCode::kInvalidInput);
  VoxelGrid g(Opts());
  EXPECT_EQ(RasterizeScenario(Scenario{}, ro, &g).code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace asv::mapping
