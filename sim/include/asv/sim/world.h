// The simulated world of a closed-loop run: the vehicle's dynamics
// (SimVehicle) and IMU (ImuModel), and the scene's dynamic objects and
// measurements of the truth that the autonomy stack never sees:
//
// - Pop-up obstacles (the paper's unexpected obstacles, section 2): an object
//   with popup_ttc_s >= 0 is hidden until the vehicle's time to contact with
//   it along the path it flies falls to popup_ttc_s (distance along the path
//   until the hull's circumscribed sphere, radius kVehicleRadiusM, would touch
//   the object, over the current speed, at least popup_speed_min_mps).
// - Collisions: the vehicle's contact model counts contacts with the permanent
//   objects outside the contact and ground modes (SimVehicle::Collisions); it
//   leaves pop-up objects out (they exert no force), so their contacts are
//   counted here with the same hull test. Episodes: entering contact counts once.
// - Clearance: the distance from the hull (the 0.50 x 0.50 x 0.20 m body box at
//   the true position and yaw, hull_clearance.h) to every visible object's
//   surface, its minimum over the run, and clearance violations: episodes in
//   which, per object, the hull comes closer than the clearance required at
//   that tick (the executive's current free-flight segment's; negative: no
//   requirement, e.g. docking). An episode ends once the clearance is back
//   above required + clearance_hysteresis_m. The old centre-based figure (body
//   centre's distance minus kVehicleRadiusM) is kept alongside.
//
// The closed loop calls, per control tick at time t (vehicle at t): Observe*
// after perception and the executive, then StepTo(t + dt). Deterministic; no
// random draws besides the vehicle's and the IMU's own streams. Not thread-safe.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/imu.h"
#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/core/waypoint.h"
#include "asv/sim/imu_model.h"
#include "asv/sim/sim_vehicle.h"

namespace asv::sim {

struct WorldOptions {
  SimOptions vehicle;
  // Speed floor of the pop-ups' time to contact (a mission's minimum speed).
  double popup_speed_min_mps = 0.1;
  bool imu = true;  // sample the IMU (false: TakeImu returns nothing)
  ImuModelOptions imu_model;
  double clearance_hysteresis_m = 0.01;
  Status Validate() const;
};

// A pop-up object made visible.
struct PopupReveal {
  std::size_t object = 0;  // index into Scenario::objects
  double distance_m = 0.0;  // along the path until contact
  double ttc_s = 0.0;
};

// The start of a clearance-violation episode.
struct ClearanceViolation {
  SimTimeNs t = 0;
  std::size_t object = 0;
  double clearance_m = 0.0;  // hull clearance at the episode's first tick
  double required_m = 0.0;
};

// What one Observe call found.
struct WorldObservation {
  std::vector<CollisionEvent> collisions;  // new contacts: pop-ups first, then the vehicle's
  std::vector<ClearanceViolation> violations;
  double clearance_m = std::numeric_limits<double>::infinity();  // hull, nearest visible object
};

class World {
 public:
  // `scenario` must outlive the world. The vehicle starts at rest at `start`
  // (landed when `landed`); every pop-up object starts hidden.
  World(const Scenario* scenario, const WorldOptions& options, const Transform& start, bool landed);

  SimVehicle& vehicle() { return vehicle_; }
  const SimVehicle& vehicle() const { return vehicle_; }
  const VehicleState& truth() const { return vehicle_.TrueState(); }
  bool visible(std::size_t object) const { return visible_[object]; }

  // Reveals the hidden pop-ups whose time to contact along `path` (from the
  // true position, at the true speed) has fallen to their popup_ttc_s.
  std::vector<PopupReveal> RevealPopups(const Path& path);

  // Collisions and clearance of the current true state at tick t;
  // required_clearance_m < 0: no clearance requirement at this tick.
  WorldObservation Observe(SimTimeNs t, double required_clearance_m);

  // Steps the dynamics to t (whole internal steps), sampling the IMU at each
  // of its sample times on the way.
  void StepTo(SimTimeNs t);
  // The IMU samples with time <= t not taken yet, oldest first (removed).
  std::vector<ImuSample> TakeImu(SimTimeNs t);
  const ImuModel* imu() const { return imu_ ? &*imu_ : nullptr; }

  int collisions() const { return static_cast<int>(vehicle_.Collisions().size()) + popup_collisions_; }
  int clearance_violations() const { return n_violations_; }
  double min_clearance_m() const { return min_clearance_; }
  double min_centre_clearance_m() const { return min_centre_clearance_; }
  // Over the ticks with a requirement (>= 0); +inf when there was none.
  double min_free_flight_clearance_m() const { return min_free_flight_clearance_; }

 private:
  double HullClearanceTo(std::size_t object) const;

  const Scenario* scenario_;
  WorldOptions options_;
  SimVehicle vehicle_;
  std::optional<ImuModel> imu_;
  SimTimeNs next_imu_t_ = 0;
  std::vector<ImuSample> imu_buffer_;
  std::vector<bool> visible_;
  std::vector<bool> popup_touching_;
  std::vector<bool> violating_;
  std::size_t vehicle_collisions_seen_ = 0;
  int popup_collisions_ = 0;
  int n_violations_ = 0;
  double min_clearance_ = std::numeric_limits<double>::infinity();
  double min_centre_clearance_ = std::numeric_limits<double>::infinity();
  double min_free_flight_clearance_ = std::numeric_limits<double>::infinity();
};

}  // namespace asv::sim
