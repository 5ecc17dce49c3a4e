// Brick storage of the voxel grid (voxel_grid.h): the packed layout of a cube,
// 8^3-cube bricks allocated on first write, and the open-addressing hash from a
// brick's index to its brick (voxblox's block hash, with cubes packed to bytes).
// Private to the mapping module; VoxelGrid::Impl (voxel_grid_impl.h) derives
// from BrickStore. Complexity: a lookup is O(1) expected (linear probing at a
// load factor <= 1/2); bricks are never freed or moved while the grid lives.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "asv/mapping/voxel_grid.h"

namespace asv::mapping::voxel {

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
inline const Neighbours kNeighbours;

// The bricks and their hash. Lookups never allocate; Get* allocate what is missing.
struct BrickStore {
  std::vector<std::unique_ptr<Brick>> bricks;
  std::size_t data_bricks = 0;       // bricks with a meta array
  std::size_t rest_bricks = 0;       // bricks with a rest array
  std::vector<std::uint8_t> proto;   // a fresh brick's meta array (initial state)
  // Open-addressing hash (linear probing) from packed brick key to index in bricks.
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> vals;
  int hash_shift = 64 - 6;

  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::uint32_t kNoBrick = ~std::uint32_t{0};

  std::size_t Slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> hash_shift);
  }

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

  void Rehash();
  void Insert(std::uint64_t key, std::uint32_t v);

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
  bool IsObstacleCube(const Eigen::Vector3i& ci) const {
    const std::uint8_t* c = Find(ci);
    return c && StateOf(c) == CellState::kObstacle;
  }
};

}  // namespace asv::mapping::voxel
