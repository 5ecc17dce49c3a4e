// The voxel grid against the exact geometry of indoor-test1 (issue 4, acceptance
// 1): depth clouds of the paper's camera along a flight (analytic ray casts with
// Scenario::Raycast and seeded Gaussian depth noise, standing in for the
// renderer's depth), inserted with the paper's rules (threshold 3, hover guard,
// ray clearing). Precision: obstacle cubes within one cube (26-neighbourhood) of
// a true surface cube; recall: true surface cubes that the flight saw from at
// least `obstacle_threshold` camera positions and that became obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "asv/core/scenario_catalog.h"
#include "asv/mapping/voxel_grid.h"

namespace asv {
namespace {

using Eigen::Vector3d;
using mapping::CellState;

TEST(MappingTruth, IndoorFlightFindsTheVisibleSurfacesWithFewFalseObstacles) {
  auto sc = ResolveScenario("indoor-test1");
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  mapping::VoxelGridOptions o;  // the paper's: 0.1 m, threshold 3, initially free
  mapping::VoxelGrid grid(o);
  mapping::VoxelGrid truth(o);
  ASSERT_TRUE(mapping::RasterizeScenario(*sc, {}, &truth).ok());

  const StereoRig rig = StereoRig::Default();
  const PinholeCamera& cam = rig.camera;
  RandomStream noise(DeriveSeed(2026, "mapping_truth_depth_noise"));
  // Depth noise of 1 cm (a tenth of a cube): a good stereo rig at 1 to 4 m.
  constexpr double kSigma = 0.01;
  constexpr int kStride = 4;  // 188 x 120 pixels per frame
  constexpr int kFrames = 72;
  // Cubes hit by noiseless rays, with the number of frames that saw each.
  std::map<std::tuple<int, int, int>, int> seen;
  double odometer = 0.0;
  Vector3d last = Vector3d::Zero();
  for (int f = 0; f < kFrames; ++f) {
    // A circle of radius 0.8 m around the room centre at 2.2 m (above every
    // obstacle), looking outwards and 35 deg down.
    const double a = 2.0 * M_PI * f / kFrames;
    const Vector3d p(2.0 + 0.8 * std::cos(a), 2.0 + 0.8 * std::sin(a), 2.2);
    const Eigen::Matrix3d R_W_B =
        (Eigen::AngleAxisd(a, Vector3d::UnitZ()) * Eigen::AngleAxisd(DegToRad(35.0), Vector3d::UnitY())).matrix();
    const Transform T_W_C = MakeTransform(R_W_B, p) * rig.T_B_C0;
    if (f > 0) odometer += (p - last).norm();
    last = p;
    std::vector<Vector3d> pts;
    std::map<std::tuple<int, int, int>, bool> frame_seen;
    for (int v = 0; v < cam.height; v += kStride) {
      for (int u = 0; u < cam.width; u += kStride) {
        const Vector3d d = (T_W_C.linear() * cam.Backproject(Eigen::Vector2d(u, v), 1.0)).normalized();
        const auto t = sc->Raycast(T_W_C.translation(), d, o.max_range_m);
        if (!t) continue;
        const Vector3d exact = T_W_C.translation() + *t * d;
        const Eigen::Vector3i ci = grid.CubeIndex(exact);
        frame_seen[{ci.x(), ci.y(), ci.z()}] = true;
        pts.push_back(T_W_C.translation() + (*t + noise.Normal(0.0, kSigma)) * d);
      }
    }
    for (const auto& [k, unused] : frame_seen) ++seen[k];
    grid.InsertPoints(pts, T_W_C.translation(), SecondsToNs(f / 15.0), odometer);
  }

  std::size_t obstacles = 0, near_truth = 0;
  grid.ForEachCube([&](const mapping::CubeInfo& c) {
    if (c.state != CellState::kObstacle) return;
    ++obstacles;
    // Within one cube: the truth's nearest surface cube is a 26-neighbour (or itself).
    if (truth.DistanceToObstacle(c.center) <= std::sqrt(3.0) * o.resolution_m + 1e-9) ++near_truth;
  });
  std::size_t visible = 0, found = 0, seen_enough = 0;
  for (const auto& [k, frames] : seen) {
    const Eigen::Vector3i ci(std::get<0>(k), std::get<1>(k), std::get<2>(k));
    const Vector3d c = grid.CubeCenter(ci);
    if (frames >= o.obstacle_threshold) ++seen_enough;
    if (frames < o.obstacle_threshold || truth.StateAt(c) != CellState::kObstacle) continue;
    ++visible;
    if (grid.StateAt(c) == CellState::kObstacle) ++found;
  }
  const double precision = static_cast<double>(near_truth) / static_cast<double>(obstacles);
  const double recall = static_cast<double>(found) / static_cast<double>(visible);
  std::printf("indoor-test1 flight: %zu obstacle cubes, %.4f within one cube of a surface; %zu cubes hit, %zu in >= "
              "%d frames, %zu of them true surface cubes (visible), %.4f of those found\n",
              obstacles, precision, seen.size(), seen_enough, o.obstacle_threshold, visible, recall);
  ASSERT_GT(obstacles, 1000u);  // the flight sees floor and walls: thousands of cubes
  EXPECT_GE(precision, 0.95);
  EXPECT_GE(recall, 0.90);
}

}  // namespace
}  // namespace asv
