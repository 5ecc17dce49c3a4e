// A scenario: the world (bounds, objects with materials, light), the vehicle's
// start, the mission the user gives, speeds and perception settings. Scenarios
// come from YAML (scenarios/*.yaml, embedded in the binary, or a user's file);
// see docs/scenarios.md for the format. World frame, metres; YAML angles in degrees.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/geometry.h"
#include "asv/core/status.h"
#include "asv/core/waypoint.h"

namespace asv {

enum class MaterialKind { kConcrete, kBrick, kRust, kPaintedMetal, kNoise, kSolid };

struct Material {
  MaterialKind kind = MaterialKind::kConcrete;
  Eigen::Vector3d color = Eigen::Vector3d(0.6, 0.6, 0.6);  // linear RGB in [0, 1]
  double texture_scale_m = 1.0;  // world size of one texture tile, metres
};

struct SceneObject {
  std::string name;
  Shape shape;
  Material material;
  // Pop-up obstacle (issue: executive): hidden until the vehicle's time to
  // collision with it falls to `popup_ttc_s`; < 0 means always present.
  double popup_ttc_s = -1.0;
};

enum class TaskKind { kInspect, kGoTo, kVisualInspect, kPhysicalInspect, kNone };

struct MissionSpec {
  TaskKind task = TaskKind::kInspect;
  Waypoint start;   // the vehicle starts hovering (or landed) here
  Waypoint target;  // Inspect / GoTo pose
  bool start_landed = false;
  // kPhysicalInspect: the line to slide along in contact (on the wall surface).
  Eigen::Vector3d line_start = Eigen::Vector3d::Zero();
  Eigen::Vector3d line_end = Eigen::Vector3d::Zero();
  // kVisualInspect: surface centre, outward normal, width (horizontal) x height.
  Eigen::Vector3d surface_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d surface_normal = Eigen::Vector3d::UnitX();
  double surface_width_m = 0.0, surface_height_m = 0.0;
  double standoff_m = 0.50;  // approach distance from the surface
  double scan_step_m = 0.50;
  double speed_min_mps = 0.1, speed_max_mps = 0.3;
};

struct PerceptionSpec {
  // Oracle perception reveals the known map within this horizon; <= 0: unlimited.
  double visibility_horizon_m = 0.0;
  bool known_map = false;  // the paper's simulated plant tests: a known map
};

struct Scenario {
  std::string name;
  std::string description;
  Aabb bounds;  // the planner's search space
  std::vector<SceneObject> objects;
  Eigen::Vector3d light_direction = Eigen::Vector3d(-0.3, -0.5, -1.0);  // towards the scene
  double ambient = 0.35;  // ambient light fraction in [0, 1]
  MissionSpec mission;
  PerceptionSpec perception;

  Status Validate() const;
  // Signed distance from p to the nearest object (planes count as surfaces).
  double DistanceToNearest(const Eigen::Vector3d& p) const;
  // First hit along a ray against all objects.
  std::optional<double> Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                double t_max) const;
};

// Parses a scenario from YAML text; `name` is used in messages (file path or
// "scenario:NAME"). Unknown keys, wrong types and bad values are errors naming
// the file, line and key.
Result<Scenario> ParseScenario(const std::string& yaml_text, const std::string& name);
Result<Scenario> LoadScenarioFile(const std::filesystem::path& path);

}  // namespace asv
