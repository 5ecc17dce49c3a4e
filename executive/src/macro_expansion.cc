#include "macro_expansion.h"

#include <algorithm>
#include <cmath>

#include "asv/core/vehicle_body.h"

namespace asv::executive {

namespace {

// Body centre to hull front: half the body's depth.
double HalfDepthM() { return 0.5 * VehicleBodySize().x(); }

double YawFacing(const Eigen::Vector3d& n) { return std::atan2(-n.y(), -n.x()); }

void ExpandApproach(const MacroAction& a, const Waypoint& here, const ExpansionOptions& o,
                    std::vector<MicroSpec>* out) {
  const bool cautious = a.mode == StepMode::kCautious;
  const bool physical = a.goal == GoalKind::kPhysicalInspect;
  Eigen::Vector3d n, p0;
  if (physical) {
    n = LineNormal(a.args, here.p);
    p0 = a.args.line_start + n * a.args.standoff_m;
  } else {
    n = a.args.surface_normal.normalized();
    p0 = ScanPoints(a.args).front();
  }
  const double yaw = YawFacing(n);
  // The hull front at the standoff, in the approach mode the docking guard starts from.
  if (physical) p0 += n * HalfDepthM();
  // Free flight to a point 0.5 m farther out, then the straight approach.
  out->push_back(PlanToMicro(Waypoint{p0 + n * 0.5, yaw}, cautious));
  if (physical) {
    out->push_back(PrimitiveMicro("approach", MicroAction::GoToApproach(p0, yaw)));
    return;
  }
  out->push_back(StraightMicro("approach", ControlMode::kApproach, p0, yaw, o.speed_min_mps));
  out->push_back(HoldMicro("hover_at_standoff", ControlMode::kHover, 1.0));
}

}  // namespace

Status ExpansionOptions::Validate() const {
  if (!(speed_min_mps > 0 && speed_max_mps >= speed_min_mps))
    return Status::InvalidInput("macro expansion: speeds need 0 < min <= max");
  if (!(take_off_height_m > 0) || !(hover_s >= 0) || !(observe_s >= 0) || !(contact_force_N >= 0))
    return Status::InvalidInput("macro expansion: take-off height > 0, durations and force >= 0 required");
  return Status::Ok();
}

Eigen::Vector3d LineNormal(const GoalArgs& a, const Eigen::Vector3d& from) {
  Eigen::Vector3d d = a.line_end - a.line_start;
  Eigen::Vector3d n = d.cross(Eigen::Vector3d::UnitZ());
  if (n.norm() < 1e-9) n = Eigen::Vector3d::UnitX();
  n.normalize();
  if (n.dot(from - a.line_start) < 0) n = -n;
  return n;
}

std::vector<Eigen::Vector3d> ScanPoints(const GoalArgs& a) {
  const Eigen::Vector3d n = a.surface_normal.normalized();
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ().cross(n);
  if (u.norm() < 1e-9) u = Eigen::Vector3d::UnitX();
  u.normalize();
  const Eigen::Vector3d v = n.cross(u).normalized();
  const double step = a.scan_step_m > 0 ? a.scan_step_m : 0.5;
  const int nu = std::max(1, static_cast<int>(std::round(a.surface_width_m / step)));
  const int nv = std::max(1, static_cast<int>(std::round(a.surface_height_m / step)));
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d base = a.surface_center + n * a.standoff_m;
  for (int j = nv; j >= 0; --j) {
    const double vv = a.surface_height_m * (static_cast<double>(j) / nv - 0.5);
    for (int k = 0; k <= nu; ++k) {
      const int kk = ((nv - j) % 2 == 0) ? k : nu - k;
      const double uu = a.surface_width_m * (static_cast<double>(kk) / nu - 0.5);
      pts.push_back(base + u * uu + v * vv);
    }
  }
  return pts;
}

std::vector<MicroSpec> ExpandMacro(const MacroAction& a, const Waypoint& here, const Aabb& bounds,
                                   const ExpansionOptions& o) {
  std::vector<MicroSpec> out;
  const bool cautious = a.mode == StepMode::kCautious;
  const double v_slow = o.speed_min_mps;
  switch (a.kind) {
    case MacroKind::kTakeOff: {
      Eigen::Vector3d up = here.p + Eigen::Vector3d(0, 0, o.take_off_height_m);
      up.z() = std::min(up.z(), bounds.max.z() - 0.2);
      out.push_back(StraightMicro("climb", ControlMode::kTakeOff, up, here.yaw_rad, v_slow));
      out.push_back(HoldMicro("hover", ControlMode::kHover, 1.0));
      break;
    }
    case MacroKind::kLand:
      out.push_back(StraightMicro("descend", ControlMode::kLand, Eigen::Vector3d(here.p.x(), here.p.y(), 0.10),
                                  here.yaw_rad, v_slow));
      out.push_back(HoldMicro("landed", ControlMode::kLanded, 0.5));
      break;
    case MacroKind::kHover: out.push_back(HoldMicro("hover", ControlMode::kHover, o.hover_s)); break;
    case MacroKind::kMoveTo:
      out.push_back(PlanToMicro(a.args.pose, cautious));
      out.push_back(HoldMicro("settle", ControlMode::kHover, 0.5));
      break;
    case MacroKind::kObserve:
      out.push_back(StraightMicro("face_target", ControlMode::kHover, a.args.pose.p, a.args.pose.yaw_rad, v_slow));
      out.push_back(HoldMicro("observe", ControlMode::kHover, o.observe_s));
      break;
    case MacroKind::kApproach: ExpandApproach(a, here, o, &out); break;
    case MacroKind::kScan: {
      MicroSpec m;
      m.kind = MicroKind::kTrajectory;
      m.name = "scan";
      m.mode = ControlMode::kApproach;
      m.points = ScanPoints(a.args);
      m.yaws.assign(m.points.size(), YawFacing(a.args.surface_normal.normalized()));
      m.speed_mps = v_slow;
      out.push_back(m);
      out.push_back(HoldMicro("hover_at_standoff", ControlMode::kHover, 1.0));
      break;
    }
    // Contact work through the primitive supervisor: docking at the line's
    // start until the normal force has settled in its band, sliding to the
    // line's end in contact, undocking back to the standoff (hull front to
    // surface), each with the control manager's guards.
    case MacroKind::kDock: {
      MicroAction d = MicroAction::Dock(a.args.line_start, LineNormal(a.args, here.p), o.contact_force_N);
      d.speed_mps = v_slow;
      out.push_back(PrimitiveMicro("dock", d));
      break;
    }
    case MacroKind::kSlide:
      out.push_back(PrimitiveMicro("slide", MicroAction::Slide(a.args.line_start, LineNormal(a.args, here.p),
                                                               a.args.line_end, o.speed_max_mps, o.contact_force_N)));
      break;
    case MacroKind::kUndock: {
      MicroAction u = MicroAction::Undock(a.args.line_start, LineNormal(a.args, here.p), a.args.standoff_m);
      u.speed_mps = v_slow;
      out.push_back(PrimitiveMicro("undock", u));
      out.push_back(HoldMicro("hover", ControlMode::kHover, 1.0));
      break;
    }
  }
  return out;
}

}  // namespace asv::executive
