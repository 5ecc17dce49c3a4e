#include "mission_check.h"

#include <fmt/format.h>

#include "asv/core/vehicle_body.h"
#include "asv/sim/hull_clearance.h"

namespace asv::app {

std::string MissionProblem(const Scenario& sc) {
  constexpr double kStartPenetrationM = 0.005;
  const Waypoint& s = sc.mission.start;
  for (const auto& obj : sc.objects) {
    const double c = sim::HullClearance(obj.shape, VehicleBodySize(), s.p, s.yaw_rad);
    if (c < -kStartPenetrationM) {
      return fmt::format("mission start ({:.2f}, {:.2f}, {:.2f}) puts the hull {:.2f} m inside object '{}'", s.p.x(),
                         s.p.y(), s.p.z(), -c, obj.name);
    }
  }
  if (sc.mission.task != TaskKind::kInspect && sc.mission.task != TaskKind::kGoTo) return {};
  const Eigen::Vector3d tp = sc.mission.target.p;
  if (!sc.bounds.Contains(tp)) {
    return fmt::format("target ({:.2f}, {:.2f}, {:.2f}) is outside the scenario bounds", tp.x(), tp.y(), tp.z());
  }
  for (const auto& obj : sc.objects) {
    const double d = obj.shape.SignedDistance(tp);
    if (d < kVehicleRadiusM) {
      return fmt::format("target ({:.2f}, {:.2f}, {:.2f}) is {} object '{}' ({:.2f} m from its surface; the "
                         "vehicle needs {:.2f} m)",
                         tp.x(), tp.y(), tp.z(), d < 0 ? "inside" : "too close to", obj.name, d, kVehicleRadiusM);
    }
  }
  return {};
}

}  // namespace asv::app
