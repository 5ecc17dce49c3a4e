// Control manager (paper, section 1.4: the PR "exploits the Control Manager (CM)
// to select the low-level controller responsible for the execution depending on
// the micro-action"): a hybrid automaton over the vehicle's ControlMode. Edges
// carry guards (e.g. docking only from approach, close to the surface and slow
// enough), modes carry invariants; a switch that is not an edge or whose guard
// fails is refused with a reason. Each mode states its tracking accuracy (the
// planner's md uses it) and its speed limit (the planner's ms uses it).
// Pure logic: the caller (primitive supervisor) applies an accepted switch to
// the VehicleInterface. World frame, metres, seconds.
#pragma once

#include <array>
#include <limits>
#include <utility>
#include <vector>

#include "asv/core/status.h"
#include "asv/core/vehicle_interface.h"

namespace asv::executive {

inline constexpr int kNumControlModes = 11;

struct ModeSpec {
  double tracking_tolerance_m = 0.1;  // max deviation from the reference the controller holds
  double speed_limit_mps = 0.3;       // max reference speed in this mode
};

struct ControlManagerOptions {
  // Per mode, indexed by static_cast<int>(ControlMode).
  std::array<ModeSpec, kNumControlModes> specs = {{
      {0.02, 0.0},   // landed
      {0.10, 0.30},  // take-off
      {0.05, 0.10},  // hover
      {0.15, 0.50},  // free flight
      {0.05, 0.20},  // approach
      {0.02, 0.05},  // docked (docking manoeuvre and holding contact)
      {0.02, 0.10},  // slide
      {0.05, 0.10},  // undock
      {0.30, 1.00},  // brake (tolerance: the stop-distance margin; limit: highest entry speed)
      {0.20, 0.30},  // teleoperation
      {0.10, 0.30},  // land
  }};
  double takeoff_min_height_m = 0.30;   // TakeOff -> Hover: hull bottom at least this above ground
  double hover_max_speed_mps = 0.10;    // "at rest" for Brake/TakeOff/Teleop -> Hover, Land -> Landed, Hover -> Land
  double dock_max_distance_m = 0.60;    // Approach -> Docked: hull front within this of the surface
  double dock_max_speed_mps = 0.05;     // Approach -> Docked: slower than this
  double slide_min_force_N = 1.0;       // Docked -> Slide: in contact with at least this normal force
  double undock_min_distance_m = 0.05;  // Undock -> Approach/Hover: free of the surface by this
  double land_max_height_m = 0.05;      // Land -> Landed: hull bottom within this of the ground
  double invariant_speed_factor = 1.25; // invariant: speed <= factor * the mode's speed limit
  Status Validate() const;
};

// What the guards and invariants look at. The caller fills the geometric terms
// from the micro-action (the surface being docked) or the map.
struct GuardInput {
  VehicleState state;
  double surface_distance_m = std::numeric_limits<double>::infinity();  // hull front to surface
  double height_above_ground_m = std::numeric_limits<double>::infinity();  // hull bottom to ground
};

class ControlManager {
 public:
  explicit ControlManager(ControlManagerOptions options = {}, ControlMode initial = ControlMode::kLanded);

  ControlMode mode() const { return mode_; }
  const ModeSpec& Spec(ControlMode m) const { return options_.specs[static_cast<size_t>(m)]; }
  const ModeSpec& CurrentSpec() const { return Spec(mode_); }
  const ControlManagerOptions& options() const { return options_; }

  // True when from -> to is an edge of the automaton (guards aside).
  static bool IsEdge(ControlMode from, ControlMode to);
  // All edges, for documentation and tests.
  static std::vector<std::pair<ControlMode, ControlMode>> Edges();

  // Ok when switching from the current mode to `to` is allowed now; otherwise
  // Failed with the reason (not an edge, or which guard failed and by how much).
  // Staying in the current mode is always allowed.
  Status CheckSwitch(ControlMode to, const GuardInput& in) const;
  // CheckSwitch, then takes the edge.
  Status Switch(ControlMode to, const GuardInput& in);
  // The current mode's invariant: Failed with the reason when it is violated
  // (e.g. speed above the mode's limit, contact lost while sliding, contact in
  // free flight). The caller decides the reaction (brake, undock, ...).
  Status CheckInvariant(const GuardInput& in) const;
  // Forces the mode without guards, for a vehicle that switched by itself
  // (e.g. a vehicle reset); logs nothing.
  void Reset(ControlMode mode) { mode_ = mode; }

 private:
  ControlManagerOptions options_;
  ControlMode mode_;
};

}  // namespace asv::executive
