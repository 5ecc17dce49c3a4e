// VO + Kalman filter and motion-capture pose sources (see pose_source.h).
#include "asv/vision/pose_source.h"

#include <fmt/format.h>

#include "wall_clock.h"

namespace asv::vision {
using internal::Clock;
using internal::MsSince;

bool IsVoFailure(PoseStatus s) {
  return s == PoseStatus::kReinitialised || s == PoseStatus::kLost || s == PoseStatus::kRejected;
}

const char* ToString(PoseStatus s) {
  switch (s) {
    case PoseStatus::kInitialised: return "initialised";
    case PoseStatus::kTracked: return "tracked";
    case PoseStatus::kRelocalised: return "relocalised";
    case PoseStatus::kReinitialised: return "reinitialised";
    case PoseStatus::kLost: return "lost";
    case PoseStatus::kRejected: return "rejected";
    case PoseStatus::kMocap: return "mocap";
  }
  return "?";
}

Status VoPoseSourceOptions::Validate() const {
  ASV_RETURN_IF_ERROR(odometry.Validate());
  ASV_RETURN_IF_ERROR(filter.Validate());
  ASV_RETURN_IF_ERROR(imu.Validate());
  if (!IsValidTransform(T_W_B_initial)) return Status::InvalidInput("vo: T_W_B_initial is not a rigid transform");
  if (!(max_speed_mps >= 0) || !(max_rate_rad_s >= 0) || !(gate_margin_m >= 0) || !(gate_margin_rad >= 0)) {
    return Status::InvalidInput("vo: motion gate limits must be >= 0");
  }
  if (!(min_rotation_var_rad2 >= 0) || !(min_translation_var_m2 >= 0)) {
    return Status::InvalidInput("vo: covariance floors must be >= 0");
  }
  if (!(max_inertial_position_sigma_m > 0)) return Status::InvalidInput("vo: max_inertial_position_sigma_m must be > 0");
  if (max_consecutive_rejections < 0) return Status::InvalidInput("vo: max_consecutive_rejections must be >= 0");
  return Status::Ok();
}

namespace {
InertialFilterOptions InertialOptions(const VoPoseSourceOptions& o) {
  InertialFilterOptions f;
  f.imu = o.imu;
  return f;
}
}  // namespace

VoPoseSource::VoPoseSource(const StereoRig& rig, const VoPoseSourceOptions& options)
    : rig_(rig),
      options_(options),
      odometry_(rig, options.odometry),
      filter_(options.filter),
      filter_before_predict_(options.filter),
      inertial_(InertialOptions(options)) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
}

void VoPoseSource::Predict(const PoseSourceInput& in, bool first, double dt_s) {
  filter_before_predict_ = filter_;
  if (first) {
    filter_.Reset(options_.T_W_B_initial);
  } else if (!inertial_active_) {
    filter_.Predict(dt_s);
  }
  if (!inertial_active_ && options_.use_imu && !in.imu.empty()) {
    // The inertial filter takes over at the previous frame's estimate (the
    // initial pose on the first frame) and propagates from there.
    inertial_active_ = true;
    if (first) {
      inertial_.Reset(in.t_ns, options_.T_W_B_initial);
    } else {
      inertial_.Reset(last_t_ns_, filter_before_predict_.Pose(), filter_before_predict_.velocity());
    }
  }
  rotation_prior_.reset();
  if (inertial_active_) {
    const Eigen::Quaterniond q_prev = inertial_.orientation();
    for (const ImuSample& s : in.imu) inertial_.Propagate(s);
    inertial_.PropagateTo(in.t_ns);
    // The propagation alone (no update in between) turned the body by the
    // bias-corrected gyroscope: the camera's rotation since the last frame,
    // p_Ccur = R_C_B R_Bcur_Bprev R_B_C p_Cprev, the odometry's prediction.
    if (!first && !in.imu.empty()) {
      const Eigen::Matrix3d R_Bprev_Bcur = (q_prev.conjugate() * inertial_.orientation()).toRotationMatrix();
      const Eigen::Matrix3d R_B_C = rig_.T_B_C0.linear();
      rotation_prior_ = R_B_C.transpose() * R_Bprev_Bcur.transpose() * R_B_C;
    }
  }
}

bool VoPoseSource::GateRejects(const Transform& T_W_B_meas, double dt_s) const {
  if (options_.max_speed_mps <= 0) return false;
  const Transform T_prev = inertial_active_ ? inertial_.Pose() : filter_before_predict_.Pose();
  const double moved_m = (T_W_B_meas.translation() - T_prev.translation()).norm();
  const double turned_rad = RotationAngle(T_prev.inverse() * T_W_B_meas);
  if (inertial_active_) {
    return moved_m > options_.gate_margin_m + 3.0 * inertial_.PositionSigmaM() ||
           turned_rad > options_.gate_margin_rad + 3.0 * inertial_.OrientationSigmaRad();
  }
  return moved_m > options_.max_speed_mps * dt_s + options_.gate_margin_m ||
         turned_rad > options_.max_rate_rad_s * dt_s + options_.gate_margin_rad;
}

void VoPoseSource::NoMeasurement(bool first, double dt_s, PoseEstimate* out) {
  out->degraded = true;
  ++vo_failures_;
  if (inertial_active_) {
    out->inertial_only = true;
    out->usable_for_control = inertial_.PositionSigmaM() < options_.max_inertial_position_sigma_m;
    return;
  }
  out->usable_for_control = false;
  if (!first && options_.hold_when_lost) {
    filter_ = filter_before_predict_;
    filter_.HoldStill(dt_s);
  }
}

Result<PoseEstimate> VoPoseSource::Update(const PoseSourceInput& in) {
  const auto t_start = Clock::now();
  if (started_ && in.t_ns < last_t_ns_) {
    return Status::InvalidInput(fmt::format("vo: frame time {} ns before the previous {} ns", in.t_ns, last_t_ns_));
  }
  const bool first = !started_;
  const double dt_s = first ? 0.0 : NsToSeconds(in.t_ns - last_t_ns_);
  Predict(in, first, dt_s);
  started_ = true;
  last_t_ns_ = in.t_ns;

  PoseEstimate out;
  out.t_ns = in.t_ns;
  OdometryStep step;
  step.mode = OdometryMode::kLost;
  if (!in.left.empty() && !in.right.empty()) {
    auto s = odometry_.Process(in.left, in.right, rotation_prior_);
    if (!s.ok()) return s.status();
    step = std::move(s).value();
  }
  out.mode = ToString(step.mode);
  out.stats.features_left = step.num_features_left;
  out.stats.circular_matches = step.num_circular_matches;
  out.stats.reloc_matches = step.num_reloc_matches;
  out.stats.inliers = step.egomotion.num_inliers;
  out.stats.ransac_iterations = step.egomotion.ransac_iterations;
  out.stats.final_rms_px = step.egomotion.final_rms_px;
  out.timings.features_ms = step.timings.features_ms;
  out.timings.matching_ms = step.timings.matching_ms;
  out.timings.egomotion_ms = step.timings.egomotion_ms;
  out.timings.window_ms = step.timings.window_ms;

  const auto t_filter = Clock::now();
  const Transform& T_B_C = rig_.T_B_C0;
  std::optional<Transform> T_W_C_measured;  // an accepted measurement's camera pose
  switch (step.mode) {
    case OdometryMode::kInitialised:
    case OdometryMode::kReinitialised:
      // The first usable frame (at the start, after unusable frames or after
      // DropKeyframe), or a frame that could not be related to the keyframe and
      // started a new one: no motion, the pose is the filter's.
      out.status = first ? PoseStatus::kInitialised : PoseStatus::kReinitialised;
      if (!first) NoMeasurement(first, dt_s, &out);
      break;
    case OdometryMode::kTracked:
    case OdometryMode::kRelocalised: {
      ASV_CHECK(T_W_Ckf_.has_value(), "vo: a tracked frame without a keyframe pose");
      const Transform T_W_C = *T_W_Ckf_ * step.egomotion.T_C_Cref.inverse();
      const Transform T_W_B_meas = T_W_C * T_B_C.inverse();
      T_W_C_measured = T_W_C;
      if (!first && GateRejects(T_W_B_meas, dt_s)) {
        out.mode = "rejected";
        out.status = PoseStatus::kRejected;
        if (options_.max_consecutive_rejections > 0 &&
            ++consecutive_rejections_ >= options_.max_consecutive_rejections) {
          odometry_.DropKeyframe();
          consecutive_rejections_ = 0;
        }
        T_W_C_measured.reset();
        NoMeasurement(first, dt_s, &out);
        break;
      }
      Matrix6d cov = CameraMotionCovarianceToBody(step.egomotion.covariance, T_B_C);
      cov.diagonal().head<3>().array() += options_.min_rotation_var_rad2;
      cov.diagonal().tail<3>().array() += options_.min_translation_var_m2;
      out.status = step.mode == OdometryMode::kTracked ? PoseStatus::kTracked : PoseStatus::kRelocalised;
      if (inertial_active_) {
        // The IMU propagation is a prediction a relocalisation fix can be
        // weighed against: an ordinary update.
        inertial_.Update(T_W_B_meas, cov);
      } else {
        // Relocalisation is an absolute fix after tracking was lost: the
        // constant-velocity prediction is not trusted against it, so the
        // filter restarts at the measured pose (at rest) before the update.
        if (step.mode == OdometryMode::kRelocalised) filter_.Reset(T_W_B_meas);
        filter_.Update(T_W_B_meas, cov);
      }
      out.degraded = false;
      consecutive_rejections_ = 0;
      break;
    }
    case OdometryMode::kLost:
      out.status = PoseStatus::kLost;
      NoMeasurement(first, dt_s, &out);
      break;
  }
  const Transform T_W_B = inertial_active_ ? inertial_.Pose() : filter_.Pose();
  const Transform T_W_C = T_W_B * T_B_C;
  // A new keyframe is anchored at the current estimate (after a loss: the
  // inertial propagation, or the held / extrapolated pose without IMU). Under
  // the inertial filter a measured keyframe is anchored at its measurement
  // instead, so the chain of keyframes stays the VO's own and the filter's
  // residual against it is not chained into the anchors.
  if (step.new_keyframe) T_W_Ckf_ = inertial_active_ && T_W_C_measured ? *T_W_C_measured : T_W_C;
  out.timings.filter_ms = MsSince(t_filter);
  out.T_W_B = T_W_B;
  out.covariance = inertial_active_ ? inertial_.PoseCovariance() : filter_.PoseCovariance();
  out.camera_origin_W = T_W_C.translation();
  out.points_W.reserve(step.inlier_points_C.size());
  for (const Eigen::Vector3d& p : step.inlier_points_C) out.points_W.push_back(T_W_C * p);
  out.timings.total_ms = MsSince(t_start);
  return out;
}

Status MocapPoseSourceOptions::Validate() const {
  if (!(position_sigma_m >= 0) || !(rotation_sigma_rad >= 0)) {
    return Status::InvalidInput("mocap: noise sigmas must be >= 0");
  }
  return Status::Ok();
}

MocapPoseSource::MocapPoseSource(const MocapPoseSourceOptions& options)
    : options_(options), rng_(options.seed) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
}

Result<PoseEstimate> MocapPoseSource::Update(const PoseSourceInput& in) {
  const auto t_start = Clock::now();
  if (!in.T_W_B_true) return Status::InvalidInput("mocap: the frame has no ground-truth pose");
  const Transform& T = *in.T_W_B_true;
  Eigen::Vector3d dp, dth;
  for (int i = 0; i < 3; ++i) dp[i] = rng_.Normal(0.0, options_.position_sigma_m);
  for (int i = 0; i < 3; ++i) dth[i] = rng_.Normal(0.0, options_.rotation_sigma_rad);
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::Matrix3d(T.linear())) * QuatExp(dth);
  PoseEstimate out;
  out.t_ns = in.t_ns;
  out.T_W_B = MakeTransform(q, T.translation() + dp);
  out.covariance.setZero();
  out.covariance.diagonal().head<3>().setConstant(options_.rotation_sigma_rad * options_.rotation_sigma_rad);
  out.covariance.diagonal().tail<3>().setConstant(options_.position_sigma_m * options_.position_sigma_m);
  out.mode = "mocap";
  out.status = PoseStatus::kMocap;
  out.degraded = false;
  out.camera_origin_W = out.T_W_B.translation();
  out.timings.total_ms = MsSince(t_start);
  return out;
}

Result<std::unique_ptr<PoseSource>> MakePoseSource(std::string_view name, const StereoRig& rig,
                                                   const VoPoseSourceOptions& vo_options,
                                                   const MocapPoseSourceOptions& mocap_options) {
  if (name == "vo") {
    ASV_RETURN_IF_ERROR(rig.Validate());
    ASV_RETURN_IF_ERROR(vo_options.Validate());
    return std::unique_ptr<PoseSource>(new VoPoseSource(rig, vo_options));
  }
  if (name == "mocap") {
    ASV_RETURN_IF_ERROR(mocap_options.Validate());
    return std::unique_ptr<PoseSource>(new MocapPoseSource(mocap_options));
  }
  return Status::InvalidInput(fmt::format("unknown pose source '{}' (expected vo or mocap)", name));
}

}  // namespace asv::vision
