#include "asv/executive/teleop.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "asv/core/pose.h"

namespace asv::executive {

Status TelemanOptions::Validate() const {
  if (!(md_m >= 0) || !(max_speed_mps > 0) || !(max_yaw_rate > 0) || !(body_size_m.array() > 0).all())
    return Status::InvalidInput("teleman: md >= 0, speed and yaw-rate limits > 0 required");
  return Status::Ok();
}

Teleman::Teleman(const mapping::VoxelGrid* map, TelemanOptions options) : map_(map), options_(options) {
  ASV_CHECK(map_ != nullptr, "teleman needs a map");
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
}

void Teleman::Reset(const VehicleState& state) {
  ref_ = Reference();
  ref_.p_W = state.T_W_B.translation();
  ref_.yaw_rad = YawOf(state.T_W_B);
  blocked_ = false;
}

double Teleman::HullDistance(const Eigen::Vector3d& p_W, double yaw_rad) const {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double d = std::numeric_limits<double>::infinity();
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const Eigen::Vector3d h(0.5 * i * options_.body_size_m.x(), 0.5 * j * options_.body_size_m.y(),
                                0.5 * k * options_.body_size_m.z());
        d = std::min(d, map_->DistanceToObstacle(p_W + R * h));
      }
  return d;
}

bool Teleman::PoseClear(const Eigen::Vector3d& p_W, double yaw_rad) const {
  if (options_.bounds && !options_.bounds->Contains(p_W)) return false;
  return HullDistance(p_W, yaw_rad) >= options_.md_m + 0.5 * map_->resolution();
}

const Reference& Teleman::Step(const TeleopCommand& cmd, double dt_s) {
  Eigen::Vector3d v(cmd.vx, cmd.vy, 0.0);
  if (options_.frame == TeleopFrame::kBodyYaw) v = Eigen::AngleAxisd(ref_.yaw_rad, Eigen::Vector3d::UnitZ()) * v;
  v.z() = cmd.vz;
  if (v.norm() > options_.max_speed_mps) v *= options_.max_speed_mps / v.norm();
  const double w = std::clamp(cmd.yaw_rate, -options_.max_yaw_rate, options_.max_yaw_rate);
  const Eigen::Vector3d p_new = ref_.p_W + v * dt_s;
  const double yaw_new = WrapAngle(ref_.yaw_rad + w * dt_s);
  blocked_ = false;
  const bool moving = v.norm() > 0.0 || w != 0.0;
  // A pose already too close (teleop started near a wall) may still move away.
  const bool improves = HullDistance(p_new, yaw_new) > HullDistance(ref_.p_W, ref_.yaw_rad);
  if (!moving || PoseClear(p_new, yaw_new) || (improves && !PoseClear(ref_.p_W, ref_.yaw_rad))) {
    ref_.p_W = p_new;
    ref_.v_W = v;
    ref_.yaw_rad = yaw_new;
    ref_.yaw_rate = w;
  } else if (w != 0.0 && PoseClear(p_new, ref_.yaw_rad)) {
    // The turn is what collides: translate only.
    ref_.p_W = p_new;
    ref_.v_W = v;
    ref_.yaw_rate = 0.0;
    blocked_ = true;
  } else {
    ref_.v_W.setZero();
    ref_.yaw_rate = 0.0;
    blocked_ = true;
  }
  ref_.a_W.setZero();
  return ref_;
}

}  // namespace asv::executive
