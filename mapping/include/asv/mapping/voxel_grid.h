// The paper's inlier-count voxel grid (section 1.3, "3D Mapping"): the workspace
// is cut into cubes of equal size (0.10 m for the 0.50 x 0.50 x 0.20 m vehicle);
// per cube the grid keeps the number of inliers (triangulated points) that fell
// into it from different camera positions, the last camera position an inlier
// came from (the hovering guard), the time and distance travelled at its last
// update (spatial / temporal vanishing) and its state (free, occupied, obstacle,
// target, ignored, unknown). The planner queries it for validity and clearance.
//
// Frames: everything is in the world frame W (metres). Cube (i, j, k) covers
// [i*r, (i+1)*r) x [j*r, (j+1)*r) x [k*r, (k+1)*r), r = resolution: the floor(p / r)
// indexing that PCL's VoxelGrid and OctoMap (key = floor(p / r) + 2^15) use.
//
// Storage (voxblox-like): hashed bricks of 8^3 cubes, allocated on first write,
// so only observed space (plus the distance halo, below) costs memory. A brick
// holding an endpoint (or a state set by SetState) stores 15 bytes per cube (a
// meta byte, 11 bytes of inliers, camera and stamps, a 3-byte distance offset); a
// brick that rays only crossed (observed free space) stores the meta byte and the
// offset, 4 bytes per cube; a brick of the distance halo that holds no observed
// cube stores only the offsets, 3 bytes per cube. Extent limits: cube indices must lie in [-2^23, 2^23) on every
// axis (+-838 km at 0.1 m); points outside are skipped and counted as out of range.
// Time stamps saturate after 46.6 h of simulated time (10 ms ticks in 24 bits),
// odometer stamps after 167 km (1 cm ticks in 24 bits).
//
// Distance field: every cube within max_distance_m of an obstacle cube stores the
// offset to its nearest obstacle cube, kept up to date incrementally after every
// mutating call (raise/lower wavefronts in the manner of Lau et al.'s dynamic
// EDT). Distances are centre-to-centre: from the centre of the cube containing the
// query point to the centre of the nearest obstacle cube (0 inside an obstacle).
// Bricks inside that halo are allocated (offsets only) even if unobserved; the
// halo can be clipped to a box (distance_clip_*), e.g. the planner's bounds.
//
// Obstacle-ness: only kObstacle blocks. kOccupied (below the inlier threshold),
// kTarget and kIgnored do not block; kUnknown does not block either (use
// DistanceToUnknown when unknown space must be avoided).
//
// Thread safety: const queries may run concurrently with each other; a mutating
// call needs exclusive access.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/core/time.h"

namespace asv {
struct Scenario;
}

namespace asv::mapping {

enum class CellState : std::uint8_t { kUnknown = 0, kFree, kOccupied, kObstacle, kTarget, kIgnored };
inline constexpr int kNumCellStates = 6;
// "unknown", "free", "occupied", "obstacle", "target", "ignored".
const char* CellStateName(CellState s);

struct VoxelGridOptions {
  double resolution_m = 0.10;  // cube edge, metres (the paper: 0.10)
  // Inliers (from distinct camera positions) at which a cube becomes an obstacle; in [1, 255].
  int obstacle_threshold = 3;
  // State of never-observed space: kFree as in the paper, or kUnknown.
  CellState initial_state = CellState::kFree;
  // Rays from the camera origin to each point mark the crossed cubes observed free.
  // Rule for cubes with inliers on the way: an obstacle cube is never cleared by
  // rays (only vanishing or SetState clear it); an occupied cube (below the
  // threshold) loses one inlier per InsertPoints call whose rays cross it and
  // becomes free at zero, under the hovering guard (below) as its inliers are:
  // a ray counts against it only from farther than hover_guard_m from the
  // camera position it last counted (for or against) from, so a camera that
  // hovers or creeps adds and removes evidence at the same rate, once per
  // distinct viewpoint. Cubes that receive a point in the same call are not
  // cleared by that call's rays (as OctoMap's insertPointCloud).
  bool ray_clearing = true;
  // A ray ends at the first cube it crosses that holds evidence of a surface
  // (occupied or obstacle, the call's own end cubes included, after the rule
  // above has treated the cube): the cubes behind it are not cleared.
  // A camera cannot see through a surface it has observed, and a point beyond
  // one is a mismatch: a stereo match on a repeated texture's neighbouring
  // repeat lands metres behind its surface, and its ray would clear the
  // inside of the object. Cubes before the first such cube are cleared as
  // usual. False: rays run to their end.
  bool rays_stop_at_surfaces = true;
  // Points farther than this from the origin are skipped (no endpoint, no ray).
  // The last camera position is stored in 10 bits per axis relative to the cube
  // centre, in steps of max(2 cm, (max_range_m + resolution_m) / 511).
  double max_range_m = 10.0;
  // Hovering guard: a point counts as a new inlier only when the camera origin is
  // farther than this from the cube's last camera position (the first point
  // always counts). So one InsertPoints call (one origin) adds at most one inlier
  // per cube. Negative: off (every point counts). Metres; >= 0.02 is meaningful
  // (positions are stored to 2 cm).
  double hover_guard_m = 0.05;
  // Vanishing (Vanish()): occupied / obstacle cubes not updated within this distance
  // travelled (metres of odometer) or this time (seconds) are discarded. 0 = off.
  double vanish_distance_m = 0.0;
  double vanish_time_s = 0.0;
  // Distance queries are exact (to one cube) up to this, and saturate beyond.
  // Metres; the grid clamps it to [1, 127] cubes (int8 offsets): options() shows
  // the value in use. The cost of an obstacle change grows with its cube.
  double max_distance_m = 3.0;
  // When false, the distance field is only brought up to date by
  // UpdateDistanceField() (e.g. to measure insertion alone); queries in between
  // see the previous field.
  bool update_distance_field = true;
  // The distance field is kept only for cubes whose index lies within the cubes
  // of these two corners (W, metres); elsewhere queries saturate at max_distance_m.
  // Only obstacle cubes inside the box seed it: an obstacle outside does not
  // count even for a query inside, so the box must reach past the queried
  // space by the largest distance a caller relies on.
  // Non-finite (the default): everywhere. For wide scenes such as the 100 x 100 m
  // plant, clipping to the planning bounds keeps the halo of the ground plane
  // from extending below the ground and past the bounds.
  Eigen::Vector3d distance_clip_min = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector3d distance_clip_max = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());

  Status Validate() const;
};

struct InsertStats {
  std::size_t points = 0;             // points given
  std::size_t skipped_nonfinite = 0;  // NaN / inf coordinates
  std::size_t skipped_range = 0;      // beyond max_range_m or outside the index range
  std::size_t counted = 0;            // points that raised an inlier count (after the hover guard)
  std::size_t became_obstacle = 0;    // cubes that reached the threshold in this call
  double time_ms = 0.0;               // wall-clock time of the call (with the distance update)
};

// One allocated, observed cube, for export and drawing.
struct CubeInfo {
  Eigen::Vector3i index;   // cube index (see the header comment)
  Eigen::Vector3d center;  // W, metres
  CellState state;
  int inliers;
};

class VoxelGrid {
 public:
  // Aborts when options.Validate() fails (callers validate user input first).
  explicit VoxelGrid(const VoxelGridOptions& options);
  ~VoxelGrid();
  VoxelGrid(VoxelGrid&&) noexcept;
  VoxelGrid& operator=(VoxelGrid&&) noexcept;
  VoxelGrid(const VoxelGrid&) = delete;
  VoxelGrid& operator=(const VoxelGrid&) = delete;

  // points_W: triangulated inliers in the world frame; origin_W: the camera centre
  // they came from; t: sim time; odometer_m: distance travelled by the vehicle so
  // far (for spatial vanishing). Non-finite points are skipped and counted.
  //
  // free_ends_W: ends of free-space rays, points where a ray to a surface
  // measured farther than the caller trusts its depth was cut short
  // (OctoMap's insertPointCloud with a maximum range): the cubes such a ray
  // crosses before its end are observed free by the same rule as any ray's,
  // its end cube is left as it is, and no inlier is counted. One ray per end
  // cube; skipped as points are (non-finite, beyond max_range_m, outside the
  // index range), and not counted in InsertStats.
  InsertStats InsertPoints(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Vector3d& origin_W,
                           SimTimeNs t, double odometer_m, const std::vector<Eigen::Vector3d>& free_ends_W = {});
  // Sets the state of the cube containing p_W (prior maps, oracle perception).
  // kObstacle raises the inlier count to the threshold; kFree / kUnknown reset it to 0.
  void SetState(const Eigen::Vector3d& p_W, CellState s);
  // SetState for many cubes with one distance-field update (much faster than a loop).
  void SetStates(const std::vector<Eigen::Vector3d>& points_W, CellState s);
  // The cube of target_W becomes kTarget; every cube crossed by the optical ray
  // from each viewpoint to the target (excluding the target cube) becomes kIgnored.
  void MarkTarget(const Eigen::Vector3d& target_W, const std::vector<Eigen::Vector3d>& viewpoints_W);
  // Discards (back to the initial state, zero inliers) the occupied and obstacle
  // cubes whose last update is older than vanish_time_s or farther back than
  // vanish_distance_m of odometer. Returns the number of cubes discarded.
  std::size_t Vanish(SimTimeNs now, double odometer_m);
  // Brings the distance field up to date (needed only with update_distance_field = false).
  void UpdateDistanceField();

  CellState StateAt(const Eigen::Vector3d& p_W) const;
  int InliersAt(const Eigen::Vector3d& p_W) const;
  bool IsObstacle(const Eigen::Vector3d& p_W) const { return StateAt(p_W) == CellState::kObstacle; }
  // Metres from the centre of p_W's cube to the centre of the nearest obstacle
  // cube; 0 inside an obstacle; saturates at max_distance_m.
  double DistanceToObstacle(const Eigen::Vector3d& p_W) const;
  // Metres from p_W itself to the nearest point of an obstacle cube (the cube's
  // box, not its centre: a lower bound on the distance to any surface the cube
  // holds); 0 inside one; saturates at max_distance_m. The candidates are the
  // distance field's nearest obstacle cubes of p_W's cube and its six face
  // neighbours. O(1): seven lookups.
  double DistanceToObstacleSurface(const Eigen::Vector3d& p_W) const;
  // Metres (centre to centre) to the nearest cube whose state is kUnknown (with
  // initial_state kUnknown: also never-observed space); max_m when none within max_m.
  // Cost grows with (max_m / resolution)^3: for short look-arounds.
  double DistanceToUnknown(const Eigen::Vector3d& p_W, double max_m) const;
  // True when every point of segment a-b has DistanceToObstacle >= min_distance_m.
  // Sampled at no coarser than half a cube (steps grow with the clearance: sphere
  // tracing, never skipping a cube that could violate the bound).
  bool SegmentClear(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double min_distance_m) const;
  struct PathHit {
    std::size_t segment;     // index i of the segment polyline[i] -> polyline[i + 1]
    Eigen::Vector3d q_obs;   // first sample point closer than min_distance_m, W
    double distance_along_m; // path length from polyline[0] to q_obs
  };
  // The first point along the polyline that is closer than min_distance_m to an
  // obstacle (sampled as SegmentClear); nullopt when the whole path is clear.
  std::optional<PathHit> FirstObstacleAlong(const std::vector<Eigen::Vector3d>& polyline_W,
                                            double min_distance_m) const;

  const VoxelGridOptions& options() const;
  double resolution() const;
  Eigen::Vector3i CubeIndex(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d CubeCenter(const Eigen::Vector3i& index) const;
  // Allocated cubes (bricks x 512), with map storage or distance offsets only.
  std::size_t NumCubes() const;
  // Cubes with map storage (bricks holding an observed cube, x 512).
  std::size_t NumMapCubes() const;
  // Observed cubes by state, indexed by CellState; never-observed allocated cubes
  // (brick fill, distance halo) are not counted.
  std::array<std::size_t, kNumCellStates> CountByState() const;
  // Bytes of the map (bricks, cube arrays, hash table, pending distance changes).
  std::size_t MemoryBytes() const;
  // Bytes of the reusable per-call work buffers (endpoint grouping, ray marks,
  // distance wavefronts), kept between calls to avoid reallocation; they grow
  // with the largest cloud inserted, not with the map.
  std::size_t ScratchBytes() const;
  // Calls f for every observed cube (any state set by a point, ray or SetState).
  // Order: brick allocation order, then x fastest within a brick.
  void ForEachCube(const std::function<void(const CubeInfo&)>& f) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Options for filling a grid from exact scene geometry.
struct RasterizeOptions {
  // Only cubes whose centre lies within horizon_m of horizon_center_W are written
  // (the paper's known map revealed within a visibility horizon); <= 0: everywhere.
  double horizon_m = 0.0;
  Eigen::Vector3d horizon_center_W = Eigen::Vector3d::Zero();
  // Also write observed-free cubes inside scenario.bounds (within the horizon).
  // Off: only obstacle cubes are written (free is then the grid's initial state).
  bool mark_free = false;
  // Only cubes whose centre lies in this box (W, metres) are written; by default
  // everywhere. A planner that never leaves its bounds clips to the bounds grown
  // by the grid's max_distance_m (the obstacles that can be nearest to a point inside).
  Eigen::Vector3d clip_min = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector3d clip_max = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  // InvalidInput for a non-finite horizon or centre, or a clip box with NaN corners.
  Status Validate() const;
};

// Fills the grid from exact scene geometry (core/scenario.h): kObstacle for every
// cube touching a surface of an object (box, cylinder, plane), kFree elsewhere
// (see mark_free). InvalidInput when options.Validate() fails or grid is null.
Status RasterizeScenario(const Scenario& scenario, const RasterizeOptions& options, VoxelGrid* grid);

}  // namespace asv::mapping
