// Shared pieces of the stereo and circular matchers: a grid index over feature
// positions and the sub-pixel refinement of a match by SAD parabolas.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "asv/vision/descriptor.h"
#include "asv/vision/features.h"

namespace asv::vision::internal {

// Features bucketed into cells of cell_w x cell_h pixels (integer positions).
// Each cell's entries hold the feature's index and integer pixel side by side,
// so a search reads its candidates' positions from contiguous memory and
// touches a feature (its descriptor) only when it lies in the window.
// Precondition: feature pixels fit in 16 bits (core/camera.h bounds the image
// side well below 32768).
class GridIndex {
 public:
  GridIndex(const ImageFeatures& f, int cell_w, int cell_h)
      : cw_(cell_w), ch_(cell_h),
        nx_((std::max(f.width, 1) + cell_w - 1) / cell_w),
        ny_((std::max(f.height, 1) + cell_h - 1) / cell_h),
        start_(static_cast<std::size_t>(nx_ * ny_ + 1), 0) {
    // Counting sort of the feature indices by cell.
    for (const Feature& p : f.features) ++start_[Cell(p.u, p.v) + 1];
    for (std::size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
    items_.resize(f.features.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (int i = 0; i < static_cast<int>(f.features.size()); ++i) {
      const Feature& p = f.features[i];
      items_[fill[Cell(p.u, p.v)]++] = {i, static_cast<std::int16_t>(p.u), static_cast<std::int16_t>(p.v)};
    }
  }

  // Calls fn(index) for every feature whose cell overlaps [u0, u1] x [v0, v1]
  // (the caller checks exact bounds).
  template <typename Fn>
  void ForEach(int u0, int u1, int v0, int v1, Fn&& fn) const {
    ForEachItem(u0, u1, v0, v1, [&](const Item& it) { fn(it.index); });
  }

  // Calls fn(index) for every feature at an integer pixel in [u0, u1] x [v0, v1]
  // (inclusive), in the order ForEach visits them.
  template <typename Fn>
  void ForEachIn(int u0, int u1, int v0, int v1, Fn&& fn) const {
    ForEachItem(u0, u1, v0, v1, [&](const Item& it) {
      if (it.u >= u0 && it.u <= u1 && it.v >= v0 && it.v <= v1) fn(it.index);
    });
  }

 private:
  struct Item {
    int index;
    std::int16_t u, v;
  };
  template <typename Fn>
  void ForEachItem(int u0, int u1, int v0, int v1, Fn&& fn) const {
    const int cx0 = std::clamp(u0 / cw_, 0, nx_ - 1), cx1 = std::clamp(u1 / cw_, 0, nx_ - 1);
    const int cy0 = std::clamp(v0 / ch_, 0, ny_ - 1), cy1 = std::clamp(v1 / ch_, 0, ny_ - 1);
    if (u1 < 0 || v1 < 0 || u0 > nx_ * cw_ || v0 > ny_ * ch_) return;
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) {
        const int c = cy * nx_ + cx;
        for (int k = start_[c]; k < start_[c + 1]; ++k) fn(items_[k]);
      }
    }
  }
  int Cell(int u, int v) const {
    return std::clamp(v / ch_, 0, ny_ - 1) * nx_ + std::clamp(u / cw_, 0, nx_ - 1);
  }
  int cw_, ch_, nx_, ny_;
  std::vector<int> start_;
  std::vector<Item> items_;
};

// Best and second-best candidate of a search.
struct Best {
  int index = -1;
  std::uint32_t distance = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t second = std::numeric_limits<std::uint32_t>::max();
  void Offer(int i, std::uint32_t d) {
    if (d < distance) {
      second = distance;
      distance = d;
      index = i;
    } else if (d < second) {
      second = d;
    }
  }
};

inline double ParabolaVertex(double a, double b, double c) {
  const double den = a - 2.0 * b + c;
  if (den <= 0.0) return 0.0;
  return std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
}

// Sub-pixel position in image `target` of the patch `ref`: the integer pixel of
// least SAD within +-search_u, +-search_v of (u, v), then a parabola through the
// SAD of its neighbours along each searched axis. Returns false when the search
// would leave the image or the minimum lies on the search border (no interior
// minimum: the match is unreliable) or when the least SAD exceeds max_distance
// (the matched feature's own descriptor agreed, but the patch at the refined
// position does not: e.g. a feature matched on the wrong column).
inline bool RefineMatch(const Descriptor& ref, const ImageFeatures& target, int u, int v,
                        int search_u, int search_v, int max_distance, double* u_out,
                        double* v_out) {
  const int r = kDescriptorRadiusPx;
  const int su = search_u + 1, sv = search_v + 1;
  if (u - su < r || v - sv < r || u + su >= target.width - r || v + sv >= target.height - r) {
    return false;
  }
  const auto cost = [&](int x, int y) {
    return static_cast<double>(DescriptorDistance(ref, DescriptorAt(target.du, target.dv, x, y)));
  };
  int bu = u, bv = v;
  double bc = std::numeric_limits<double>::max();
  for (int y = v - search_v; y <= v + search_v; ++y) {
    for (int x = u - search_u; x <= u + search_u; ++x) {
      const double c = cost(x, y);
      if (c < bc) {
        bc = c;
        bu = x;
        bv = y;
      }
    }
  }
  if (bc > max_distance) return false;
  double du = 0.0, dv = 0.0;
  const double cl = cost(bu - 1, bv), cr = cost(bu + 1, bv);
  if (search_u > 0 && (cl < bc || cr < bc)) return false;
  du = ParabolaVertex(cl, bc, cr);
  if (search_v > 0) {
    const double ct = cost(bu, bv - 1), cb = cost(bu, bv + 1);
    if (ct < bc || cb < bc) return false;
    dv = ParabolaVertex(ct, bc, cb);
  }
  *u_out = bu + du;
  *v_out = bv + dv;
  return true;
}

}  // namespace asv::vision::internal
