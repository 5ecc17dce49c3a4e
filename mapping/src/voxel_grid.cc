// The inlier-count voxel grid (paper section 1.3): construction, the states set
// from outside (SetState, vanishing), the per-cube queries and the export. Point
// insertion is in voxel_raycast.cc, the distance field in voxel_distance.cc, the
// brick storage in voxel_bricks.h. See voxel_grid.h for the semantics.
#include "asv/mapping/voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "asv/core/check.h"
#include "voxel_grid_impl.h"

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

using namespace voxel;  // NOLINT: the brick layout (voxel_bricks.h)

VoxelGrid::Impl::Impl(const VoxelGridOptions& o) : opt(o) {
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

VoxelGrid::VoxelGrid(const VoxelGridOptions& options) {
  const Status s = options.Validate();
  ASV_CHECK(s.ok(), "VoxelGridOptions: " + s.message());
  impl_ = std::make_unique<Impl>(options);
}
VoxelGrid::~VoxelGrid() = default;
VoxelGrid::VoxelGrid(VoxelGrid&&) noexcept = default;
VoxelGrid& VoxelGrid::operator=(VoxelGrid&&) noexcept = default;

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
