// Timing of the quintic trajectory supervisor (planning/quintic_trajectory.h),
// shared by `asv bench traj` and bench/traj_bench.cc. Targets: at most
// 2 us per segment and 50 us for a 20-waypoint trajectory, build only.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace asv::bench {

struct TrajTiming {
  double per_segment_us = 0.0;   // median build time of a 101-waypoint path / 100
  double waypoints20_us = 0.0;   // median build time of a 20-waypoint path
  int repetitions = 0;
};

// A seeded random polyline of n waypoints (segments 0.2 to 3 m, random turns),
// the kind of path the RRT returns.
std::vector<Eigen::Vector3d> RandomWaypoints(int n, std::uint64_t seed);

// Times QuinticTrajectory::Build (default options) with `repetitions` runs per
// figure and returns the medians.
TrajTiming MeasureTrajTiming(int repetitions, std::uint64_t seed);

}  // namespace asv::bench
