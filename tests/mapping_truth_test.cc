// The voxel grid against the exact geometry of indoor-test1 (issue 4, acceptance
// 1), with the paper's rules (threshold 3, hover guard, ray clearing), from three
// kinds of clouds: analytic ray casts with seeded depth noise on a circle; the
// renderer's depth images along the default flight; and the points the stereo VO
// triangulates from the rendered pairs, at the poses it estimates. Precision:
// obstacle cubes within one cube (26-neighbourhood) of a true surface cube;
// recall: true surface cubes that the flight saw from at least
// `obstacle_threshold` camera positions and that became obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <tuple>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "asv/core/scenario_catalog.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/render/default_flight.h"
#include "asv/render/stereo_renderer.h"
#include "asv/vision/pose_source.h"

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

// Cube key and per-frame "seen" bookkeeping shared by the two rendered tests.
using CubeKey = std::tuple<int, int, int>;
CubeKey Key(const Eigen::Vector3i& c) { return {c.x(), c.y(), c.z()}; }

// Precision and recall with the same tolerance of one cube (as distance-threshold
// map and reconstruction scores do): an obstacle cube is right when a true surface
// cube lies within one cube (26-neighbourhood) of it, and a visible true surface
// cube is found when an obstacle cube lies within one cube of it. found_exact
// counts the visible cubes that became obstacles themselves. Walls and floor of
// indoor-test1 lie on cube faces, so their points fall on either side and split
// their inliers between two cubes: the tolerance is what makes recall meaningful.
struct TruthScore {
  std::size_t obstacles = 0, near_truth = 0, visible = 0, found = 0, found_exact = 0;
  double precision() const { return static_cast<double>(near_truth) / static_cast<double>(obstacles); }
  double recall() const { return static_cast<double>(found) / static_cast<double>(visible); }
  double recall_exact() const { return static_cast<double>(found_exact) / static_cast<double>(visible); }
};

// Which true surface cubes a flight saw, from how many distinct camera positions:
// as the grid's hover guard, a frame counts for a cube only when its camera is
// more than hover_guard_m from the last counted one.
class SeenCubes {
 public:
  explicit SeenCubes(double hover_guard_m) : guard_(hover_guard_m) {}
  void Frame(const std::map<CubeKey, bool>& cubes, const Vector3d& camera) {
    for (const auto& [k, unused] : cubes) {
      auto [it, fresh] = last_.try_emplace(k, camera);
      if (fresh || (camera - it->second).norm() > guard_) {
        it->second = camera;
        ++count_[k];
      }
    }
  }
  const std::map<CubeKey, int>& counts() const { return count_; }

 private:
  double guard_;
  std::map<CubeKey, Vector3d> last_;
  std::map<CubeKey, int> count_;
};

TruthScore Score(const mapping::VoxelGrid& grid, const mapping::VoxelGrid& truth, const std::map<CubeKey, int>& seen) {
  const double tol = std::sqrt(3.0) * grid.resolution() + 1e-9;
  TruthScore s;
  grid.ForEachCube([&](const mapping::CubeInfo& c) {
    if (c.state != CellState::kObstacle) return;
    ++s.obstacles;
    if (truth.DistanceToObstacle(c.center) <= tol) ++s.near_truth;
  });
  for (const auto& [k, positions] : seen) {
    const Vector3d c = grid.CubeCenter(Eigen::Vector3i(std::get<0>(k), std::get<1>(k), std::get<2>(k)));
    if (positions < grid.options().obstacle_threshold || truth.StateAt(c) != CellState::kObstacle) continue;
    ++s.visible;
    if (grid.DistanceToObstacle(c) <= tol) ++s.found;
    if (grid.StateAt(c) == CellState::kObstacle) ++s.found_exact;
  }
  return s;
}

// The default indoor-test1 flight (6 s at the camera's 15 Hz: 90 stereo pairs),
// rendered once for both tests below.
struct RenderedFlight {
  Scenario scenario;
  std::vector<std::pair<SimTimeNs, Transform>> poses;
  std::vector<render::StereoImages> frames;
};

const RenderedFlight& IndoorFlight() {
  static const RenderedFlight flight = [] {
    setenv("LP_NUM_THREADS", "1", 0);  // llvmpipe is deterministic across thread counts; one keeps ctest -j fair
    RenderedFlight f;
    f.scenario = *ResolveScenario("indoor-test1");
    f.poses = *render::DefaultFlight(f.scenario, 6.0, 15.0);
    render::RenderOptions ro;
    ro.seed = 7;
    auto r = render::StereoRenderer::Create(f.scenario, ro);
    for (std::size_t i = 0; i < f.poses.size(); ++i) f.frames.push_back(*(*r)->Render(f.poses[i].second, true, i));
    return f;
  }();
  return flight;
}

// Length of the step from frame i - 1 to frame i (0 for the first), metres.
double StepLength(const std::vector<std::pair<SimTimeNs, Transform>>& poses, std::size_t i) {
  return i == 0 ? 0.0 : (poses[i].second.translation() - poses[i - 1].second.translation()).norm();
}

TEST(MappingTruth, RenderedDepthAlongTheDefaultFlight) {
  const RenderedFlight& fl = IndoorFlight();
  ASSERT_EQ(fl.frames.size(), 90u);
  mapping::VoxelGridOptions o;
  mapping::VoxelGrid grid(o), truth(o);
  ASSERT_TRUE(mapping::RasterizeScenario(fl.scenario, {}, &truth).ok());
  const StereoRig rig = StereoRig::Default();
  constexpr int kStride = 4;
  SeenCubes seen(o.hover_guard_m);
  double odometer = 0.0;
  for (std::size_t i = 0; i < fl.frames.size(); ++i) {
    odometer += StepLength(fl.poses, i);
    const Transform T_W_C = fl.poses[i].second * rig.T_B_C0;
    const cv::Mat& depth = fl.frames[i].depth_m;
    std::vector<Vector3d> pts;
    std::map<CubeKey, bool> frame_seen;
    for (int v = 0; v < depth.rows; v += kStride) {
      for (int u = 0; u < depth.cols; u += kStride) {
        const float z = depth.at<float>(v, u);
        if (!(z > 0.0f)) continue;  // nothing rendered there
        const Vector3d p = T_W_C * rig.camera.Backproject(Eigen::Vector2d(u, v), z);
        pts.push_back(p);
        // The true surface point along the same pixel ray decides which cube the frame saw.
        const Vector3d dir = (p - T_W_C.translation()).normalized();
        if (auto t = fl.scenario.Raycast(T_W_C.translation(), dir, o.max_range_m)) {
          frame_seen[Key(grid.CubeIndex(T_W_C.translation() + *t * dir))] = true;
        }
      }
    }
    seen.Frame(frame_seen, T_W_C.translation());
    grid.InsertPoints(pts, T_W_C.translation(), fl.poses[i].first, odometer);
  }
  const TruthScore s = Score(grid, truth, seen.counts());
  std::printf("rendered depth, indoor-test1 default flight (90 frames): %zu obstacle cubes, %.4f within one cube of a "
              "surface; %zu surface cubes seen from >= 3 positions, %.4f found within one cube (%.4f exactly)\n",
              s.obstacles, s.precision(), s.visible, s.recall(), s.recall_exact());
  ASSERT_GT(s.obstacles, 1000u);
  EXPECT_GE(s.precision(), 0.95);
  EXPECT_GE(s.recall(), 0.90);
  // Dense depth: even without the tolerance 90 % of the seen cubes are obstacles themselves (measured 0.94).
  EXPECT_GE(s.recall_exact(), 0.90);
}

TEST(MappingTruth, TriangulatedVoPointsAlongTheDefaultFlight) {
  const RenderedFlight& fl = IndoorFlight();
  mapping::VoxelGridOptions o;
  mapping::VoxelGrid grid(o), truth(o);
  ASSERT_TRUE(mapping::RasterizeScenario(fl.scenario, {}, &truth).ok());
  const StereoRig rig = StereoRig::Default();
  vision::VoPoseSourceOptions vo;
  ASSERT_FALSE(fl.poses.empty());
  vo.T_W_B_initial = fl.poses[0].second;  // the known start pose, as in the closed loop
  vision::VoPoseSource source(rig, vo);
  SeenCubes seen(o.hover_guard_m);
  std::size_t points = 0;
  double odometer = 0.0;
  for (std::size_t i = 0; i < fl.frames.size(); ++i) {
    odometer += StepLength(fl.poses, i);
    vision::PoseSourceInput in;
    in.t_ns = fl.poses[i].first;
    in.left = fl.frames[i].left;
    in.right = fl.frames[i].right;
    auto est = source.Update(in);
    ASSERT_TRUE(est.ok()) << est.status().ToString();
    // Which true surface cube each triangulated inlier belongs to: the scene hit
    // along the ray from the true camera centre through the point.
    const Vector3d c_true = (fl.poses[i].second * rig.T_B_C0).translation();
    std::map<CubeKey, bool> frame_seen;
    for (const Vector3d& p : est->points_W) {
      const Vector3d dir = (p - c_true).normalized();
      if (auto t = fl.scenario.Raycast(c_true, dir, o.max_range_m)) {
        frame_seen[Key(grid.CubeIndex(c_true + *t * dir))] = true;
      }
    }
    seen.Frame(frame_seen, c_true);
    points += est->points_W.size();
    // Mapping takes the estimated world points and camera origin (what the closed loop does).
    grid.InsertPoints(est->points_W, est->camera_origin_W, fl.poses[i].first, odometer);
  }
  const TruthScore s = Score(grid, truth, seen.counts());
  std::printf("triangulated VO inliers, indoor-test1 default flight (90 frames, %zu points): %zu obstacle cubes, %.4f "
              "within one cube of a surface; %zu surface cubes hit by features from >= 3 positions, %.4f found "
              "within one cube (%.4f exactly)\n",
              points, s.obstacles, s.precision(), s.visible, s.recall(), s.recall_exact());
  ASSERT_GT(s.obstacles, 100u);
  EXPECT_GE(s.precision(), 0.95);
  // Sparse features: recall over the cubes the features themselves hit from >= 3 positions.
  EXPECT_GE(s.recall(), 0.90);
  // Exactly (measured 0.70): a feature on a face-aligned wall lands on either side
  // of the face with the triangulation's ~2 cm depth error, splitting its inliers.
  EXPECT_GE(s.recall_exact(), 0.60);
}

}  // namespace
}  // namespace asv
