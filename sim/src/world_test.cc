#include "asv/sim/world.h"

#include <cmath>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/core/vehicle_body.h"

namespace asv::sim {
namespace {

// A 6 x 4 x 3 m room: floor, east wall at x = 6, and a pop-up box in the
// middle of the line y = 2 (hidden until the time to contact falls to 2 s).
Scenario Room() {
  Scenario sc;
  sc.name = "room";
  sc.bounds.min = Eigen::Vector3d(0, 0, 0);
  sc.bounds.max = Eigen::Vector3d(6, 4, 3);
  SceneObject floor;
  floor.name = "floor";
  floor.shape.type = ShapeType::kPlane;
  floor.shape.center = Eigen::Vector3d(3, 2, 0);
  floor.shape.size = Eigen::Vector3d(6, 4, 0);
  floor.shape.normal = Eigen::Vector3d::UnitZ();
  SceneObject east = floor;
  east.name = "east";
  east.shape.center = Eigen::Vector3d(6, 2, 1.5);
  east.shape.size = Eigen::Vector3d(4, 3, 0);
  east.shape.normal = Eigen::Vector3d(-1, 0, 0);
  SceneObject popup;
  popup.name = "popup";
  popup.shape.type = ShapeType::kBox;
  popup.shape.center = Eigen::Vector3d(3.5, 2, 1);
  popup.shape.size = Eigen::Vector3d(0.4, 0.4, 2);
  popup.popup_ttc_s = 2.0;
  sc.objects = {floor, east, popup};
  return sc;
}

WorldOptions Options() {
  WorldOptions o;
  o.popup_speed_min_mps = 0.2;
  o.imu_model.seed = 9;
  return o;
}

Path Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return {Waypoint{a, 0.0}, Waypoint{b, 0.0}}; }

TEST(World, PopupIsRevealedWhenTheTimeToContactFallsToItsThreshold) {
  const Scenario sc = Room();
  // Hovering at (1, 2, 1): 2.5 m to the box's face less the vehicle radius;
  // at the 0.2 m/s floor that is ~10 s away, beyond 2 s: hidden.
  World w(&sc, Options(), PoseFromYaw(Eigen::Vector3d(1, 2, 1), 0.0), false);
  const Path path = Line(Eigen::Vector3d(1, 2, 1), Eigen::Vector3d(5, 2, 1));
  EXPECT_TRUE(w.RevealPopups(path).empty());
  EXPECT_FALSE(w.visible(2));
  // Starting 0.7 m from the face: 0.33 m to contact, 1.7 s at 0.2 m/s.
  World w2(&sc, Options(), PoseFromYaw(Eigen::Vector3d(2.6, 2, 1), 0.0), false);
  const auto shown = w2.RevealPopups(Line(Eigen::Vector3d(2.6, 2, 1), Eigen::Vector3d(5, 2, 1)));
  ASSERT_EQ(shown.size(), 1u);
  EXPECT_EQ(shown[0].object, 2u);
  EXPECT_NEAR(shown[0].distance_m, 0.7 - kVehicleRadiusM, 0.05);  // sampled every 5 cm
  EXPECT_NEAR(shown[0].ttc_s, shown[0].distance_m / 0.2, 1e-9);
  EXPECT_TRUE(w2.visible(2));
  EXPECT_TRUE(w2.RevealPopups(path).empty());  // once
}

TEST(World, ContactWithAPopupCountsOnceAnEpisode) {
  const Scenario sc = Room();
  // Hull overlapping the (hidden) pop-up box: the contact model leaves it out,
  // the world counts it.
  World w(&sc, Options(), PoseFromYaw(Eigen::Vector3d(3.2, 2, 1), 0.0), false);
  const WorldObservation a = w.Observe(0, -1.0);
  ASSERT_EQ(a.collisions.size(), 1u);
  EXPECT_EQ(a.collisions[0].object, "popup");
  EXPECT_TRUE(w.Observe(10'000'000, -1.0).collisions.empty());
  EXPECT_EQ(w.collisions(), 1);
}

TEST(World, HullClearanceAndTheCentreFigure) {
  const Scenario sc = Room();
  // 1.0 m from the east wall, 1.0 m above the floor: the hull's face is
  // 0.75 m from the wall and its bottom 0.90 m above the floor.
  World w(&sc, Options(), PoseFromYaw(Eigen::Vector3d(5, 1, 1), 0.0), false);
  const WorldObservation o = w.Observe(0, 0.0);
  EXPECT_NEAR(o.clearance_m, 0.75, 1e-4);
  EXPECT_NEAR(w.min_clearance_m(), 0.75, 1e-4);
  EXPECT_NEAR(w.min_free_flight_clearance_m(), 0.75, 1e-4);
  EXPECT_NEAR(w.min_centre_clearance_m(), 1.0 - kVehicleRadiusM, 1e-12);
  EXPECT_TRUE(o.violations.empty());
  EXPECT_EQ(w.clearance_violations(), 0);
}

TEST(World, ViolationEpisodesWithHysteresis) {
  const Scenario sc = Room();
  World w(&sc, Options(), PoseFromYaw(Eigen::Vector3d(5, 1, 1), 0.0), false);
  // Required 0.80 m, the hull is at 0.75 m from the east wall: one episode.
  auto o = w.Observe(0, 0.80);
  ASSERT_EQ(o.violations.size(), 1u);
  EXPECT_EQ(sc.objects[o.violations[0].object].name, "east");
  EXPECT_NEAR(o.violations[0].clearance_m, 0.75, 1e-4);
  EXPECT_DOUBLE_EQ(o.violations[0].required_m, 0.80);
  // Still inside, and just back above the requirement (within the hysteresis):
  // the same episode.
  EXPECT_TRUE(w.Observe(1, 0.80).violations.empty());
  EXPECT_TRUE(w.Observe(2, 0.745).violations.empty());
  EXPECT_TRUE(w.Observe(3, 0.80).violations.empty());
  // Clear of it (0.75 >= 0.70 + 0.01), then violated again: a second episode.
  EXPECT_TRUE(w.Observe(4, 0.70).violations.empty());
  EXPECT_EQ(w.Observe(5, 0.80).violations.size(), 1u);
  // No requirement (contact, teleop): the episode ends; nothing is counted.
  EXPECT_TRUE(w.Observe(6, -1.0).violations.empty());
  EXPECT_EQ(w.Observe(7, 0.80).violations.size(), 1u);
  EXPECT_EQ(w.clearance_violations(), 3);
}

TEST(World, ImuSamplesAtItsRateAreTakenOnce) {
  const Scenario sc = Room();
  World w(&sc, Options(), PoseFromYaw(Eigen::Vector3d(3, 1, 1), 0.0), false);
  w.StepTo(100'000'000);  // 0.1 s: 20 samples at 200 Hz
  const auto first = w.TakeImu(50'000'000);
  ASSERT_EQ(first.size(), 10u);
  for (size_t k = 0; k < first.size(); ++k) EXPECT_EQ(first[k].t, static_cast<SimTimeNs>(k + 1) * 5'000'000);
  const auto rest = w.TakeImu(100'000'000);
  ASSERT_EQ(rest.size(), 10u);
  EXPECT_EQ(rest.front().t, 55'000'000);
  EXPECT_TRUE(w.TakeImu(100'000'000).empty());
  // Hovering: the specific force holds the vehicle up (about +g on z).
  for (const ImuSample& s : rest) EXPECT_NEAR(s.accel_B.z(), kGravityMps2, 0.3);
}

TEST(World, WithoutImuNoSamplesAndTheSameDynamics) {
  const Scenario sc = Room();
  WorldOptions off = Options();
  off.imu = false;
  World a(&sc, Options(), PoseFromYaw(Eigen::Vector3d(3, 1, 1), 0.0), false);
  World b(&sc, off, PoseFromYaw(Eigen::Vector3d(3, 1, 1), 0.0), false);
  Reference r;
  r.p_W = Eigen::Vector3d(3.5, 1.5, 1.2);
  a.vehicle().SendReference(r);
  b.vehicle().SendReference(r);
  for (SimTimeNs t = 10'000'000; t <= 2'000'000'000; t += 10'000'000) {
    a.StepTo(t);
    b.StepTo(t);
  }
  EXPECT_TRUE(b.TakeImu(a.vehicle().time()).empty());
  EXPECT_EQ(a.TakeImu(a.vehicle().time()).size(), 400u);
  EXPECT_EQ(a.truth().T_W_B.matrix(), b.truth().T_W_B.matrix());
}

TEST(World, OptionsValidate) {
  WorldOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.imu_model.noise.rate_hz = 300;  // 3.33 ms: not a whole number of 1 ms steps
  EXPECT_FALSE(o.Validate().ok());
  o = WorldOptions();
  o.popup_speed_min_mps = 0;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace asv::sim
