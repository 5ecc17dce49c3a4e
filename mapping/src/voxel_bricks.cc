// Brick storage of the voxel grid: growth of the brick hash (voxel_bricks.h).
#include "voxel_bricks.h"

namespace asv::mapping::voxel {

void BrickStore::Rehash() {
  const std::size_t cap = keys.size() * 2;
  keys.assign(cap, kEmpty);
  vals.assign(cap, 0);
  --hash_shift;
  for (std::uint32_t i = 0; i < bricks.size(); ++i) Insert(PackKey(bricks[i]->index), i);
}
void BrickStore::Insert(std::uint64_t key, std::uint32_t v) {
  const std::size_t mask = keys.size() - 1;
  std::size_t s = Slot(key);
  while (keys[s] != kEmpty) s = (s + 1) & mask;
  keys[s] = key;
  vals[s] = v;
}

}  // namespace asv::mapping::voxel
