#include "asv/render/default_flight.h"

#include <cmath>

#include <gtest/gtest.h>


namespace asv::render {
namespace {

Scenario Room() {
  // A 4 x 4 x 3 m room (walls 0.3 m outside the bounds) with two obstacles on
  // the way of a centred ellipse, like the catalogue's indoor scenarios.
  const char* yaml = R"(name: room
bounds: {min: [0, 0, 0], max: [4, 4, 3]}
objects:
  - {name: floor, type: plane, center: [2, 2, 0], size: [4.6, 4.6], normal: [0, 0, 1]}
  - {name: s, type: plane, center: [2, -0.3, 1.5], size: [4.6, 3], normal: [0, 1, 0]}
  - {name: n, type: plane, center: [2, 4.3, 1.5], size: [4.6, 3], normal: [0, -1, 0]}
  - {name: w, type: plane, center: [-0.3, 2, 1.5], size: [4.6, 3], normal: [1, 0, 0]}
  - {name: e, type: plane, center: [4.3, 2, 1.5], size: [4.6, 3], normal: [-1, 0, 0]}
  - {name: crate, type: box, center: [3.3, 2.0, 1.0], size: [0.6, 0.6, 2.0], yaw_deg: 30}
  - {name: pipe, type: cylinder, center: [2.0, 0.8, 1.5], radius: 0.15, length: 3, axis: z}
mission: {task: none, start: [0.5, 0.5, 1.0, 0]}
)";
  auto sc = ParseScenario(yaml, "room");
  EXPECT_TRUE(sc.ok()) << sc.status().ToString();
  return *sc;
}

// The properties the vision engineers rely on: inside the bounds, >= margin
// from every object, the requested speed, bounded yaw rate and acceleration.
void ExpectGoodFlight(const Scenario& sc, const FlightOptions& o, double expected_speed, double max_yaw_rate,
                      double max_acc) {
  auto f = DefaultFlight(sc, o);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  ASSERT_EQ(f->size(), static_cast<std::size_t>(std::floor(o.duration_s * o.rate_hz + 1e-9)));
  const double dt = 1.0 / o.rate_hz;
  for (std::size_t i = 0; i < f->size(); ++i) {
    const auto& s = (*f)[i];
    EXPECT_EQ(s.t, SecondsToNs(i * dt));
    const Eigen::Vector3d p = s.T_W_B.translation();
    EXPECT_TRUE(sc.bounds.Contains(p)) << i;
    EXPECT_GE(sc.DistanceToNearest(p), o.margin_m) << "sample " << i;
    EXPECT_TRUE(IsValidTransform(s.T_W_B));
    EXPECT_NEAR(s.T_W_B.linear().col(2).z(), 1.0, 1e-12);  // level: roll = pitch = 0
    if (i == 0) continue;
    const Eigen::Vector3d p0 = (*f)[i - 1].T_W_B.translation();
    // Constant speed along the curve: a chord of 1/15 s is at most the arc.
    EXPECT_NEAR((p - p0).norm() / dt, expected_speed, 0.03 * expected_speed) << i;
    EXPECT_LT(std::abs(WrapAngle(YawOf(s.T_W_B) - YawOf((*f)[i - 1].T_W_B))) / dt, max_yaw_rate) << i;
    if (i >= 2) {
      const Eigen::Vector3d pm = (*f)[i - 2].T_W_B.translation();
      // Smooth in position: the acceleration stays in reach of a ducted-fan
      // vehicle (a kink would give about v / dt: 4.5 m/s^2 at 0.3 m/s, 45 m/s^2
      // at 3 m/s, at 15 Hz).
      EXPECT_LT(((p - 2 * p0 + pm) / (dt * dt)).norm(), max_acc) << i;
    }
  }
}

TEST(DefaultFlight, RoomLoopKeepsTheMarginAtTheScenarioSpeed) {
  FlightOptions o;
  o.duration_s = 40.0;
  ExpectGoodFlight(Room(), o, 0.3, 1.0, 2.5);
}

TEST(DefaultFlight, CatalogueScenariosGetAValidFlight) {
  FlightOptions o;
  o.duration_s = 60.0;
  // indoor-test1 and -2: 0.3 m/s; plant-HH: 3 % of 100 m per second.
  // Acceleration bounds: a quarter g indoors, 0.4 g in the plant.
  struct Case {
    const char* name;
    double speed, max_acc;
  };
  for (const Case& c : {Case{"indoor-test1", 0.3, 2.5}, Case{"indoor-test2", 0.3, 2.5}, Case{"plant-HH", 3.0, 4.0}}) {
    const std::string name = c.name;
    SCOPED_TRACE(name);
    auto sc = LoadScenarioFile(std::string(ASV_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    ASSERT_TRUE(sc.ok()) << sc.status().ToString();
    ExpectGoodFlight(*sc, o, c.speed, 1.0, c.max_acc);
  }
}

TEST(DefaultFlight, FailsWhenNoLoopFits) {
  Scenario sc = Room();
  SceneObject block;
  block.name = "block";
  block.shape.type = ShapeType::kBox;
  block.shape.center = Eigen::Vector3d(2, 2, 1.5);
  block.shape.size = Eigen::Vector3d(3.8, 3.8, 3.0);
  sc.objects.push_back(block);
  auto f = DefaultFlight(sc, FlightOptions{});
  EXPECT_EQ(f.status().code(), StatusCode::kFailed);
}

TEST(DefaultFlight, RejectsBadOptions) {
  FlightOptions o;
  o.rate_hz = 0;
  EXPECT_EQ(DefaultFlight(Room(), o).status().code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace asv::render
