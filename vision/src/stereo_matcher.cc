// Stereo matching on rectified rows (paper Sec. 1.3, libviso2 ref. [6]).
#include "asv/vision/stereo_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

#include "stereo_matcher_internal.h"

namespace asv::vision {

using internal::Best;
using internal::GridIndex;

Status StereoMatchOptions::Validate() const {
  if (row_tolerance_px < 0 || row_tolerance_px > 4) {
    return Status::InvalidInput("StereoMatchOptions.row_tolerance_px must be in [0, 4]");
  }
  if (!(min_disparity_px >= 0.0) || !(max_disparity_px > min_disparity_px)) {
    return Status::InvalidInput("StereoMatchOptions: need 0 <= min_disparity_px < max_disparity_px");
  }
  if (max_distance <= 0 || !(min_ratio >= 1.0)) {
    return Status::InvalidInput("StereoMatchOptions: max_distance > 0 and min_ratio >= 1 required");
  }
  if (row_shift_check_px < 0) {
    return Status::InvalidInput("StereoMatchOptions.row_shift_check_px must be >= 0");
  }
  return Status::Ok();
}

namespace {

// Best feature of `to` for feature `i` of `from` on rows v +- tol, with
// u_to in u_from + [lo, hi] (lo, hi in pixels, may be negative).
Best SearchRow(const ImageFeatures& from, int i, const ImageFeatures& to, const GridIndex& index,
               int tol, double lo, double hi) {
  const Feature& f = from.features[i];
  const Descriptor& d = from.descriptors[i];
  const double u_lo = f.u + lo, u_hi = f.u + hi;
  Best best;
  index.ForEach(static_cast<int>(std::floor(u_lo)), static_cast<int>(std::ceil(u_hi)),
                f.v - tol, f.v + tol, [&](int j) {
                  const Feature& g = to.features[j];
                  if (g.u < u_lo || g.u > u_hi || std::abs(g.v - f.v) > tol) return;
                  best.Offer(j, DescriptorDistance(d, to.descriptors[j]));
                });
  return best;
}

// Block matching along row v of `to`: SAD between `ref` and the descriptor at
// every integer u in [u_lo, u_hi] (clamped to the descriptor's support).
struct RowSearch {
  int best_u = -1;
  std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
  // Least SAD more than 1 px from best_u (distinctiveness test).
  std::uint32_t second = std::numeric_limits<std::uint32_t>::max();
  double subpixel = 0.0;  // parabola vertex offset from best_u, [-0.5, 0.5]
  bool interior = false;  // best_u has a neighbour on both sides
};

RowSearch DenseRow(const Descriptor& ref, const ImageFeatures& to, int v, int u_lo, int u_hi,
                   std::vector<std::uint32_t>* costs) {
  const int r = kDescriptorRadiusPx;
  RowSearch s;
  u_lo = std::max(u_lo, r);
  u_hi = std::min(u_hi, to.width - 1 - r);
  if (u_hi - u_lo < 2 || v < r || v >= to.height - r) return s;
  DescriptorDistancesAlongRow(ref, to.du, to.dv, v, u_lo, u_hi, costs);
  for (int u = u_lo; u <= u_hi; ++u) {
    const std::uint32_t c = (*costs)[u - u_lo];
    if (c < s.best) {
      s.best = c;
      s.best_u = u;
    }
  }
  for (int u = u_lo; u <= u_hi; ++u) {
    if (std::abs(u - s.best_u) > 1) s.second = std::min(s.second, (*costs)[u - u_lo]);
  }
  s.interior = s.best_u > u_lo && s.best_u < u_hi;
  if (s.interior) {
    const int k = s.best_u - u_lo;
    s.subpixel = internal::ParabolaVertex((*costs)[k - 1], (*costs)[k], (*costs)[k + 1]);
  }
  return s;
}

bool Distinct(std::uint32_t best, std::uint32_t second, double ratio) {
  return ratio <= 1.0 || second == std::numeric_limits<std::uint32_t>::max() ||
         static_cast<double>(second) >= ratio * static_cast<double>(best);
}

// The neighbour check of the dense mode (StereoMatchOptions::neighbour_check_px,
// neighbour_diagonals, neighbour_full_range): true when the left patch at each
// offset finds its least SAD in R within 1 px of the column implied by the
// feature's disparity (left (u, v) matched at right column ur). False also when
// a neighbour lies outside the descriptor's support.
bool NeighboursAgree(const ImageFeatures& L, const ImageFeatures& R, int u, int v, int ur, int d_lo,
                     int d_hi, const StereoMatchOptions& o, std::vector<std::uint32_t>* costs) {
  const int n = o.neighbour_check_px;
  const int offsets[8][2] = {{-n, 0}, {n, 0}, {0, -n}, {0, n}, {-n, -n}, {n, -n}, {-n, n}, {n, n}};
  const int count = o.neighbour_diagonals ? 8 : 4;
  for (int k = 0; k < count; ++k) {
    const int un = u + offsets[k][0], vn = v + offsets[k][1];
    const int ur_n = ur + offsets[k][0];
    if (un < kDescriptorRadiusPx || un >= L.width - kDescriptorRadiusPx || vn < kDescriptorRadiusPx ||
        vn >= L.height - kDescriptorRadiusPx) {
      return false;
    }
    const Descriptor dn = DescriptorAt(L.du, L.dv, un, vn);
    const RowSearch nb = o.neighbour_full_range ? DenseRow(dn, R, vn, un - d_hi, un - d_lo, costs)
                                                : DenseRow(dn, R, vn, ur_n - 3, ur_n + 3, costs);
    if (nb.best_u < 0 || std::abs(nb.best_u - ur_n) > 1) return false;
  }
  return true;
}

// Sobel images of `r` half a row down: row v holds the mean of rows v and v + 1
// (the last row is kept), as the descriptors' source for rows v + 0.5.
ImageFeatures HalfRowShifted(const ImageFeatures& r) {
  ImageFeatures h;
  h.width = r.width;
  h.height = r.height;
  const auto shift = [](const cv::Mat& in, cv::Mat* out) {
    cv::Mat next = in.clone();
    in.rowRange(1, in.rows).copyTo(next.rowRange(0, in.rows - 1));
    cv::addWeighted(in, 0.5, next, 0.5, 0.0, *out);
  };
  shift(r.du, &h.du);
  shift(r.dv, &h.dv);
  return h;
}

// The row-shift check (StereoMatchOptions::row_shift_check_px): the left
// descriptor searched over [u_lo, u_hi] on rows v - 0.5 and v + 0.5 of R
// (half: HalfRowShifted(R)) finds its least SAD within tol px of column ur.
bool StableAcrossRows(const Descriptor& ref, const ImageFeatures& half, int v, int u_lo, int u_hi,
                      int ur, int tol, std::vector<std::uint32_t>* costs) {
  for (const int row : {v - 1, v}) {  // rows v - 0.5 and v + 0.5
    const RowSearch s = DenseRow(ref, half, row, u_lo, u_hi, costs);
    if (s.best_u < 0 || std::abs(s.best_u - ur) > tol) return false;
  }
  return true;
}

// The dense mode of MatchStereo (see StereoMatchOptions::Search).
std::vector<StereoMatch> MatchStereoDense(const StereoFeatures& features,
                                          const StereoMatchOptions& o) {
  const ImageFeatures& L = features.left;
  const ImageFeatures& R = features.right;
  std::vector<StereoMatch> out;
  std::vector<std::uint32_t> costs;
  const int d_lo = static_cast<int>(std::ceil(o.min_disparity_px));
  const int d_hi = static_cast<int>(std::floor(o.max_disparity_px));
  const ImageFeatures half = o.row_shift_check_px > 0 ? HalfRowShifted(R) : ImageFeatures{};
  for (int i = 0; i < static_cast<int>(L.features.size()); ++i) {
    const Feature& f = L.features[i];
    const RowSearch fwd = DenseRow(L.descriptors[i], R, f.v, f.u - d_hi, f.u - d_lo, &costs);
    if (!fwd.interior || fwd.best > static_cast<std::uint32_t>(o.max_distance)) continue;
    if (!Distinct(fwd.best, fwd.second, o.min_ratio)) continue;
    if (o.left_right_check) {
      const Descriptor back_ref = DescriptorAt(R.du, R.dv, fwd.best_u, f.v);
      const RowSearch back =
          DenseRow(back_ref, L, f.v, fwd.best_u + d_lo, fwd.best_u + d_hi, &costs);
      if (back.best_u < 0 || std::abs(back.best_u - f.u) > o.left_right_tolerance_px) continue;
    }
    if (o.neighbour_check_px > 0 && !NeighboursAgree(L, R, f.u, f.v, fwd.best_u, d_lo, d_hi, o, &costs)) {
      continue;
    }
    if (o.row_shift_check_px > 0 &&
        !StableAcrossRows(L.descriptors[i], half, f.v, f.u - d_hi, f.u - d_lo, fwd.best_u,
                          o.row_shift_check_px, &costs)) {
      continue;
    }
    const double ur = fwd.best_u + (o.subpixel ? fwd.subpixel : 0.0);
    const double d = f.u - ur;
    if (d < o.min_disparity_px || d > o.max_disparity_px) continue;
    StereoMatch m;
    m.left_index = i;
    m.right_index = -1;
    m.uv_left = f.uv;
    m.disparity_px = d;
    m.uv_right = Eigen::Vector2d(f.uv.x() - d, f.uv.y());
    m.distance = static_cast<int>(fwd.best);
    out.push_back(m);
  }
  return out;
}

}  // namespace

std::vector<StereoMatch> MatchStereo(const StereoFeatures& features,
                                     const StereoMatchOptions& options) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
  const ImageFeatures& L = features.left;
  const ImageFeatures& R = features.right;
  std::vector<StereoMatch> out;
  if (L.features.empty()) return out;
  if (options.search == StereoMatchOptions::Search::kDense) return MatchStereoDense(features, options);
  if (R.features.empty()) return out;
  const int tol = options.row_tolerance_px;
  // Cells one row high and 32 px wide: a row search touches few features.
  const GridIndex right_index(R, 32, 1);
  const GridIndex left_index(L, 32, 1);
  out.reserve(L.features.size());
  for (int i = 0; i < static_cast<int>(L.features.size()); ++i) {
    const Best b = SearchRow(L, i, R, right_index, tol, -options.max_disparity_px,
                             -options.min_disparity_px);
    if (b.index < 0 || b.distance > static_cast<std::uint32_t>(options.max_distance)) continue;
    if (options.min_ratio > 1.0 && b.second != std::numeric_limits<std::uint32_t>::max() &&
        static_cast<double>(b.second) < options.min_ratio * b.distance) {
      continue;
    }
    if (options.left_right_check) {
      const Best back = SearchRow(R, b.index, L, left_index, tol, options.min_disparity_px,
                                  options.max_disparity_px);
      if (back.index != i) continue;
    }
    const Feature& fl = L.features[i];
    const Feature& fr = R.features[b.index];
    // Right position on the left feature's row (rectified: the true match lies on
    // it), refined around the matched right feature's column.
    double ur = fr.u, vr = fl.v;
    if (options.subpixel) {
      if (!internal::RefineMatch(L.descriptors[i], R, fr.u, fl.v, 2, 0, options.max_distance, &ur, &vr)) continue;
    }
    const double d = fl.u - ur;
    if (d < options.min_disparity_px || d > options.max_disparity_px) continue;
    StereoMatch m;
    m.left_index = i;
    m.right_index = b.index;
    m.uv_left = fl.uv;
    m.disparity_px = d;
    m.uv_right = Eigen::Vector2d(fl.uv.x() - d, fl.uv.y());
    m.distance = static_cast<int>(b.distance);
    out.push_back(m);
  }
  return out;
}

}  // namespace asv::vision
