// Circular matching over four images and wide-baseline descriptor matching
// (paper Sec. 1.3; libviso2 / StereoScan, ref. [6]).
#include "asv/vision/circular_matcher.h"

#include <cmath>

#include "stereo_matcher_internal.h"

namespace asv::vision {

using internal::Best;
using internal::GridIndex;

Status CircularMatchOptions::Validate() const {
  if (row_tolerance_px < 0 || row_tolerance_px > 4) {
    return Status::InvalidInput("CircularMatchOptions.row_tolerance_px must be in [0, 4]");
  }
  if (!(min_disparity_px >= 0.0) || !(max_disparity_px > min_disparity_px)) {
    return Status::InvalidInput("CircularMatchOptions: need 0 <= min_disparity_px < max_disparity_px");
  }
  if (search_radius_u_px < 1 || search_radius_v_px < 1 || max_distance <= 0 ||
      !(closure_tolerance_px >= 0.0) || !prior_flow_px.allFinite()) {
    return Status::InvalidInput("CircularMatchOptions: radii >= 1, max_distance > 0, tolerance >= 0");
  }
  return Status::Ok();
}

Status DescriptorMatchOptions::Validate() const {
  if (max_distance <= 0 || !(min_ratio >= 1.0)) {
    return Status::InvalidInput("DescriptorMatchOptions: max_distance > 0 and min_ratio >= 1 required");
  }
  return Status::Ok();
}

namespace {

// Best feature of `to` inside the window [u + u_lo, u + u_hi] x [v + v_lo, v + v_hi]
// around feature i of `from`; -1 when none or above max_distance.
int SearchWindow(const ImageFeatures& from, int i, const ImageFeatures& to, const GridIndex& index,
                 double u_lo, double u_hi, double v_lo, double v_hi, int max_distance,
                 std::uint32_t* distance) {
  const Feature& f = from.features[i];
  const Descriptor& d = from.descriptors[i];
  // Integer pixels inside the window: [ceil(lo), floor(hi)] on each axis.
  const int u0 = static_cast<int>(std::ceil(f.u + u_lo)), u1 = static_cast<int>(std::floor(f.u + u_hi));
  const int v0 = static_cast<int>(std::ceil(f.v + v_lo)), v1 = static_cast<int>(std::floor(f.v + v_hi));
  Best best;
  if (u0 > u1 || v0 > v1) return -1;
  index.ForEachIn(u0, u1, v0, v1, [&](int j) { best.Offer(j, DescriptorDistance(d, to.descriptors[j])); });
  if (best.index < 0 || best.distance > static_cast<std::uint32_t>(max_distance)) return -1;
  *distance = best.distance;
  return best.index;
}

}  // namespace

std::vector<QuadMatch> MatchCircular(const StereoFeatures& prev, const StereoFeatures& cur,
                                     const CircularMatchOptions& o,
                                     const FlowPrediction* pred) {
  ASV_CHECK(o.Validate().ok(), o.Validate().message());
  if (pred != nullptr) {
    ASV_CHECK(pred->flow_left_px.size() == prev.left.features.size() &&
                  pred->flow_right_px.size() == prev.left.features.size() && pred->radius_px >= 1,
              "MatchCircular: the prediction needs one flow per prev-left feature");
  }
  std::vector<QuadMatch> out;
  if (prev.left.features.empty() || prev.right.features.empty() || cur.left.features.empty() ||
      cur.right.features.empty()) {
    return out;
  }
  const int tol = o.row_tolerance_px;
  const double ru = pred ? pred->radius_px : o.search_radius_u_px;
  const double rv = pred ? pred->radius_px : o.search_radius_v_px;
  // Stereo legs search one-row-high cells; temporal legs square cells.
  const GridIndex idx_prev_right(prev.right, 32, 1);
  const GridIndex idx_cur_left_rows(cur.left, 32, 1);
  const GridIndex idx_cur_right(cur.right, 32, 32);
  const GridIndex idx_prev_left(prev.left, 32, 32);

  // Leg results are cached: many circles share a leg.
  std::vector<int> cache_cr_cl(cur.right.features.size(), -2);
  std::vector<std::uint32_t> cache_cr_cl_d(cur.right.features.size(), 0);
  out.reserve(prev.left.features.size() / 2);
  for (int i = 0; i < static_cast<int>(prev.left.features.size()); ++i) {
    std::uint32_t d1 = 0, d2 = 0, d3 = 0, d4 = 0;
    // 1. prev-left -> prev-right: same row band, disparity range.
    const int j = SearchWindow(prev.left, i, prev.right, idx_prev_right, -o.max_disparity_px,
                               -o.min_disparity_px, -tol, tol, o.max_distance, &d1);
    if (j < 0) continue;
    // Expected flow of this point in the left and the right image.
    const Eigen::Vector2d flow_l = pred ? pred->flow_left_px[i] : o.prior_flow_px;
    const Eigen::Vector2d flow_r = pred ? pred->flow_right_px[i] : o.prior_flow_px;
    // 2. prev-right -> cur-right: motion window around the prior flow.
    const int k = SearchWindow(prev.right, j, cur.right, idx_cur_right, flow_r.x() - ru, flow_r.x() + ru,
                               flow_r.y() - rv, flow_r.y() + rv, o.max_distance, &d2);
    if (k < 0) continue;
    // 3. cur-right -> cur-left: same row band, u_left = u_right + d.
    if (cache_cr_cl[k] == -2) {
      cache_cr_cl[k] = SearchWindow(cur.right, k, cur.left, idx_cur_left_rows, o.min_disparity_px,
                                    o.max_disparity_px, -tol, tol, o.max_distance,
                                    &cache_cr_cl_d[k]);
    }
    const int l = cache_cr_cl[k];
    if (l < 0) continue;
    d3 = cache_cr_cl_d[k];
    // 4. cur-left -> prev-left: back through the motion window.
    const int m = SearchWindow(cur.left, l, prev.left, idx_prev_left, -flow_l.x() - ru, -flow_l.x() + ru,
                               -flow_l.y() - rv, -flow_l.y() + rv, o.max_distance, &d4);
    if (m < 0) continue;
    if (m != i && (prev.left.features[m].uv - prev.left.features[i].uv).norm() >
                      o.closure_tolerance_px) {
      continue;
    }

    const Feature& fl0 = prev.left.features[i];
    const Feature& fr0 = prev.right.features[j];
    const Feature& fl1 = cur.left.features[l];
    const Feature& fr1 = cur.right.features[k];
    const Descriptor& dl0 = prev.left.descriptors[i];
    // Integer-pixel positions of the patch of fl0 in the other three images.
    double ur0 = fr0.u, vr0 = fl0.v, ul1 = fl1.u, vl1 = fl1.v, ur1 = fr1.u, vr1 = fl1.v;
    if (o.subpixel) {
      // prev-right on prev-left's row; cur-left in 2D; cur-right on cur-left's row,
      // matched against cur-left's own patch.
      if (!internal::RefineMatch(dl0, prev.right, fr0.u, fl0.v, 2, 0, o.max_distance, &ur0, &vr0)) continue;
      if (!internal::RefineMatch(dl0, cur.left, fl1.u, fl1.v, 2, 2, o.max_distance, &ul1, &vl1)) continue;
      if (!internal::RefineMatch(cur.left.descriptors[l], cur.right, fr1.u, fl1.v, 2, 0, o.max_distance, &ur1,
                                 &vr1)) {
        continue;
      }
    }
    QuadMatch q;
    q.index_left_prev = i;
    q.index_right_prev = j;
    q.index_left_cur = l;
    q.index_right_cur = k;
    q.left_prev = fl0.uv;
    q.disparity_prev_px = fl0.u - ur0;
    q.right_prev = Eigen::Vector2d(fl0.uv.x() - q.disparity_prev_px, fl0.uv.y());
    // Subpixel offset of fl0 from its integer pixel carries over to cur-left.
    const Eigen::Vector2d frac = fl0.uv - Eigen::Vector2d(fl0.u, fl0.v);
    q.left_cur = Eigen::Vector2d(ul1, vl1) + frac;
    q.disparity_cur_px = fl1.u - ur1;
    q.right_cur = Eigen::Vector2d(q.left_cur.x() - q.disparity_cur_px, q.left_cur.y());
    if (q.disparity_prev_px < o.min_disparity_px || q.disparity_prev_px > o.max_disparity_px ||
        q.disparity_cur_px < o.min_disparity_px || q.disparity_cur_px > o.max_disparity_px) {
      continue;
    }
    q.distance = static_cast<int>(d1 + d2 + d3 + d4);
    out.push_back(q);
  }
  return out;
}

std::vector<FeatureMatch> MatchDescriptors(const ImageFeatures& a, const ImageFeatures& b,
                                           const DescriptorMatchOptions& o) {
  ASV_CHECK(o.Validate().ok(), o.Validate().message());
  std::vector<FeatureMatch> out;
  const int na = static_cast<int>(a.features.size()), nb = static_cast<int>(b.features.size());
  if (na == 0 || nb == 0) return out;
  // Best of b for each a, and best of a for each b (for the mutual check).
  std::vector<Best> ab(na), ba(nb);
  for (int i = 0; i < na; ++i) {
    for (int j = 0; j < nb; ++j) {
      const std::uint32_t d = DescriptorDistance(a.descriptors[i], b.descriptors[j]);
      ab[i].Offer(j, d);
      ba[j].Offer(i, d);
    }
  }
  for (int i = 0; i < na; ++i) {
    const Best& m = ab[i];
    if (m.index < 0 || m.distance > static_cast<std::uint32_t>(o.max_distance)) continue;
    if (m.second != std::numeric_limits<std::uint32_t>::max() &&
        static_cast<double>(m.second) < o.min_ratio * m.distance) {
      continue;
    }
    if (o.mutual && ba[m.index].index != i) continue;
    FeatureMatch f;
    f.index_a = i;
    f.index_b = m.index;
    f.uv_a = a.features[i].uv;
    f.uv_b = b.features[m.index].uv;
    f.distance = static_cast<int>(m.distance);
    out.push_back(f);
  }
  return out;
}

}  // namespace asv::vision
