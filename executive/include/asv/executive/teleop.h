// Teleoperation input, "Teleman" (paper, section 1.4: "the operator can always
// switch to a manual control, in this case TS should monitor the trajectory
// provided by Teleman"). Velocity commands are integrated into a position
// reference (for the kTeleop position / velocity controller) that is checked
// against the map before every step: the vehicle's hull, grown by md (the
// minimum distance), must stay clear of obstacle cubes, so the reference stops
// short of obstacles at md (and inside the search space, when one is given).
// World frame W; commands in the body's yaw frame or in W (options).
#pragma once

#include <Eigen/Core>

#include <optional>

#include "asv/core/geometry.h"
#include "asv/core/status.h"
#include "asv/core/vehicle_body.h"
#include "asv/core/vehicle_interface.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::executive {

// The frame of an operator command's horizontal velocity.
enum class TeleopFrame {
  kBodyYaw,  // x forward, y left (the body's yaw frame)
  kWorld,    // W's x and y
};

// Operator command: horizontal velocity (in the options' frame), vertical
// velocity along world z, yaw rate. m/s, rad/s.
struct TeleopCommand {
  double vx = 0.0, vy = 0.0, vz = 0.0, yaw_rate = 0.0;
};

struct TelemanOptions {
  double md_m = 0.20;             // minimum hull-to-obstacle distance (the teleop mode's tolerance)
  double max_speed_mps = 0.30;    // command speed clamp (the teleop mode's speed limit)
  double max_yaw_rate = 0.5;      // rad/s
  Eigen::Vector3d body_size_m = VehicleBodySize();
  TeleopFrame frame = TeleopFrame::kBodyYaw;
  // When set, a pose whose centre leaves these bounds is not clear.
  std::optional<Aabb> bounds;
  Status Validate() const;
};

class Teleman {
 public:
  // `map` is not owned and must outlive the Teleman.
  Teleman(const mapping::VoxelGrid* map, TelemanOptions options = {});

  // Starts the reference at the vehicle's pose, at rest.
  void Reset(const VehicleState& state);
  // Integrates the command over dt seconds; the move (and the turn) is taken
  // only if the hull at the new pose keeps md from every obstacle cube, else
  // the reference stops where it is (velocity zero) and blocked() is true.
  const Reference& Step(const TeleopCommand& cmd, double dt_s);
  const Reference& reference() const { return ref_; }
  bool blocked() const { return blocked_; }
  // True when the hull at (p, yaw) keeps md from every obstacle cube: each of
  // 26 hull points (corners, edge and face centres) has a cube-centre distance
  // >= md + half a cube (the obstacle cube's half size); and p lies in the
  // bounds when the options give them.
  bool PoseClear(const Eigen::Vector3d& p_W, double yaw_rad) const;
  // The smallest cube-centre obstacle distance over those hull points, metres.
  double HullDistance(const Eigen::Vector3d& p_W, double yaw_rad) const;

 private:
  const mapping::VoxelGrid* map_;
  TelemanOptions options_;
  Reference ref_;
  bool blocked_ = false;
};

}  // namespace asv::executive
