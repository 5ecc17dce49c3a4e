// The abstract vehicle seen by the executive: the simulated vehicle
// (sim::SimVehicle) and any real vehicle implement it, so the executive never
// includes sim and sim never depends on the executive (ARCHITECTURE.md layering).
// Frames: world W (z up), body B (x forward, y left, z up); T_W_B maps B into W.
// Units: metres, seconds, radians, newtons; times are simulated ns (core/time.h).
#pragma once

#include <string_view>

#include <Eigen/Core>

#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/core/time.h"

namespace asv {

// Flight / contact modes of the control manager's hybrid automaton (paper,
// low-level supervision: "control manager"). The vehicle's low-level controller
// depends on the mode: position tracking with feed-forward in the flight modes,
// force-regulated contact in kDocked / kSlide, direct velocity in kTeleop.
enum class ControlMode {
  kLanded,
  kTakeOff,
  kHover,
  kFreeFlight,
  kApproach,
  kDocked,
  kSlide,
  kUndock,
  kBrake,
  kTeleop,
  kLand,
};

// Lower-case name of a mode ("free_flight", ...), for logs and messages.
std::string_view ControlModeName(ControlMode mode);

// What the vehicle reports about itself at time t.
struct VehicleState {
  SimTimeNs t = 0;
  Transform T_W_B = Transform::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();      // m/s, world frame
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  // rad/s, body frame
  ControlMode mode = ControlMode::kLanded;
  bool in_contact = false;                            // touching a scene surface
  Eigen::Vector3d contact_force_W = Eigen::Vector3d::Zero();  // N, force ON the vehicle
};

// One reference sample for the low-level controller (trajectory supervisor output).
// In the contact modes, contact_force_N is the desired normal push against the
// surface (N, >= 0); in kTeleop, v_W and yaw_rate are the commanded velocities.
struct Reference {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  // m/s^2
  double yaw_rad = 0.0;
  double yaw_rate = 0.0;  // rad/s
  double contact_force_N = 0.0;
};

class VehicleInterface {
 public:
  virtual ~VehicleInterface() = default;
  // The latest state (t is the vehicle's clock).
  virtual VehicleState State() const = 0;
  // Switches the low-level controller. The control manager checks the guards
  // first; the vehicle may still refuse (e.g. kDocked without contact).
  virtual Status SetMode(ControlMode mode) = 0;
  // The reference the current mode's controller tracks until the next one.
  virtual void SendReference(const Reference& ref) = 0;
};

}  // namespace asv
