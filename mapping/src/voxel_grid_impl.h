// VoxelGrid::Impl, shared by the grid's sources: voxel_grid.cc (construction,
// SetState, vanishing, export), voxel_raycast.cc (InsertPoints: endpoint rule
// and 3D DDA ray clearing, MarkTarget) and voxel_distance.cc (the incremental
// nearest-obstacle field and the distance queries). The brick storage it derives
// from is in voxel_bricks.h. Private to the mapping module.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "asv/mapping/voxel_grid.h"
#include "voxel_bricks.h"

namespace asv::mapping {

struct VoxelGrid::Impl : voxel::BrickStore {
  VoxelGridOptions opt;
  double res = 0.1, inv_res = 10.0;
  double cam_quantum = 0.02;  // metres per step of the stored camera offset
  int max_d_cubes = 30;
  int max_d2 = 900;           // squared, in cubes
  // Sites are propagated only into cubes within [clip_lo, clip_hi] (distance_clip).
  Eigen::Vector3i clip_lo, clip_hi;
  // Pending distance-field changes.
  std::vector<Eigen::Vector3i> added, removed;
  // Scratch (reused between calls).
  std::vector<std::uint8_t*> marked;    // meta bytes marked in this call
  std::vector<std::uint8_t*> end_rest;  // the other bytes of the end cubes (marked[0, n_end))
  std::vector<std::uint32_t> marked_point;
  std::vector<Eigen::Vector3i> marked_index;
  std::vector<Eigen::Vector3i> raise_queue;
  // The lower wave's bucket queue (Dial): entry d2 = squared distance in cubes
  // of the site the cube had when pushed; buckets[d2], d2 in [0, max_d2].
  struct Wave {
    std::uint32_t brick;  // index into bricks
    std::uint16_t local;  // LocalIndex of the cube in its brick
    std::uint16_t d2;     // <= 127^2 * 3 < 2^16
  };
  std::vector<std::vector<Wave>> buckets;
  // Buffers of expanded buckets, handed to buckets that start filling: a bulk
  // update then grows few vectors from nothing (no copying, no fresh pages).
  std::vector<std::vector<Wave>> spare;
  void Push(int bucket, const Wave& w) {
    std::vector<Wave>& v = buckets[static_cast<std::size_t>(bucket)];
    if (v.capacity() == 0 && !spare.empty()) {
      v.swap(spare.back());
      spare.pop_back();
    }
    v.push_back(w);
  }

  explicit Impl(const VoxelGridOptions& o);

  static bool InRange(const Eigen::Vector3i& ci) {
    constexpr int lim = static_cast<int>(voxel::kIndexLimit);
    return ci.x() >= -lim && ci.x() < lim && ci.y() >= -lim && ci.y() < lim && ci.z() >= -lim && ci.z() < lim;
  }

  // floor() for |x| < 2^31 without a libm call (the x86-64 baseline has no roundsd).
  static int FastFloor(double x) {
    const int i = static_cast<int>(x);
    return i - (x < static_cast<double>(i));
  }

  // The cube of p. Precondition: p / res lies in [-2^23, 2^23) on every axis.
  // Shifted by 2^23 the values are positive, where truncation is floor (exact:
  // doubles keep 29 fractional bits at 2^23).
  Eigen::Vector3i IndexUnchecked(const Eigen::Vector3d& p) const {
    constexpr double lim = static_cast<double>(voxel::kIndexLimit);
    constexpr int ilim = static_cast<int>(voxel::kIndexLimit);
    return {static_cast<int>(p.x() * inv_res + lim) - ilim, static_cast<int>(p.y() * inv_res + lim) - ilim,
            static_cast<int>(p.z() * inv_res + lim) - ilim};
  }
  // Returns false when p is outside the index range (or not finite).
  bool Index(const Eigen::Vector3d& p, Eigen::Vector3i* ci) const {
    const double x = p.x() * inv_res, y = p.y() * inv_res, z = p.z() * inv_res;
    const double lim = static_cast<double>(voxel::kIndexLimit);
    if (!(x >= -lim && x < lim && y >= -lim && y < lim && z >= -lim && z < lim)) return false;
    *ci = IndexUnchecked(p);
    return true;
  }
  Eigen::Vector3d Center(const Eigen::Vector3i& ci) const { return (ci.cast<double>().array() + 0.5) * res; }
  bool InClip(const Eigen::Vector3i& ci) const {
    return (ci.array() >= clip_lo.array()).all() && (ci.array() <= clip_hi.array()).all();
  }

  // Changes the state of a cube and records obstacle transitions for the distance field.
  void ChangeState(std::uint8_t* c, const Eigen::Vector3i& ci, CellState s) {
    const CellState old = voxel::StateOf(c);
    if (old == s) return;
    voxel::PutState(c, s);
    if (old == CellState::kObstacle) removed.push_back(ci);
    if (s == CellState::kObstacle) added.push_back(ci);
  }

  std::uint32_t TimeTicks(SimTimeNs t) const {
    const double ticks = std::floor(static_cast<double>(t) / 1e7);
    return static_cast<std::uint32_t>(std::clamp(ticks, 0.0, static_cast<double>(voxel::kMax24)));
  }
  static std::uint32_t OdoTicks(double odo_m) {
    const double ticks = std::floor(odo_m * 100.0);
    if (!(ticks >= 0.0)) return 0;
    return static_cast<std::uint32_t>(std::min(ticks, static_cast<double>(voxel::kMax24)));
  }

  std::uint32_t EncodeCam(const Eigen::Vector3d& offset) const {
    std::uint32_t v = 0;
    for (int a = 0; a < 3; ++a) {
      const double q = std::clamp(offset[a] / cam_quantum, -511.0, 511.0);
      v |= static_cast<std::uint32_t>(FastFloor(q + 0.5) + 512) << (10 * a);
    }
    return v;
  }
  Eigen::Vector3d DecodeCam(std::uint32_t v) const {
    Eigen::Vector3d o;
    for (int a = 0; a < 3; ++a) o[a] = (static_cast<int>((v >> (10 * a)) & 0x3FF) - 512) * cam_quantum;
    return o;
  }

  // Point insertion (voxel_raycast.cc).
  // The endpoint rule of section 1.3 for one cube hit by `origin`'s points.
  // Returns true when the inlier count was raised.
  bool UpdateEndpoint(voxel::Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin, std::uint32_t t_ticks,
                      std::uint32_t odo_ticks, std::size_t* became_obstacle);
  // The clearing rule for a cube crossed by a ray (see VoxelGridOptions::ray_clearing).
  void ClearCrossed(voxel::Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin);
  bool NewViewpoint(voxel::Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin) const;
  // Stores origin as the camera position c last counted evidence from.
  void RecordViewpoint(voxel::Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin);
  // Amanatides-Woo 3D DDA from the cube of a towards the cube of b, in the ray
  // parameter t in [0, 1] (a to b) held in 2^-40 fixed point (integer compares
  // and adds in the loop). 2^-40 of a ray is far below a cube for any ray within
  // the index range; only crossings that coincide to that precision can be
  // ordered differently from exact arithmetic.
  struct Dda;
  // Returns false when a or b is out of the index range. Every step moves one
  // axis one cube towards b, so b's cube would be the n-th step (not visited);
  // an axis is stepped at most its own count of times before t passes 1, so t
  // stays below 2^62.
  bool MakeDda(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Dda* r) const;
  // Calls f(x, y, z) for every cube crossed from the cube of a to the cube of b
  // (b's cube excluded). Returns false when a or b is out of the index range.
  template <typename F>
  bool Traverse(const Eigen::Vector3d& a, const Eigen::Vector3d& b, F&& f) const;
  // A direct-mapped cache from brick key (PackKey) to the brick (with its meta
  // array), for one InsertPoints call (bricks do not move while only added).
  struct BrickCache;
  voxel::Brick* CachedBrick(BrickCache* cache, int bx, int by, int bz);
  // Free-space clearing along one ray (pass 3 of InsertPoints): every cube from
  // the cube of a to the cube of b (excluded) gets the clearing rule, once per
  // call. The position is kept as brick + local coordinates, so a step costs a
  // few integer operations and a brick is looked up only when the ray leaves it.
  // Cubes left free and observed carry no mark (clearing them again changes
  // nothing); others are marked kRayMark and listed in `marked`.
  void ClearRay(const Eigen::Vector3d& a, const Eigen::Vector3d& b, BrickCache* cache);

  // The distance field (voxel_distance.cc).
  // Brings the nearest-obstacle offsets up to date after obstacle changes: a raise
  // wave clears cubes whose nearest obstacle disappeared, then a lower wave
  // propagates sites to 26-neighbours while it shortens their distance, up to
  // max_distance (Lau, Sprunk, Burgard 2013, dynamic EDT). The lower wave runs in
  // order of distance (a bucket queue over squared cube distances), so a cube is
  // mostly expanded once even when millions of obstacles arrive together (a
  // rasterised plant); a FIFO expands the halo's cubes about eight times each.
  void UpdateDistances();
  // One lower-wave step: the cube of w (pushed with squared distance w.d2, now
  // in bucket b) offers its site to the neighbours that lie strictly away from
  // the site (the others are reached from cubes nearer to it: brushfire
  // pruning); a site itself offers to all 26. Stale entries (improved since) are skipped.
  void ExpandSite(const Wave& w, int b);
  // Metres from the centre of p's cube to the nearest obstacle cube's, saturated.
  double Distance(const Eigen::Vector3d& p) const;

  // SetState without the distance update (voxel_grid.cc).
  void SetStateNoUpdate(const Eigen::Vector3d& p_W, CellState s);
};

}  // namespace asv::mapping
