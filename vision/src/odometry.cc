// Keyframe-based stereo odometry with relocalisation (see odometry.h).
#include "asv/vision/odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "asv/vision/triangulation.h"
#include "lk_refinement.h"

namespace asv::vision {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Median of the components (x and y separately) of `v`; zero when empty.
Eigen::Vector2d MedianFlow(std::vector<Eigen::Vector2d> v) {
  if (v.empty()) return Eigen::Vector2d::Zero();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  const double x = mid->x();
  std::nth_element(v.begin(), mid, v.end(), [](const auto& a, const auto& b) { return a.y() < b.y(); });
  return {x, mid->y()};
}

}  // namespace

struct StereoOdometry::Keyframe {
  int id = -1;
  StereoFeatures features;
  // points_C[i]: the triangulated point of left feature i (frame C of the
  // keyframe), nullopt when feature i has no stereo match.
  std::vector<std::optional<Eigen::Vector3d>> points_C;
  int num_points = 0;
  // True when points_C comes from a whole-image stereo matching; false when
  // only the inlier tracks' features have a point
  // (OdometryOptions::keyframe_points_from_tracks). Relocalisation completes
  // them (a stereo pass over the stored features) before it matches.
  bool whole_image_points = false;
  // The keyframe's own images (copies) for the LK refinement; empty without it.
  LkImage left_lk;
  cv::Mat right;
};

// Keyframes of the sliding-window refinement (see OdometryOptions::window_*).
struct StereoOdometry::Window {
  struct Entry {
    int keyframe_id = -1;
    // The keyframe's pose as passed on: maps the window's first keyframe's
    // camera (W) into this keyframe's camera.
    Transform T_Ck_W = Transform::Identity();
    // Observations (left, right pixels) of keyframe features on inlier tracks.
    std::unordered_map<int, std::pair<Eigen::Vector2d, Eigen::Vector2d>> obs;
    // Feature of this keyframe -> the feature of the previous keyframe it was tracked from.
    std::unordered_map<int, int> link_to_prev;
  };
  std::deque<Entry> entries;

  void Reset(int keyframe_id) {
    entries.clear();
    entries.push_back(Entry{});
    entries.back().keyframe_id = keyframe_id;
  }
};

Status OdometryOptions::Validate() const {
  ASV_RETURN_IF_ERROR(features.Validate());
  ASV_RETURN_IF_ERROR(stereo.Validate());
  ASV_RETURN_IF_ERROR(circular.Validate());
  ASV_RETURN_IF_ERROR(reloc_matching.Validate());
  ASV_RETURN_IF_ERROR(egomotion.Validate());
  if (!(disparity_sigma_px > 0)) return Status::InvalidInput("odometry: disparity_sigma_px must be > 0");
  if (!(min_disparity_px > 0)) return Status::InvalidInput("odometry: min_disparity_px must be > 0");
  if (keyframe_min_inliers < 0 || keyframe_max_frames < 1 || !(keyframe_max_rotation_deg > 0)) {
    return Status::InvalidInput(
        "odometry: keyframe_min_inliers >= 0, keyframe_max_frames >= 1 and keyframe_max_rotation_deg > 0");
  }
  if (predicted_radius_growth_px < 0 || !(gate_m_per_frame > 0) || !(gate_deg_per_frame > 0)) {
    return Status::InvalidInput("odometry: predicted_radius_growth_px >= 0 and gates > 0 required");
  }
  if (predicted_radius_px < 1) return Status::InvalidInput("odometry: predicted_radius_px must be >= 1");
  if (reloc_min_inliers < 3) return Status::InvalidInput("odometry: reloc_min_inliers must be >= 3");
  ASV_RETURN_IF_ERROR(window.Validate());
  if (window_keyframes < 2 || !(window_max_correction_m > 0) || !(window_max_correction_deg > 0)) {
    return Status::InvalidInput("odometry: window_keyframes >= 2 and window corrections > 0 required");
  }
  return Status::Ok();
}

const char* ToString(OdometryMode m) {
  switch (m) {
    case OdometryMode::kInitialised: return "initialised";
    case OdometryMode::kTracked: return "tracked";
    case OdometryMode::kRelocalised: return "relocalised";
    case OdometryMode::kReinitialised: return "reinitialised";
    case OdometryMode::kLost: return "lost";
  }
  return "unknown";
}

StereoOdometry::StereoOdometry(const StereoRig& rig, const OdometryOptions& options)
    : rig_(rig), options_(options), window_(std::make_unique<Window>()) {
  ASV_CHECK(rig.Validate().ok(), rig.Validate().message());
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
}
StereoOdometry::~StereoOdometry() = default;
StereoOdometry::StereoOdometry(StereoOdometry&&) noexcept = default;
StereoOdometry& StereoOdometry::operator=(StereoOdometry&&) noexcept = default;

bool StereoOdometry::has_keyframe() const { return keyframe_ != nullptr; }

void StereoOdometry::DropKeyframe() {
  keyframe_.reset();
  frames_since_keyframe_ = 0;
  last_T_C_Ckf_.reset();
  delta_T_Ccur_Cprev_ = Transform::Identity();
  frames_since_usable_ = 0;
  have_velocity_ = false;
  reinitialised_last_frame_ = false;
}

Result<OdometryStep> StereoOdometry::Process(const cv::Mat& left, const cv::Mat& right) {
  const auto t_start = Clock::now();
  OdometryStep step;
  if (left.empty() || right.empty() || left.type() != CV_8UC1 || right.type() != CV_8UC1 ||
      left.cols != rig_.camera.width || left.rows != rig_.camera.height ||
      right.size() != left.size()) {
    return Status::InvalidInput("odometry: images must be CV_8UC1 of the rig's size");
  }
  auto feats_or = ExtractStereoFeatures(left, right, options_.features);
  if (!feats_or.ok()) return feats_or.status();
  StereoFeatures& cur = feats_or.value();
  step.num_features_left = static_cast<int>(cur.left.features.size());
  step.timings.features_ms = MsSince(t_start);

  // Stereo matches of the current frame, computed only when needed (keyframe,
  // relocalisation).
  std::vector<std::optional<Eigen::Vector3d>> cur_points;
  std::vector<Eigen::Vector2d> cur_right;
  bool have_cur_points = false;
  bool cur_points_whole_image = false;
  int cur_num_points = 0;
  auto compute_cur_points = [&] {
    if (have_cur_points) return;
    cur_points_whole_image = true;
    const auto t0 = Clock::now();
    const std::vector<StereoMatch> sm = MatchStereo(cur, options_.stereo);
    cur_points.assign(cur.left.features.size(), std::nullopt);
    cur_right.assign(cur.left.features.size(), Eigen::Vector2d::Zero());
    for (const StereoMatch& m : sm) {
      const auto tp = TriangulateRectified(rig_, m.uv_left, m.disparity_px, options_.disparity_sigma_px,
                                           options_.min_disparity_px);
      if (!tp) continue;
      cur_points[m.left_index] = tp->p_C0;
      cur_right[m.left_index] = m.uv_right;
      ++cur_num_points;
    }
    have_cur_points = true;
    step.timings.matching_ms += MsSince(t0);
  };
  const LkRefinementOptions lk_options;
  std::optional<LkImage> cur_lk;
  auto get_cur_lk = [&]() -> const LkImage& {
    if (!cur_lk) cur_lk = MakeLkImage(left, lk_options);
    return *cur_lk;
  };
  auto make_keyframe = [&] {
    compute_cur_points();
    auto kf = std::make_unique<Keyframe>();
    if (options_.refine_lk) {
      // The pyramid holds its own (bordered) copy of the image; the images are
      // copied because the caller may reuse its buffers for the next frame.
      kf->left_lk = get_cur_lk();
      kf->left_lk.image = left.clone();
      kf->right = right.clone();
    }
    kf->id = next_keyframe_id_++;
    kf->features = std::move(cur);
    kf->points_C = std::move(cur_points);
    kf->num_points = cur_num_points;
    kf->whole_image_points = cur_points_whole_image;
    keyframe_ = std::move(kf);
    frames_since_keyframe_ = 0;
    last_T_C_Ckf_ = Transform::Identity();
    step.new_keyframe = true;
    step.new_keyframe_id = keyframe_->id;
  };

  if (keyframe_ == nullptr) {
    compute_cur_points();
    if (cur_num_points >= options_.egomotion.min_inliers) {
      // The first keyframe's stereo points are this frame's output points.
      for (const auto& p : cur_points) {
        if (p) step.inlier_points_C.push_back(*p);
      }
      make_keyframe();
      window_->Reset(step.new_keyframe_id);
      step.mode = OdometryMode::kInitialised;
    } else {
      step.mode = OdometryMode::kLost;
    }
    step.timings.total_ms = MsSince(t_start);
    return step;
  }

  step.keyframe_id = keyframe_->id;
  // Constant-velocity prediction of this frame relative to the keyframe: the
  // last frame-to-frame motion repeated once per frame since the last usable one.
  Transform prior = last_T_C_Ckf_.value_or(Transform::Identity());
  for (int k = 0; k <= frames_since_usable_ && k < 30; ++k) prior = delta_T_Ccur_Cprev_ * prior;

  // 1. Circular matching against the keyframe, first around the predicted
  // flow, then (if that leaves too few inliers) in the wide window.
  std::vector<QuadMatch> quads;
  std::vector<MotionCorrespondence> corr;
  std::vector<int> corr_quad;
  // Rejects an estimate too far from the constant-velocity prediction (see
  // OdometryOptions::gate_m_per_frame); no gate before a velocity is known.
  const double n_pred = static_cast<double>(std::min(frames_since_usable_, 30) + 1);
  auto Gate = [&](EgomotionSummary* e) {
    if (!e->IsUsable() || !have_velocity_) return;
    const Transform d = prior.inverse() * e->T_C_Cref;
    const double dm = d.translation().norm(), ddeg = RadToDeg(RotationAngle(d));
    // Plus three standard deviations of the estimate itself (far points give
    // centimetre-level translation noise on the plant).
    const double sigma_m = std::sqrt(std::max(0.0, e->covariance.bottomRightCorner<3, 3>().trace()));
    const double sigma_deg = RadToDeg(std::sqrt(std::max(0.0, e->covariance.topLeftCorner<3, 3>().trace())));
    if (dm > n_pred * options_.gate_m_per_frame + 3.0 * sigma_m ||
        ddeg > n_pred * options_.gate_deg_per_frame + 3.0 * sigma_deg) {
      e->termination = EgomotionTermination::kTooFewInliers;
      e->message = fmt::format("{:.3f} m / {:.2f} deg from the constant-velocity prediction", dm, ddeg);
    }
  };
  auto track = [&](const FlowPrediction* pred) {
    auto t0 = Clock::now();
    quads = MatchCircular(keyframe_->features, cur, options_.circular, pred);
    if (options_.refine_lk && !keyframe_->right.empty()) {
      RefineQuadsLk(keyframe_->left_lk, keyframe_->right, get_cur_lk(), right, lk_options, &quads);
    }
    step.num_circular_matches = static_cast<int>(quads.size());
    corr.clear();
    corr_quad.clear();
    corr.reserve(quads.size());
    for (int i = 0; i < static_cast<int>(quads.size()); ++i) {
      const QuadMatch& q = quads[i];
      const auto tp = TriangulateRectified(rig_, q.left_prev, q.disparity_prev_px,
                                           options_.disparity_sigma_px, options_.min_disparity_px);
      if (!tp) continue;
      corr.push_back({tp->p_C0, q.left_cur, q.right_cur});
      corr_quad.push_back(i);
    }
    step.timings.matching_ms += MsSince(t0);
    t0 = Clock::now();
    step.egomotion = EstimateEgomotion(corr, rig_, options_.egomotion, &prior);
    Gate(&step.egomotion);
    step.timings.egomotion_ms += MsSince(t0);
  };
  bool tracked_with_prediction = false;
  if (options_.predict_flow) {
    const auto t0 = Clock::now();
    FlowPrediction pred;
    pred.radius_px = options_.predicted_radius_px +
                     options_.predicted_radius_growth_px * std::min(frames_since_usable_, 30);
    const std::size_t n = keyframe_->features.left.features.size();
    pred.flow_left_px.assign(n, Eigen::Vector2d::Zero());
    pred.flow_right_px.assign(n, Eigen::Vector2d::Zero());
    std::vector<bool> known(n, false);
    std::vector<Eigen::Vector2d> all_l, all_r;
    const PinholeCamera& cam = rig_.camera;
    const Eigen::Vector3d b(rig_.baseline_m, 0.0, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = keyframe_->points_C[i];
      if (!p) continue;
      const Eigen::Vector3d q = prior * *p;
      const auto l0 = cam.Project(*p), r0 = cam.Project(*p - b);
      const auto l1 = cam.Project(q), r1 = cam.Project(q - b);
      if (!l0 || !r0 || !l1 || !r1) continue;
      pred.flow_left_px[i] = *l1 - *l0;
      pred.flow_right_px[i] = *r1 - *r0;
      known[i] = true;
      all_l.push_back(pred.flow_left_px[i]);
      all_r.push_back(pred.flow_right_px[i]);
    }
    // Features without a stereo point are predicted as if at the median depth
    // of those with one (exact for the rotation, approximate for the parallax).
    std::vector<double> depths;
    for (const auto& p : keyframe_->points_C) {
      if (p) depths.push_back(p->z());
    }
    if (!depths.empty()) {
      std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
      const double z_med = depths[depths.size() / 2];
      for (std::size_t i = 0; i < n; ++i) {
        if (known[i]) continue;
        const Eigen::Vector3d p = cam.Backproject(keyframe_->features.left.features[i].uv, z_med);
        const Eigen::Vector3d q = prior * p;
        const auto l0 = cam.Project(p), r0 = cam.Project(p - b);
        const auto l1 = cam.Project(q), r1 = cam.Project(q - b);
        if (!l0 || !r0 || !l1 || !r1) continue;
        pred.flow_left_px[i] = *l1 - *l0;
        pred.flow_right_px[i] = *r1 - *r0;
        known[i] = true;
      }
    }
    const Eigen::Vector2d med_l = MedianFlow(all_l), med_r = MedianFlow(all_r);
    for (std::size_t i = 0; i < n; ++i) {
      if (known[i]) continue;
      pred.flow_left_px[i] = med_l;
      pred.flow_right_px[i] = med_r;
    }
    step.timings.matching_ms += MsSince(t0);
    track(&pred);
    tracked_with_prediction = step.egomotion.IsUsable();
  }
  if (!tracked_with_prediction) {
    const EgomotionSummary predicted = step.egomotion;
    const std::vector<QuadMatch> predicted_quads = quads;
    const std::vector<MotionCorrespondence> predicted_corr = corr;
    const std::vector<int> predicted_corr_quad = corr_quad;
    track(nullptr);
    // Keep the prediction's result when the wide window did no better.
    if (options_.predict_flow && predicted.IsUsable() &&
        (!step.egomotion.IsUsable() || step.egomotion.num_inliers <= predicted.num_inliers)) {
      step.egomotion = predicted;
      quads = predicted_quads;
      corr = predicted_corr;
      corr_quad = predicted_corr_quad;
      step.num_circular_matches = static_cast<int>(quads.size());
    }
  }

  if (step.egomotion.IsUsable()) {
    step.mode = OdometryMode::kTracked;
    for (int k : step.egomotion.inliers) {
      const QuadMatch& q = quads[corr_quad[k]];
      const auto tp = TriangulateRectified(rig_, q.left_cur, q.disparity_cur_px,
                                           options_.disparity_sigma_px, options_.min_disparity_px);
      if (tp) step.inlier_points_C.push_back(tp->p_C0);
    }
  } else if (options_.enable_relocalisation) {
    // 2. Relocalisation: whole-image descriptor matching of the current left
    // image against the keyframe's, no motion prior; 3D from the keyframe's
    // stereo points, the right observation from the current stereo matches.
    compute_cur_points();
    auto t0 = Clock::now();
    if (!keyframe_->whole_image_points) {
      // The keyframe's points came from its inlier tracks (a few hundred
      // features): relocalisation after a gap needs a point for every
      // matchable feature (on indoor-test1's 1 s gap, 10 inliers with the
      // tracks' points, below reloc_min_inliers), so they are completed here,
      // once per keyframe, from its stored features.
      for (const StereoMatch& m : MatchStereo(keyframe_->features, options_.stereo)) {
        auto& p = keyframe_->points_C[m.left_index];
        if (p) continue;
        const auto tp = TriangulateRectified(rig_, m.uv_left, m.disparity_px, options_.disparity_sigma_px,
                                             options_.min_disparity_px);
        if (!tp) continue;
        p = tp->p_C0;
        ++keyframe_->num_points;
      }
      keyframe_->whole_image_points = true;
    }
    const std::vector<FeatureMatch> dm =
        MatchDescriptors(keyframe_->features.left, cur.left, options_.reloc_matching);
    step.num_reloc_matches = static_cast<int>(dm.size());
    std::vector<MotionCorrespondence> rc;
    std::vector<int> rc_cur;
    for (const FeatureMatch& m : dm) {
      const auto& p_kf = keyframe_->points_C[m.index_a];
      if (!p_kf || !cur_points[m.index_b]) continue;
      rc.push_back({*p_kf, cur.left.features[m.index_b].uv, cur_right[m.index_b]});
      rc_cur.push_back(m.index_b);
    }
    step.timings.matching_ms += MsSince(t0);
    t0 = Clock::now();
    EgomotionOptions ro = options_.egomotion;
    ro.min_inliers = options_.reloc_min_inliers;
    EgomotionSummary rs = EstimateEgomotion(rc, rig_, ro, nullptr);
    step.timings.egomotion_ms += MsSince(t0);
    Gate(&rs);
    if (rs.IsUsable()) {
      step.mode = OdometryMode::kRelocalised;
      for (int k : rs.inliers) step.inlier_points_C.push_back(*cur_points[rc_cur[k]]);
      step.egomotion = std::move(rs);
    } else {
      step.mode = OdometryMode::kLost;
      step.egomotion.message += "; relocalisation: " + rs.message;
    }
  } else {
    step.mode = OdometryMode::kLost;
  }

  ++frames_since_keyframe_;
  if (step.mode == OdometryMode::kTracked || step.mode == OdometryMode::kRelocalised) {
    // Frame-to-frame motion for the next prediction; after lost frames (or a
    // relocalisation, which has no trusted previous frame) the last one is kept.
    if (step.mode == OdometryMode::kTracked && frames_since_usable_ == 0 && last_T_C_Ckf_) {
      delta_T_Ccur_Cprev_ = step.egomotion.T_C_Cref * last_T_C_Ckf_->inverse();
      have_velocity_ = true;
    }
    frames_since_usable_ = 0;
    last_T_C_Ckf_ = step.egomotion.T_C_Cref;
    const bool weak = step.egomotion.num_inliers < options_.keyframe_min_inliers;
    // Rotation from the keyframe (see OdometryOptions::keyframe_max_rotation_deg).
    const bool turned = RadToDeg(RotationAngle(step.egomotion.T_C_Cref)) > options_.keyframe_max_rotation_deg;
    if (weak || turned || step.mode == OdometryMode::kRelocalised ||
        frames_since_keyframe_ >= options_.keyframe_max_frames) {
      if (options_.keyframe_points_from_tracks && step.mode == OdometryMode::kTracked && !have_cur_points) {
        // The new keyframe's stereo points come from the inlier tracks (their
        // current disparity at the matched feature), not from a whole-image
        // stereo matching: that would double the cost of a keyframe frame.
        const auto t0 = Clock::now();
        cur_points.assign(cur.left.features.size(), std::nullopt);
        cur_right.assign(cur.left.features.size(), Eigen::Vector2d::Zero());
        for (int k : step.egomotion.inliers) {
          const QuadMatch& q = quads[corr_quad[k]];
          const Eigen::Vector2d& uv = cur.left.features[q.index_left_cur].uv;
          const auto tp = TriangulateRectified(rig_, uv, q.disparity_cur_px, options_.disparity_sigma_px,
                                               options_.min_disparity_px);
          if (!tp || cur_points[q.index_left_cur]) continue;
          cur_points[q.index_left_cur] = tp->p_C0;
          cur_right[q.index_left_cur] = uv - Eigen::Vector2d(q.disparity_cur_px, 0.0);
          ++cur_num_points;
        }
        have_cur_points = true;
        step.timings.matching_ms += MsSince(t0);
      }
      compute_cur_points();
      // Keep the old keyframe if the new one could not be tracked from.
      if (cur_num_points >= options_.egomotion.min_inliers) {
        const int prev_keyframe_id = keyframe_->id;
        make_keyframe();
        if (options_.window_refinement && step.mode == OdometryMode::kTracked &&
            !window_->entries.empty() && window_->entries.back().keyframe_id == prev_keyframe_id) {
          const auto t0 = Clock::now();
          RefineOverWindow(quads, corr_quad, &step);
          step.timings.window_ms = MsSince(t0);
          last_T_C_Ckf_ = Transform::Identity();
        }
      }
    }
  }
  bool reinitialised = false;
  if (step.mode == OdometryMode::kLost) {
    ++frames_since_usable_;
    // A textured frame that neither tracking nor relocalisation relates to the
    // keyframe (the keyframe is out of view after a gap, or only a repeated
    // texture matched): it starts a new keyframe; its pose is the caller's
    // prediction (degraded), and the constant-velocity model is kept.
    compute_cur_points();
    if (cur_num_points >= options_.egomotion.min_inliers) {
      for (const auto& p : cur_points) {
        if (p) step.inlier_points_C.push_back(*p);
      }
      make_keyframe();
      step.mode = OdometryMode::kReinitialised;
      // The prediction for the next frame continues from this one. A second
      // re-initialisation in a row means the velocity itself is wrong (it
      // would reject every correct estimate): it stops gating until measured
      // again.
      frames_since_usable_ = 0;
      if (reinitialised_last_frame_) have_velocity_ = false;
      reinitialised = true;
    }
  }
  reinitialised_last_frame_ = reinitialised;
  // A keyframe that was not appended to the window (first, relocalised or
  // re-initialised keyframe: no tracks link it to the previous one) starts a new one.
  if (step.new_keyframe &&
      (window_->entries.empty() || window_->entries.back().keyframe_id != step.new_keyframe_id)) {
    window_->Reset(step.new_keyframe_id);
  }
  step.timings.total_ms = MsSince(t_start);
  return step;
}

void StereoOdometry::RefineOverWindow(const std::vector<QuadMatch>& quads, const std::vector<int>& corr_quad,
                                      OdometryStep* step) {
  auto& entries = window_->entries;
  Window::Entry& prev = entries.back();
  Window::Entry cur;
  cur.keyframe_id = step->new_keyframe_id;
  for (int k : step->egomotion.inliers) {
    const QuadMatch& q = quads[corr_quad[k]];
    prev.obs.try_emplace(q.index_left_prev, q.left_prev, q.right_prev);
    if (cur.obs.try_emplace(q.index_left_cur, q.left_cur, q.right_cur).second) {
      cur.link_to_prev.emplace(q.index_left_cur, q.index_left_prev);
    }
  }
  cur.T_Ck_W = step->egomotion.T_C_Cref * prev.T_Ck_W;
  entries.push_back(std::move(cur));
  while (static_cast<int>(entries.size()) > options_.window_keyframes) {
    entries.pop_front();
    const Transform T_W_Wnew = entries.front().T_Ck_W.inverse();
    for (Window::Entry& e : entries) e.T_Ck_W = e.T_Ck_W * T_W_Wnew;
    entries.front().link_to_prev.clear();
  }
  const Transform T_prev_Wcur = entries[entries.size() - 2].T_Ck_W;  // after re-basing

  // Tracks: a keyframe's observation continues the track of the feature it
  // was tracked from in the previous keyframe, or starts a new point
  // triangulated from its own stereo observation.
  WindowProblem problem;
  std::vector<std::unordered_map<int, int>> track(entries.size());
  const PinholeCamera& cam = rig_.camera;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    problem.T_Ck_W.push_back(entries[k].T_Ck_W);
    for (const auto& [f, lr] : entries[k].obs) {
      int id = -1;
      if (k > 0) {
        const auto link = entries[k].link_to_prev.find(f);
        if (link != entries[k].link_to_prev.end()) {
          const auto t = track[k - 1].find(link->second);
          if (t != track[k - 1].end()) id = t->second;
        }
      }
      if (id < 0) {
        const double d = lr.first.x() - lr.second.x();
        if (d < options_.min_disparity_px) continue;
        const Eigen::Vector3d p_C = cam.Backproject(lr.first, rig_.DepthAt(d));
        id = static_cast<int>(problem.points_W.size());
        problem.points_W.push_back(entries[k].T_Ck_W.inverse() * p_C);
      }
      track[k][f] = id;
      problem.observations.push_back({static_cast<int>(k), id, lr.first, lr.second, true});
    }
  }
  step->window = RefineWindow(rig_, options_.window, &problem);
  if (!step->window.ran || !(step->window.final_rms_px < step->window.initial_rms_px)) return;
  // The new keyframe relative to the previous one as that was passed on.
  const Transform T_C_Cprev = problem.T_Ck_W.back() * T_prev_Wcur.inverse();
  const Transform d = step->egomotion.T_C_Cref.inverse() * T_C_Cprev;
  if (d.translation().norm() > options_.window_max_correction_m ||
      RadToDeg(RotationAngle(d)) > options_.window_max_correction_deg) {
    return;
  }
  step->egomotion.T_C_Cref = T_C_Cprev;
  entries.back().T_Ck_W = problem.T_Ck_W.back();
  step->window_applied = true;
}

}  // namespace asv::vision
