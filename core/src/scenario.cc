#include "asv/core/scenario.h"

#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "asv/core/config.h"
#include "asv/core/io.h"
#include "asv/core/pose.h"

namespace asv {

namespace {

// The shortest inspection line and scan step, m.
constexpr double kMinLengthM = 1e-3;
// Scenario bounds stay within this of the origin on every axis, m: the run's
// map (0.10 m cubes) exports to OctoMap's 16-bit keys, +-3276.8 m.
constexpr double kMaxBoundsM = 3000.0;

bool ParseWaypointList(ConfigReader& r, const std::string& key, bool required, Waypoint* out) {
  std::vector<double> v;
  if (required) {
    r.Required(key, &v);
  } else {
    if (!r.Has(key)) return false;
    r.Optional(key, &v);
  }
  if (!r.Has(key)) return false;
  if (v.size() != 4) {
    r.Error(key, "expected [x, y, z, yaw_deg]");
    return false;
  }
  out->p = Eigen::Vector3d(v[0], v[1], v[2]);
  out->yaw_rad = WrapAngle(DegToRad(v[3]));
  return true;
}

void ParseMaterial(ConfigReader r, Material* m) {
  static const std::map<std::string, MaterialKind> kKinds = {
      {"concrete", MaterialKind::kConcrete}, {"brick", MaterialKind::kBrick},
      {"rust", MaterialKind::kRust},         {"painted_metal", MaterialKind::kPaintedMetal},
      {"noise", MaterialKind::kNoise},       {"solid", MaterialKind::kSolid}};
  std::string kind = "concrete";
  r.Optional("kind", &kind);
  auto it = kKinds.find(kind);
  if (it == kKinds.end()) {
    r.Error("kind", "expected one of concrete, brick, rust, painted_metal, noise, solid; got '" + kind + "'");
  } else {
    m->kind = it->second;
  }
  r.Optional("color", &m->color);
  if ((m->color.array() < 0).any() || (m->color.array() > 1).any()) r.Error("color", "components must be in [0, 1]");
  r.Optional("scale_m", &m->texture_scale_m);
  if (!(m->texture_scale_m > 0)) r.Error("scale_m", "must be positive");
}

void ParseObject(ConfigReader r, int index, SceneObject* o) {
  o->name = fmt::format("object{}", index);
  r.Optional("name", &o->name);
  std::string type;
  r.Required("type", &type);
  Shape& s = o->shape;
  r.Required("center", &s.center);
  if (type == "box") {
    s.type = ShapeType::kBox;
    r.Required("size", &s.size);
    double yaw_deg = 0.0;
    r.Optional("yaw_deg", &yaw_deg);
    s.yaw_rad = DegToRad(yaw_deg);
    if ((s.size.array() <= 0).any()) r.Error("size", "box extents must be positive");
  } else if (type == "cylinder") {
    s.type = ShapeType::kCylinder;
    r.Required("radius", &s.radius);
    r.Required("length", &s.length);
    std::string axis = "z";
    r.Optional("axis", &axis);
    if (axis == "x") s.axis = 0;
    else if (axis == "y") s.axis = 1;
    else if (axis == "z") s.axis = 2;
    else r.Error("axis", "expected x, y or z");
    if (!(s.radius > 0) || !(s.length > 0)) r.Error("radius", "cylinder radius and length must be positive");
  } else if (type == "plane") {
    s.type = ShapeType::kPlane;
    std::vector<double> size;
    r.Required("size", &size);
    if (size.size() != 2 || size[0] <= 0 || size[1] <= 0) {
      if (r.Has("size")) r.Error("size", "plane size must be [width, height], both positive");
    } else {
      s.size = Eigen::Vector3d(size[0], size[1], 0.0);
    }
    r.Required("normal", &s.normal);
    if (s.normal.norm() < 1e-9) r.Error("normal", "must be non-zero");
    else s.normal.normalize();
  } else if (!type.empty()) {
    r.Error("type", "expected box, cylinder or plane; got '" + type + "'");
  }
  ParseMaterial(r.Child("material"), &o->material);
  r.Optional("popup_ttc_s", &o->popup_ttc_s);
}

void ParseMission(ConfigReader r, MissionSpec* m) {
  static const std::map<std::string, TaskKind> kTasks = {{"inspect", TaskKind::kInspect},
                                                         {"goto", TaskKind::kGoTo},
                                                         {"vinspect", TaskKind::kVisualInspect},
                                                         {"pinspect", TaskKind::kPhysicalInspect},
                                                         {"none", TaskKind::kNone}};
  std::string task = "inspect";
  r.Optional("task", &task);
  auto it = kTasks.find(task);
  if (it == kTasks.end()) r.Error("task", "expected inspect, goto, vinspect, pinspect or none; got '" + task + "'");
  else m->task = it->second;
  ParseWaypointList(r, "start", true, &m->start);
  ParseWaypointList(r, "target", m->task == TaskKind::kInspect || m->task == TaskKind::kGoTo, &m->target);
  r.Optional("start_landed", &m->start_landed);
  ConfigReader line = r.Child("line");
  line.Optional("start", &m->line_start);
  line.Optional("end", &m->line_end);
  if (m->task == TaskKind::kPhysicalInspect && !((m->line_end - m->line_start).norm() >= kMinLengthM)) {
    line.Error("end", "the inspection line must be at least 1 mm long (line.start and line.end differ)");
  }
  ConfigReader surf = r.Child("surface");
  surf.Optional("center", &m->surface_center);
  surf.Optional("normal", &m->surface_normal);
  surf.Optional("width_m", &m->surface_width_m);
  surf.Optional("height_m", &m->surface_height_m);
  if (m->surface_normal.norm() > 1e-9) {
    m->surface_normal.normalize();
  } else {
    surf.Error("normal", "must be non-zero");
  }
  if (m->task == TaskKind::kVisualInspect && !(m->surface_width_m > 0 && m->surface_height_m > 0)) {
    surf.Error("width_m", "a visual inspection needs a positive width_m and height_m");
  }
  if (m->surface_width_m < 0 || m->surface_height_m < 0) surf.Error("width_m", "width_m and height_m must be >= 0");
  r.Optional("standoff_m", &m->standoff_m);
  r.Optional("scan_step_m", &m->scan_step_m);
  if (!(m->standoff_m > 0 && m->standoff_m <= 100)) r.Error("standoff_m", "must be in (0, 100] m");
  if (!(m->scan_step_m >= kMinLengthM && m->scan_step_m <= 100)) r.Error("scan_step_m", "must be in [0.001, 100] m");
  ConfigReader speed = r.Child("speed");
  speed.Optional("min_mps", &m->speed_min_mps);
  speed.Optional("max_mps", &m->speed_max_mps);
  if (!(m->speed_min_mps >= 0.01 && m->speed_max_mps >= m->speed_min_mps && m->speed_max_mps <= 10)) {
    speed.Error("max_mps", "speeds must satisfy 0.01 <= min_mps <= max_mps <= 10 m/s");
  }
}

}  // namespace

Result<Scenario> ParseScenario(const std::string& text, const std::string& name) {
  auto doc = ConfigDocument::Parse(text, name);
  if (!doc.ok()) return doc.status();
  ConfigReader root = doc->Root();
  Scenario sc;
  root.Required("name", &sc.name);
  root.Optional("description", &sc.description);
  ConfigReader b = root.Child("bounds");
  b.Required("min", &sc.bounds.min);
  b.Required("max", &sc.bounds.max);
  if (root.Has("bounds") && !(sc.bounds.max.array() > sc.bounds.min.array()).all()) {
    b.Error("max", "bounds.max must exceed bounds.min on every axis");
  }
  if (sc.bounds.min.cwiseAbs().maxCoeff() > kMaxBoundsM || sc.bounds.max.cwiseAbs().maxCoeff() > kMaxBoundsM) {
    b.Error("max", "bounds must lie within +-3000 m of the origin (the map's 0.10 m cubes export to OctoMap keys)");
  }
  ConfigReader light = root.Child("light");
  light.Optional("direction", &sc.light_direction);
  light.Optional("ambient", &sc.ambient);
  if (sc.light_direction.norm() < 1e-9) light.Error("direction", "must be non-zero");
  if (sc.ambient < 0 || sc.ambient > 1) light.Error("ambient", "must be in [0, 1]");
  int i = 0;
  for (ConfigReader o : root.Sequence("objects")) {
    SceneObject obj;
    ParseObject(o, i++, &obj);
    sc.objects.push_back(obj);
  }
  ParseMission(root.Child("mission"), &sc.mission);
  ConfigReader per = root.Child("perception");
  per.Optional("visibility_horizon_m", &sc.perception.visibility_horizon_m);
  per.Optional("known_map", &sc.perception.known_map);
  ASV_RETURN_IF_ERROR(doc->Finish());
  Status v = sc.Validate();
  if (!v.ok()) return Status::InvalidInput(name + ": " + v.message());
  return sc;
}

Result<Scenario> LoadScenarioFile(const std::filesystem::path& path) {
  auto doc = ReadFile(path);
  if (!doc.ok()) return doc.status();
  return ParseScenario(*doc, path.string());
}

Status Scenario::Validate() const {
  if (name.empty()) return Status::InvalidInput("scenario has no name");
  if (!bounds.Contains(mission.start.p)) {
    return Status::InvalidInput(fmt::format("mission start ({:.2f}, {:.2f}, {:.2f}) is outside the bounds",
                                            mission.start.p.x(), mission.start.p.y(), mission.start.p.z()));
  }
  return Status::Ok();
}

double Scenario::DistanceToNearest(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : objects) best = std::min(best, o.shape.SignedDistance(p));
  return best;
}

std::optional<double> Scenario::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                        double t_max) const {
  std::optional<double> best;
  for (const auto& o : objects) {
    auto t = o.shape.Raycast(origin, dir, 0.0, best ? *best : t_max);
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}

}  // namespace asv
