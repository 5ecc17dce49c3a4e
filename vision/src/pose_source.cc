// VO + Kalman filter and motion-capture pose sources (see pose_source.h).
#include "asv/vision/pose_source.h"

#include <chrono>

#include <fmt/format.h>

namespace asv::vision {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

Status VoPoseSourceOptions::Validate() const {
  ASV_RETURN_IF_ERROR(odometry.Validate());
  ASV_RETURN_IF_ERROR(filter.Validate());
  if (!IsValidTransform(T_W_B_initial)) return Status::InvalidInput("vo: T_W_B_initial is not a rigid transform");
  if (!(max_speed_mps >= 0) || !(max_rate_rad_s >= 0) || !(gate_margin_m >= 0) || !(gate_margin_rad >= 0)) {
    return Status::InvalidInput("vo: motion gate limits must be >= 0");
  }
  if (!(min_rotation_var_rad2 >= 0) || !(min_translation_var_m2 >= 0)) {
    return Status::InvalidInput("vo: covariance floors must be >= 0");
  }
  if (max_consecutive_rejections < 0) return Status::InvalidInput("vo: max_consecutive_rejections must be >= 0");
  return Status::Ok();
}

VoPoseSource::VoPoseSource(const StereoRig& rig, const VoPoseSourceOptions& options)
    : rig_(rig), options_(options), odometry_(rig, options.odometry), filter_(options.filter) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
}

Result<PoseEstimate> VoPoseSource::Update(const PoseSourceInput& in) {
  const auto t_start = Clock::now();
  if (started_ && in.t_ns < last_t_ns_) {
    return Status::InvalidInput(fmt::format("vo: frame time {} ns before the previous {} ns", in.t_ns, last_t_ns_));
  }
  const bool first = !started_;
  const double dt_s = first ? 0.0 : NsToSeconds(in.t_ns - last_t_ns_);
  // The filter before this frame's prediction, for hold_when_lost.
  const PoseKalmanFilter before_predict = filter_;
  if (first) {
    filter_.Reset(options_.T_W_B_initial);
    started_ = true;
  } else {
    filter_.Predict(dt_s);
  }
  last_t_ns_ = in.t_ns;

  PoseEstimate out;
  out.t_ns = in.t_ns;
  OdometryStep step;
  step.mode = OdometryMode::kLost;
  if (!in.left.empty() && !in.right.empty()) {
    auto s = odometry_.Process(in.left, in.right);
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
  switch (step.mode) {
    case OdometryMode::kInitialised:
    case OdometryMode::kReinitialised:
      // The first usable frame: the pose is the filter's (the initial pose, or a
      // prediction when earlier frames were unusable).
      out.degraded = !first;
      if (!first && options_.hold_when_lost) {
        filter_ = before_predict;
        filter_.HoldStill(dt_s);
      }
      break;
    case OdometryMode::kTracked:
    case OdometryMode::kRelocalised: {
      ASV_CHECK(T_W_Ckf_.has_value(), "vo: a tracked frame without a keyframe pose");
      const Transform T_W_C = *T_W_Ckf_ * step.egomotion.T_C_Cref.inverse();
      const Transform T_W_B_meas = T_W_C * T_B_C.inverse();
      if (!first && options_.max_speed_mps > 0) {
        const Transform T_prev = before_predict.Pose();
        const double moved_m = (T_W_B_meas.translation() - T_prev.translation()).norm();
        const double turned_rad = RotationAngle(T_prev.inverse() * T_W_B_meas);
        if (moved_m > options_.max_speed_mps * dt_s + options_.gate_margin_m ||
            turned_rad > options_.max_rate_rad_s * dt_s + options_.gate_margin_rad) {
          out.mode = "rejected";
          out.degraded = true;
          ++vo_failures_;
          if (options_.max_consecutive_rejections > 0 &&
              ++consecutive_rejections_ >= options_.max_consecutive_rejections) {
            odometry_.DropKeyframe();
            consecutive_rejections_ = 0;
          }
          if (options_.hold_when_lost) {
            filter_ = before_predict;
            filter_.HoldStill(dt_s);
          }
          break;
        }
      }
      Matrix6d cov = CameraMotionCovarianceToBody(step.egomotion.covariance, T_B_C);
      cov.diagonal().head<3>().array() += options_.min_rotation_var_rad2;
      cov.diagonal().tail<3>().array() += options_.min_translation_var_m2;
      if (step.mode == OdometryMode::kRelocalised) {
        // Relocalisation is an absolute fix after tracking was lost: the
        // constant-velocity prediction is not trusted against it (a 0.4 m jump
        // in one frame is far outside the motion model), so the filter restarts
        // at the measured pose (at rest, velocity re-estimated from the next
        // frames) before taking the measurement with its covariance.
        filter_.Reset(T_W_B_meas);
      }
      filter_.Update(T_W_B_meas, cov);
      out.degraded = false;
      consecutive_rejections_ = 0;
      break;
    }
    case OdometryMode::kLost:
      out.degraded = true;
      ++vo_failures_;
      if (!first && options_.hold_when_lost) {
        filter_ = before_predict;
        filter_.HoldStill(dt_s);
      }
      break;
  }
  const Transform T_W_B = filter_.Pose();
  const Transform T_W_C = T_W_B * T_B_C;
  if (step.new_keyframe) T_W_Ckf_ = T_W_C;
  out.timings.filter_ms = MsSince(t_filter);
  out.T_W_B = T_W_B;
  out.covariance = filter_.PoseCovariance();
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
