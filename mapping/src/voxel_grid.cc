// The inlier-count voxel grid (paper section 1.3): packed cubes in hashed 8^3
// bricks, endpoint grouping and 3D DDA ray clearing, and an incrementally
// maintained nearest-obstacle field. See voxel_grid.h for the semantics.
#include "asv/mapping/voxel_grid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>

#include "asv/core/check.h"

namespace asv::mapping {

const char* CellStateName(CellState s) {
  switch (s) {
    case CellState::kUnknown: return "unknown";
    case CellState::kFree: return "free";
    case CellState::kOccupied: return "occupied";
    case CellState::kObstacle: return "obstacle";
    case CellState::kTarget: return "target";
    case CellState::kIgnored: return "ignored";
  }
  return "invalid";
}

Status VoxelGridOptions::Validate() const {
  if (!(resolution_m > 1e-4 && resolution_m <= 100.0)) {
    return Status::InvalidInput("resolution_m must be in (1e-4, 100] m, got " + std::to_string(resolution_m));
  }
  if (obstacle_threshold < 1 || obstacle_threshold > 255) {
    return Status::InvalidInput("obstacle_threshold must be in [1, 255], got " +
                                std::to_string(obstacle_threshold));
  }
  if (initial_state != CellState::kFree && initial_state != CellState::kUnknown) {
    return Status::InvalidInput("initial_state must be free or unknown");
  }
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m)) {
    return Status::InvalidInput("max_range_m must be positive and finite, got " + std::to_string(max_range_m));
  }
  if (!std::isfinite(hover_guard_m)) return Status::InvalidInput("hover_guard_m must be finite");
  if (!(vanish_distance_m >= 0.0) || !(vanish_time_s >= 0.0)) {
    return Status::InvalidInput("vanish_distance_m and vanish_time_s must be >= 0");
  }
  if (!(max_distance_m > 0.0) || !std::isfinite(max_distance_m)) {
    return Status::InvalidInput("max_distance_m must be positive and finite, got " + std::to_string(max_distance_m));
  }
  return Status::Ok();
}

namespace {

constexpr int kBrickBits = 3;
constexpr int kBrickSide = 1 << kBrickBits;          // 8 cubes
constexpr int kBrickCubes = kBrickSide * kBrickSide * kBrickSide;  // 512
constexpr int kRestBytes = 11;  // per cube in a brick's rest array (the meta byte is apart)
constexpr std::int64_t kIndexLimit = std::int64_t{1} << 23;  // cube index range [-2^23, 2^23)
constexpr std::int32_t kBrickBias = 1 << 20;

// Cube layout (12 bytes: a meta byte in the brick's meta array, which ray casting
// reads and marks alone, and 11 bytes in its rest array, which exists only once
// a cube of the brick holds inliers or was set by SetState: bricks that rays only
// crossed, most of a map's observed free space, cost 1 byte per cube plus the
// distance site):
//   meta     bits 0-2 state, bit 3 observed, bit 4 end mark, bit 5 ray mark, bit 6 has camera
//   rest[0]      inliers (saturating at 255)
//   rest[1..4]   last camera position: 3 x 10-bit signed offsets from the cube centre (biased by 512)
//   rest[5..7]   last update time, 10 ms ticks (24 bits, saturating)
//   rest[8..10]  odometer at last update, 1 cm ticks (24 bits, saturating)
// Distance site (3 bytes, in the brick's site array, so that bricks of the
// distance halo need no cube array): offset to the nearest obstacle cube in
// cubes, int8 x 3; x = -128: none.
constexpr std::uint8_t kStateMask = 0x07;
constexpr std::uint8_t kObserved = 0x08;
constexpr std::uint8_t kEndMark = 0x10;
constexpr std::uint8_t kRayMark = 0x20;
constexpr std::uint8_t kHasCam = 0x40;
constexpr std::int8_t kNoSite = -128;
constexpr std::uint32_t kMax24 = (1u << 24) - 1;

// A cube of a brick: its meta byte and its other 11 bytes (null while the brick
// has no rest array: inliers, camera, time and odometer all read 0).
struct Cube {
  std::uint8_t* m;
  std::uint8_t* r;
};

inline CellState StateOf(const std::uint8_t* meta) { return static_cast<CellState>(meta[0] & kStateMask); }
inline void PutState(std::uint8_t* c, CellState s) {
  c[0] = static_cast<std::uint8_t>((c[0] & ~kStateMask) | static_cast<std::uint8_t>(s));
}
inline std::uint32_t Get24(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16);
}
inline void Put24(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
  p[2] = static_cast<std::uint8_t>(v >> 16);
}
inline bool HasSite(const std::int8_t* s) { return s[0] != kNoSite; }
inline Eigen::Vector3i SiteOffset(const std::int8_t* s) { return {s[0], s[1], s[2]}; }
inline void PutSite(std::int8_t* s, const Eigen::Vector3i& o) {
  s[0] = static_cast<std::int8_t>(o.x());
  s[1] = static_cast<std::int8_t>(o.y());
  s[2] = static_cast<std::int8_t>(o.z());
}
inline void ClearSite(std::int8_t* s) { s[0] = kNoSite; }

struct Brick {
  Eigen::Vector3i index;  // brick index: cube index >> 3
  // kBrickCubes meta bytes; null for a brick of the distance halo that holds
  // no observed cube (its cubes read as the initial state).
  std::unique_ptr<std::uint8_t[]> data;
  // kBrickCubes x kRestBytes; null until a cube of the brick needs them.
  std::unique_ptr<std::uint8_t[]> rest;
  std::int8_t site[kBrickCubes * 3];  // nearest-obstacle offsets, 3 per cube
};

inline Cube CubeIn(const Brick& b, int li) {
  return {b.data.get() + li, b.rest ? b.rest.get() + li * kRestBytes : nullptr};
}

inline int LocalIndex(const Eigen::Vector3i& ci) {
  return (ci.x() & (kBrickSide - 1)) | ((ci.y() & (kBrickSide - 1)) << kBrickBits) |
         ((ci.z() & (kBrickSide - 1)) << (2 * kBrickBits));
}
inline Eigen::Vector3i BrickOf(const Eigen::Vector3i& ci) {
  return {ci.x() >> kBrickBits, ci.y() >> kBrickBits, ci.z() >> kBrickBits};
}
inline std::uint64_t PackKey(const Eigen::Vector3i& b) {
  return (static_cast<std::uint64_t>(b.x() + kBrickBias) << 42) |
         (static_cast<std::uint64_t>(b.y() + kBrickBias) << 21) | static_cast<std::uint64_t>(b.z() + kBrickBias);
}

// 26-neighbourhood offsets.
struct Neighbours {
  std::array<Eigen::Vector3i, 26> d;
  std::array<int, 26> local;  // the change of LocalIndex for a step d inside a brick
  Neighbours() {
    int n = 0;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
          if (x || y || z) {
            d[n] = Eigen::Vector3i(x, y, z);
            local[n++] = x + y * kBrickSide + z * kBrickSide * kBrickSide;
          }
  }
};
const Neighbours kNeighbours;

}  // namespace

struct VoxelGrid::Impl {
  VoxelGridOptions opt;
  double res = 0.1, inv_res = 10.0;
  double cam_quantum = 0.02;  // metres per step of the stored camera offset
  int max_d_cubes = 30;
  int max_d2 = 900;           // squared, in cubes
  // Sites are propagated only into cubes within [clip_lo, clip_hi] (distance_clip).
  Eigen::Vector3i clip_lo, clip_hi;
  std::vector<std::unique_ptr<Brick>> bricks;
  std::size_t data_bricks = 0;       // bricks with a meta array
  std::size_t rest_bricks = 0;       // bricks with a rest array
  std::vector<std::uint8_t> proto;   // a fresh brick's meta array (initial state)
  // Open-addressing hash (linear probing) from packed brick key to index in bricks.
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> vals;
  int hash_shift = 64 - 6;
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

  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  explicit Impl(const VoxelGridOptions& o) : opt(o) {
    res = o.resolution_m;
    inv_res = 1.0 / res;
    cam_quantum = std::max(0.02, (o.max_range_m + res) / 511.0);
    // The stored offsets are int8: at most 127 cubes; at least one cube.
    opt.max_distance_m = std::clamp(o.max_distance_m, res, 127.0 * res);
    max_d_cubes = static_cast<int>(std::floor(opt.max_distance_m * inv_res + 1e-9));
    max_d2 = max_d_cubes * max_d_cubes;
    keys.assign(64, kEmpty);
    vals.assign(64, 0);
    proto.assign(kBrickCubes, static_cast<std::uint8_t>(opt.initial_state));
    constexpr int lim = static_cast<int>(kIndexLimit);
    clip_lo = Eigen::Vector3i::Constant(-lim);
    clip_hi = Eigen::Vector3i::Constant(lim - 1);
    if (o.distance_clip_min.allFinite() && o.distance_clip_max.allFinite()) {
      Eigen::Vector3i lo, hi;
      if (Index(o.distance_clip_min, &lo) && Index(o.distance_clip_max, &hi)) {
        clip_lo = lo;
        clip_hi = hi;
      }
    }
  }

  std::size_t Slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> hash_shift);
  }

  static constexpr std::uint32_t kNoBrick = ~std::uint32_t{0};
  std::uint32_t FindBrickIndex(const Eigen::Vector3i& b) const {
    const std::uint64_t key = PackKey(b);
    const std::size_t mask = keys.size() - 1;
    for (std::size_t s = Slot(key);; s = (s + 1) & mask) {
      if (keys[s] == key) return vals[s];
      if (keys[s] == kEmpty) return kNoBrick;
    }
  }
  Brick* FindBrick(const Eigen::Vector3i& b) const {
    const std::uint32_t i = FindBrickIndex(b);
    return i == kNoBrick ? nullptr : bricks[i].get();
  }

  void Rehash() {
    const std::size_t cap = keys.size() * 2;
    keys.assign(cap, kEmpty);
    vals.assign(cap, 0);
    --hash_shift;
    for (std::uint32_t i = 0; i < bricks.size(); ++i) Insert(PackKey(bricks[i]->index), i);
  }
  void Insert(std::uint64_t key, std::uint32_t v) {
    const std::size_t mask = keys.size() - 1;
    std::size_t s = Slot(key);
    while (keys[s] != kEmpty) s = (s + 1) & mask;
    keys[s] = key;
    vals[s] = v;
  }

  // The index of brick b, allocated (without a cube array) when missing.
  std::uint32_t GetSiteBrickIndex(const Eigen::Vector3i& b) {
    if (const std::uint32_t f = FindBrickIndex(b); f != kNoBrick) return f;
    if (2 * (bricks.size() + 1) > keys.size()) Rehash();
    auto brick = std::unique_ptr<Brick>(new Brick);  // default-initialised: sites set below
    brick->index = b;
    std::memset(brick->site, kNoSite, sizeof(brick->site));  // every byte -128: x = -128 marks "none"
    const auto i = static_cast<std::uint32_t>(bricks.size());
    Insert(PackKey(b), i);
    bricks.push_back(std::move(brick));
    return i;
  }
  Brick* GetSiteBrick(const Eigen::Vector3i& b) { return bricks[GetSiteBrickIndex(b)].get(); }
  // The brick b with its meta array, allocated when missing.
  Brick* GetBrick(const Eigen::Vector3i& b) {
    Brick* brick = GetSiteBrick(b);
    if (!brick->data) {
      brick->data.reset(new std::uint8_t[kBrickCubes]);
      std::memcpy(brick->data.get(), proto.data(), proto.size());
      ++data_bricks;
    }
    return brick;
  }
  // The rest bytes of cube li of brick b (which has its meta array), the brick's
  // rest array allocated (zeroed) when missing.
  std::uint8_t* RestOf(Brick* b, int li) {
    if (!b->rest) {
      b->rest.reset(new std::uint8_t[kBrickCubes * kRestBytes]());
      ++rest_bricks;
    }
    return b->rest.get() + li * kRestBytes;
  }

  static bool InRange(const Eigen::Vector3i& ci) {
    constexpr int lim = static_cast<int>(kIndexLimit);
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
    constexpr double lim = static_cast<double>(kIndexLimit);
    constexpr int ilim = static_cast<int>(kIndexLimit);
    return {static_cast<int>(p.x() * inv_res + lim) - ilim, static_cast<int>(p.y() * inv_res + lim) - ilim,
            static_cast<int>(p.z() * inv_res + lim) - ilim};
  }
  // Returns false when p is outside the index range (or not finite).
  bool Index(const Eigen::Vector3d& p, Eigen::Vector3i* ci) const {
    const double x = p.x() * inv_res, y = p.y() * inv_res, z = p.z() * inv_res;
    const double lim = static_cast<double>(kIndexLimit);
    if (!(x >= -lim && x < lim && y >= -lim && y < lim && z >= -lim && z < lim)) return false;
    *ci = IndexUnchecked(p);
    return true;
  }
  Eigen::Vector3d Center(const Eigen::Vector3i& ci) const { return (ci.cast<double>().array() + 0.5) * res; }

  // The meta byte of cube ci (nullptr when its brick holds no cube array).
  const std::uint8_t* Find(const Eigen::Vector3i& ci) const {
    const Brick* b = FindBrick(BrickOf(ci));
    return b && b->data ? b->data.get() + LocalIndex(ci) : nullptr;
  }
  std::optional<Cube> FindCube(const Eigen::Vector3i& ci) const {
    const Brick* b = FindBrick(BrickOf(ci));
    if (!b || !b->data) return std::nullopt;
    return CubeIn(*b, LocalIndex(ci));
  }
  // Cube ci with both arrays of its brick (allocated when missing).
  Cube GetCube(const Eigen::Vector3i& ci) {
    Brick* b = GetBrick(BrickOf(ci));
    const int li = LocalIndex(ci);
    return {b->data.get() + li, RestOf(b, li)};
  }
  // The meta byte of cube ci (its brick's meta array allocated when missing).
  std::uint8_t* Get(const Eigen::Vector3i& ci) { return GetBrick(BrickOf(ci))->data.get() + LocalIndex(ci); }
  std::int8_t* GetSite(const Eigen::Vector3i& ci) { return GetSiteBrick(BrickOf(ci))->site + LocalIndex(ci) * 3; }
  bool InClip(const Eigen::Vector3i& ci) const {
    return (ci.array() >= clip_lo.array()).all() && (ci.array() <= clip_hi.array()).all();
  }

  bool IsObstacleCube(const Eigen::Vector3i& ci) const {
    const std::uint8_t* c = Find(ci);
    return c && StateOf(c) == CellState::kObstacle;
  }

  // Changes the state of a cube and records obstacle transitions for the distance field.
  void ChangeState(std::uint8_t* c, const Eigen::Vector3i& ci, CellState s) {
    const CellState old = StateOf(c);
    if (old == s) return;
    PutState(c, s);
    if (old == CellState::kObstacle) removed.push_back(ci);
    if (s == CellState::kObstacle) added.push_back(ci);
  }

  std::uint32_t TimeTicks(SimTimeNs t) const {
    const double ticks = std::floor(static_cast<double>(t) / 1e7);
    return static_cast<std::uint32_t>(std::clamp(ticks, 0.0, static_cast<double>(kMax24)));
  }
  static std::uint32_t OdoTicks(double odo_m) {
    const double ticks = std::floor(odo_m * 100.0);
    if (!(ticks >= 0.0)) return 0;
    return static_cast<std::uint32_t>(std::min(ticks, static_cast<double>(kMax24)));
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

  // The endpoint rule of section 1.3 for one cube hit by `origin`'s points.
  // Returns true when the inlier count was raised.
  bool UpdateEndpoint(Cube c, const Eigen::Vector3i& ci, const Eigen::Vector3d& origin, std::uint32_t t_ticks,
                      std::uint32_t odo_ticks, std::size_t* became_obstacle) {
    *c.m |= kObserved;
    const Eigen::Vector3d center = Center(ci);
    bool counts = !(*c.m & kHasCam) || opt.hover_guard_m < 0.0;
    if (!counts) {
      std::uint32_t cam;
      std::memcpy(&cam, c.r + 1, 4);
      counts = (origin - (center + DecodeCam(cam))).norm() > opt.hover_guard_m;
    }
    if (counts) {
      if (c.r[0] < 255) ++c.r[0];
      const std::uint32_t cam = EncodeCam(origin - center);
      std::memcpy(c.r + 1, &cam, 4);
      *c.m |= kHasCam;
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

  // The clearing rule for a cube crossed by a ray (see VoxelGridOptions::ray_clearing).
  void ClearCrossed(Cube c, const Eigen::Vector3i& ci) {
    *c.m |= kObserved;
    switch (StateOf(c.m)) {
      case CellState::kUnknown: ChangeState(c.m, ci, CellState::kFree); break;
      case CellState::kOccupied:
        // (An occupied cube has its rest bytes: only endpoints and SetState make one.)
        if (c.r && c.r[0] > 0) --c.r[0];
        if (!c.r || c.r[0] == 0) {
          *c.m &= static_cast<std::uint8_t>(~kHasCam);
          ChangeState(c.m, ci, CellState::kFree);
        }
        break;
      default: break;  // free stays free; obstacle, target and ignored are not cleared by rays
    }
  }

  // Amanatides-Woo 3D DDA from the cube of a towards the cube of b, in the ray
  // parameter t in [0, 1] (a to b) held in 2^-40 fixed point (integer compares
  // and adds in the loop). 2^-40 of a ray is far below a cube for any ray within
  // the index range; only crossings that coincide to that precision can be
  // ordered differently from exact arithmetic.
  struct Dda {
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
  // Returns false when a or b is out of the index range. Every step moves one
  // axis one cube towards b, so b's cube would be the n-th step (not visited);
  // an axis is stepped at most its own count of times before t passes 1, so t
  // stays below 2^62.
  bool MakeDda(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Dda* r) const {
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

  // Calls f(x, y, z) for every cube crossed from the cube of a to the cube of b
  // (b's cube excluded). Returns false when a or b is out of the index range.
  template <typename F>
  bool Traverse(const Eigen::Vector3d& a, const Eigen::Vector3d& b, F&& f) const {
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

  // A direct-mapped cache from brick key (PackKey) to the brick (with its meta
  // array), for one InsertPoints call (bricks do not move while only added).
  struct BrickCache {
    static constexpr int kSlots = 256;
    std::uint64_t key[kSlots];
    Brick* brick[kSlots] = {};
  };
  Brick* CachedBrick(BrickCache* cache, int bx, int by, int bz) {
    const Eigen::Vector3i b(bx, by, bz);
    const std::uint64_t key = PackKey(b);
    const auto s = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 56);  // 8 bits: 256 slots
    if (cache->brick[s] && cache->key[s] == key) return cache->brick[s];
    cache->key[s] = key;
    cache->brick[s] = GetBrick(b);
    return cache->brick[s];
  }

  // Free-space clearing along one ray (pass 3 of InsertPoints): every cube from
  // the cube of a to the cube of b (excluded) gets the clearing rule, once per
  // call. The position is kept as brick + local coordinates, so a step costs a
  // few integer operations and a brick is looked up only when the ray leaves it.
  // Cubes left free and observed carry no mark (clearing them again changes
  // nothing); others are marked kRayMark and listed in `marked`.
  void ClearRay(const Eigen::Vector3d& a, const Eigen::Vector3d& b, BrickCache* cache) {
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
      } else if (!(m & (kEndMark | kRayMark))) {
        ClearCrossed(CubeIn(*brick, li),
                     Eigen::Vector3i(bx * kBrickSide + lx, by * kBrickSide + ly, bz * kBrickSide + lz));
        if ((c[0] & kRule) != kDone) {
          c[0] |= kRayMark;
          marked.push_back(c);
        }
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

  // Brings the nearest-obstacle offsets up to date after obstacle changes: a raise
  // wave clears cubes whose nearest obstacle disappeared, then a lower wave
  // propagates sites to 26-neighbours while it shortens their distance, up to
  // max_distance (Lau, Sprunk, Burgard 2013, dynamic EDT). The lower wave runs in
  // order of distance (a bucket queue over squared cube distances), so a cube is
  // mostly expanded once even when millions of obstacles arrive together (a
  // rasterised plant); a FIFO expands the halo's cubes about eight times each.
  void UpdateDistances() {
    if (added.empty() && removed.empty()) return;
    buckets.resize(static_cast<std::size_t>(max_d2) + 1);  // allocated on the first obstacle change
    raise_queue.clear();
    for (const Eigen::Vector3i& ci : removed) {
      if (StateOf(Get(ci)) == CellState::kObstacle) continue;  // removed and re-added
      ClearSite(GetSite(ci));
      raise_queue.push_back(ci);
    }
    for (std::size_t h = 0; h < raise_queue.size(); ++h) {
      const Eigen::Vector3i ci = raise_queue[h];
      for (const Eigen::Vector3i& d : kNeighbours.d) {
        const Eigen::Vector3i ni = ci + d;
        Brick* b = FindBrick(BrickOf(ni));
        if (!b) continue;
        std::int8_t* n = b->site + LocalIndex(ni) * 3;
        if (!HasSite(n)) continue;
        if (!IsObstacleCube(ni + SiteOffset(n))) {
          ClearSite(n);
          raise_queue.push_back(ni);
        } else {
          const int d2 = SiteOffset(n).squaredNorm();
          Push(std::min(d2, max_d2),
               {FindBrickIndex(BrickOf(ni)), static_cast<std::uint16_t>(LocalIndex(ni)), static_cast<std::uint16_t>(d2)});
        }
      }
    }
    for (const Eigen::Vector3i& ci : added) {
      if (StateOf(Get(ci)) != CellState::kObstacle) continue;
      const std::uint32_t bi = GetSiteBrickIndex(BrickOf(ci));
      PutSite(bricks[bi]->site + LocalIndex(ci) * 3, Eigen::Vector3i::Zero());
      Push(0, {bi, static_cast<std::uint16_t>(LocalIndex(ci)), 0});
    }
    for (int b = 0; b <= max_d2; ++b) {
      // The bucket may grow while it is expanded (neighbours at the same distance).
      for (std::size_t h = 0; h < buckets[b].size(); ++h) {
        const Wave w = buckets[b][h];
        ExpandSite(w, b);
      }
      buckets[b].clear();
      if (buckets[b].capacity() > 0) spare.push_back(std::move(buckets[b]));  // leaves buckets[b] empty
    }
    added.clear();
    removed.clear();
    raise_queue.clear();
    // Pending-change lists of a bulk update are not kept.
    if (added.capacity() > 4096) std::vector<Eigen::Vector3i>().swap(added);
    if (removed.capacity() > 4096) std::vector<Eigen::Vector3i>().swap(removed);
    // A bulk update (a rasterised plant) can leave buckets of hundreds of MB: give them back.
    std::size_t cap = 0;
    for (const auto& bu : spare) cap += bu.capacity();
    if (cap * sizeof(Wave) > (std::size_t{64} << 20)) spare.clear();
  }

  // One lower-wave step: the cube of w (pushed with squared distance w.d2, now
  // in bucket b) offers its site to the neighbours that lie strictly away from
  // the site (the others are reached from cubes nearer to it: brushfire
  // pruning); a site itself offers to all 26. Stale entries (improved since) are skipped.
  void ExpandSite(const Wave& w, int b) {
    Brick* cb = bricks[w.brick].get();
    std::int8_t* c = cb->site + w.local * 3;
    const Eigen::Vector3i back = SiteOffset(c);  // site - ci
    if (!HasSite(c) || back.squaredNorm() != w.d2) return;
    const Eigen::Vector3i lc(w.local & 7, (w.local >> 3) & 7, w.local >> 6);
    const Eigen::Vector3i ci = cb->index * kBrickSide + lc;
    // Interior of its brick and of the clip box: every neighbour is in cb and clipped in.
    const bool interior = lc.minCoeff() >= 1 && lc.maxCoeff() <= 6 &&
                          (ci.array() > clip_lo.array()).all() && (ci.array() < clip_hi.array()).all();
    const bool is_site = back == Eigen::Vector3i::Zero();
    // On a brick's border: the neighbour bricks (3 x 3 x 3 around cb), looked up once each.
    std::uint32_t near[27];
    if (!interior) std::fill(std::begin(near), std::end(near), kNoBrick);
    for (int k = 0; k < 26; ++k) {
      const Eigen::Vector3i& d = kNeighbours.d[k];
      const int towards = d.dot(back);
      if (towards > 0 || (towards == 0 && !is_site)) continue;
      const Eigen::Vector3i off = back - d;  // site - neighbour
      const int d2 = off.squaredNorm();
      if (d2 > max_d2) continue;
      std::uint32_t nb = w.brick;
      int nl = w.local + kNeighbours.local[k];
      if (!interior) {
        if (!InClip(ci + d)) continue;
        const Eigen::Vector3i nlc = lc + d;  // local coordinates, -1 .. 8
        const Eigen::Vector3i bd(nlc.x() >> kBrickBits, nlc.y() >> kBrickBits, nlc.z() >> kBrickBits);  // -1, 0, 1
        const int slot = (bd.x() + 1) + 3 * (bd.y() + 1) + 9 * (bd.z() + 1);
        if (near[slot] == kNoBrick) {
          // May allocate: bricks are heap-allocated, so cb stays valid.
          near[slot] = (bd.x() | bd.y() | bd.z()) == 0 ? w.brick : GetSiteBrickIndex(cb->index + bd);
        }
        nb = near[slot];
        nl = (nlc.x() & 7) | ((nlc.y() & 7) << kBrickBits) | ((nlc.z() & 7) << (2 * kBrickBits));
      }
      std::int8_t* n = bricks[nb]->site + nl * 3;
      if (HasSite(n) && SiteOffset(n).squaredNorm() <= d2) continue;
      PutSite(n, off);
      Push(std::max(d2, b), {nb, static_cast<std::uint16_t>(nl), static_cast<std::uint16_t>(d2)});
    }
  }

  void SetStateNoUpdate(const Eigen::Vector3d& p_W, CellState s);

  double Distance(const Eigen::Vector3d& p) const {
    Eigen::Vector3i ci;
    if (!Index(p, &ci)) return opt.max_distance_m;
    const Brick* b = FindBrick(BrickOf(ci));
    if (!b) return opt.max_distance_m;
    const std::int8_t* c = b->site + LocalIndex(ci) * 3;
    if (!HasSite(c)) return opt.max_distance_m;
    const Eigen::Vector3i o = SiteOffset(c);
    return std::min(std::sqrt(static_cast<double>(o.squaredNorm())) * res, opt.max_distance_m);
  }
};

VoxelGrid::VoxelGrid(const VoxelGridOptions& options) {
  const Status s = options.Validate();
  ASV_CHECK(s.ok(), "VoxelGridOptions: " + s.message());
  impl_ = std::make_unique<Impl>(options);
}
VoxelGrid::~VoxelGrid() = default;
VoxelGrid::VoxelGrid(VoxelGrid&&) noexcept = default;
VoxelGrid& VoxelGrid::operator=(VoxelGrid&&) noexcept = default;

InsertStats VoxelGrid::InsertPoints(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Vector3d& origin_W,
                                    SimTimeNs t, double odometer_m) {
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
  }
  for (std::uint8_t* c : m.marked) c[0] &= static_cast<std::uint8_t>(~(kEndMark | kRayMark));
  if (m.opt.update_distance_field) m.UpdateDistances();
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

void VoxelGrid::SetState(const Eigen::Vector3d& p_W, CellState s) {
  impl_->SetStateNoUpdate(p_W, s);
  if (impl_->opt.update_distance_field) impl_->UpdateDistances();
}

void VoxelGrid::SetStates(const std::vector<Eigen::Vector3d>& points_W, CellState s) {
  for (const Eigen::Vector3d& p : points_W) impl_->SetStateNoUpdate(p, s);
  if (impl_->opt.update_distance_field) impl_->UpdateDistances();
}

void VoxelGrid::Impl::SetStateNoUpdate(const Eigen::Vector3d& p_W, CellState s) {
  Impl& m = *this;
  Eigen::Vector3i ci;
  if (!p_W.allFinite() || !m.Index(p_W, &ci)) return;
  const Cube c = m.GetCube(ci);
  std::uint8_t& inliers = c.r[0];
  *c.m |= kObserved;
  const int thr = m.opt.obstacle_threshold;
  switch (s) {
    case CellState::kObstacle: inliers = static_cast<std::uint8_t>(std::max<int>(inliers, thr)); break;
    case CellState::kOccupied:
      inliers =
          static_cast<std::uint8_t>(thr > 1 ? std::clamp<int>(inliers, 1, thr - 1) : std::max<int>(inliers, 1));
      break;
    case CellState::kFree:
    case CellState::kUnknown:
      inliers = 0;
      *c.m &= static_cast<std::uint8_t>(~kHasCam);
      break;
    default: break;
  }
  m.ChangeState(c.m, ci, s);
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

std::size_t VoxelGrid::Vanish(SimTimeNs now, double odometer_m) {
  Impl& m = *impl_;
  if (m.opt.vanish_distance_m <= 0.0 && m.opt.vanish_time_s <= 0.0) return 0;
  const std::uint32_t now_t = m.TimeTicks(now);
  const std::uint32_t now_o = Impl::OdoTicks(odometer_m);
  std::size_t n = 0;
  for (auto& b : m.bricks) {
    if (!b->rest) continue;  // occupied and obstacle cubes have rest bytes (endpoints, SetState)
    for (int i = 0; i < kBrickCubes; ++i) {
      const Cube cube = CubeIn(*b, i);
      std::uint8_t* c = cube.m;
      const CellState s = StateOf(c);
      if (s != CellState::kOccupied && s != CellState::kObstacle) continue;
      const double age_s = (static_cast<double>(now_t) - Get24(cube.r + 5)) * 0.01;
      const double travelled_m = (static_cast<double>(now_o) - Get24(cube.r + 8)) * 0.01;
      const bool old_t = m.opt.vanish_time_s > 0.0 && age_s > m.opt.vanish_time_s;
      const bool old_d = m.opt.vanish_distance_m > 0.0 && travelled_m > m.opt.vanish_distance_m;
      if (!old_t && !old_d) continue;
      const Eigen::Vector3i ci = b->index * kBrickSide + Eigen::Vector3i(i & 7, (i >> 3) & 7, i >> 6);
      cube.r[0] = 0;
      c[0] &= static_cast<std::uint8_t>(~(kHasCam | kObserved));
      m.ChangeState(c, ci, m.opt.initial_state);
      ++n;
    }
  }
  if (m.opt.update_distance_field) m.UpdateDistances();
  return n;
}

void VoxelGrid::UpdateDistanceField() { impl_->UpdateDistances(); }

CellState VoxelGrid::StateAt(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3i ci;
  if (!p_W.allFinite() || !impl_->Index(p_W, &ci)) return impl_->opt.initial_state;
  const std::uint8_t* c = impl_->Find(ci);
  return c ? StateOf(c) : impl_->opt.initial_state;
}

int VoxelGrid::InliersAt(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3i ci;
  if (!p_W.allFinite() || !impl_->Index(p_W, &ci)) return 0;
  const auto c = impl_->FindCube(ci);
  return c && c->r ? c->r[0] : 0;
}

double VoxelGrid::DistanceToObstacle(const Eigen::Vector3d& p_W) const { return impl_->Distance(p_W); }

double VoxelGrid::DistanceToUnknown(const Eigen::Vector3d& p_W, double max_m) const {
  const Impl& m = *impl_;
  Eigen::Vector3i ci;
  if (!(max_m > 0.0) || !p_W.allFinite() || !m.Index(p_W, &ci)) return std::max(max_m, 0.0);
  const int r = static_cast<int>(std::floor(max_m * m.inv_res));
  const bool unknown_default = m.opt.initial_state == CellState::kUnknown;
  int best2 = std::numeric_limits<int>::max();
  const int r2 = r * r;
  for (int z = -r; z <= r; ++z) {
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) {
        const int d2 = x * x + y * y + z * z;
        if (d2 > r2 || d2 >= best2) continue;
        const std::uint8_t* c = m.Find(ci + Eigen::Vector3i(x, y, z));
        const bool unknown = c ? StateOf(c) == CellState::kUnknown : unknown_default;
        if (unknown) best2 = d2;
      }
    }
  }
  if (best2 == std::numeric_limits<int>::max()) return max_m;
  return std::min(std::sqrt(static_cast<double>(best2)) * m.res, max_m);
}

namespace {
// Step along a segment after a sample at clearance d (>= min_d): the cube centre
// of a point moved by s moves by at most s + sqrt(3) r, so steps of
// d - min_d - sqrt(3) r keep the bound; never more coarsely than r / 2 otherwise.
double SafeStep(double d, double min_d, double res) {
  return std::max(0.5 * res, d - min_d - std::sqrt(3.0) * res);
}
}  // namespace

bool VoxelGrid::SegmentClear(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double min_distance_m) const {
  const Eigen::Vector3d ab = b_W - a_W;
  const double len = ab.norm();
  if (!std::isfinite(len)) return false;
  const Eigen::Vector3d dir = len > 0 ? Eigen::Vector3d(ab / len) : Eigen::Vector3d::Zero();
  double s = 0.0;
  while (true) {
    const Eigen::Vector3d p = s >= len ? b_W : Eigen::Vector3d(a_W + s * dir);
    const double d = impl_->Distance(p);
    if (d < min_distance_m) return false;
    if (s >= len) return true;
    s = std::min(len, s + SafeStep(d, min_distance_m, impl_->res));
  }
}

std::optional<VoxelGrid::PathHit> VoxelGrid::FirstObstacleAlong(const std::vector<Eigen::Vector3d>& polyline_W,
                                                                double min_distance_m) const {
  double along = 0.0;
  if (polyline_W.size() == 1 && impl_->Distance(polyline_W[0]) < min_distance_m) {
    return PathHit{0, polyline_W[0], 0.0};
  }
  for (std::size_t i = 0; i + 1 < polyline_W.size(); ++i) {
    const Eigen::Vector3d& a = polyline_W[i];
    const Eigen::Vector3d ab = polyline_W[i + 1] - a;
    const double len = ab.norm();
    const Eigen::Vector3d dir = len > 0 ? Eigen::Vector3d(ab / len) : Eigen::Vector3d::Zero();
    double s = 0.0;
    while (true) {
      const Eigen::Vector3d p = s >= len ? polyline_W[i + 1] : Eigen::Vector3d(a + s * dir);
      const double d = impl_->Distance(p);
      if (d < min_distance_m) return PathHit{i, p, along + std::min(s, len)};
      if (s >= len) break;
      s = std::min(len, s + SafeStep(d, min_distance_m, impl_->res));
    }
    along += len;
  }
  return std::nullopt;
}

const VoxelGridOptions& VoxelGrid::options() const { return impl_->opt; }
double VoxelGrid::resolution() const { return impl_->res; }
Eigen::Vector3i VoxelGrid::CubeIndex(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3i ci = Eigen::Vector3i::Zero();
  impl_->Index(p_W, &ci);
  return ci;
}
Eigen::Vector3d VoxelGrid::CubeCenter(const Eigen::Vector3i& index) const { return impl_->Center(index); }
std::size_t VoxelGrid::NumCubes() const { return impl_->bricks.size() * kBrickCubes; }
std::size_t VoxelGrid::NumMapCubes() const { return impl_->data_bricks * kBrickCubes; }

std::array<std::size_t, kNumCellStates> VoxelGrid::CountByState() const {
  std::array<std::size_t, kNumCellStates> n{};
  for (const auto& b : impl_->bricks) {
    if (!b->data) continue;
    for (int i = 0; i < kBrickCubes; ++i) {
      const std::uint8_t* c = b->data.get() + i;  // meta byte
      if (c[0] & kObserved) ++n[static_cast<int>(StateOf(c))];
    }
  }
  return n;
}

std::size_t VoxelGrid::MemoryBytes() const {
  const Impl& m = *impl_;
  return m.bricks.size() * (sizeof(Brick) + sizeof(std::unique_ptr<Brick>)) +
         m.data_bricks * kBrickCubes + m.rest_bricks * kBrickCubes * kRestBytes +
         m.keys.capacity() * sizeof(std::uint64_t) +
         m.vals.capacity() * sizeof(std::uint32_t) +
         (m.added.capacity() + m.removed.capacity()) * sizeof(Eigen::Vector3i) + m.proto.capacity();
}

std::size_t VoxelGrid::ScratchBytes() const {
  const Impl& m = *impl_;
  std::size_t waves = 0;
  for (const auto& b : m.buckets) waves += b.capacity() * sizeof(Impl::Wave) + sizeof(b);
  for (const auto& b : m.spare) waves += b.capacity() * sizeof(Impl::Wave) + sizeof(b);
  return waves + (m.raise_queue.capacity() + m.marked_index.capacity()) * sizeof(Eigen::Vector3i) +
         (m.marked.capacity() + m.end_rest.capacity()) * sizeof(std::uint8_t*) +
         m.marked_point.capacity() * sizeof(std::uint32_t);
}

void VoxelGrid::ForEachCube(const std::function<void(const CubeInfo&)>& f) const {
  for (const auto& b : impl_->bricks) {
    if (!b->data) continue;
    for (int i = 0; i < kBrickCubes; ++i) {
      const Cube cube = CubeIn(*b, i);
      const std::uint8_t* c = cube.m;
      if (!(c[0] & kObserved)) continue;
      CubeInfo info;
      info.index = b->index * kBrickSide + Eigen::Vector3i(i & 7, (i >> 3) & 7, i >> 6);
      info.center = impl_->Center(info.index);
      info.state = StateOf(c);
      info.inliers = cube.r ? cube.r[0] : 0;
      f(info);
    }
  }
}

}  // namespace asv::mapping
