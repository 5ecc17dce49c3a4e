// The scenario catalogue of the paper's experiments (ARCHITECTURE.md table):
// every entry parses, starts and ends where the vehicle fits, and the plant and
// pop-up variants carry the settings their acceptance tests rely on.
#include <gtest/gtest.h>

#include "asv/core/scenario_catalog.h"
#include "asv/planning/replan.h"

namespace asv {
namespace {

// The vehicle's bounding sphere (0.50 x 0.50 x 0.20 m box) radius.
constexpr double kRadius = 0.367;

TEST(ClosedLoopScenarios, CatalogueHasThePapersScenarios) {
  for (const char* name : {"indoor-test1", "plant-LL", "plant-LH", "plant-HL", "wall-vi"}) {
    auto sc = ResolveScenario(name);
    ASSERT_TRUE(sc.ok()) << name << ": " << sc.status().message();
  }
}

TEST(ClosedLoopScenarios, EveryScenarioStartsAndEndsWhereTheVehicleFits) {
  for (const auto& e : ScenarioCatalog()) {
    auto sc = ParseScenario(e.yaml, e.name);
    ASSERT_TRUE(sc.ok()) << e.name << ": " << sc.status().message();
    EXPECT_GT(sc->DistanceToNearest(sc->mission.start.p), kRadius) << e.name;
    if (sc->mission.task == TaskKind::kInspect || sc->mission.task == TaskKind::kGoTo) {
      EXPECT_TRUE(sc->bounds.Contains(sc->mission.target.p)) << e.name;
      for (const auto& o : sc->objects) {
        if (o.popup_ttc_s < 0) {
          EXPECT_GT(o.shape.SignedDistance(sc->mission.target.p), kRadius) << e.name << " " << o.name;
        }
      }
    }
  }
}

TEST(ClosedLoopScenarios, PlantsMatchThePapersSettings) {
  struct Want {
    const char* name;
    double horizon;
    int obstacles;  // besides the ground and the inspected vessel
  };
  for (const Want& w : {Want{"plant-LL", 15, 4}, Want{"plant-LH", 25, 4}, Want{"plant-HL", 15, 9}}) {
    auto sc = ResolveScenario(w.name);
    ASSERT_TRUE(sc.ok());
    EXPECT_DOUBLE_EQ(sc->perception.visibility_horizon_m, w.horizon);
    EXPECT_EQ(static_cast<int>(sc->objects.size()) - 2, w.obstacles);
    EXPECT_TRUE(sc->mission.start.p.isApprox(Eigen::Vector3d(5, 5, 5)));
    EXPECT_TRUE(sc->mission.target.p.isApprox(Eigen::Vector3d(90, 90, 5)));
    EXPECT_NEAR(sc->mission.target.yaw_rad, M_PI / 2, 1e-12);
    EXPECT_DOUBLE_EQ(sc->mission.speed_max_mps, 0.5);
    EXPECT_DOUBLE_EQ(sc->mission.speed_min_mps, 0.1);
    // The straight line start -> target crosses an obstacle that is beyond the
    // horizon at the start: the first plan must be repaired (replanning).
    bool blocked_beyond_horizon = false;
    for (int i = 0; i <= 1000; ++i) {
      const Eigen::Vector3d p = sc->mission.start.p + (sc->mission.target.p - sc->mission.start.p) * (i / 1000.0);
      if (sc->DistanceToNearest(p) < kRadius && (p - sc->mission.start.p).norm() > w.horizon) blocked_beyond_horizon = true;
    }
    EXPECT_TRUE(blocked_beyond_horizon) << w.name;
  }
}

TEST(ClosedLoopScenarios, PopupTimesBracketTheReactionThresholds) {
  const planning::ReactionOptions policy;  // T_b, T_e of the plan supervisor's defaults
  auto ttc = [](const char* name) {
    auto sc = ResolveScenario(name);
    EXPECT_TRUE(sc.ok()) << name;
    for (const auto& o : sc->objects) {
      if (o.popup_ttc_s >= 0) return o.popup_ttc_s;
    }
    return -1.0;
  };
  EXPECT_LT(ttc("indoor-popup-brake"), policy.brake_time_s);
  EXPECT_GT(ttc("indoor-popup-escape"), policy.brake_time_s);
  EXPECT_LT(ttc("indoor-popup-escape"), policy.escape_time_s);
  EXPECT_GT(ttc("indoor-popup-replan"), policy.escape_time_s);
}

}  // namespace
}  // namespace asv
