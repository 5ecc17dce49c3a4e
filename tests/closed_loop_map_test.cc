// The closed loop's map: walls that stand just outside a room's bounds (the
// catalogue's rooms put them 0.3 m past the bounds) count in its distance
// field, so clearances near the bounds' edge see them; a ground plane below
// the bounds' floor does not cost a halo.
#include <filesystem>

#include <gtest/gtest.h>

#include "asv/core/scenario_catalog.h"
#include "asv/mapping/voxel_grid.h"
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

// What the vision loop's map holds after the start of a mission: hovering at
// indoor-test1's start, turning a quarter turn at the vision loop's rate and
// holding on the crates (where every mission begins). No cube that lies wholly
// inside a solid may be observed free: the camera cannot see into an object,
// and a free cube there is where the planner would put the vehicle. The VO's
// inliers once cleared the crate's inside this way: a few of every frame's
// are stereo matches on a repeated texture's neighbouring repeat, metres
// behind their surface. A hovering camera measures no parallax, so tracking
// cannot tell them from the rest.
TEST(ClosedLoopMap, AHoveringTurningCameraObservesNoCubeInsideASolidFree) {
  setenv("LP_NUM_THREADS", "1", 0);
  auto sc = ResolveScenario("indoor-test1");
  ASSERT_TRUE(sc.ok()) << sc.status().message();
  ClosedLoopOptions o;
  o.scenario = *sc;
  o.perception = PerceptionMode::kVision;
  o.pose = PoseMode::kVo;
  o.imu = false;  // no IMU samples here: the constant-velocity filter
  o.seed = 11;
  mapping::VoxelGrid grid(ClosedLoopMapOptions(o));
  const Eigen::Vector3d p = sc->mission.start.p;
  auto pose = [&p](double yaw) { return MakeTransform(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix(), p); };
  auto stage = PerceptionStage::Create(o, pose(0.0), &grid);
  ASSERT_TRUE(stage.ok()) << stage.status().message();
  // 0 to 90 degrees at kVisionMaxYawRate, then 3 s facing the crates (40 degrees).
  const double turn_s = (M_PI / 2) / kVisionMaxYawRate;
  int frames = 0;
  for (SimTimeNs t = 0; t <= SecondsToNs(turn_s + 3.0); t += SecondsToNs(0.01)) {
    if (!(*stage)->Due(t)) continue;
    const double s = NsToSeconds(t);
    const double yaw = s < turn_s ? kVisionMaxYawRate * s : DegToRad(40.0);
    auto f = (*stage)->Frame(t, pose(yaw), 0.0, {}, false, false);
    ASSERT_TRUE(f.ok()) << f.status().message();
    (*stage)->Advance();
    ++frames;
  }
  ASSERT_GT(frames, 70);
  // A cube lies wholly inside a solid when its centre is deeper than half its diagonal.
  const double inside = -0.5 * std::sqrt(3.0) * grid.resolution() - 1e-9;
  std::size_t free_cubes = 0, with_inliers = 0, free_inside = 0;
  grid.ForEachCube([&](const mapping::CubeInfo& c) {
    if (c.inliers > 0) ++with_inliers;  // occupied: a hovering camera counts one viewpoint
    if (c.state != mapping::CellState::kFree) return;
    ++free_cubes;
    for (const SceneObject& obj : sc->objects) {
      if (obj.shape.SignedDistance(c.center) < inside) {
        ++free_inside;
        ADD_FAILURE() << "free cube at " << c.center.transpose() << " inside " << obj.name;
        break;
      }
    }
  });
  EXPECT_GT(free_cubes, 2000u);
  EXPECT_GT(with_inliers, 1000u);
  EXPECT_EQ(free_inside, 0u);
}

}  // namespace
}  // namespace asv::app
