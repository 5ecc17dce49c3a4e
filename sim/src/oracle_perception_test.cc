#include "asv/sim/oracle_perception.h"

#include <cmath>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "asv/core/random.h"

namespace asv::sim {
namespace {

Scenario TwoBoxes() {
  Scenario sc;
  sc.name = "two-boxes";
  sc.bounds.min = Eigen::Vector3d(0, 0, 1);
  sc.bounds.max = Eigen::Vector3d(40, 40, 10);
  SceneObject ground;
  ground.shape.type = ShapeType::kPlane;
  ground.shape.center = Eigen::Vector3d(20, 20, 0);
  ground.shape.size = Eigen::Vector3d(40, 40, 0);
  ground.shape.normal = Eigen::Vector3d::UnitZ();
  SceneObject near_box;
  near_box.shape.type = ShapeType::kBox;
  near_box.shape.center = Eigen::Vector3d(10, 10, 3);
  near_box.shape.size = Eigen::Vector3d(2, 2, 4);
  near_box.shape.yaw_rad = 0.3;
  SceneObject far_cyl;
  far_cyl.shape.type = ShapeType::kCylinder;
  far_cyl.shape.center = Eigen::Vector3d(30, 30, 3);
  far_cyl.shape.radius = 1.0;
  far_cyl.shape.length = 4.0;
  SceneObject popup = near_box;
  popup.shape.center = Eigen::Vector3d(20, 5, 3);
  popup.popup_ttc_s = 3.0;
  sc.objects = {ground, near_box, far_cyl, popup};
  return sc;
}

// A cube touched by a surface has its centre within half a cube diagonal of it.
constexpr double kHalfDiagonal = 0.5 * 0.10 * 1.7320508075688772 + 1e-9;

TEST(OraclePerception, RevealsOnlySurfaceCubesWithinTheHorizon) {
  const Scenario sc = TwoBoxes();
  OraclePerceptionOptions o;
  o.visibility_horizon_m = 8.0;
  OraclePerception oracle(sc, o);
  const Eigen::Vector3d p(5, 5, 3);
  auto cubes = oracle.Update(p);
  ASSERT_FALSE(cubes.empty());
  for (const auto& c : cubes) {
    EXPECT_LE((c - p).norm(), 8.0);
    EXPECT_LE(std::abs(sc.objects[1].shape.SignedDistance(c)), kHalfDiagonal);
  }
  // Nothing twice.
  EXPECT_TRUE(oracle.Update(p).empty());
}

// Batched updates (update_step_m) along a straight flight: at every position,
// every cube that per-frame updates would have revealed by then is already
// revealed (the batch reaches the horizon plus the step), and only about one
// update in (step / distance per frame) reveals anything.
TEST(OraclePerception, BatchedUpdatesRevealASupersetOfThePerFrameHorizon) {
  const Scenario sc = TwoBoxes();
  OraclePerceptionOptions every;
  every.visibility_horizon_m = 8.0;
  OraclePerceptionOptions batched = every;
  batched.update_step_m = 2.0;
  OraclePerception a(sc, every), b(sc, batched);
  auto key = [](const Eigen::Vector3d& c) {
    return std::make_tuple(std::lround(c.x() * 100), std::lround(c.y() * 100), std::lround(c.z() * 100));
  };
  std::set<std::tuple<long, long, long>> seen_a, seen_b;
  int revealing_b = 0, frames = 0;
  for (double s = 0.0; s <= 30.0; s += 0.05, ++frames) {  // 0.05 m per frame, (2, 2, 3) to (23.2, 23.2, 3)
    const Eigen::Vector3d p = Eigen::Vector3d(2, 2, 3) + s * Eigen::Vector3d(1, 1, 0).normalized();
    for (const auto& c : a.Update(p)) seen_a.insert(key(c));
    const auto nb = b.Update(p);
    revealing_b += !nb.empty();
    for (const auto& c : nb) {
      EXPECT_LE((c - p).norm(), 8.0 + 2.0 + 1e-9);
      seen_b.insert(key(c));
    }
    for (const auto& k : seen_a) ASSERT_TRUE(seen_b.count(k)) << "at s = " << s;
  }
  EXPECT_GT(seen_a.size(), 1000u);
  // One reveal per 2 m of the 30 m flight (and the first), not one per frame.
  EXPECT_LE(revealing_b, 30 / 2 + 1);
  EXPECT_GT(frames, 500);
}

TEST(OraclePerception, EverySurfacePointIsCoveredOnceFullyRevealed) {
  const Scenario sc = TwoBoxes();
  OraclePerception oracle(sc, OraclePerceptionOptions{});
  auto cubes = oracle.Update(Eigen::Vector3d(5, 5, 3));
  std::set<std::tuple<int, int, int>> keys;
  for (const auto& c : cubes) keys.emplace(std::floor(c.x() / 0.1), std::floor(c.y() / 0.1), std::floor(c.z() / 0.1));
  // Random points on the cylinder's side (seeded) are covered.
  RandomStream rng(7);
  for (int i = 0; i < 500; ++i) {
    const double th = rng.Uniform(0, 2 * M_PI), z = rng.Uniform(1.05, 4.95);
    const Eigen::Vector3d q(30 + std::cos(th), 30 + std::sin(th), z);
    // Sampling at half a cube may skip a cube the surface only clips at a
    // corner, so the guarantee is: a revealed cube centre lies within half a
    // cube diagonal plus half the sampling step (0.025 m) of every surface point.
    bool covered = false;
    const int ix = static_cast<int>(std::floor(q.x() / 0.1)), iy = static_cast<int>(std::floor(q.y() / 0.1)),
              iz = static_cast<int>(std::floor(q.z() / 0.1));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (!keys.count({ix + dx, iy + dy, iz + dz})) continue;
          const Eigen::Vector3d c((ix + dx + 0.5) * 0.1, (iy + dy + 0.5) * 0.1, (iz + dz + 0.5) * 0.1);
          covered = covered || (c - q).norm() <= kHalfDiagonal + 0.025;
        }
    EXPECT_TRUE(covered)
        << q.transpose();
  }
  // The ground (z = 0) lies more than the margin below bounds.min.z = 1: left out.
  for (const auto& c : cubes) EXPECT_GT(c.z(), 0.4);
}

TEST(OraclePerception, PopupStaysHiddenUntilRevealed) {
  const Scenario sc = TwoBoxes();
  OraclePerception oracle(sc, OraclePerceptionOptions{});
  for (const auto& c : oracle.Update(Eigen::Vector3d(20, 8, 3))) {
    EXPECT_GT(std::abs(sc.objects[3].shape.SignedDistance(c)), kHalfDiagonal);
  }
  auto popup = oracle.Reveal(3);
  ASSERT_FALSE(popup.empty());
  for (const auto& c : popup) EXPECT_LE(std::abs(sc.objects[3].shape.SignedDistance(c)), kHalfDiagonal);
  EXPECT_EQ(oracle.revealed_cubes(), oracle.total_cubes());
}

}  // namespace
}  // namespace asv::sim
