// State and motion validity for the path planner (section 1.2: minimal distance
// from obstacles, tied to the operative mode; maximum pitch and yaw). One
// interface (OMPL-style) with two implementations: ClearanceValidityChecker on a
// MapQuery (the vehicle's bounding sphere plus a mode margin, against the grid's
// distance field) and, in supercover.h, the exact-voxel checker of the Moving AI
// benchmark. World frame, metres, radians.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/geometry.h"
#include "asv/core/status.h"
#include "asv/planning/map_query.h"

namespace asv::planning {

// The operative modes whose controllers differ in accuracy, hence in the minimum
// obstacle distance the planner keeps (section 1.2, "Minimal distance").
enum class OperativeMode { kFreeFlight, kApproach, kContact };
const char* OperativeModeName(OperativeMode m);
Result<OperativeMode> ParseOperativeMode(const std::string& name);

enum class UnknownPolicy {
  kAllowWithCost,  // unknown cubes are flyable; c_unk of equation (1) penalises them
  kForbid,         // a state whose bounding sphere touches an unknown cube is invalid
};

struct ValidityOptions {
  // Vehicle 0.50 x 0.50 x 0.20 m (ARCHITECTURE.md): a ducted fan, i.e. a disc
  // 0.50 m across and 0.20 m tall inside that box. We use the disc's bounding
  // sphere, radius sqrt(0.25^2 + 0.10^2) = 0.269 m: independent of yaw, one
  // distance-field lookup per state. (The box's own bounding sphere, kVehicleRadiusM, would
  // not fit the paper's indoor start and target poses 0.50 m from the walls once
  // a mode distance is added.) Set kVehicleRadiusM (core/vehicle_body.h) for a square airframe.
  double vehicle_radius_m = 0.269;
  // Minimum distance between the vehicle's bounding sphere and obstacles, per mode.
  double min_distance_free_flight_m = 0.10;
  double min_distance_approach_m = 0.05;
  double min_distance_contact_m = 0.0;
  OperativeMode mode = OperativeMode::kFreeFlight;
  UnknownPolicy unknown = UnknownPolicy::kAllowWithCost;
  // Maximum pitch (climb or descent angle of a segment against the horizontal);
  // pi/2 disables the constraint.
  double max_pitch_rad = 1.5707963267948966;
  // Maximum change of heading (yaw) between consecutive segments; pi disables it.
  // Segments shorter than 1 mm horizontally have no heading and are not checked.
  double max_yaw_change_rad = 3.141592653589793;
  // Maximum pitch of a segment that passes through space the map has not
  // observed (a cube of MapCell::kUnknown at a sample of its centre line, or
  // `unknown_probe_half_height_m` above or below it: the body's top and
  // bottom). A body-fixed forward camera sees where a segment climbs or
  // descends only within its vertical half field of view: a steeper segment
  // into unknown space flies where nothing has been seen. Segments through
  // observed space may be as steep as max_pitch_rad. pi/2 disables it.
  double max_pitch_unknown_rad = 1.5707963267948966;
  double unknown_probe_half_height_m = 0.10;
  // Steepest descent of a segment along which the lower half of the body (a
  // cylinder of radius unknown_probe_radius_m from the centre line down to
  // unknown_probe_half_height_m below it, and the mode's minimum distance
  // further down) meets an unknown cube. A forward
  // camera does not see below a descent steeper than its vertical half field
  // of view, so such a segment would lower the body onto whatever the unseen
  // cube holds (the top of an object the camera saw only from the side); a
  // steep descent through observed space, or a shallow one the camera
  // watches, stays allowed. pi/2 disables it.
  double max_descent_unknown_rad = 1.5707963267948966;
  // The body's reach from its centre line at any heading: half the diagonal
  // of the 0.50 x 0.50 m footprint.
  double unknown_probe_radius_m = 0.3535533905932738;

  // vehicle_radius_m + the current mode's minimum distance: the smallest allowed
  // DistanceToObstacle of a path point.
  double RequiredClearance() const;
  Status Validate() const;
};

// Pure virtual validity (OMPL's StateValidityChecker + MotionValidator in one).
// Implementations are immutable after construction and safe to query from
// several threads.
class ValidityChecker {
 public:
  virtual ~ValidityChecker() = default;
  // The search space: states outside are invalid.
  virtual Aabb Bounds() const = 0;
  virtual bool StateValid(const Eigen::Vector3d& p) const = 0;
  // Every point of the straight segment a-b is valid and the segment respects the
  // pitch limit. Precondition: nothing about a, b (they are checked too).
  virtual bool MotionValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const = 0;
  // Margin of p to the nearest invalid configuration, metres (>= 0; 0 when
  // invalid or unknown); used for cost and for segment constraints.
  virtual double Clearance(const Eigen::Vector3d& p) const = 0;
  // Heading constraint between the segments a-b and b-c.
  virtual double MaxYawChange() const = 0;
  // The finest step motion checks use, metres.
  virtual double Resolution() const = 0;
};

// Heading change between the segments a-b and b-c, radians in [0, pi]; 0 when
// either segment has no horizontal extent (vertical or zero-length).
double YawChange(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);
// Pitch of segment a-b, radians in [-pi/2, pi/2] (positive climbing).
double SegmentPitch(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// Validity against a MapQuery's distance field. A state is valid when it lies in
// `bounds` (the scenario's search space), DistanceToObstacle >= RequiredClearance
// and, with UnknownPolicy::kForbid, DistanceToUnknown >= vehicle_radius_m.
// Motion checks sphere-trace: from a valid point with free margin m the next
// sample is max(m, resolution / 2) further, so every point of the segment lies in
// a certified free ball or within half a cube of a checked sample. A segment
// steeper than max_pitch_unknown_rad is also sampled every half cube for
// unknown cubes on its centre line and at the body's top and bottom (three
// CellAt lookups per sample; only steep segments pay it). A segment descending
// more steeply than max_descent_unknown_rad is sampled every half cube for
// unknown cubes in the lower half of the body and the mode's distance below it
// (a lattice of one cube's pitch in layers a cube apart; about 135 CellAt
// lookups per sample for the default body, free-flight distance and cube).
class ClearanceValidityChecker final : public ValidityChecker {
 public:
  // `map` must outlive the checker. Precondition: options.Validate().ok().
  ClearanceValidityChecker(const MapQuery* map, const Aabb& bounds, const ValidityOptions& options);

  Aabb Bounds() const override { return bounds_; }
  bool StateValid(const Eigen::Vector3d& p) const override;
  bool MotionValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override;
  double Clearance(const Eigen::Vector3d& p) const override;
  double MaxYawChange() const override { return options_.max_yaw_change_rad; }
  double Resolution() const override { return map_->Resolution(); }

  const MapQuery& map() const { return *map_; }
  const ValidityOptions& options() const { return options_; }
  double required_clearance() const { return required_; }

 private:
  // Free margin of p (>= 0 when valid), -1 when invalid.
  double Margin(const Eigen::Vector3d& p) const;
  // Whether a sample of segment a-b (every half cube) has an unknown cube at
  // one of `probes` (offsets from the sample): pitch_probes_ (the centre line,
  // unknown_probe_half_height_m above and below it) or descent_probes_ (the
  // lower half of the body).
  bool MeetsUnknown(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const std::vector<Eigen::Vector3d>& probes) const;
  const MapQuery* map_;
  Aabb bounds_;
  ValidityOptions options_;
  double required_;
  double sin_max_pitch_;
  double sin_max_pitch_unknown_;
  double sin_max_descent_unknown_;
  std::vector<Eigen::Vector3d> pitch_probes_;
  std::vector<Eigen::Vector3d> descent_probes_;
};

}  // namespace asv::planning
