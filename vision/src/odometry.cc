// Keyframe-based stereo odometry with relocalisation (see odometry.h).
#include "asv/vision/odometry.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "asv/vision/triangulation.h"
#include "flow_prediction.h"
#include "lk_refinement.h"
#include "wall_clock.h"

namespace asv::vision {
using internal::Clock;
using internal::MsSince;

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

// Working state of one Process call: the current frame's features, its stereo
// points (computed once, when a step needs them), its LK image and the
// circular matches against the keyframe.
struct StereoOdometry::Frame {
  Frame(const cv::Mat& l, const cv::Mat& r, StereoFeatures f) : left(l), right(r), features(std::move(f)) {}

  // The left image's LK pyramid, built when the frame becomes a keyframe.
  const LkImage& Lk() {
    if (!lk) lk = MakeLkImage(left, lk_options);
    return *lk;
  }

  const cv::Mat& left;
  const cv::Mat& right;
  StereoFeatures features;
  // points[i]: the triangulated point of left feature i (frame C), nullopt
  // without a stereo match; right_uv[i] its right observation. Valid once
  // have_points; whole_image_points when from a whole-image stereo matching.
  std::vector<std::optional<Eigen::Vector3d>> points;
  std::vector<Eigen::Vector2d> right_uv;
  bool have_points = false;
  bool whole_image_points = false;
  int num_points = 0;
  const LkRefinementOptions lk_options;
  std::optional<LkImage> lk;
  // Constant-velocity prediction of this frame relative to the keyframe, and
  // the number of frame steps it spans.
  Transform prior = Transform::Identity();
  double n_pred = 1.0;
  // Circular matches against the keyframe, the correspondences with a
  // keyframe point and, per correspondence, its quad.
  std::vector<QuadMatch> quads;
  std::vector<MotionCorrespondence> corr;
  std::vector<int> corr_quad;
  OdometryStep step;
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
  if (!(keyframe_max_scale_change >= 0)) {
    return Status::InvalidInput("odometry: keyframe_max_scale_change must be >= 0 (0 disables)");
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
  rotation_since_usable_.setIdentity();
  rotation_complete_ = true;
}

Result<OdometryStep> StereoOdometry::Process(const cv::Mat& left, const cv::Mat& right,
                                             const std::optional<Eigen::Matrix3d>& R_Ccur_Cprev) {
  const auto t_start = Clock::now();
  if (left.empty() || right.empty() || left.type() != CV_8UC1 || right.type() != CV_8UC1 ||
      left.cols != rig_.camera.width || left.rows != rig_.camera.height ||
      right.size() != left.size()) {
    return Status::InvalidInput("odometry: images must be CV_8UC1 of the rig's size");
  }
  if (R_Ccur_Cprev && R_Ccur_Cprev->allFinite()) {
    rotation_since_usable_ = *R_Ccur_Cprev * rotation_since_usable_;
  } else {
    rotation_complete_ = false;
  }
  auto feats_or = ExtractStereoFeatures(left, right, options_.features);
  if (!feats_or.ok()) return feats_or.status();
  Frame f(left, right, std::move(feats_or).value());
  OdometryStep& step = f.step;
  step.num_features_left = static_cast<int>(f.features.left.features.size());
  step.timings.features_ms = MsSince(t_start);

  if (keyframe_ == nullptr) {
    if (StartKeyframe(f)) {
      window_->Reset(step.new_keyframe_id);
      step.mode = OdometryMode::kInitialised;
    } else {
      step.mode = OdometryMode::kLost;
    }
    if (step.mode != OdometryMode::kLost) RestartRotation();
    step.timings.total_ms = MsSince(t_start);
    return std::move(step);
  }

  step.keyframe_id = keyframe_->id;
  PredictFromVelocity(f);
  Track(f);
  if (step.egomotion.IsUsable()) {
    AcceptTracked(f);
  } else if (options_.enable_relocalisation) {
    Relocalise(f);
  } else {
    step.mode = OdometryMode::kLost;
  }
  ++frames_since_keyframe_;
  if (step.mode == OdometryMode::kTracked || step.mode == OdometryMode::kRelocalised) {
    UpdateMotionModel(f);
    if (KeyframeDue(f)) SwitchKeyframe(f);
  }
  ReinitialiseIfLost(f);
  // A keyframe that was not appended to the window (first, relocalised or
  // re-initialised keyframe: no tracks link it to the previous one) starts a new one.
  if (step.new_keyframe &&
      (window_->entries.empty() || window_->entries.back().keyframe_id != step.new_keyframe_id)) {
    window_->Reset(step.new_keyframe_id);
  }
  if (step.mode != OdometryMode::kLost) RestartRotation();
  step.timings.total_ms = MsSince(t_start);
  return std::move(step);
}

// This frame is the new reference of the prediction (usable, or a new
// keyframe): the callers' rotation is summed from here.
void StereoOdometry::RestartRotation() {
  rotation_since_usable_.setIdentity();
  rotation_complete_ = true;
}

// Whole-image stereo matching of the current frame, triangulated; once per
// frame (a no-op when the points exist, whether from here or PointsFromTracks).
void StereoOdometry::ComputeStereoPoints(Frame& f) const {
  if (f.have_points) return;
  f.whole_image_points = true;
  const auto t0 = Clock::now();
  const std::vector<StereoMatch> sm = MatchStereo(f.features, options_.stereo);
  f.points.assign(f.features.left.features.size(), std::nullopt);
  f.right_uv.assign(f.features.left.features.size(), Eigen::Vector2d::Zero());
  for (const StereoMatch& m : sm) {
    const auto tp = TriangulateRectified(rig_, m.uv_left, m.disparity_px, options_.disparity_sigma_px,
                                         options_.min_disparity_px);
    if (!tp) continue;
    f.points[m.left_index] = tp->p_C0;
    f.right_uv[m.left_index] = m.uv_right;
    ++f.num_points;
  }
  f.have_points = true;
  f.step.timings.matching_ms += MsSince(t0);
}

// The current frame becomes the keyframe (its features and points are moved
// into it); the motion relative to the keyframe restarts at identity.
void StereoOdometry::MakeKeyframe(Frame& f) {
  ComputeStereoPoints(f);
  auto kf = std::make_unique<Keyframe>();
  if (options_.refine_lk) {
    // The pyramid holds its own (bordered) copy of the image; the images are
    // copied because the caller may reuse its buffers for the next frame.
    kf->left_lk = f.Lk();
    kf->left_lk.image = f.left.clone();
    kf->right = f.right.clone();
  }
  kf->id = next_keyframe_id_++;
  kf->features = std::move(f.features);
  kf->points_C = std::move(f.points);
  kf->num_points = f.num_points;
  kf->whole_image_points = f.whole_image_points;
  keyframe_ = std::move(kf);
  frames_since_keyframe_ = 0;
  last_T_C_Ckf_ = Transform::Identity();
  f.step.new_keyframe = true;
  f.step.new_keyframe_id = keyframe_->id;
}

// A keyframe without a motion (first frame, re-initialisation): when the frame
// has enough stereo points to be tracked from, they are its output points and
// it becomes the keyframe. Returns whether it did.
bool StereoOdometry::StartKeyframe(Frame& f) {
  ComputeStereoPoints(f);
  if (f.num_points < options_.egomotion.min_inliers) return false;
  for (const auto& p : f.points) {
    if (p) f.step.inlier_points_C.push_back(*p);
  }
  MakeKeyframe(f);
  return true;
}

// Constant-velocity prediction of this frame relative to the keyframe: the
// last frame-to-frame motion repeated once per frame since the last usable one
// (at most 30), its rotation replaced by the callers' when they gave it.
void StereoOdometry::PredictFromVelocity(Frame& f) const {
  f.prior = last_T_C_Ckf_.value_or(Transform::Identity());
  f.n_pred = static_cast<double>(std::min(frames_since_usable_, 30) + 1);
  if (!rotation_complete_) {
    for (int k = 0; k <= frames_since_usable_ && k < 30; ++k) f.prior = delta_T_Ccur_Cprev_ * f.prior;
    return;
  }
  Transform d = Transform::Identity();
  for (int k = 0; k <= frames_since_usable_ && k < 30; ++k) d = delta_T_Ccur_Cprev_ * d;
  f.prior = MakeTransform(Eigen::Matrix3d(rotation_since_usable_), d.translation()) * f.prior;
}

// Rejects an estimate too far from the constant-velocity prediction (see
// OdometryOptions::gate_m_per_frame): its termination becomes kTooFewInliers.
// No gate before a velocity is known.
void StereoOdometry::Gate(const Frame& f, EgomotionSummary* e) const {
  if (!e->IsUsable() || !have_velocity_) return;
  const Transform d = f.prior.inverse() * e->T_C_Cref;
  const double dm = d.translation().norm(), ddeg = RadToDeg(RotationAngle(d));
  // Plus three standard deviations of the estimate itself (far points give
  // centimetre-level translation noise).
  const double sigma_m = std::sqrt(std::max(0.0, e->covariance.bottomRightCorner<3, 3>().trace()));
  const double sigma_deg = RadToDeg(std::sqrt(std::max(0.0, e->covariance.topLeftCorner<3, 3>().trace())));
  if (dm > f.n_pred * options_.gate_m_per_frame + 3.0 * sigma_m ||
      ddeg > f.n_pred * options_.gate_deg_per_frame + 3.0 * sigma_deg) {
    e->termination = EgomotionTermination::kTooFewInliers;
    e->message = fmt::format("{:.3f} m / {:.2f} deg from the constant-velocity prediction", dm, ddeg);
  }
}

// One circular matching against the keyframe (around `pred` when given, else
// in the wide window), LK refinement, and the gated egomotion from the
// keyframe's triangulated points into f.step.egomotion.
void StereoOdometry::MatchAndEstimate(Frame& f, const FlowPrediction* pred) const {
  auto t0 = Clock::now();
  f.quads = MatchCircular(keyframe_->features, f.features, options_.circular, pred);
  if (options_.refine_lk && !keyframe_->right.empty()) {
    RefineQuadsLk(keyframe_->left_lk, keyframe_->right, f.left, f.right, f.lk_options, &f.quads);
  }
  f.step.num_circular_matches = static_cast<int>(f.quads.size());
  f.corr.clear();
  f.corr_quad.clear();
  f.corr.reserve(f.quads.size());
  for (int i = 0; i < static_cast<int>(f.quads.size()); ++i) {
    const QuadMatch& q = f.quads[i];
    const auto tp = TriangulateRectified(rig_, q.left_prev, q.disparity_prev_px, options_.disparity_sigma_px,
                                         options_.min_disparity_px);
    if (!tp) continue;
    f.corr.push_back({tp->p_C0, q.left_cur, q.right_cur});
    f.corr_quad.push_back(i);
  }
  f.step.timings.matching_ms += MsSince(t0);
  t0 = Clock::now();
  f.step.egomotion = EstimateEgomotion(f.corr, rig_, options_.egomotion, &f.prior);
  Gate(f, &f.step.egomotion);
  f.step.timings.egomotion_ms += MsSince(t0);
}

// Tracking: circular matching around the predicted flow, then, if that is not
// usable, in the wide window; the wide window's result replaces the
// prediction's only when it is usable with more inliers.
void StereoOdometry::Track(Frame& f) const {
  bool tracked_with_prediction = false;
  if (options_.predict_flow) {
    const auto t0 = Clock::now();
    const FlowPrediction pred = PredictFlow(
        rig_, keyframe_->features, keyframe_->points_C, f.prior,
        options_.predicted_radius_px + options_.predicted_radius_growth_px * std::min(frames_since_usable_, 30));
    f.step.timings.matching_ms += MsSince(t0);
    MatchAndEstimate(f, &pred);
    tracked_with_prediction = f.step.egomotion.IsUsable();
  }
  if (tracked_with_prediction) return;
  EgomotionSummary predicted = f.step.egomotion;
  std::vector<QuadMatch> predicted_quads = std::move(f.quads);
  std::vector<MotionCorrespondence> predicted_corr = std::move(f.corr);
  std::vector<int> predicted_corr_quad = std::move(f.corr_quad);
  MatchAndEstimate(f, nullptr);
  if (options_.predict_flow && predicted.IsUsable() &&
      (!f.step.egomotion.IsUsable() || f.step.egomotion.num_inliers <= predicted.num_inliers)) {
    f.step.egomotion = std::move(predicted);
    f.quads = std::move(predicted_quads);
    f.corr = std::move(predicted_corr);
    f.corr_quad = std::move(predicted_corr_quad);
    f.step.num_circular_matches = static_cast<int>(f.quads.size());
  }
}

// A usable tracking result: the frame is kTracked and its output points are
// the inliers triangulated from the current frame's own disparities.
void StereoOdometry::AcceptTracked(Frame& f) const {
  f.step.mode = OdometryMode::kTracked;
  for (int k : f.step.egomotion.inliers) {
    const QuadMatch& q = f.quads[f.corr_quad[k]];
    const auto tp = TriangulateRectified(rig_, q.left_cur, q.disparity_cur_px, options_.disparity_sigma_px,
                                         options_.min_disparity_px);
    if (tp) f.step.inlier_points_C.push_back(tp->p_C0);
  }
}

// A keyframe whose points came from its inlier tracks (a few hundred
// features) gets a point for every stereo-matched feature, once: relocalisation
// after a gap needs a point for every matchable feature.
void StereoOdometry::CompleteKeyframePoints() {
  if (keyframe_->whole_image_points) return;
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

// Relocalisation after tracking failed: whole-image descriptor matching of the
// current left image against the keyframe's, no motion prior; 3D from the
// keyframe's stereo points, the right observation from the current stereo
// matches. kRelocalised when the gated estimate is usable, else kLost (the
// tracking result stays in f.step.egomotion with both messages).
void StereoOdometry::Relocalise(Frame& f) {
  OdometryStep& step = f.step;
  ComputeStereoPoints(f);
  auto t0 = Clock::now();
  CompleteKeyframePoints();
  const std::vector<FeatureMatch> dm = MatchDescriptors(keyframe_->features.left, f.features.left,
                                                        options_.reloc_matching);
  step.num_reloc_matches = static_cast<int>(dm.size());
  std::vector<MotionCorrespondence> rc;
  std::vector<int> rc_cur;
  for (const FeatureMatch& m : dm) {
    const auto& p_kf = keyframe_->points_C[m.index_a];
    if (!p_kf || !f.points[m.index_b]) continue;
    rc.push_back({*p_kf, f.features.left.features[m.index_b].uv, f.right_uv[m.index_b]});
    rc_cur.push_back(m.index_b);
  }
  step.timings.matching_ms += MsSince(t0);
  t0 = Clock::now();
  EgomotionOptions ro = options_.egomotion;
  ro.min_inliers = options_.reloc_min_inliers;
  EgomotionSummary rs = EstimateEgomotion(rc, rig_, ro, nullptr);
  step.timings.egomotion_ms += MsSince(t0);
  Gate(f, &rs);
  if (rs.IsUsable()) {
    step.mode = OdometryMode::kRelocalised;
    for (int k : rs.inliers) step.inlier_points_C.push_back(*f.points[rc_cur[k]]);
    step.egomotion = std::move(rs);
  } else {
    step.mode = OdometryMode::kLost;
    step.egomotion.message += "; relocalisation: " + rs.message;
  }
}

// After a tracked or relocalised frame: the frame-to-frame motion for the next
// prediction (only from a tracked frame right after a usable one; after lost
// frames or a relocalisation the last one is kept) and the motion relative to
// the keyframe.
void StereoOdometry::UpdateMotionModel(const Frame& f) {
  if (f.step.mode == OdometryMode::kTracked && frames_since_usable_ == 0 && last_T_C_Ckf_) {
    delta_T_Ccur_Cprev_ = f.step.egomotion.T_C_Cref * last_T_C_Ckf_->inverse();
    have_velocity_ = true;
  }
  frames_since_usable_ = 0;
  last_T_C_Ckf_ = f.step.egomotion.T_C_Cref;
}

// The keyframe policy (see the header): few inliers, turned too far, a
// relocalisation, or an old keyframe.
bool StereoOdometry::KeyframeDue(const Frame& f) const {
  const bool weak = f.step.egomotion.num_inliers < options_.keyframe_min_inliers;
  const bool turned = RadToDeg(RotationAngle(f.step.egomotion.T_C_Cref)) > options_.keyframe_max_rotation_deg;
  return weak || turned || MovedTooFar(f) || f.step.mode == OdometryMode::kRelocalised ||
         frames_since_keyframe_ >= options_.keyframe_max_frames;
}

// Whether a tracked frame has moved from the keyframe by more than
// keyframe_max_scale_change times the median depth of its inliers' keyframe
// points (see OdometryOptions).
bool StereoOdometry::MovedTooFar(const Frame& f) const {
  const EgomotionSummary& e = f.step.egomotion;
  if (!(options_.keyframe_max_scale_change > 0.0) || f.step.mode != OdometryMode::kTracked ||
      e.inliers.empty()) {
    return false;
  }
  std::vector<double> depth;
  depth.reserve(e.inliers.size());
  for (int k : e.inliers) depth.push_back(f.corr[k].p_ref.z());
  std::nth_element(depth.begin(), depth.begin() + depth.size() / 2, depth.end());
  return e.T_C_Cref.translation().norm() > options_.keyframe_max_scale_change * depth[depth.size() / 2];
}

// The stereo points of a tracked frame from its inlier tracks (their current
// disparity at the matched feature): no whole-image stereo matching.
void StereoOdometry::PointsFromTracks(Frame& f) const {
  const auto t0 = Clock::now();
  f.points.assign(f.features.left.features.size(), std::nullopt);
  f.right_uv.assign(f.features.left.features.size(), Eigen::Vector2d::Zero());
  for (int k : f.step.egomotion.inliers) {
    const QuadMatch& q = f.quads[f.corr_quad[k]];
    const Eigen::Vector2d& uv = f.features.left.features[q.index_left_cur].uv;
    const auto tp = TriangulateRectified(rig_, uv, q.disparity_cur_px, options_.disparity_sigma_px,
                                         options_.min_disparity_px);
    if (!tp || f.points[q.index_left_cur]) continue;
    f.points[q.index_left_cur] = tp->p_C0;
    f.right_uv[q.index_left_cur] = uv - Eigen::Vector2d(q.disparity_cur_px, 0.0);
    ++f.num_points;
  }
  f.have_points = true;
  f.step.timings.matching_ms += MsSince(t0);
}

// A tracked or relocalised frame becomes the keyframe when it has enough
// stereo points to be tracked from (else the old keyframe is kept); a tracked
// one extends the sliding window when that is on.
void StereoOdometry::SwitchKeyframe(Frame& f) {
  const bool tracked = f.step.mode == OdometryMode::kTracked;
  if (options_.keyframe_points_from_tracks && tracked && !f.have_points) PointsFromTracks(f);
  ComputeStereoPoints(f);
  if (f.num_points < options_.egomotion.min_inliers) return;
  const int prev_keyframe_id = keyframe_->id;
  MakeKeyframe(f);
  if (options_.window_refinement && tracked && !window_->entries.empty() &&
      window_->entries.back().keyframe_id == prev_keyframe_id) {
    const auto t0 = Clock::now();
    RefineOverWindow(f.quads, f.corr_quad, &f.step);
    f.step.timings.window_ms = MsSince(t0);
    last_T_C_Ckf_ = Transform::Identity();
  }
}

// A lost frame that is textured (the keyframe is out of view after a gap, or
// only a repeated texture matched) starts a new keyframe: kReinitialised. The
// prediction for the next frame continues from it; a second re-initialisation
// in a row means the velocity itself is wrong (it would reject every correct
// estimate), so gating stops until a velocity is measured again.
void StereoOdometry::ReinitialiseIfLost(Frame& f) {
  bool reinitialised = false;
  if (f.step.mode == OdometryMode::kLost) {
    ++frames_since_usable_;
    if (StartKeyframe(f)) {
      f.step.mode = OdometryMode::kReinitialised;
      frames_since_usable_ = 0;
      if (reinitialised_last_frame_) have_velocity_ = false;
      reinitialised = true;
    }
  }
  reinitialised_last_frame_ = reinitialised;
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
  if (!step->window.ran() || !(step->window.final_rms_px < step->window.initial_rms_px)) return;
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
