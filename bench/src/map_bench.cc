// Mapping benchmark shared by `asv bench map` and bench/map_bench.cc (see map_bench.h).
#include "asv/bench/map_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "asv/core/scenario_catalog.h"
#include "asv/core/statistics.h"
#include "asv/mapping/octomap_baseline.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::bench {

Result<DepthCloud> MakeDepthCloud(const std::string& scenario, const Transform& T_W_B, int stride,
                                  double max_range_m) {
  if (stride < 1) return Status::InvalidInput("stride must be >= 1");
  auto sc = ResolveScenario(scenario);
  if (!sc.ok()) return sc.status();
  const StereoRig rig = StereoRig::Default();
  const Transform T_W_C = T_W_B * rig.T_B_C0;
  DepthCloud out;
  out.origin_W = T_W_C.translation();
  const PinholeCamera& cam = rig.camera;
  out.points_W.reserve(static_cast<std::size_t>(cam.width / stride + 1) * (cam.height / stride + 1));
  for (int v = 0; v < cam.height; v += stride) {
    for (int u = 0; u < cam.width; u += stride) {
      const Eigen::Vector3d d_C = cam.Backproject(Eigen::Vector2d(u, v), 1.0).normalized();
      const Eigen::Vector3d d_W = T_W_C.linear() * d_C;
      const auto t = sc->Raycast(out.origin_W, d_W, max_range_m);
      if (t) out.points_W.push_back(out.origin_W + *t * d_W);
    }
  }
  return out;
}

Result<DepthCloud> MakeIndoorDepthCloud(int stride, double max_range_m) {
  return MakeDepthCloud("indoor-test1", PoseFromYaw(Eigen::Vector3d(0.4, 0.4, 0.5), DegToRad(45.0)), stride,
                        max_range_m);
}

Result<DepthCloud> MakePlantDepthCloud(int stride, double max_range_m) {
  return MakeDepthCloud("plant-HH", PoseFromYaw(Eigen::Vector3d(30.0, 14.0, 8.0), DegToRad(90.0)), stride,
                        max_range_m);
}

Result<DepthCloud> MakeBenchDepthCloud(const std::string& scene, int stride, double max_range_m) {
  if (scene == "indoor") return MakeIndoorDepthCloud(stride, max_range_m);
  if (scene == "plant") return MakePlantDepthCloud(stride, max_range_m);
  return Status::InvalidInput("scene must be indoor or plant, got '" + scene + "'");
}

namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

mapping::VoxelGridOptions GridOptions() {
  mapping::VoxelGridOptions o;
  o.resolution_m = 0.1;
  o.max_range_m = 10.0;
  o.update_distance_field = false;  // measured separately (asv_esdf_ms)
  return o;
}

}  // namespace

Result<MapBenchFigures> MeasureMap(const std::string& scene, int stride, int repetitions) {
  if (repetitions < 1) return Status::InvalidInput("repetitions must be >= 1");
  auto cloud = MakeBenchDepthCloud(scene, stride, 10.0);
  if (!cloud.ok()) return cloud.status();
  const auto& pts = cloud->points_W;
  MapBenchFigures f;
  f.points = pts.size();
  f.repetitions = repetitions;
  // Each figure runs back to back on fresh maps, after one unrecorded warm-up
  // run, as Google Benchmark does (bench/map_bench.cc): both libraries are timed
  // with their own code and data hot, not after the other library evicted them.
  auto repeat = [repetitions](const auto& run_once) {
    std::vector<double> ms;
    for (int r = -1; r < repetitions; ++r) {
      const double t = run_once();
      if (r >= 0) ms.push_back(t);
    }
    return ms;
  };
  std::vector<double> esdf;
  const std::vector<double> asv = repeat([&] {
    mapping::VoxelGrid g(GridOptions());
    const double ms = g.InsertPoints(pts, cloud->origin_W, 0, 0.0).time_ms;
    f.bytes_per_cube = static_cast<double>(g.MemoryBytes()) / static_cast<double>(g.NumCubes());
    f.cubes = g.NumCubes();
    const auto t0 = std::chrono::steady_clock::now();
    g.UpdateDistanceField();
    esdf.push_back(MsSince(t0));
    f.bytes_per_cube_with_halo = static_cast<double>(g.MemoryBytes()) / static_cast<double>(g.NumCubes());
    f.cubes_with_halo = g.NumCubes();
    f.asv_bytes = g.MemoryBytes();
    f.scratch_bytes = g.ScratchBytes();
    return ms;
  });
  esdf.erase(esdf.begin());  // the warm-up run
  const std::vector<double> om = repeat([&] {
    mapping::OctoMapBaseline b(0.1, 10.0);
    const double ms = b.InsertPointCloud(pts, cloud->origin_W);
    f.octomap_bytes = b.MemoryBytes();
    return ms;
  });
  const std::vector<double> asv_ep = repeat([&] {
    mapping::VoxelGridOptions o = GridOptions();
    o.ray_clearing = false;
    mapping::VoxelGrid g(o);
    return g.InsertPoints(pts, cloud->origin_W, 0, 0.0).time_ms;
  });
  const std::vector<double> om_ep = repeat([&] {
    mapping::OctoMapBaseline b(0.1, 10.0);
    return b.UpdateEndpoints(pts);
  });
  f.asv_ms = Median(asv);
  f.asv_esdf_ms = Median(esdf);
  f.octomap_ms = Median(om);
  f.speedup = f.octomap_ms / std::max(f.asv_ms, 1e-9);
  f.asv_endpoint_mpts = static_cast<double>(pts.size()) / (Median(asv_ep) * 1e3);
  f.octomap_endpoint_mpts = static_cast<double>(pts.size()) / (Median(om_ep) * 1e3);
  // Distance queries at random points of the cloud's bounding box (with the camera).
  mapping::VoxelGridOptions o = GridOptions();
  o.update_distance_field = true;
  mapping::VoxelGrid g(o);
  g.InsertPoints(pts, cloud->origin_W, 0, 0.0);
  g.InsertPoints(pts, cloud->origin_W + Eigen::Vector3d(0.1, 0, 0), 1, 0.1);
  g.InsertPoints(pts, cloud->origin_W + Eigen::Vector3d(0.2, 0, 0), 2, 0.2);  // three viewpoints: obstacles
  RandomStream rng(42);
  std::vector<Eigen::Vector3d> q(4096);
  Eigen::Vector3d lo = cloud->origin_W, hi = cloud->origin_W;
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (auto& p : q) p = Eigen::Vector3d(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()), rng.Uniform(lo.z(), hi.z()));
  constexpr int kQueries = 2'000'000;
  double sink = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kQueries; ++i) sink += g.DistanceToObstacle(q[i & 4095]);
  f.query_ns = MsSince(t0) * 1e6 / kQueries;
  if (sink < 0) f.query_ns = -1;  // keeps the loop observable
  return f;
}

}  // namespace asv::bench
