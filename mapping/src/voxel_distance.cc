// The voxel grid's nearest-obstacle field, kept up to date incrementally after
// every mutating call (raise and lower wavefronts, Lau, Sprunk and Burgard's
// dynamic EDT), and the queries on it: distance to the nearest obstacle or
// unknown cube, segment and path clearance. See voxel_grid.h for the semantics.
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>

#include "asv/mapping/voxel_grid.h"
#include "voxel_grid_impl.h"

namespace asv::mapping {

using namespace voxel;  // NOLINT: the brick layout (voxel_bricks.h)

void VoxelGrid::Impl::UpdateDistances() {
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

void VoxelGrid::Impl::ExpandSite(const Wave& w, int b) {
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

double VoxelGrid::Impl::Distance(const Eigen::Vector3d& p) const {
  Eigen::Vector3i ci;
  if (!Index(p, &ci)) return opt.max_distance_m;
  const Brick* b = FindBrick(BrickOf(ci));
  if (!b) return opt.max_distance_m;
  const std::int8_t* c = b->site + LocalIndex(ci) * 3;
  if (!HasSite(c)) return opt.max_distance_m;
  const Eigen::Vector3i o = SiteOffset(c);
  return std::min(std::sqrt(static_cast<double>(o.squaredNorm())) * res, opt.max_distance_m);
}

double VoxelGrid::DistanceToObstacle(const Eigen::Vector3d& p_W) const { return impl_->Distance(p_W); }

double VoxelGrid::DistanceToObstacleSurface(const Eigen::Vector3d& p_W) const {
  const Impl& m = *impl_;
  Eigen::Vector3i ci;
  if (!m.Index(p_W, &ci)) return m.opt.max_distance_m;
  static const std::array<Eigen::Vector3i, 7> kAround = {
      Eigen::Vector3i(0, 0, 0),  Eigen::Vector3i(1, 0, 0),  Eigen::Vector3i(-1, 0, 0), Eigen::Vector3i(0, 1, 0),
      Eigen::Vector3i(0, -1, 0), Eigen::Vector3i(0, 0, 1),  Eigen::Vector3i(0, 0, -1)};
  double best = m.opt.max_distance_m;
  for (const Eigen::Vector3i& d : kAround) {
    const Eigen::Vector3i ni = ci + d;
    const Brick* b = m.FindBrick(BrickOf(ni));
    if (!b) continue;
    const std::int8_t* c = b->site + LocalIndex(ni) * 3;
    if (!HasSite(c)) continue;
    const Eigen::Vector3d centre = m.Center(ni + SiteOffset(c));
    const Eigen::Vector3d gap = ((p_W - centre).cwiseAbs().array() - 0.5 * m.res).max(0.0).matrix();
    best = std::min(best, gap.norm());
  }
  return best;
}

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

}  // namespace asv::mapping
