// The simulated ducted-fan vehicle (sim module): translational
// dynamics of a 0.50 x 0.50 x 0.20 m body with thrust / tilt limits, drag, a
// first-order attitude (acceleration) response and yaw response, optional
// seeded wind gusts and sensor noise; the low-level controller of each
// ControlMode; wall contact as a spring-damper normal force with Coulomb
// friction against the exact scene geometry (core Shape / Scenario), and
// collision counting. Implements VehicleInterface; steps on the simulated
// clock with a fixed internal step (1 ms default). Deterministic for a seed.
//
// Frames: world W (z up), body B (x forward, y left, z up). T_W_B maps B into W.
// Simplifications (stated): the contact hull is the body box upright at the
// vehicle's yaw (roll / pitch of a few degrees are ignored for contact); contact
// forces act on the centre of mass (no contact torques); gravity is cancelled
// by the nominal hover thrust, so the actuator acceleration below excludes it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/random.h"
#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/core/vehicle_body.h"
#include "asv/core/vehicle_interface.h"

namespace asv::sim {

struct VehicleParams {
  double mass_kg = 2.5;
  Eigen::Vector3d size_m = VehicleBodySize();  // body box, x y z (core/vehicle_body.h)
  double max_tilt_rad = 0.35;     // horizontal acceleration limit g * tan(tilt) = 3.6 m/s^2
  double max_acc_up_mps2 = 4.0;   // vertical thrust margin above hover
  double max_acc_down_mps2 = 4.0;
  double tau_att_s = 0.08;        // first-order response of the actuator acceleration (attitude loop)
  double tau_yaw_s = 0.10;        // first-order yaw-rate response
  double drag_lin_Nspm = 0.3;     // linear drag, N per m/s
  double drag_quad_Ns2pm2 = 0.2;  // quadratic drag, N per (m/s)^2
  // Contact (spring-damper normal force, regularised Coulomb friction).
  double contact_stiffness_Npm = 2000.0;
  double contact_damping_Nspm = 60.0;
  double friction_mu = 0.3;
  double friction_v_eps_mps = 0.005;  // below this sliding speed friction ramps linearly to 0
  Status Validate() const;
};

struct ControllerGains {
  double kp = 4.0, kd = 4.0;           // position tracking, 1/s^2 and 1/s (critically damped)
  // Integral of the position error (1/s^3; stable for ki < kp * kd), rejecting
  // slow gusts; integrated only within integral_zone_m of the reference and
  // clamped to integral_max_mps2, reset on every mode switch.
  double ki = 2.0;
  double integral_zone_m = 0.3;
  double integral_max_mps2 = 1.0;
  double max_acc_mps2 = 2.0;           // commanded acceleration limit of the flight controllers
  double yaw_kp = 3.0;                 // 1/s
  double brake_decel_mps2 = 1.5;       // kBrake: constant deceleration a_max of the brake
  double brake_stop_speed_mps = 0.03;  // kBrake: below this speed, hold the position reached
  // Contact (kDocked / kSlide in contact): force regulation along the normal,
  // position tracking with integral and friction feed-forward along the surface.
  double force_kp = 1.0;               // extra push per N of force error
  double force_ki = 4.0;               // 1/s
  double normal_kd = 6.0;              // 1/s, damping of the normal velocity
  double tangent_kp = 6.0, tangent_kd = 5.0, tangent_ki = 3.0;
};

struct DisturbanceOptions {
  double wind_sigma_N = 0.0;        // stationary std of the gust force per axis (0: off)
  double wind_tau_s = 2.0;          // gust correlation time (Ornstein-Uhlenbeck)
  double position_noise_m = 0.0;    // std of the reported position per axis
  double velocity_noise_mps = 0.0;  // std of the reported velocity per axis
  std::uint64_t seed = 1;
  // InvalidInput for a negative std or a non-positive correlation time.
  Status Validate() const;
};

struct SimOptions {
  VehicleParams vehicle;
  ControllerGains gains;
  DisturbanceOptions disturbances;
  SimTimeNs step_ns = 1'000'000;  // fixed internal step (1 ms)
  Status Validate() const;
};

// A contact with scene geometry outside the contact / ground modes.
struct CollisionEvent {
  SimTimeNs t = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // the deepest hull point
  std::string object;
  ControlMode mode = ControlMode::kHover;
  double speed_mps = 0.0;  // vehicle speed at impact
};

class SimVehicle final : public VehicleInterface {
 public:
  // `scenario` must outlive the vehicle. Starts at rest at `start` (roll =
  // pitch = 0) in kLanded when `landed`, else kHover holding the start pose.
  SimVehicle(const Scenario* scenario, const SimOptions& options, const Transform& start, bool landed);

  // VehicleInterface. State() carries the configured sensor noise.
  VehicleState State() const override { return measured_; }
  // Refuses kSlide without contact and any mode but kTakeOff / kLanded from kLanded.
  Status SetMode(ControlMode mode) override;
  void SendReference(const Reference& ref) override { ref_ = ref; }

  // Advances the simulation by whole internal steps until time() >= t.
  void StepTo(SimTimeNs t);
  SimTimeNs time() const { return truth_.t; }

  // Noise-free state.
  const VehicleState& TrueState() const { return truth_; }
  // Magnitude of the summed contact normal forces at the last step, N.
  double ContactNormalForce() const { return contact_normal_N_; }
  // Unit contact normal (from the surface towards the vehicle) of the last
  // contact, zero before any contact.
  const Eigen::Vector3d& ContactNormal() const { return contact_normal_W_; }
  const std::vector<CollisionEvent>& Collisions() const { return collisions_; }
  const SimOptions& options() const { return options_; }

  // Penetration depth (m, > 0 when touching) and unit normal (towards the hull)
  // of the body box at (p_W, yaw) against one object; exact geometry of core
  // Shape sampled at 66 points of the box surface. Exposed for tests.
  static double Penetration(const Shape& shape, const Eigen::Vector3d& size_m, const Eigen::Vector3d& p_W,
                            double yaw_rad, Eigen::Vector3d* normal_W, Eigen::Vector3d* deepest_W);

 private:
  Eigen::Vector3d ControlAcceleration(double dt);
  void Step();

  const Scenario* scenario_;
  SimOptions options_;
  VehicleState truth_;
  VehicleState measured_;
  Reference ref_;
  Eigen::Vector3d a_act_W_ = Eigen::Vector3d::Zero();  // actuator acceleration (excl. gravity)
  double yaw_ = 0.0;
  double yaw_rate_ = 0.0;
  Eigen::Vector3d wind_N_ = Eigen::Vector3d::Zero();
  RandomStream rng_;
  // Contact state.
  double contact_normal_N_ = 0.0;
  Eigen::Vector3d contact_normal_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d contact_force_W_ = Eigen::Vector3d::Zero();
  std::vector<bool> touching_;  // per scenario object, at the last step
  // Controller memory.
  double force_integral_ = 0.0;
  Eigen::Vector3d tangent_integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_integral_ = Eigen::Vector3d::Zero();  // m s
  bool brake_holding_ = false;
  Eigen::Vector3d brake_hold_p_ = Eigen::Vector3d::Zero();
  std::vector<CollisionEvent> collisions_;
};

}  // namespace asv::sim
