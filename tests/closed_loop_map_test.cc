// The closed loop's map: walls that stand just outside a room's bounds (the
// catalogue's rooms put them 0.3 m past the bounds) count in its distance
// field, so clearances near the bounds' edge see them; a ground plane below
// the bounds' floor does not cost a halo.
#include <filesystem>

#include <gtest/gtest.h>

#include "asv/core/scenario_catalog.h"
#include "asv/sim/hull_clearance.h"
#include "closed_loop.h"
#include "closed_loop_perception.h"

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

// The vision loop clears the unknown cubes of the start's turning volume
// (closed_loop_perception.h): every scenario we ship starts hovering where
// nothing lies in it, i.e. a 1.0 x 1.0 x 0.4 m box about the start (which holds
// the cleared cylinder and its cubes) touches no surface.
TEST(ClosedLoopMap, EveryShippedStartLeavesItsTurningVolumeClear) {
  std::vector<std::string> names;
  for (const CatalogEntry& e : ScenarioCatalog()) names.push_back(e.name);
  for (const auto& f : std::filesystem::directory_iterator(std::filesystem::path(ASV_SOURCE_DIR) / "scenarios/rooms"))
    if (f.path().extension() == ".yaml") names.push_back(f.path().string());
  ASSERT_GE(names.size(), 14u);
  const double r = kStartTurnRadiusM + 0.5 * std::sqrt(2.0) * 0.1;
  const Eigen::Vector3d box(2 * r, 2 * r, 2 * (kStartTurnHalfHeightM + 0.05));
  for (const std::string& n : names) {
    auto sc = ResolveScenario(n);
    ASSERT_TRUE(sc.ok()) << n << ": " << sc.status().message();
    if (sc->mission.start_landed) continue;  // the take-off climbs; the vehicle turns once airborne
    for (const SceneObject& obj : sc->objects) {
      if (obj.popup_ttc_s >= 0) continue;
      EXPECT_GT(sim::HullClearance(obj.shape, box, sc->mission.start.p, 0.0), 0.0) << n << ": " << obj.name;
    }
  }
}

}  // namespace
}  // namespace asv::app
