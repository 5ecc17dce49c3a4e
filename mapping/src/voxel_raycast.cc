// Point insertion into the voxel grid (paper section 1.3): the points of one
// InsertPoints call grouped by end cube, the endpoint rule once per cube, and
// free-space clearing along each ray with an integer 3D DDA (Amanatides and
// Woo), plus MarkTarget's optical rays. See voxel_grid.h for the semantics.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

#include "asv/mapping/voxel_grid.h"
#include "voxel_grid_impl.h"

namespace asv::mapping {

using namespace voxel;  // NOLINT: the brick layout (voxel_bricks.h)

bool VoxelGrid::Impl::UpdateEndpoint(Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin,
                                     std::uint32_t t_ticks, std::uint32_t odo_ticks,
                                     std::size_t* became_obstacle) {
  *c.m |= kObserved;
  const bool counts = NewViewpoint(c, ci, origin);
  if (counts) {
    if (c.r[0] < 255) ++c.r[0];
    RecordViewpoint(c, ci, origin);
  }
  Put24(c.r + 5, t_ticks);
  Put24(c.r + 8, odo_ticks);
  const CellState s = StateOf(c.m);
  if ((s == CellState::kFree || s == CellState::kUnknown || s == CellState::kOccupied) && c.r[0] > 0) {
    const CellState ns = c.r[0] >= opt.obstacle_threshold ? CellState::kObstacle : CellState::kOccupied;
    if (ns == CellState::kObstacle) ++*became_obstacle;
    ChangeState(c.m, ci, ns);
  }
  return counts;
}

// The hovering guard, for the evidence for a cube (an endpoint) and against
// it (a crossing ray) alike: from within hover_guard_m of the camera position
// the cube last counted evidence from, an observation is not a new one.
// Applied to inliers only, a vehicle creeping past a surface would gain an
// inlier there every hover_guard_m but lose one at every frame to the rays of
// the few mismatches that land behind it.
bool VoxelGrid::Impl::NewViewpoint(Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin) const {
  if (opt.hover_guard_m < 0.0 || !(*c.m & kHasCam)) return true;
  std::uint32_t cam;
  std::memcpy(&cam, c.r + 1, 4);
  return (origin - (Center(ci) + DecodeCam(cam))).norm() > opt.hover_guard_m;
}

void VoxelGrid::Impl::RecordViewpoint(Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin) {
  const std::uint32_t cam = EncodeCam(origin - Center(ci));
  std::memcpy(c.r + 1, &cam, 4);
  *c.m |= kHasCam;
}

void VoxelGrid::Impl::ClearCrossed(Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin) {
  *c.m |= kObserved;
  switch (StateOf(c.m)) {
    case CellState::kUnknown: ChangeState(c.m, ci, CellState::kFree); break;
    case CellState::kOccupied:
      // (An occupied cube has its rest bytes: only endpoints and SetState make one.)
      if (c.r && !NewViewpoint(c, ci, origin)) break;
      if (c.r && c.r[0] > 0) {
        --c.r[0];
        RecordViewpoint(c, ci, origin);
      }
      if (!c.r || c.r[0] == 0) {
        *c.m &= static_cast<std::uint8_t>(~kHasCam);
        ChangeState(c.m, ci, CellState::kFree);
      }
      break;
    default: break;  // free stays free; obstacle, target and ignored are not cleared by rays
  }
}

struct VoxelGrid::Impl::Dda {
  Eigen::Vector3i start;           // cube of a
  int step[3];                     // -1, 0, +1 per axis
  std::int64_t t_next[3];          // t of the next face crossed on each axis
  std::int64_t t_delta[3];         // t between faces on each axis
  int n;                           // cubes to visit: the Manhattan distance from a's cube to b's
  // Steps the axis with the smallest t_next (ties go to z, then y) and returns it.
  int Next() {
    const int a = t_next[0] < t_next[1] && t_next[0] < t_next[2] ? 0 : (t_next[1] < t_next[2] ? 1 : 2);
    t_next[a] += t_delta[a];
    return a;
  }
};

bool VoxelGrid::Impl::MakeDda(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Dda* r) const {
  Eigen::Vector3i cb;
  if (!Index(a, &r->start) || !Index(b, &cb)) return false;
  const Eigen::Vector3d d = b - a;
  constexpr double kOne = 1099511627776.0;          // 2^40: t = 1
  constexpr double kNever = 1152921504606846976.0;  // 2^60: an axis the ray does not cross
  for (int i = 0; i < 3; ++i) {
    double tm = kNever, td = kNever;
    r->step[i] = 0;
    if (d[i] > 0) {
      r->step[i] = 1;
      td = res / d[i] * kOne;
      tm = ((r->start[i] + 1) * res - a[i]) / d[i] * kOne;
    } else if (d[i] < 0) {
      r->step[i] = -1;
      td = -res / d[i] * kOne;
      tm = (r->start[i] * res - a[i]) / d[i] * kOne;
    }
    r->t_next[i] = static_cast<std::int64_t>(std::clamp(tm, 0.0, kNever));
    r->t_delta[i] = static_cast<std::int64_t>(std::clamp(td, 0.0, kNever));
  }
  r->n = (cb - r->start).cwiseAbs().sum();
  return true;
}

template <typename F>
bool VoxelGrid::Impl::Traverse(const Eigen::Vector3d& a, const Eigen::Vector3d& b, F&& f) const {
  Dda dda;
  if (!MakeDda(a, b, &dda)) return false;
  Eigen::Vector3i c = dda.start;
  for (int n = dda.n; n > 0; --n) {
    f(c.x(), c.y(), c.z());
    const int a = dda.Next();
    c[a] += dda.step[a];
  }
  return true;
}

struct VoxelGrid::Impl::BrickCache {
  static constexpr int kSlots = 256;
  std::uint64_t key[kSlots];
  Brick* brick[kSlots] = {};
};

Brick* VoxelGrid::Impl::CachedBrick(BrickCache* cache, int bx, int by, int bz) {
  const Eigen::Vector3i b(bx, by, bz);
  const std::uint64_t key = PackKey(b);
  const auto s = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 56);  // 8 bits: 256 slots
  if (cache->brick[s] && cache->key[s] == key) return cache->brick[s];
  cache->key[s] = key;
  cache->brick[s] = GetBrick(b);
  return cache->brick[s];
}

void VoxelGrid::Impl::ClearRay(const Eigen::Vector3d& a, const Eigen::Vector3d& b, BrickCache* cache) {
  Dda dda;
  if (!MakeDda(a, b, &dda)) return;
  constexpr std::uint8_t kRule = kStateMask | kObserved | kEndMark | kRayMark;
  constexpr std::uint8_t kDone = static_cast<std::uint8_t>(CellState::kFree) | kObserved;
  int bx = dda.start.x() >> kBrickBits, by = dda.start.y() >> kBrickBits, bz = dda.start.z() >> kBrickBits;
  int lx = dda.start.x() & 7, ly = dda.start.y() & 7, lz = dda.start.z() & 7;  // in the brick
  // Scalars, so that the loop runs in registers.
  const int sx = dda.step[0], sy = dda.step[1], sz = dda.step[2];
  std::int64_t tx = dda.t_next[0], ty = dda.t_next[1], tz = dda.t_next[2];
  const std::int64_t dx = dda.t_delta[0], dy = dda.t_delta[1], dz = dda.t_delta[2];
  Brick* brick = CachedBrick(cache, bx, by, bz);
  std::uint8_t* data = brick->data.get();
  // One axis steps per cube, and a brick is left only across the stepped axis
  // (its local coordinate at -1 or 8; >> is arithmetic in C++20).
  auto leave = [&](int* l, int* b) {
    *b += *l >> kBrickBits;
    *l &= 7;
    brick = CachedBrick(cache, bx, by, bz);
    data = brick->data.get();
  };
  for (int n = dda.n; n > 0; --n) {
    const int li = lx | (ly << kBrickBits) | (lz << (2 * kBrickBits));
    std::uint8_t* c = data + li;  // meta byte
    const std::uint8_t m = c[0];
    if ((m & kStateMask) <= static_cast<std::uint8_t>(CellState::kFree)) {
      // Unknown or free (most cubes): the rule makes it free and observed, a
      // change of the meta byte alone (the distance field tracks obstacles
      // only). Written without a branch, since whether a cube was reached
      // before is what a branch here would mispredict; an end cube keeps its byte.
      const auto cleared = static_cast<std::uint8_t>((m & ~kStateMask) | kDone);
      c[0] = (m & kEndMark) ? m : cleared;
    } else {
      if (!(m & (kEndMark | kRayMark))) {
        ClearCrossed(CubeIn(*brick, li),
                     Eigen::Vector3i(bx * kBrickSide + lx, by * kBrickSide + ly, bz * kBrickSide + lz), a);
        if ((c[0] & kRule) != kDone) {
          c[0] |= kRayMark;
          marked.push_back(c);
        }
      }
      // A cube with evidence of a surface (occupied or obstacle) ends the
      // ray: the cubes behind it are not cleared (see VoxelGridOptions).
      const auto s = static_cast<CellState>(c[0] & kStateMask);
      if (opt.rays_stop_at_surfaces && (s == CellState::kOccupied || s == CellState::kObstacle)) return;
    }
    // The smallest t steps (ties go to z, then y, as in Dda::Next). Branches,
    // not masks: along a ray the choice repeats in predictable runs, and
    // branch-free selection (measured) put all three t's on one dependency
    // chain and ran at half the speed.
    if (tx < ty && tx < tz) {
      tx += dx;
      lx += sx;
      if (static_cast<unsigned>(lx) > 7u) leave(&lx, &bx);
    } else if (ty < tz) {
      ty += dy;
      ly += sy;
      if (static_cast<unsigned>(ly) > 7u) leave(&ly, &by);
    } else {
      tz += dz;
      lz += sz;
      if (static_cast<unsigned>(lz) > 7u) leave(&lz, &bz);
    }
  }
}

InsertStats VoxelGrid::InsertPoints(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Vector3d& origin_W,
                                    SimTimeNs t, double odometer_m, const std::vector<Eigen::Vector3d>& free_ends_W) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  InsertStats st;
  st.points = points_W.size();
  Eigen::Vector3i origin_index;
  if (!origin_W.allFinite()) {
    st.skipped_nonfinite = points_W.size();
    return st;
  }
  if (!m.Index(origin_W, &origin_index)) {
    st.skipped_range = points_W.size();
    return st;
  }
  const std::uint32_t t_ticks = m.TimeTicks(t);
  const std::uint32_t odo_ticks = Impl::OdoTicks(odometer_m);
  const double range2 = m.opt.max_range_m * m.opt.max_range_m;
  m.marked.clear();
  m.end_rest.clear();
  m.marked_point.clear();
  m.marked_index.clear();
  // Pass 1: group the points by end cube (the first point of each cube is its ray's end).
  Brick* cache = nullptr;
  Eigen::Vector3i cache_index(0, 0, 0);
  // Neighbouring pixels of a depth image mostly fall into the cube of the point
  // before: that cube is marked already.
  Eigen::Vector3i last(std::numeric_limits<int>::min(), 0, 0);
  // When the ball of max_range_m around the origin lies inside the index range,
  // a point within range needs no index-range check.
  const double reach = (m.opt.max_range_m + m.res) * m.inv_res;
  const double lim = static_cast<double>(kIndexLimit) - 1.0;
  const bool ball_inside = ((origin_W.array() * m.inv_res).abs() + reach < lim).all();
  for (std::size_t i = 0; i < points_W.size(); ++i) {
    const Eigen::Vector3d& p = points_W[i];
    // One comparison rejects both NaN (comparisons false) and out-of-range points.
    if (!((p - origin_W).squaredNorm() <= range2)) {
      if (!p.allFinite()) {
        ++st.skipped_nonfinite;
      } else {
        ++st.skipped_range;
      }
      continue;
    }
    Eigen::Vector3i ci;
    if (ball_inside) {
      ci = m.IndexUnchecked(p);
    } else if (!m.Index(p, &ci)) {
      ++st.skipped_range;
      continue;
    }
    if (ci == last) continue;
    last = ci;
    const Eigen::Vector3i bi = BrickOf(ci);
    if (!cache || bi != cache_index) {
      cache = m.GetBrick(bi);
      cache_index = bi;
    }
    const int li = LocalIndex(ci);
    std::uint8_t* c = cache->data.get() + li;  // meta byte
    if (c[0] & kEndMark) continue;
    c[0] |= kEndMark;
    m.marked.push_back(c);
    m.end_rest.push_back(m.RestOf(cache, li));
    m.marked_point.push_back(static_cast<std::uint32_t>(i));
    m.marked_index.push_back(ci);
  }
  const std::size_t n_end = m.marked.size();
  // Pass 2: the endpoint rule, once per cube (one origin: the hover guard admits one inlier).
  for (std::size_t k = 0; k < n_end; ++k) {
    if (m.UpdateEndpoint(Cube{m.marked[k], m.end_rest[k]}, m.marked_index[k], origin_W, t_ticks, odo_ticks,
                         &st.became_obstacle)) {
      ++st.counted;
    }
  }
  // Pass 3: one ray per end cube, each crossed cube cleared at most once per call.
  if (m.opt.ray_clearing) {
    Impl::BrickCache bricks;
    for (std::size_t k = 0; k < n_end; ++k) m.ClearRay(origin_W, points_W[m.marked_point[k]], &bricks);
    // The free-space rays, one per end cube (the end cubes of the points
    // are still marked: these rays do not clear them either).
    std::unordered_set<std::uint64_t> free_end_cubes;
    free_end_cubes.reserve(free_ends_W.size());
    for (const Eigen::Vector3d& p : free_ends_W) {
      Eigen::Vector3i ci;
      if (!((p - origin_W).squaredNorm() <= range2) || !m.Index(p, &ci)) continue;
      // Keyed relative to the origin's cube with the bricks' packing
      // (PackKey, 21 bits per axis); an end more than 2^20 cubes away (beyond
      // any useful range) is not deduplicated.
      const Eigen::Vector3i rel = ci - origin_index;
      if ((rel.array().abs() < kBrickBias).all() && !free_end_cubes.insert(PackKey(rel)).second) continue;
      m.ClearRay(origin_W, p, &bricks);
    }
  }
  for (std::uint8_t* c : m.marked) c[0] &= static_cast<std::uint8_t>(~(kEndMark | kRayMark));
  if (m.opt.update_distance_field) m.UpdateDistances();
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

void VoxelGrid::MarkTarget(const Eigen::Vector3d& target_W, const std::vector<Eigen::Vector3d>& viewpoints_W) {
  Impl& m = *impl_;
  Eigen::Vector3i ti;
  if (!target_W.allFinite() || !m.Index(target_W, &ti)) return;
  std::uint8_t* tc = m.Get(ti);
  tc[0] |= kObserved;
  m.ChangeState(tc, ti, CellState::kTarget);
  for (const Eigen::Vector3d& v : viewpoints_W) {
    if (!v.allFinite()) continue;
    m.Traverse(v, target_W, [&](int x, int y, int z) {
      const Eigen::Vector3i ci(x, y, z);
      std::uint8_t* c = m.Get(ci);
      c[0] |= kObserved;
      m.ChangeState(c, ci, CellState::kIgnored);
    });
  }
  if (m.opt.update_distance_field) m.UpdateDistances();
}

}  // namespace asv::mapping
