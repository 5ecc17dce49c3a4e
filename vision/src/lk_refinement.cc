// Lucas-Kanade refinement of circular matches (see lk_refinement.h).
#include "lk_refinement.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/video/tracking.hpp>

namespace asv::vision {
namespace {

// Tracks pts from `from` into `to` starting at `guess`; ok[i] false on failure
// or when the result moved more than max_shift from the guess.
void Track(const LkImage& from, const cv::Mat& to, const std::vector<cv::Point2f>& pts,
           std::vector<cv::Point2f>* guess, const LkRefinementOptions& o, std::vector<bool>* ok) {
  ok->assign(pts.size(), false);
  if (pts.empty()) return;
  const std::vector<cv::Point2f> initial = *guess;
  std::vector<unsigned char> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(from.pyramid, to, pts, *guess, status, err, cv::Size(o.window_px, o.window_px), 0,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, o.max_iterations,
                                            o.epsilon_px),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const cv::Point2f d = (*guess)[i] - initial[i];
    (*ok)[i] = status[i] != 0 && std::hypot(d.x, d.y) <= o.max_shift_px;
  }
}

// The window rows y - h .. y + h of `m` at fractional row y (each blended from
// its two nearest integer rows) over the integer columns [c0, c0 + len).
// Precondition: rows floor(y) - h .. floor(y) + h + 1 and the columns exist.
void BlendRows(const cv::Mat& m, float y, int h, int c0, int len, std::vector<float>* out) {
  const int y0 = static_cast<int>(std::floor(y));
  const float a = y - static_cast<float>(y0);
  out->resize(static_cast<std::size_t>((2 * h + 1) * len));
  float* o = out->data();
  for (int r = -h; r <= h; ++r) {
    const std::uint8_t* p0 = m.ptr<std::uint8_t>(y0 + r) + c0;
    const std::uint8_t* p1 = m.ptr<std::uint8_t>(y0 + r + 1) + c0;
    for (int c = 0; c < len; ++c) *o++ = (1.0f - a) * p0[c] + a * p1[c];
  }
}

// Samples (1 - a) row[i] + a row[i + 1] for i = i0 .. i0 + n - 1 (one
// fractional offset for the whole window row: the loop vectorises).
inline void Interpolate(const float* row, int i0, float a, int n, float* out) {
  const float b = 1.0f - a;
  for (int c = 0; c < n; ++c) out[c] = b * row[i0 + c] + a * row[i0 + c + 1];
}

// 1D Lucas-Kanade (inverse compositional): the window around p in `from`
// along row p.y of `to`, from column *u_to. False when a window would leave
// the image, the window has no horizontal gradient, or the result is more
// than max_shift_px from the start.
// Working buffers of TrackAlongRow, reused across calls (sized on first use).
struct RowTrackScratch {
  std::vector<float> src, dst, t, tx, row;
};

bool TrackAlongRow(const cv::Mat& from, const cv::Mat& to, cv::Point2f p, float* u_to,
                   const LkRefinementOptions& o, RowTrackScratch* scratch) {
  const int h = o.window_px / 2, n = 2 * h + 1;
  const int reach = static_cast<int>(std::ceil(o.max_shift_px)) + 2;  // search slack, pixels
  const float u0 = *u_to;
  const int y0 = static_cast<int>(std::floor(p.y));
  const int px = static_cast<int>(std::floor(p.x));
  const int cf = px - h - 2, lf = 2 * h + 5;
  const int ct = static_cast<int>(std::floor(u0)) - h - reach - 1, lt = 2 * h + 2 * reach + 4;
  if (y0 - h < 0 || y0 + h + 1 >= from.rows || cf < 0 || cf + lf > from.cols || ct < 0 ||
      ct + lt > to.cols) {
    return false;
  }
  std::vector<float>& src = scratch->src;
  std::vector<float>& dst = scratch->dst;
  BlendRows(from, p.y, h, cf, lf, &src);
  BlendRows(to, p.y, h, ct, lt, &dst);
  // Template rows at p.x - h - 1 .. p.x + h + 1 (one extra sample each side
  // for the central-difference gradient).
  std::vector<float>& t = scratch->t;
  std::vector<float>& tx = scratch->tx;
  std::vector<float>& row = scratch->row;
  t.resize(static_cast<std::size_t>(n * n));
  tx.resize(t.size());
  row.resize(static_cast<std::size_t>(n + 2));
  const float ax = p.x - static_cast<float>(px);
  double hessian = 0.0;
  for (int r = 0; r < n; ++r) {
    Interpolate(src.data() + r * lf, 1, ax, n + 2, row.data());  // column px - h - 1 is src index 1
    for (int c = 0; c < n; ++c) {
      t[r * n + c] = row[c + 1];
      tx[r * n + c] = 0.5f * (row[c + 2] - row[c]);
      hessian += static_cast<double>(tx[r * n + c]) * tx[r * n + c];
    }
  }
  if (!(hessian > 1e-6)) return false;
  float u = u0;
  for (int it = 0; it < o.max_iterations; ++it) {
    if (std::abs(u - u0) > static_cast<float>(reach - 1)) return false;
    const int ui = static_cast<int>(std::floor(u));
    const float au = u - static_cast<float>(ui);
    double e = 0.0;
    for (int r = 0; r < n; ++r) {
      Interpolate(dst.data() + r * lt, ui - h - ct, au, n, row.data());
      float er = 0.0f;
      for (int c = 0; c < n; ++c) er += tx[r * n + c] * (row[c] - t[r * n + c]);
      e += er;
    }
    const float du = static_cast<float>(e / hessian);
    u -= du;
    if (std::abs(du) < o.epsilon_px) break;
  }
  if (!(std::abs(u - u0) <= o.max_shift_px)) return false;
  *u_to = u;
  return true;
}

cv::Point2f ToCv(const Eigen::Vector2d& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y())}; }

}  // namespace

Status LkRefinementOptions::Validate() const {
  if (window_px < 3 || window_px % 2 == 0) return Status::InvalidInput("lk: window_px must be odd and >= 3");
  if (max_iterations < 1 || !(epsilon_px > 0) || !(max_shift_px > 0)) {
    return Status::InvalidInput("lk: iterations >= 1 and positive tolerances required");
  }
  return Status::Ok();
}

LkImage MakeLkImage(const cv::Mat& grey, const LkRefinementOptions& o) {
  LkImage out;
  out.image = grey;
  cv::buildOpticalFlowPyramid(grey, out.pyramid, cv::Size(o.window_px, o.window_px), 0, true);
  return out;
}

void RefineQuadsLk(const LkImage& kf_left, const cv::Mat& kf_right, const cv::Mat& cur_left,
                   const cv::Mat& cur_right, const LkRefinementOptions& o, std::vector<QuadMatch>* quads) {
  ASV_CHECK(o.Validate().ok(), o.Validate().message());
  const std::size_t n = quads->size();
  if (n == 0) return;
  std::vector<cv::Point2f> start(n), left_cur(n);
  for (std::size_t i = 0; i < n; ++i) {
    start[i] = ToCv((*quads)[i].left_prev);
    left_cur[i] = ToCv((*quads)[i].left_cur);
  }
  std::vector<bool> ok_lc;
  Track(kf_left, cur_left, start, &left_cur, o, &ok_lc);
  RowTrackScratch scratch;
  std::size_t w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok_lc[i]) continue;
    QuadMatch q = (*quads)[i];
    // The current right guess keeps the descriptor disparity from the refined left.
    float u_rp = static_cast<float>(q.right_prev.x());
    float u_rc = left_cur[i].x - static_cast<float>(q.disparity_cur_px);
    if (!TrackAlongRow(kf_left.image, kf_right, start[i], &u_rp, o, &scratch) ||
        !TrackAlongRow(cur_left, cur_right, left_cur[i], &u_rc, o, &scratch)) {
      continue;
    }
    q.disparity_prev_px = q.left_prev.x() - u_rp;
    q.right_prev = Eigen::Vector2d(u_rp, q.left_prev.y());
    q.left_cur = Eigen::Vector2d(left_cur[i].x, left_cur[i].y);
    q.disparity_cur_px = left_cur[i].x - u_rc;
    q.right_cur = Eigen::Vector2d(u_rc, left_cur[i].y);
    if (q.disparity_prev_px <= 0.0 || q.disparity_cur_px <= 0.0) continue;
    (*quads)[w++] = q;
  }
  quads->resize(w);
}

}  // namespace asv::vision
