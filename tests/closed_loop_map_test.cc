// The closed loop's map: walls that stand just outside a room's bounds (the
// catalogue's rooms put them 0.3 m past the bounds) count in its distance
// field, so clearances near the bounds' edge see them; a ground plane below
// the bounds' floor does not cost a halo.
#include <gtest/gtest.h>

#include "asv/core/scenario_catalog.h"
#include "closed_loop.h"

namespace asv::app {
namespace {

TEST(ClosedLoopMap, AWallJustOutsideTheBoundsCountsInTheDistanceField) {
  auto sc = ResolveScenario("indoor-test2");
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  ClosedLoopOptions o;
  o.scenario = *sc;
  o.perception = PerceptionMode::kVision;
  const mapping::VoxelGridOptions go = ClosedLoopMapOptions(o);
  mapping::VoxelGrid grid(go);
  const double y_max = sc->bounds.max.y();
  // Obstacle cubes of a wall 0.25 m past the bounds' north side.
  std::vector<Eigen::Vector3d> wall;
  for (double x = 0.05; x < sc->bounds.max.x(); x += 0.1)
    for (double z = 0.05; z < sc->bounds.max.z(); z += 0.1) wall.emplace_back(x, y_max + 0.25, z);
  grid.SetStates(wall, mapping::CellState::kObstacle);
  // From 0.1 m inside the bounds: cube centres 0.35 m apart (0.1 m cubes).
  const Eigen::Vector3d p(2.05, y_max - 0.05, 1.05);
  EXPECT_NEAR(grid.DistanceToObstacle(p), 0.3, 1e-9);
  // Obstacles farther out than the margin are not kept.
  mapping::VoxelGrid far(go);
  far.SetStates({Eigen::Vector3d(2.05, y_max + kDistanceClipMarginM + 0.25, 1.05)}, mapping::CellState::kObstacle);
  EXPECT_DOUBLE_EQ(far.DistanceToObstacle(p), go.max_distance_m);
  // Below the floor the field is not kept.
  EXPECT_DOUBLE_EQ(go.distance_clip_min.z(), sc->bounds.min.z());
}

}  // namespace
}  // namespace asv::app
