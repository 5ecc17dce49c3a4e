#include "asv/sim/hull_clearance.h"

#include <cmath>

#include <gtest/gtest.h>

#include "asv/core/random.h"
#include "asv/core/vehicle_body.h"
#include "asv/sim/sim_vehicle.h"

namespace asv::sim {
namespace {

Shape Plane(const Eigen::Vector3d& c, const Eigen::Vector3d& n, double w, double h) {
  Shape s;
  s.type = ShapeType::kPlane;
  s.center = c;
  s.normal = n;
  s.size = Eigen::Vector3d(w, h, 0);
  return s;
}

Shape Box(const Eigen::Vector3d& c, const Eigen::Vector3d& size, double yaw) {
  Shape s;
  s.type = ShapeType::kBox;
  s.center = c;
  s.size = size;
  s.yaw_rad = yaw;
  return s;
}

Shape Cylinder(const Eigen::Vector3d& c, double r, double len, int axis) {
  Shape s;
  s.type = ShapeType::kCylinder;
  s.center = c;
  s.radius = r;
  s.length = len;
  s.axis = axis;
  return s;
}

// Dense sampling of the hull's surface (a 41 x 41 lattice per face): an upper
// bound on the clearance within the lattice's half-diagonal (~1 cm).
double BruteForce(const Shape& s, const Eigen::Vector3d& size, const Eigen::Vector3d& p, double yaw) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double best = std::numeric_limits<double>::infinity();
  const int n = 40;
  for (int f = 0; f < 3; ++f) {
    for (double side : {-0.5, 0.5}) {
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d u;
          u[f] = side;
          u[(f + 1) % 3] = -0.5 + static_cast<double>(i) / n;
          u[(f + 2) % 3] = -0.5 + static_cast<double>(j) / n;
          best = std::min(best, s.SignedDistance(p + R * u.cwiseProduct(size)));
        }
      }
    }
  }
  return best;
}

const Eigen::Vector3d kSize = VehicleBodySize();

TEST(HullClearance, FaceParallelToAWall) {
  const Shape wall = Plane(Eigen::Vector3d(3, 0, 1.5), Eigen::Vector3d(-1, 0, 0), 6, 3);
  EXPECT_NEAR(HullClearance(wall, kSize, Eigen::Vector3d(2, 0, 1), 0.0), 1.0 - 0.25, 1e-4);
  // Turned 45 degrees: the vertical edge leads by the half-diagonal.
  EXPECT_NEAR(HullClearance(wall, kSize, Eigen::Vector3d(2, 0, 1), M_PI / 4), 1.0 - 0.25 * std::sqrt(2.0), 1e-4);
}

TEST(HullClearance, FloorBelowTheHull) {
  const Shape floor = Plane(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), 10, 10);
  EXPECT_NEAR(HullClearance(floor, kSize, Eigen::Vector3d(1, 1, 0.5), 0.3), 0.5 - 0.10, 1e-4);
}

TEST(HullClearance, VerticalPipeBesideTheHull) {
  const Shape pipe = Cylinder(Eigen::Vector3d(1, 0, 1), 0.15, 2.0, 2);
  // Face-on: the pipe's axis 1 m from the centre along x.
  EXPECT_NEAR(HullClearance(pipe, kSize, Eigen::Vector3d(0, 0, 1), 0.0), 1.0 - 0.25 - 0.15, 1e-4);
  // Corner-on: the corner at 0.25 sqrt(2) from the centre.
  EXPECT_NEAR(HullClearance(pipe, kSize, Eigen::Vector3d(0, 0, 1), M_PI / 4), 1.0 - 0.25 * std::sqrt(2.0) - 0.15,
              1e-4);
}

TEST(HullClearance, PenetrationIsTheContactModelsDepth) {
  const Shape wall = Plane(Eigen::Vector3d(3, 0, 1.5), Eigen::Vector3d(-1, 0, 0), 6, 3);
  const Eigen::Vector3d p(2.9, 0, 1);
  const double depth = SimVehicle::Penetration(wall, kSize, p, 0.0, nullptr, nullptr);
  EXPECT_NEAR(depth, 0.15, 1e-9);
  EXPECT_NEAR(HullClearance(wall, kSize, p, 0.0), -depth, 1e-12);
}

TEST(HullClearance, MatchesDenseSamplingOnRandomScenes) {
  // Exact from below: never above the dense sampling (an upper bound), and
  // within its resolution of it.
  RandomStream rng(5);
  int n_checked = 0;
  for (int k = 0; k < 300; ++k) {
    Shape s;
    switch (k % 3) {
      case 0:
        s = Box(Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(0, 2)),
                Eigen::Vector3d(rng.Uniform(0.1, 1.5), rng.Uniform(0.1, 1.5), rng.Uniform(0.1, 2)), rng.Uniform(-3, 3));
        break;
      case 1:
        s = Cylinder(Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(0, 2)), rng.Uniform(0.03, 0.5),
                     rng.Uniform(0.2, 3), static_cast<int>(rng.UniformInt(0, 2)));
        break;
      default:
        s = Plane(Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(0, 2)),
                  Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)).normalized(),
                  rng.Uniform(0.2, 4), rng.Uniform(0.2, 4));
    }
    const Eigen::Vector3d p(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-1, 3));
    const double yaw = rng.Uniform(-3.14, 3.14);
    const double brute = BruteForce(s, kSize, p, yaw);
    if (brute < 0.02) continue;  // touching: the sampled model's depth, checked above
    const double c = HullClearance(s, kSize, p, yaw);
    EXPECT_LE(c, brute + 1e-6) << k;
    EXPECT_NEAR(c, brute, 0.015) << k;
    ++n_checked;
  }
  EXPECT_GT(n_checked, 200);
}

}  // namespace
}  // namespace asv::sim
