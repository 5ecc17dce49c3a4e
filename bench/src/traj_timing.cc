#include "asv/bench/traj_timing.h"

#include <algorithm>
#include <chrono>

#include "asv/core/check.h"
#include "asv/core/random.h"
#include "asv/planning/quintic_trajectory.h"

namespace asv::bench {

std::vector<Eigen::Vector3d> RandomWaypoints(int n, std::uint64_t seed) {
  RandomStream rng(seed);
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(static_cast<size_t>(n));
  Eigen::Vector3d p(0, 0, 1);
  for (int i = 0; i < n; ++i) {
    pts.push_back(p);
    const Eigen::Vector3d d(rng.Normal(), rng.Normal(), 0.3 * rng.Normal());
    p += d.normalized() * rng.Uniform(0.2, 3.0);
  }
  return pts;
}

namespace {

double MedianBuildUs(const std::vector<Eigen::Vector3d>& pts, int reps) {
  const planning::TrajectoryOptions opt;
  std::vector<double> us;
  us.reserve(static_cast<size_t>(reps));
  double sink = 0.0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    auto tr = planning::QuinticTrajectory::Build(pts, {}, {}, opt);
    const auto t1 = std::chrono::steady_clock::now();
    ASV_CHECK(tr.ok(), "benchmark trajectory failed");
    sink += tr->Duration();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  ASV_CHECK(sink > 0.0, "empty trajectories");
  std::nth_element(us.begin(), us.begin() + reps / 2, us.end());
  return us[static_cast<size_t>(reps / 2)];
}

}  // namespace

TrajTiming MeasureTrajTiming(int repetitions, std::uint64_t seed) {
  TrajTiming t;
  t.repetitions = std::max(1, repetitions);
  t.per_segment_us = MedianBuildUs(RandomWaypoints(101, seed), t.repetitions) / 100.0;
  t.waypoints20_us = MedianBuildUs(RandomWaypoints(20, seed + 1), t.repetitions);
  return t;
}

}  // namespace asv::bench
