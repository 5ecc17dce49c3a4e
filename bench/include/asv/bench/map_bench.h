// Mapping benchmark, shared by `asv bench map` and
// bench/map_bench.cc: the voxel grid side by side with OctoMap on the same
// depth-camera cloud (indoor-test1, the paper's 752 x 480 camera, analytic ray
// casts), at 0.1 m with rays to 10 m.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/pose.h"
#include "asv/core/status.h"

namespace asv::bench {

struct DepthCloud {
  std::vector<Eigen::Vector3d> points_W;  // world frame, metres
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  // camera centre
};

// Every stride-th pixel (in u and v) of the default rig's left camera
// (StereoRig::Default: 752 x 480, ~50 deg) in indoor-test1, camera at the
// mission start (0.4, 0.4, 0.5) looking at yaw 45 deg (across the room), depth
// by Scenario::Raycast; pixels with no hit within max_range_m are dropped.
// stride 1: ~361k points; stride 4: ~22k. Rays are 1.5 to 5 m long.
Result<DepthCloud> MakeIndoorDepthCloud(int stride, double max_range_m);

// The same camera in plant-HH at (30, 14, 8) looking north (yaw 90 deg) at tank_a,
// whose wall fills the image 8 to 9.5 m away: every ray is close to the 10 m range,
// the long-ray case of "rays to 10 m".
Result<DepthCloud> MakePlantDepthCloud(int stride, double max_range_m);

// scene "indoor" or "plant" (the two above).
Result<DepthCloud> MakeBenchDepthCloud(const std::string& scene, int stride, double max_range_m);

// Any scenario of the catalogue, camera of StereoRig::Default on body pose T_W_B.
Result<DepthCloud> MakeDepthCloud(const std::string& scenario, const Transform& T_W_B, int stride,
                                  double max_range_m);

struct MapBenchFigures {
  std::size_t points = 0;
  double asv_ms = 0.0;          // InsertPoints with ray clearing (distance field deferred), median
  double asv_esdf_ms = 0.0;     // the deferred distance-field update after that insert, median
  double octomap_ms = 0.0;      // OcTree::insertPointCloud, median
  double speedup = 0.0;         // octomap_ms / asv_ms
  double asv_endpoint_mpts = 0.0;      // endpoint-only insertion, million points per second
  double octomap_endpoint_mpts = 0.0;  // OctoMap's updateNode loop, million points per second
  double query_ns = 0.0;        // DistanceToObstacle per call, random points in the room
  // Memory per allocated cube: right after the insert (observed bricks only, 12-byte
  // cube + 3-byte offset + brick and hash overhead), and after the distance-field
  // update (which adds halo bricks holding only 3-byte offsets).
  double bytes_per_cube = 0.0;
  double bytes_per_cube_with_halo = 0.0;
  std::size_t cubes = 0, cubes_with_halo = 0;
  std::size_t scratch_bytes = 0;  // reusable per-call buffers (VoxelGrid::ScratchBytes), not map storage
  std::size_t octomap_bytes = 0, asv_bytes = 0;  // asv_bytes: with the halo
  int repetitions = 0;
};

// Runs each figure `repetitions` times on fresh maps of the scene's cloud and
// reports medians.
Result<MapBenchFigures> MeasureMap(const std::string& scene, int stride, int repetitions);

}  // namespace asv::bench
