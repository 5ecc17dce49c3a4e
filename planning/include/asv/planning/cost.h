// The path cost of equation (1), section 1.2:
//   c(path) = c_lng p_lng + c_ang p_ang + c_way p_way + c_obs p_obs + c_unk p_unk.
// Each term (path = waypoints q_0 .. q_n, segments s_i = q_i q_{i+1}):
//   c_lng  length: sum_i |q_{i+1} - q_i|, metres.
//   c_ang  angular variation: sum over interior waypoints q_i (0 < i < n) of the
//          heading change |yaw(s_i) - yaw(s_{i-1})| (wrapped to [0, pi]; 0 when a
//          segment is vertical) plus the pitch change |pitch(s_i) - pitch(s_{i-1})|,
//          radians. A straight path costs 0.
//   c_way  number of segments n (waypoints minus one): fewer segments preferred.
//   c_obs  obstacle proximity: integral over the path of
//          max(0, 1 - (d(s) - d_req) / r_obs) ds, metres, where d(s) is the
//          map's DistanceToObstacle, d_req the required clearance (validity.h)
//          and r_obs = obstacle_influence_m: 1 per metre flown at the clearance
//          limit, falling linearly to 0 at r_obs beyond it.
//   c_unk  unknown proximity: integral of max(0, 1 - u(s) / r_unk) ds, metres,
//          u(s) = DistanceToUnknown (0 inside unknown cubes), r_unk =
//          unknown_influence_m: 1 per metre flown through unexplored cubes.
// The integrals use the midpoint rule with steps no longer than the map cube.
#pragma once

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/core/waypoint.h"
#include "asv/planning/map_query.h"

namespace asv::planning {

struct CostWeights {
  double length = 1.0;    // p_lng, per metre
  double angular = 0.2;   // p_ang, per radian
  double waypoints = 0.1; // p_way, per segment
  double obstacle = 1.0;  // p_obs, per metre of c_obs
  double unknown = 2.0;   // p_unk, per metre of c_unk
  // Length only (the acceptance comparison against the optimum).
  static CostWeights LengthOnly() { return {1.0, 0.0, 0.0, 0.0, 0.0}; }
};

struct CostOptions {
  CostWeights weights;
  double obstacle_influence_m = 1.0;  // r_obs
  double unknown_influence_m = 0.5;   // r_unk
  // d_req: the validity checker's required clearance (ValidityOptions).
  double required_clearance_m = 0.369;
  Status Validate() const;
};

struct CostTerms {
  double length = 0.0, angular = 0.0, waypoints = 0.0, obstacle = 0.0, unknown = 0.0;
  double total = 0.0;  // the weighted sum of equation (1)
};

// Evaluates equation (1). `map` may be null when the obstacle and unknown weights
// are zero (their terms are then 0). Thread-safe (const).
class CostModel {
 public:
  // `map` must outlive the model. Precondition: options.Validate().ok().
  CostModel(const MapQuery* map, const CostOptions& options);

  CostTerms Evaluate(const Path& path) const;
  CostTerms Evaluate(const std::vector<Eigen::Vector3d>& points) const;
  // The weighted cost of one segment (length, obstacle, unknown terms and one
  // c_way unit), without the angular terms at its ends.
  double SegmentCost(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  // The weighted angular cost at waypoint b between segments a-b and b-c.
  double JunctionCost(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c) const;
  // Unweighted heading plus pitch change at b, radians.
  static double AngularChange(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c);
  // A lower bound of the total cost of any path from a to b (the straight line's
  // length term), for thresholds.
  double LowerBound(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  const CostOptions& options() const { return options_; }

 private:
  void SegmentTerms(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double* obstacle,
                    double* unknown) const;
  const MapQuery* map_;
  CostOptions options_;
};

// Paths as the paper defines them: yaw of each waypoint points to the next one;
// the last waypoint keeps `goal_yaw_rad`. A waypoint whose next one lies straight
// above or below keeps the previous yaw.
Path MakePath(const std::vector<Eigen::Vector3d>& points, double start_yaw_rad,
              double goal_yaw_rad);
std::vector<Eigen::Vector3d> Positions(const Path& path);

}  // namespace asv::planning
