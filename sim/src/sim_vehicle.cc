#include "asv/sim/sim_vehicle.h"

#include <algorithm>
#include <cmath>

#include "asv/core/imu.h"
#include "asv/core/pose.h"

namespace asv::sim {
namespace {

bool IsContactMode(ControlMode m) {
  return m == ControlMode::kDocked || m == ControlMode::kSlide || m == ControlMode::kUndock;
}
bool IsGroundMode(ControlMode m) {
  return m == ControlMode::kLanded || m == ControlMode::kTakeOff || m == ControlMode::kLand;
}

// 66 points on the surface of the unit box [-0.5, 0.5]^3 (a 5 x 5 x 3 lattice's
// boundary), in body coordinates once scaled by the box size.
const std::vector<Eigen::Vector3d>& UnitHullPoints() {
  static const std::vector<Eigen::Vector3d> pts = [] {
    std::vector<Eigen::Vector3d> v;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        for (int k = 0; k < 3; ++k)
          if (i == 0 || i == 4 || j == 0 || j == 4 || k == 0 || k == 2)
            v.emplace_back(-0.5 + 0.25 * i, -0.5 + 0.25 * j, -0.5 + 0.5 * k);
    return v;
  }();
  return pts;
}

}  // namespace

Status VehicleParams::Validate() const {
  if (!(mass_kg > 0) || !(size_m.array() > 0).all() || !(tau_att_s > 0) || !(tau_yaw_s > 0) ||
      !(max_tilt_rad > 0 && max_tilt_rad < 1.4) || !(max_acc_up_mps2 > 0) || !(max_acc_down_mps2 > 0) ||
      drag_lin_Nspm < 0 || drag_quad_Ns2pm2 < 0 || !(contact_stiffness_Npm > 0) || contact_damping_Nspm < 0 ||
      friction_mu < 0 || !(friction_v_eps_mps > 0))
    return Status::InvalidInput("sim: vehicle parameters out of range (masses, sizes, time constants > 0)");
  return Status::Ok();
}

Status DisturbanceOptions::Validate() const {
  if (!(wind_sigma_N >= 0) || !(wind_tau_s > 0) || !(position_noise_m >= 0) || !(velocity_noise_mps >= 0))
    return Status::InvalidInput("sim: disturbance parameters must be >= 0");
  return Status::Ok();
}

Status SimOptions::Validate() const {
  ASV_RETURN_IF_ERROR(vehicle.Validate());
  if (step_ns <= 0 || step_ns > 10'000'000) return Status::InvalidInput("sim: step must be in (0, 10] ms");
  ASV_RETURN_IF_ERROR(disturbances.Validate());
  if (!(gains.max_acc_mps2 > 0) || !(gains.brake_decel_mps2 > 0))
    return Status::InvalidInput("sim: controller acceleration limits must be > 0");
  return Status::Ok();
}

double SimVehicle::Penetration(const Shape& shape, const Eigen::Vector3d& size_m, const Eigen::Vector3d& p_W,
                               double yaw_rad, Eigen::Vector3d* normal_W, Eigen::Vector3d* deepest_W) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double best = 0.0;
  Eigen::Vector3d best_q = p_W, best_n = Eigen::Vector3d::Zero();
  if (shape.type == ShapeType::kPlane) {
    // A finite plane has no inside: the vehicle is on the side of its centre,
    // and hull points past the plane (within the rectangle) penetrate.
    Eigen::Vector3d u, v;
    shape.PlaneAxes(&u, &v);
    Eigen::Vector3d n = shape.normal.normalized();
    if (n.dot(p_W - shape.center) < 0) n = -n;
    for (const auto& h : UnitHullPoints()) {
      const Eigen::Vector3d q = p_W + R * h.cwiseProduct(size_m);
      const Eigen::Vector3d d = q - shape.center;
      if (std::abs(d.dot(u)) > 0.5 * shape.size.x() || std::abs(d.dot(v)) > 0.5 * shape.size.y()) continue;
      const double depth = -d.dot(n);
      if (depth > best) {
        best = depth;
        best_q = q;
        best_n = n;
      }
    }
  } else {
    for (const auto& h : UnitHullPoints()) {
      const Eigen::Vector3d q = p_W + R * h.cwiseProduct(size_m);
      const double depth = -shape.SignedDistance(q);
      if (depth > best) {
        best = depth;
        best_q = q;
      }
    }
    if (best > 0.0) {
      // Outward normal: gradient of the signed distance (central differences).
      const double e = 1e-5;
      Eigen::Vector3d g;
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d dq = Eigen::Vector3d::Zero();
        dq[a] = e;
        g[a] = (shape.SignedDistance(best_q + dq) - shape.SignedDistance(best_q - dq)) / (2 * e);
      }
      best_n = g.norm() > 1e-9 ? Eigen::Vector3d(g.normalized()) : Eigen::Vector3d((p_W - best_q).normalized());
    }
  }
  if (normal_W) *normal_W = best_n;
  if (deepest_W) *deepest_W = best_q;
  return best;
}

SimVehicle::SimVehicle(const Scenario* scenario, const SimOptions& options, const Transform& start, bool landed)
    : scenario_(scenario), options_(options), rng_(options.disturbances.seed) {
  ASV_CHECK(scenario_ != nullptr, "SimVehicle needs a scenario");
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
  truth_.t = 0;
  yaw_ = YawOf(start);
  truth_.T_W_B = PoseFromYaw(start.translation(), yaw_);
  truth_.mode = landed ? ControlMode::kLanded : ControlMode::kHover;
  ref_.p_W = start.translation();
  ref_.yaw_rad = yaw_;
  touching_.assign(scenario_->objects.size(), false);
  measured_ = truth_;
}

Status SimVehicle::SetMode(ControlMode mode) {
  const ControlMode cur = truth_.mode;
  if (cur == ControlMode::kLanded && mode != ControlMode::kTakeOff && mode != ControlMode::kLanded)
    return Status::Failed(std::string("vehicle: cannot switch from landed to ") +
                          std::string(ControlModeName(mode)) + " (take off first)");
  if (mode == ControlMode::kSlide && contact_normal_N_ <= 0.0)
    return Status::Failed("vehicle: slide needs contact with a surface");
  truth_.mode = mode;
  measured_.mode = mode;
  force_integral_ = 0.0;
  tangent_integral_.setZero();
  position_integral_.setZero();
  brake_holding_ = false;
  if (mode == ControlMode::kLanded) {
    truth_.v_W.setZero();
    a_act_W_.setZero();
    yaw_rate_ = 0.0;
  }
  // Until the next reference: hold where the vehicle is.
  ref_ = Reference();
  ref_.p_W = truth_.T_W_B.translation();
  ref_.yaw_rad = yaw_;
  return Status::Ok();
}

void SimVehicle::StepTo(SimTimeNs t) {
  while (truth_.t < t) Step();
}

Eigen::Vector3d SimVehicle::ControlAcceleration(double dt) {
  const VehicleParams& vp = options_.vehicle;
  const ControllerGains& g = options_.gains;
  const Eigen::Vector3d p = truth_.T_W_B.translation();
  const Eigen::Vector3d v = truth_.v_W;
  // Drag feed-forward with the nominal model (the controller knows the airframe).
  const Eigen::Vector3d drag_comp = (vp.drag_lin_Nspm + vp.drag_quad_Ns2pm2 * v.norm()) * v / vp.mass_kg;
  auto limit = [&](Eigen::Vector3d a) {
    const double n = a.norm();
    return n > g.max_acc_mps2 ? Eigen::Vector3d(a * (g.max_acc_mps2 / n)) : a;
  };
  switch (truth_.mode) {
    case ControlMode::kLanded:
      return Eigen::Vector3d::Zero();
    case ControlMode::kBrake: {
      // Constant deceleration a_max against the velocity, then hold the point
      // where the speed fell below brake_stop_speed.
      if (!brake_holding_ && v.norm() < g.brake_stop_speed_mps) {
        brake_holding_ = true;
        brake_hold_p_ = p;
      }
      if (!brake_holding_) return -g.brake_decel_mps2 * v.normalized() + drag_comp;
      return limit(g.kp * (brake_hold_p_ - p) - g.kd * v + drag_comp);
    }
    case ControlMode::kDocked:
    case ControlMode::kSlide:
      if (contact_normal_N_ > 0.0) {
        const Eigen::Vector3d n = contact_normal_W_;
        const Eigen::Matrix3d Pt = Eigen::Matrix3d::Identity() - n * n.transpose();
        // Normal axis: regulate the contact force to ref.contact_force_N
        // (actuator pushes along -n; the wall pushes back with Fn).
        const double F_des = std::max(0.0, ref_.contact_force_N);
        const double err = F_des - contact_normal_N_;
        force_integral_ = std::clamp(force_integral_ + g.force_ki * err * dt, -20.0, 20.0);
        const double push_N = F_des + g.force_kp * err + force_integral_;
        const double a_n = -push_N / vp.mass_kg - g.normal_kd * v.dot(n);
        // Surface axes: track the reference with an integral, plus friction
        // feed-forward (measured normal force times nominal mu) along v_ref.
        const Eigen::Vector3d e = Pt * (ref_.p_W - p);
        tangent_integral_ = Pt * (tangent_integral_ + e * dt);
        Eigen::Vector3d a_t = Pt * (ref_.a_W + g.tangent_kp * e + g.tangent_kd * (ref_.v_W - v) +
                                    g.tangent_ki * tangent_integral_);
        const Eigen::Vector3d vt_ref = Pt * ref_.v_W;
        if (vt_ref.norm() > 1e-6)
          a_t += vp.friction_mu * contact_normal_N_ / vp.mass_kg *
                 std::min(1.0, vt_ref.norm() / vp.friction_v_eps_mps) * vt_ref.normalized();
        return a_n * n + limit(a_t) + drag_comp;
      }
      [[fallthrough]];  // no contact yet: fly to the reference (inside the surface)
    default: {
      // Position / velocity tracking with acceleration feed-forward and a
      // bounded integral (wind rejection).
      const Eigen::Vector3d e = ref_.p_W - p;
      if (e.norm() < g.integral_zone_m && g.ki > 0) {
        position_integral_ += e * dt;
        const double cap = g.integral_max_mps2 / g.ki;
        position_integral_ = position_integral_.cwiseMax(-cap).cwiseMin(cap);
      }
      return limit(ref_.a_W + g.kp * e + g.kd * (ref_.v_W - v) + g.ki * position_integral_) + drag_comp;
    }
  }
}

void SimVehicle::Step() {
  const VehicleParams& vp = options_.vehicle;
  const DisturbanceOptions& dist = options_.disturbances;
  const double dt = static_cast<double>(options_.step_ns) * 1e-9;
  truth_.t += options_.step_ns;
  if (truth_.mode == ControlMode::kLanded) {
    truth_.v_W.setZero();
    truth_.omega_B.setZero();
    measured_ = truth_;
    return;
  }
  // Controller and actuator: saturate (tilt and thrust limits), then the
  // first-order attitude response.
  Eigen::Vector3d a_cmd = ControlAcceleration(dt);
  const double h_max = kGravityMps2 * std::tan(vp.max_tilt_rad);
  const double h = a_cmd.head<2>().norm();
  if (h > h_max) a_cmd.head<2>() *= h_max / h;
  a_cmd.z() = std::clamp(a_cmd.z(), -vp.max_acc_down_mps2, vp.max_acc_up_mps2);
  a_act_W_ += (a_cmd - a_act_W_) * (dt / vp.tau_att_s);
  const double yaw_err = WrapAngle(ref_.yaw_rad - yaw_);
  const double yaw_rate_cmd = ref_.yaw_rate + options_.gains.yaw_kp * yaw_err;
  yaw_rate_ += (yaw_rate_cmd - yaw_rate_) * (dt / vp.tau_yaw_s);

  // Wind gusts: Ornstein-Uhlenbeck force with stationary std wind_sigma_N.
  if (dist.wind_sigma_N > 0) {
    const double s = dist.wind_sigma_N * std::sqrt(2.0 * dt / dist.wind_tau_s);
    for (int a = 0; a < 3; ++a) wind_N_[a] += -wind_N_[a] * dt / dist.wind_tau_s + s * rng_.Normal();
  }

  // Contact against the exact scene geometry.
  const Eigen::Vector3d p = truth_.T_W_B.translation();
  const Eigen::Vector3d& v = truth_.v_W;
  const double reach = 0.5 * vp.size_m.norm() + 0.05;
  contact_force_W_.setZero();
  contact_normal_N_ = 0.0;
  Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < scenario_->objects.size(); ++i) {
    const SceneObject& obj = scenario_->objects[i];
    bool touch = false;
    if (obj.popup_ttc_s < 0 && obj.shape.SignedDistance(p) < reach) {
      Eigen::Vector3d n, q;
      const double depth = Penetration(obj.shape, vp.size_m, p, yaw_, &n, &q);
      if (depth > 0.0) {
        touch = true;
        const double depth_rate = -v.dot(n);
        const double Fn = std::max(0.0, vp.contact_stiffness_Npm * depth + vp.contact_damping_Nspm * depth_rate);
        const Eigen::Vector3d vt = v - v.dot(n) * n;
        const double vt_n = vt.norm();
        Eigen::Vector3d Ff = Eigen::Vector3d::Zero();
        if (vt_n > 1e-12) Ff = -vp.friction_mu * Fn * std::min(1.0, vt_n / vp.friction_v_eps_mps) * (vt / vt_n);
        contact_force_W_ += Fn * n + Ff;
        contact_normal_N_ += Fn;
        normal_sum += Fn * n;
        const bool allowed = IsContactMode(truth_.mode) || (IsGroundMode(truth_.mode) && std::abs(n.z()) > 0.9);
        if (!touching_[i] && !allowed)
          collisions_.push_back({truth_.t, q, obj.name, truth_.mode, v.norm()});
      }
    }
    touching_[i] = touch;
  }
  if (normal_sum.norm() > 1e-9) contact_normal_W_ = normal_sum.normalized();

  // Translational dynamics (semi-implicit Euler).
  const Eigen::Vector3d drag = -(vp.drag_lin_Nspm + vp.drag_quad_Ns2pm2 * v.norm()) * v;
  const Eigen::Vector3d acc = a_act_W_ + (drag + wind_N_ + contact_force_W_) / vp.mass_kg;
  truth_.v_W += acc * dt;
  const Eigen::Vector3d p_new = p + truth_.v_W * dt;
  yaw_ = WrapAngle(yaw_ + yaw_rate_ * dt);
  // Attitude: thrust axis along (a_act + g z), then the yaw.
  const Eigen::Vector3d thrust = a_act_W_ + Eigen::Vector3d(0, 0, kGravityMps2);
  const Eigen::Quaterniond q_tilt = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), thrust);
  const Eigen::Quaterniond q = q_tilt * Eigen::Quaterniond(Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()));
  truth_.T_W_B = MakeTransform(q, p_new);
  truth_.omega_B = truth_.T_W_B.rotation().transpose() * Eigen::Vector3d(0, 0, yaw_rate_);
  truth_.in_contact = contact_normal_N_ > 0.0;
  truth_.contact_force_W = contact_force_W_;

  // Measurement (sensor noise).
  measured_ = truth_;
  if (dist.position_noise_m > 0)
    measured_.T_W_B.translation() +=
        dist.position_noise_m * Eigen::Vector3d(rng_.Normal(), rng_.Normal(), rng_.Normal());
  if (dist.velocity_noise_mps > 0)
    measured_.v_W += dist.velocity_noise_mps * Eigen::Vector3d(rng_.Normal(), rng_.Normal(), rng_.Normal());
}

}  // namespace asv::sim
