// Lucas-Kanade refinement of circular matches (see lk_refinement.h).
#include "lk_refinement.h"

#include <cmath>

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

cv::Point2f ToCv(const Eigen::Vector2d& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y())}; }

}  // namespace

Status LkRefinementOptions::Validate() const {
  if (window_px < 3 || window_px % 2 == 0) return Status::InvalidInput("lk: window_px must be odd and >= 3");
  if (max_iterations < 1 || !(epsilon_px > 0) || !(max_shift_px > 0) || !(max_row_error_px > 0)) {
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

void RefineQuadsLk(const LkImage& kf_left, const cv::Mat& kf_right, const LkImage& cur_left,
                   const cv::Mat& cur_right, const LkRefinementOptions& o, std::vector<QuadMatch>* quads) {
  ASV_CHECK(o.Validate().ok(), o.Validate().message());
  const std::size_t n = quads->size();
  if (n == 0) return;
  std::vector<cv::Point2f> start(n), right_prev(n), left_cur(n);
  for (std::size_t i = 0; i < n; ++i) {
    const QuadMatch& q = (*quads)[i];
    start[i] = ToCv(q.left_prev);
    right_prev[i] = ToCv(q.right_prev);
    left_cur[i] = ToCv(q.left_cur);
  }
  std::vector<bool> ok_rp, ok_lc, ok_rc;
  Track(kf_left, kf_right, start, &right_prev, o, &ok_rp);
  Track(kf_left, cur_left.image, start, &left_cur, o, &ok_lc);
  std::vector<cv::Point2f> right_cur(n);
  for (std::size_t i = 0; i < n; ++i) {
    const QuadMatch& q = (*quads)[i];
    // The current right guess keeps the descriptor disparity from the refined left.
    right_cur[i] = cv::Point2f(left_cur[i].x - static_cast<float>(q.disparity_cur_px), left_cur[i].y);
  }
  Track(cur_left, cur_right, left_cur, &right_cur, o, &ok_rc);
  std::size_t w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok_rp[i] || !ok_lc[i] || !ok_rc[i]) continue;
    if (std::abs(right_prev[i].y - start[i].y) > o.max_row_error_px ||
        std::abs(right_cur[i].y - left_cur[i].y) > o.max_row_error_px) {
      continue;
    }
    QuadMatch q = (*quads)[i];
    q.disparity_prev_px = q.left_prev.x() - right_prev[i].x;
    q.right_prev = Eigen::Vector2d(right_prev[i].x, q.left_prev.y());
    q.left_cur = Eigen::Vector2d(left_cur[i].x, left_cur[i].y);
    q.disparity_cur_px = left_cur[i].x - right_cur[i].x;
    q.right_cur = Eigen::Vector2d(right_cur[i].x, left_cur[i].y);
    if (q.disparity_prev_px <= 0.0 || q.disparity_cur_px <= 0.0) continue;
    (*quads)[w++] = q;
  }
  quads->resize(w);
}

}  // namespace asv::vision
