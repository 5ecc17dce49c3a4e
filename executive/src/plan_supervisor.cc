#include "asv/executive/plan_supervisor.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "asv/core/check.h"
#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "asv/executive/control_manager.h"
#include "asv/executive/primitive_supervisor.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/planning/cost.h"
#include "asv/planning/quintic_trajectory.h"
#include "asv/planning/refine_rrt.h"
#include "asv/planning/replan.h"
#include "asv/planning/rrt.h"
#include "asv/planning/validity.h"
#include "asv/planning/voxel_grid_map.h"

namespace asv::executive {

namespace {

using Clock = std::chrono::steady_clock;

// Half the vehicle's 0.50 m depth: body centre to hull front.
constexpr double kHalfDepthM = 0.25;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// One micro-action (paper: "endowed with detailed information about the
// geometrical paths").
struct Micro {
  // kPrimitive: run by the primitive supervisor (control manager guards,
  // contact completion checks): approach, dock, slide and undock of a physical
  // inspection (paper section 1.4).
  enum Kind { kTrajectory, kHold, kPlanTo, kPrimitive };
  Kind kind = kHold;
  std::string name;
  ControlMode mode = ControlMode::kHover;
  // kTrajectory: waypoints after the current position; the trajectory is built
  // from the current reference when the micro-action starts.
  std::vector<Eigen::Vector3d> points;
  std::vector<double> yaws;
  double speed_mps = 0.3;
  bool monitored = false;  // free flight: watched by the path monitor
  // kPlanTo (and kTrajectory that fly to a goal): the goal to (re)plan to.
  Waypoint goal;
  bool has_goal = false;
  bool cautious = false;
  int attempts = 0;
  bool backed_off = false;  // kPlanTo: a back-off from a too-close start was flown
  // kHold
  double hold_s = 0.0;
  double contact_force_N = 0.0;
  // kTrajectory that starts from the current motion (replanning) instead of rest.
  bool from_motion = false;
  // kHold at the vehicle's position when it starts (after a brake) instead of
  // at the last reference.
  bool at_vehicle = false;
  // kPrimitive
  MicroAction primitive;
};

}  // namespace

Status PlanSupervisorOptions::Validate() const {
  if (!(speed_min_mps > 0 && speed_max_mps >= speed_min_mps)) return Status::InvalidInput("speeds need 0 < min <= max");
  if (!(max_acc_mps2 > 0 && max_yaw_rate > 0)) return Status::InvalidInput("limits must be positive");
  if (!(brake_time_s > 0 && escape_time_s > brake_time_s)) return Status::InvalidInput("need 0 < T_b < T_e");
  if (!(plan_timeout_s > 0) || plan_max_solves < 1) return Status::InvalidInput("planning budget must be positive");
  return Status::Ok();
}

// estimatedRepTime of Algorithm 2 as a fixed simulated budget: the simulated
// vehicle does not move while the planner runs (the clock is simulated), so a
// measured wall-clock estimate would only make runs unrepeatable.
planning::RepTimeEstimator FixedRepTime(double s) {
  planning::RepTimeEstimator::Options o;
  o.min_s = o.max_s = o.initial_s = s;
  return planning::RepTimeEstimator(o);
}

struct PlanSupervisor::Impl {
  Impl(const mapping::VoxelGrid* g, const Aabb& b, VehicleInterface* v, EventLog* l, const PlanSupervisorOptions& o)
      : grid(g),
        bounds(b),
        vehicle(v),
        log(l),
        opt(o),
        map(g, b),
        rep_estimator(FixedRepTime(o.replan_time_s)),
        cm({}, v->State().mode),
        prim(v, &cm, PrimitiveOptions(o)) {
    planning::ValidityOptions vo;
    vo.vehicle_radius_m = o.vehicle_radius_m;
    vo.min_distance_free_flight_m = o.min_distance_m;
    vo.min_distance_approach_m = o.approach_min_distance_m;
    checker = std::make_unique<planning::ClearanceValidityChecker>(&map, b, vo);
    planning::CostOptions co;
    co.required_clearance_m = checker->required_clearance();
    cost = std::make_unique<planning::CostModel>(&map, co);
    solver = planning::MakeRrtConnectSolver(checker.get());
    reaction.brake_time_s = o.brake_time_s;
    reaction.escape_time_s = o.escape_time_s;
  }

  const mapping::VoxelGrid* grid;
  Aabb bounds;
  VehicleInterface* vehicle;
  EventLog* log;
  PlanSupervisorOptions opt;
  planning::VoxelGridMap map;
  std::unique_ptr<planning::ClearanceValidityChecker> checker;
  std::unique_ptr<planning::CostModel> cost;
  std::unique_ptr<planning::RrtSolver> solver;
  planning::ReactionOptions reaction;
  planning::RepTimeEstimator rep_estimator;
  // The low-level layer of contact work: the control manager's automaton and
  // the primitive supervisor over the same vehicle. Other micro-actions switch
  // the vehicle's mode directly; the manager is re-synchronised with the
  // vehicle before each primitive starts.
  ControlManager cm;
  PrimitiveSupervisor prim;
  SupervisorStats stats;

  static PrimitiveSupervisorOptions PrimitiveOptions(const PlanSupervisorOptions& o) {
    PrimitiveSupervisorOptions po;
    po.trajectory.max_acc_mps2 = o.max_acc_mps2;
    po.trajectory.max_yaw_rate = o.max_yaw_rate;
    return po;
  }

  std::optional<MacroAction> action;
  std::deque<Micro> micros;
  bool micro_started = false;
  SimTimeNs micro_t0 = 0;
  // Degraded pose (SetPoseDegraded): braking until pose_hold_brake_end, then
  // hovering at hold_pose; the suspended micro-action stays at the front.
  bool pose_degraded = false;
  bool pose_hold = false;
  SimTimeNs pose_hold_brake_end = 0;
  bool pose_hold_hovering = false;
  std::optional<planning::QuinticTrajectory> traj;
  Path traj_path;  // the path of the running trajectory (monitor, drawing)
  Waypoint hold_pose;
  Reference last_ref;
  bool have_ref = false;
  bool teleop = false;
  Eigen::Vector4d teleop_v = Eigen::Vector4d::Zero();
  bool teleop_blocked = false;
  std::uint64_t query = 0;
  std::optional<MacroResult> pending_result;

  VehicleState State() const { return vehicle->State(); }
  Waypoint Pose() const {
    const VehicleState s = State();
    return Waypoint{s.T_W_B.translation(), YawOf(s.T_W_B)};
  }

  Status SwitchMode(SimTimeNs t, ControlMode m) {
    const VehicleState s = State();
    if (s.mode == m) return Status::Ok();
    Status st = vehicle->SetMode(m);
    log->Emit(t, "mode_switch")
        .Add("from", std::string(ControlModeName(s.mode)))
        .Add("to", std::string(ControlModeName(m)))
        .Add("ok", st.ok())
        .Add("message", st.message());
    return st;
  }

  // Refine_RRT from the current pose to `goal`; the planner's budget is the
  // options' (doubled for cautious flights and on the second attempt).
  // A mode switch made by the primitive supervisor, logged like SwitchMode's.
  void LogModeChange(SimTimeNs t, ControlMode before) {
    const ControlMode now = State().mode;
    if (now == before) return;
    log->Emit(t, "mode_switch")
        .Add("from", std::string(ControlModeName(before)))
        .Add("to", std::string(ControlModeName(now)))
        .Add("ok", true)
        .Add("message", std::string("primitive supervisor"));
  }

  Result<Path> PlanPath(SimTimeNs t, const Waypoint& from, const Waypoint& goal, bool cautious, int attempt,
                        double* wall_s) {
    map.Refresh();
    planning::RefineOptions ro;
    ro.seed = DeriveSeed(opt.seed, fmt::format("plan{}", query++));
    ro.max_solves = opt.plan_max_solves * (cautious ? 2 : 1) * (attempt + 1);
    const double budget = opt.plan_timeout_s * (cautious ? 2 : 1) * (attempt + 1);
    const auto t0 = Clock::now();
    planning::RefineResult r = planning::RefineRrt(*solver, *checker, *cost, from, goal,
                                                   planning::StopCondition::Timeout(budget), ro);
    *wall_s = Seconds(t0, Clock::now());
    stats.tpp_s += *wall_s;
    ++stats.plans;
    log->Emit(t, "path_planned")
        .Add("status", std::string(planning::SolveStatusName(r.summary.status)))
        .Add("solves", std::int64_t{r.summary.solves})
        .Add("waypoints", static_cast<std::int64_t>(r.path.size()))
        .Add("length_m", PathLength(r.path))
        .Add("cost", r.summary.cost.total)
        .Add("wall_s", *wall_s)
        .Add("message", r.summary.message);
    if (r.summary.status != planning::SolveStatus::kExact) {
      return Status::Failed(fmt::format("no path to ({:.2f}, {:.2f}, {:.2f}): {} ({})", goal.p.x(), goal.p.y(),
                                        goal.p.z(), planning::SolveStatusName(r.summary.status), r.summary.message));
    }
    return r.path;
  }

  Micro TrajectoryAlong(const Path& path, const Waypoint& goal, bool cautious) {
    Micro m;
    m.kind = Micro::kTrajectory;
    m.name = "follow_path";
    m.mode = ControlMode::kFreeFlight;
    // The path's yaw points to the next waypoint (section 1.2): the vehicle turns
    // on the spot to face each segment, flies it facing forward (so the forward
    // stereo rig sees what lies ahead: the map in front is built before the
    // vehicle gets there), and turns to the goal's yaw at the end. A segment with
    // less than 1 cm of horizontal extent keeps the heading it has.
    double heading = path.empty() ? 0.0 : path.front().yaw_rad;
    for (size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector3d d = path[i].p - path[i - 1].p;
      if (d.head<2>().norm() >= 0.01) heading = std::atan2(d.y(), d.x());
      m.points.push_back(path[i - 1].p);  // turn on the spot (merged when already facing it)
      m.yaws.push_back(heading);
      m.points.push_back(path[i].p);
      m.yaws.push_back(heading);
    }
    if (path.size() >= 2) {
      m.points.push_back(path.back().p);
      m.yaws.push_back(path.back().yaw_rad);
    }
    m.speed_mps = cautious ? opt.speed_min_mps : opt.speed_max_mps;
    m.monitored = true;
    m.goal = goal;
    m.has_goal = true;
    m.cautious = cautious;
    return m;
  }

  static Micro Hold(const std::string& name, ControlMode mode, double s, double force = 0.0) {
    Micro m;
    m.kind = Micro::kHold;
    m.name = name;
    m.mode = mode;
    m.hold_s = s;
    m.contact_force_N = force;
    return m;
  }

  static Micro Straight(const std::string& name, ControlMode mode, const Eigen::Vector3d& p, double yaw,
                        double speed, double force = 0.0) {
    Micro m;
    m.kind = Micro::kTrajectory;
    m.name = name;
    m.mode = mode;
    m.points = {p};
    m.yaws = {yaw};
    m.speed_mps = speed;
    m.contact_force_N = force;
    return m;
  }

  static Micro Primitive(const std::string& name, const MicroAction& a) {
    Micro m;
    m.kind = Micro::kPrimitive;
    m.name = name;
    m.primitive = a;
    return m;
  }

  static Micro PlanTo(const Waypoint& goal, bool cautious) {
    Micro m;
    m.kind = Micro::kPlanTo;
    m.name = "plan_path";
    m.mode = ControlMode::kHover;
    m.goal = goal;
    m.has_goal = true;
    m.cautious = cautious;
    return m;
  }

  // Standoff pose of the surface / line, facing it. For a line the surface
  // normal is taken horizontal, perpendicular to the line, on the side of `from`.
  static Eigen::Vector3d LineNormal(const GoalArgs& a, const Eigen::Vector3d& from) {
    Eigen::Vector3d d = a.line_end - a.line_start;
    Eigen::Vector3d n = d.cross(Eigen::Vector3d::UnitZ());
    if (n.norm() < 1e-9) n = Eigen::Vector3d::UnitX();
    n.normalize();
    if (n.dot(from - a.line_start) < 0) n = -n;
    return n;
  }

  // Raster scan points of the visual inspection at the standoff (rows along z
  // every scan step, boustrophedon along the surface's horizontal axis).
  static std::vector<Eigen::Vector3d> ScanPoints(const GoalArgs& a) {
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

  void Expand(const MacroAction& a) {
    const Waypoint here = Pose();
    const bool cautious = a.mode == StepMode::kCautious;
    const double v_slow = opt.speed_min_mps;
    switch (a.kind) {
      case MacroKind::kTakeOff: {
        Eigen::Vector3d up = here.p + Eigen::Vector3d(0, 0, opt.take_off_height_m);
        up.z() = std::min(up.z(), bounds.max.z() - 0.2);
        micros.push_back(Straight("climb", ControlMode::kTakeOff, up, here.yaw_rad, v_slow));
        micros.push_back(Hold("hover", ControlMode::kHover, 1.0));
        break;
      }
      case MacroKind::kLand:
        micros.push_back(Straight("descend", ControlMode::kLand, Eigen::Vector3d(here.p.x(), here.p.y(), 0.10),
                                  here.yaw_rad, v_slow));
        micros.push_back(Hold("landed", ControlMode::kLanded, 0.5));
        break;
      case MacroKind::kHover: micros.push_back(Hold("hover", ControlMode::kHover, opt.hover_s)); break;
      case MacroKind::kMoveTo:
        micros.push_back(PlanTo(a.args.pose, cautious));
        micros.push_back(Hold("settle", ControlMode::kHover, 0.5));
        break;
      case MacroKind::kObserve:
        micros.push_back(Straight("face_target", ControlMode::kHover, a.args.pose.p, a.args.pose.yaw_rad, v_slow));
        micros.push_back(Hold("observe", ControlMode::kHover, opt.observe_s));
        break;
      case MacroKind::kApproach: {
        Eigen::Vector3d n, p0;
        if (a.goal == GoalKind::kPhysicalInspect) {
          n = LineNormal(a.args, here.p);
          p0 = a.args.line_start + n * a.args.standoff_m;
        } else {
          n = a.args.surface_normal.normalized();
          p0 = ScanPoints(a.args).front();
        }
        const double yaw = std::atan2(-n.y(), -n.x());
        if (a.goal == GoalKind::kPhysicalInspect) {
          // The hull front (half the 0.50 m depth ahead of the centre) at the
          // standoff, in the approach mode the docking guard starts from.
          p0 += n * kHalfDepthM;
        }
        // Free flight to a point 0.5 m farther out, then the straight approach.
        Waypoint pre{p0 + n * 0.5, yaw};
        micros.push_back(PlanTo(pre, cautious));
        if (a.goal == GoalKind::kPhysicalInspect) {
          micros.push_back(Primitive("approach", MicroAction::GoToApproach(p0, yaw)));
          break;
        }
        micros.push_back(Straight("approach", ControlMode::kApproach, p0, yaw, v_slow));
        micros.push_back(Hold("hover_at_standoff", ControlMode::kHover, 1.0));
        break;
      }
      case MacroKind::kScan: {
        const Eigen::Vector3d n = a.args.surface_normal.normalized();
        Micro m;
        m.kind = Micro::kTrajectory;
        m.name = "scan";
        m.mode = ControlMode::kApproach;
        m.points = ScanPoints(a.args);
        m.yaws.assign(m.points.size(), std::atan2(-n.y(), -n.x()));
        m.speed_mps = v_slow;
        micros.push_back(m);
        micros.push_back(Hold("hover_at_standoff", ControlMode::kHover, 1.0));
        break;
      }
      // Contact work through the primitive supervisor: docking at the line's
      // start until the normal force has settled in its band, sliding to the
      // line's end in contact, undocking back to the standoff (hull front to
      // surface), each with the control manager's guards.
      case MacroKind::kDock: {
        const Eigen::Vector3d n = LineNormal(a.args, here.p);
        MicroAction d = MicroAction::Dock(a.args.line_start, n, opt.contact_force_N);
        d.speed_mps = v_slow;
        micros.push_back(Primitive("dock", d));
        break;
      }
      case MacroKind::kSlide: {
        const Eigen::Vector3d n = LineNormal(a.args, here.p);
        micros.push_back(Primitive("slide", MicroAction::Slide(a.args.line_start, n, a.args.line_end,
                                                               opt.speed_max_mps, opt.contact_force_N)));
        break;
      }
      case MacroKind::kUndock: {
        const Eigen::Vector3d n = LineNormal(a.args, here.p);
        MicroAction u = MicroAction::Undock(a.args.line_start, n, a.args.standoff_m);
        u.speed_mps = v_slow;
        micros.push_back(Primitive("undock", u));
        micros.push_back(Hold("hover", ControlMode::kHover, 1.0));
        break;
      }
    }
  }

  void SendHold(SimTimeNs /*t*/, double force) {
    Reference r;
    r.p_W = hold_pose.p;
    r.yaw_rad = hold_pose.yaw_rad;
    r.contact_force_N = force;
    vehicle->SendReference(r);
    last_ref = r;
    have_ref = true;
  }

  planning::TrajectoryStart CurrentStart(bool from_motion) const {
    planning::TrajectoryStart s;
    const VehicleState st = State();
    if (have_ref && from_motion) {
      s.p_W = last_ref.p_W;
      s.v_W = last_ref.v_W;
      s.a_W = last_ref.a_W;
      s.yaw_rad = last_ref.yaw_rad;
      s.yaw_rate = last_ref.yaw_rate;
    } else {
      s.p_W = have_ref ? last_ref.p_W : st.T_W_B.translation();
      s.yaw_rad = have_ref ? last_ref.yaw_rad : YawOf(st.T_W_B);
    }
    return s;
  }

  void Finish(SimTimeNs t, bool ok, const std::string& msg) {
    ASV_CHECK(action.has_value(), "Finish without an action");
    pending_result = MacroResult{action->id, ok, msg};
    micros.clear();
    traj.reset();
    traj_path.clear();
    micro_started = false;
    hold_pose = have_ref ? Waypoint{last_ref.p_W, last_ref.yaw_rad} : Pose();
    (void)t;
    action.reset();
  }

  // Where to back off to when `p` is closer to an obstacle than the planner's
  // clearance (a start the planner refuses, e.g. after braking next to an
  // obstacle that the map showed late): along the distance field's gradient
  // (central differences over one cube) by the missing clearance plus one
  // cube, at most 0.5 m, inside the bounds. nullopt when p is clear or the
  // field gives no direction.
  std::optional<Eigen::Vector3d> BackOffTarget(const Eigen::Vector3d& p) const {
    const double need = checker->required_clearance();
    const double d = grid->DistanceToObstacle(p);
    if (d >= need) return std::nullopt;
    const double h = grid->resolution();
    Eigen::Vector3d g;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
      g[i] = grid->DistanceToObstacle(p + e) - grid->DistanceToObstacle(p - e);
    }
    if (g.norm() < 1e-9) return std::nullopt;
    const double step = std::min(0.5, need - d + h);
    Eigen::Vector3d q = p + g.normalized() * step;
    q = q.cwiseMax(bounds.min).cwiseMin(bounds.max);
    return q;
  }

  // Starts the front micro-action; false when it failed (then Finish was called).
  bool StartMicro(SimTimeNs t) {
    Micro& m = micros.front();
    if (m.kind == Micro::kPlanTo) {
      const Waypoint from = have_ref ? Waypoint{last_ref.p_W, last_ref.yaw_rad} : Pose();
      if (!m.backed_off) {
        if (const auto q = BackOffTarget(from.p)) {
          // Fly straight out of the obstacles' clearance first (slowly, on
          // the heading it has), then plan from there.
          m.backed_off = true;
          log->Emit(t, "back_off")
              .Add("from", fmt::format("{:.2f},{:.2f},{:.2f}", from.p.x(), from.p.y(), from.p.z()))
              .Add("to", fmt::format("{:.2f},{:.2f},{:.2f}", q->x(), q->y(), q->z()))
              .Add("clearance_m", grid->DistanceToObstacle(from.p));
          micros.push_front(Straight("back_off", ControlMode::kFreeFlight, *q, from.yaw_rad, opt.speed_min_mps));
          return StartMicro(t);
        }
      }
      double wall = 0;
      auto path = PlanPath(t, from, m.goal, m.cautious, m.attempts, &wall);
      if (!stats.moved) stats.tp_s += wall;
      else if (in_reaction) stats.tr_s += wall;
      if (!path.ok()) {
        if (m.attempts == 0) {
          // Ask the path planner for another path (fresh seed, larger budget).
          ++m.attempts;
          log->Emit(t, "micro_retry").Add("micro", m.name).Add("reason", path.status().message());
          return StartMicro(t);
        }
        Finish(t, false, path.status().message());
        return false;
      }
      stats.planned_paths.push_back(*path);
      Micro follow = TrajectoryAlong(*path, m.goal, m.cautious);
      in_reaction = false;
      micros.pop_front();
      micros.push_front(follow);
      return StartMicro(t);
    }
    if (m.kind == Micro::kPrimitive) {
      const ControlMode before = State().mode;
      cm.Reset(before);
      const Status ps = prim.Start(m.primitive, t);
      LogModeChange(t, before);
      if (!ps.ok()) {
        Finish(t, false, fmt::format("{}: {}", m.name, ps.message()));
        return false;
      }
      log->Emit(t, "micro_start").Add("micro", m.name).Add("mode", std::string(ControlModeName(cm.mode())));
      micro_started = true;
      micro_t0 = t;
      traj.reset();
      traj_path.clear();
      return true;
    }
    Status st = SwitchMode(t, m.mode);
    if (!st.ok()) {
      Finish(t, false, fmt::format("{}: controller mode {} refused: {}", m.name, ControlModeName(m.mode), st.message()));
      return false;
    }
    log->Emit(t, "micro_start").Add("micro", m.name).Add("mode", std::string(ControlModeName(m.mode)));
    micro_started = true;
    micro_t0 = t;
    traj.reset();
    traj_path.clear();
    if (m.kind == Micro::kHold) {
      hold_pose = (have_ref && !m.at_vehicle) ? Waypoint{last_ref.p_W, last_ref.yaw_rad} : Pose();
      if (m.at_vehicle) {
        last_ref = Reference{};
        last_ref.p_W = hold_pose.p;
        last_ref.yaw_rad = hold_pose.yaw_rad;
      }
      return true;
    }
    planning::TrajectoryOptions to;
    to.max_speed_mps = m.speed_mps;
    to.max_acc_mps2 = opt.max_acc_mps2;
    to.max_yaw_rate = opt.max_yaw_rate;
    const auto t0 = Clock::now();
    const planning::TrajectoryStart start = CurrentStart(m.from_motion);
    auto built = planning::QuinticTrajectory::Build(m.points, m.yaws, {}, to, start);
    stats.tm_s += Seconds(t0, Clock::now());
    if (!built.ok()) {
      // A trajectory to where the vehicle already is: nothing to fly.
      if ((m.points.back() - start.p_W).norm() < 1e-3) {
        hold_pose = Waypoint{m.points.back(), m.yaws.back()};
        micros.front() = Hold(m.name, m.mode, 0.0, m.contact_force_N);
        return true;
      }
      Finish(t, false, m.name + ": trajectory generation failed: " + built.status().message());
      return false;
    }
    traj = *built;
    traj_path.push_back(Waypoint{start.p_W, start.yaw_rad});
    for (size_t i = 0; i < m.points.size(); ++i) traj_path.push_back(Waypoint{m.points[i], m.yaws[i]});
    if (m.monitored) stats.moved = true;
    if (m.mode == ControlMode::kFreeFlight || m.mode == ControlMode::kApproach) stats.moved = true;
    return true;
  }

  bool in_reaction = false;

  // The front micro is an escape with the plan to the goal queued after it.
  bool IsEscapeBeforePlan(const Micro& m) const {
    return m.name == "escape" && micros.size() > 1 && micros[1].kind == Micro::kPlanTo;
  }

  // Brake on the current heading, hover where the vehicle stopped, then the
  // micro-action the caller left at the front (a plan to the goal). The
  // vehicle's brake controller decelerates on its own (sim: constant
  // deceleration, then holds); allow v / a_brake plus half a second.
  void BrakeThenHover(SimTimeNs t) {
    const double v = last_ref.v_W.norm();
    micros.push_front(Hold("hover_after_brake", ControlMode::kHover, 0.5));
    micros.front().at_vehicle = true;
    Micro stop = Hold("brake", ControlMode::kBrake, v / 1.5 + 0.5);
    stop.at_vehicle = true;
    micros.push_front(stop);
    micro_started = false;
    in_reaction = true;
    StartMicro(t);
  }

  // Drops the escape at the front (IsEscapeBeforePlan): brake, hover, then the
  // queued plan to the goal from where the vehicle stops.
  void DropEscape(SimTimeNs t, const std::string& why) {
    ++stats.n_brake;
    ++stats.nr;
    const double v = last_ref.v_W.norm();
    log->Emit(t, "brake")
        .Add("speed_mps", v)
        .Add("stop_distance_m", v * v / (2 * opt.max_acc_mps2))
        .Add("escape_dropped", why);
    micros.pop_front();
    BrakeThenHover(t);
  }

  // Path monitor + reaction policy (section 1.2).
  void Monitor(SimTimeNs t) {
    if (!action || micros.empty() || !micro_started || !traj) return;
    Micro& m = micros.front();
    if (!m.monitored || !m.has_goal) return;
    const double te = NsToSeconds(t - micro_t0);
    const int seg = traj->SegmentAt(te);
    std::vector<Eigen::Vector3d> poly = {last_ref.p_W};
    const auto& knots = traj->Knots();
    for (size_t i = static_cast<size_t>(seg) + 1; i < knots.size(); ++i) poly.push_back(knots[i]);
    if (poly.size() < 2) return;
    // An escape target the map now holds closer to an obstacle than the
    // planner's clearance is dropped too, before the vehicle gets there: the
    // monitor's own clearance (0.30 m to cube centres) lets a path end beside
    // an object (indoor-test1 seed 4: an escape target 0.32 m from the shelf's
    // cubes, mapped on the way there, and a touch on arrival).
    if (IsEscapeBeforePlan(m) && grid->DistanceToObstacle(m.goal.p) < checker->required_clearance()) {
      DropEscape(t, "target_too_close");
      return;
    }
    auto hit = grid->FirstObstacleAlong(poly, opt.monitor_clearance_m);
    if (!hit) return;
    // v_mean: the speed along the path now (the reference's), at least the
    // minimum speed; the whole trajectory's average would include the
    // acceleration phases and overstate t_ttc.
    const double v_mean = std::max(opt.speed_min_mps, last_ref.v_W.norm());
    const planning::ReactionDecision d = planning::DecideReaction(hit->distance_along_m, v_mean, reaction);
    const Eigen::Vector3d q_c = last_ref.p_W;
    stats.replan_points.push_back(q_c);
    log->Emit(t, "obstacle_on_path")
        .Add("q_obs", fmt::format("{:.2f},{:.2f},{:.2f}", hit->q_obs.x(), hit->q_obs.y(), hit->q_obs.z()))
        .Add("d_obs_m", hit->distance_along_m)
        .Add("t_ttc_s", d.ttc_s)
        .Add("reaction", std::string(planning::ReactionName(d.reaction)));
    if (IsEscapeBeforePlan(m)) {
      // An obstacle on an escape path: the escape target was drawn in space the
      // map had not seen, and may lie beside or inside the object now seen
      // (indoor-test1 seed 1 with the 3 m mapping cloud: a target inside the
      // shelf, which no replan can reach). The escape is dropped.
      DropEscape(t, "obstacle_on_path");
      return;
    }
    const Waypoint goal = m.goal;
    const bool cautious = m.cautious;
    Path old_path;
    old_path.push_back(Waypoint{q_c, last_ref.yaw_rad});
    for (size_t i = 1; i < poly.size(); ++i) old_path.push_back(Waypoint{poly[i], 0.0});
    old_path.back() = goal;
    planning::Reaction r = d.reaction;
    if (r == planning::Reaction::kReplan) {
      map.Refresh();
      planning::ReplanOptions ro;
      ro.refine.seed = DeriveSeed(opt.seed, fmt::format("replan{}", query++));
      ro.refine.max_solves = opt.plan_max_solves;
      const auto t0 = Clock::now();
      auto rp = planning::Replan(*solver, *checker, *cost, rep_estimator, q_c, goal, old_path, hit->q_obs, d.ttc_s,
                                 v_mean, ro);
      const double wall = Seconds(t0, Clock::now());
      stats.tr_s += wall;
      stats.tpp_s += wall;
      if (rp.ok()) {
        ++stats.nr;
        log->Emit(t, "replan")
            .Add("t_rp_s", rp->t_rp_s)
            .Add("deviation", fmt::format("{:.2f},{:.2f},{:.2f}", rp->deviation.waypoint.p.x(),
                                          rp->deviation.waypoint.p.y(), rp->deviation.waypoint.p.z()))
            .Add("length_m", PathLength(rp->joined))
            .Add("wall_s", wall);
        stats.planned_paths.push_back(rp->joined);
        Micro follow = TrajectoryAlong(rp->joined, goal, cautious);
        follow.from_motion = true;
        micros.front() = follow;
        micro_started = false;
        StartMicro(t);
        return;
      }
      log->Emit(t, "replan_failed").Add("reason", rp.status().message());
      // Beyond T_e there is time to stop (v^2 / 2a is centimetres at these
      // speeds) and plan again from rest on the map as it is now; an escape
      // (a random retreat target, section 1.2) is for the band between T_b and
      // T_e, and would fly into space the map may not have seen.
      r = d.ttc_s > opt.escape_time_s ? planning::Reaction::kBrake : planning::Reaction::kEscape;
    }
    if (r == planning::Reaction::kEscape) {
      map.Refresh();
      planning::EscapeOptions eo;
      eo.seed = DeriveSeed(opt.seed, fmt::format("escape{}", query++));
      eo.plan_timeout_s = opt.plan_timeout_s;  // one seeded solve; ends long before on this machine
      // The escape target is random (section 1.2). In a map that keeps unknown
      // space (vision runs) a target in unknown space may lie beside an object
      // the camera has not seen: indoor-test2 seed 4 escaped to (1.00, 3.76,
      // 1.46), 0.3 m from the unseen cabinet, and met it. Targets in cubes the
      // camera's rays crossed (observed free) come first; when no candidate is
      // observed, the choice is as before.
      const auto observed_free = [this](const Eigen::Vector3d& p) {
        return grid->StateAt(p) == mapping::CellState::kFree;
      };
      if (grid->options().initial_state == mapping::CellState::kUnknown) eo.preferred = observed_free;
      const auto t0 = Clock::now();
      auto es = planning::Escape(*solver, *checker, *cost, q_c, last_ref.yaw_rad, hit->q_obs, eo);
      const double wall = Seconds(t0, Clock::now());
      stats.tr_s += wall;
      stats.tpp_s += wall;
      if (es.ok()) {
        ++stats.n_escape;
        ++stats.nr;
        log->Emit(t, "escape")
            .Add("target", fmt::format("{:.2f},{:.2f},{:.2f}", es->target.p.x(), es->target.p.y(), es->target.p.z()))
            .Add("observed_free", grid->StateAt(es->target.p) == mapping::CellState::kFree)
            .Add("wall_s", wall);
        stats.planned_paths.push_back(es->path);
        // Stop first (the brake controller), then fly the escape path from
        // rest: a quintic that starts with the forward velocity and ends behind
        // would overshoot towards the obstacle by a fraction of v * T.
        Micro flee = TrajectoryAlong(es->path, es->target, cautious);
        flee.name = "escape";
        // Watched like any free flight: the escape path runs into space the
        // map may not have seen yet (vision), and a new obstacle on it is met
        // with the same brake / escape / replan policy, towards the escape target.
        flee.monitored = true;
        flee.points.insert(flee.points.begin(), es->path.front().p);
        flee.yaws.insert(flee.yaws.begin(), es->path.front().yaw_rad);
        Micro stop = Hold("brake", ControlMode::kBrake, last_ref.v_W.norm() / 1.5 + 0.5);
        stop.at_vehicle = true;
        micros.pop_front();
        micros.push_front(PlanTo(goal, cautious));
        micros.push_front(flee);
        micros.push_front(stop);
        micro_started = false;
        in_reaction = true;
        StartMicro(t);
        return;
      }
      log->Emit(t, "escape_failed").Add("reason", es.status().message());
    }
    // Brake: stop on the current heading within v^2 / (2 a), then plan again.
    ++stats.n_brake;
    ++stats.nr;
    const double v = last_ref.v_W.norm();
    const double d_stop = v * v / (2 * opt.max_acc_mps2);
    log->Emit(t, "brake").Add("speed_mps", v).Add("stop_distance_m", d_stop);
    micros.pop_front();
    micros.push_front(PlanTo(goal, cautious));
    BrakeThenHover(t);
  }

  // Whether the front micro-action is one a degraded pose suspends: flights
  // in free-flight or approach mode (trajectories, holds between them);
  // contact primitives and the docked / sliding modes are left alone.
  bool SuspendsOnDegradedPose() const {
    const ControlMode mode = State().mode;
    if (mode == ControlMode::kLanded || mode == ControlMode::kDocked || mode == ControlMode::kSlide ||
        mode == ControlMode::kTeleop) {
      return false;
    }
    return micros.empty() || micros.front().kind != Micro::kPrimitive;
  }

  void OnPoseDegraded(SimTimeNs t) {
    if (teleop || !SuspendsOnDegradedPose()) {
      log->Emit(t, "pose_degraded").Add("reaction", std::string("none (") + std::string(ControlModeName(State().mode)) + ")");
      return;
    }
    pose_hold = true;
    pose_hold_hovering = false;
    const double v = have_ref ? last_ref.v_W.norm() : State().v_W.norm();
    // The brake controller stops within v / a_brake (1.5 m/s^2, sim) plus half
    // a second, as the path monitor's brake.
    pose_hold_brake_end = t + SecondsToNs(v / 1.5 + 0.5);
    const bool moving = v > 1e-3;
    if (moving) SwitchMode(t, ControlMode::kBrake);
    log->Emit(t, "pose_degraded")
        .Add("reaction", std::string(moving ? "brake_and_hover" : "hover"))
        .Add("speed_mps", v)
        .Add("micro", micros.empty() ? std::string("none") : micros.front().name);
    if (moving) ++stats.n_brake;
    hold_pose = Pose();
    if (!moving) pose_hold_brake_end = t;
  }

  void StepPoseHold(SimTimeNs t) {
    if (!pose_hold_hovering && t >= pose_hold_brake_end) {
      // Hover where the vehicle stopped (the estimate it was last given).
      hold_pose = Pose();
      SwitchMode(t, ControlMode::kHover);
      pose_hold_hovering = true;
    }
    SendHold(t, 0.0);
    last_ref.v_W.setZero();
    last_ref.a_W.setZero();
  }

  void OnPoseRecovered(SimTimeNs t) {
    if (!pose_hold) return;
    pose_hold = false;
    // Resume from where the vehicle is now (its estimate), at rest.
    hold_pose = Pose();
    last_ref = Reference{};
    last_ref.p_W = hold_pose.p;
    last_ref.yaw_rad = hold_pose.yaw_rad;
    have_ref = true;
    SwitchMode(t, ControlMode::kHover);
    std::string reaction = "hover";
    if (action && !micros.empty() && micro_started) {
      Micro& m = micros.front();
      if (m.kind == Micro::kTrajectory && m.monitored && m.has_goal) {
        // Plan again on the current map: the map grew while the pose was
        // degraded only from frames before the loss, but the vehicle is not
        // where the old path put it.
        // An interrupted escape is dropped: the plan to the goal queued after
        // it starts from here.
        const Waypoint goal = m.goal;
        const bool cautious = m.cautious;
        if (IsEscapeBeforePlan(m)) {
          micros.pop_front();
        } else {
          micros.front() = PlanTo(goal, cautious);
        }
        ++stats.nr;
        in_reaction = true;
        reaction = "replan";
      } else if (m.kind == Micro::kTrajectory && traj) {
        // Fly the waypoints not reached yet (knots after the current segment).
        const double te = NsToSeconds(t - micro_t0);
        const auto& knots = traj->Knots();
        const size_t next = static_cast<size_t>(traj->SegmentAt(te)) + 1;
        size_t from = 0;
        if (next < knots.size()) {
          for (size_t i = 0; i < m.points.size(); ++i) {
            if ((m.points[i] - knots[next]).norm() < 1e-6) {
              from = i;
              break;
            }
          }
        }
        m.points.erase(m.points.begin(), m.points.begin() + static_cast<long>(from));
        m.yaws.erase(m.yaws.begin(), m.yaws.begin() + static_cast<long>(from));
        reaction = "resume";
      } else {
        reaction = "resume";
      }
      micro_started = false;
      traj.reset();
    }
    log->Emit(t, "pose_recovered").Add("reaction", reaction);
  }

  std::optional<MacroResult> Step(SimTimeNs t) {
    if (teleop) {
      const VehicleState s = State();
      const Eigen::Vector3d p = s.T_W_B.translation();
      Eigen::Vector3d v = teleop_v.head<3>();
      // Checked against the map: a velocity that would bring the vehicle within
      // its radius of an obstacle (or out of bounds) within 1 s is refused.
      const Eigen::Vector3d ahead = p + v * 1.0;
      const bool blocked = v.norm() > 1e-9 && (!bounds.Contains(ahead) ||
                                                grid->DistanceToObstacle(ahead) < opt.vehicle_radius_m);
      if (blocked != teleop_blocked) {
        log->Emit(t, blocked ? "teleop_blocked" : "teleop_clear");
        teleop_blocked = blocked;
      }
      Reference r;
      r.p_W = p;
      r.v_W = blocked ? Eigen::Vector3d::Zero() : v;
      r.yaw_rad = YawOf(s.T_W_B);
      r.yaw_rate = teleop_v[3];
      vehicle->SendReference(r);
      last_ref = r;
      last_ref.v_W.setZero();
      have_ref = true;
      return std::nullopt;
    }
    if (pose_hold) {
      StepPoseHold(t);
      return std::nullopt;
    }
    if (pending_result) {
      auto r = pending_result;
      pending_result.reset();
      SendHold(t, 0.0);
      return r;
    }
    if (!action) {
      if (!have_ref) hold_pose = Pose();
      SendHold(t, State().mode == ControlMode::kDocked ? opt.contact_force_N : 0.0);
      return std::nullopt;
    }
    for (int guard = 0; guard < 64; ++guard) {
      if (micros.empty()) {
        log->Emit(t, "macro_done").Add("action_id", std::int64_t{action->id});
        Finish(t, true, "done");
        auto r = pending_result;
        pending_result.reset();
        SendHold(t, 0.0);
        return r;
      }
      if (!micro_started) {
        if (!StartMicro(t)) {
          auto r = pending_result;
          pending_result.reset();
          SendHold(t, 0.0);
          return r;
        }
      }
      Micro& m = micros.front();
      const double te = NsToSeconds(t - micro_t0);
      if (m.kind == Micro::kPrimitive) {
        const ControlMode before = State().mode;
        const PrimitiveStatus ps = prim.Step(t);
        LogModeChange(t, before);
        last_ref = prim.last_reference();
        have_ref = true;
        if (ps.state == PrimitiveState::kRunning) return std::nullopt;
        const bool ok = ps.state == PrimitiveState::kSucceeded;
        log->Emit(t, "micro_end").Add("micro", m.name).Add("ok", ok).Add("message", ps.reason);
        if (!ok) {
          Finish(t, false, ps.reason);
          auto res = pending_result;
          pending_result.reset();
          return res;
        }
        // Hold where the primitive ended, at rest (its last reference).
        last_ref.v_W.setZero();
        last_ref.a_W.setZero();
        last_ref.yaw_rate = 0.0;
        hold_pose = Waypoint{last_ref.p_W, last_ref.yaw_rad};
        micros.pop_front();
        micro_started = false;
        continue;
      }
      if (m.kind == Micro::kHold) {
        SendHold(t, m.contact_force_N);
        if (te + 1e-9 >= m.hold_s) {
          log->Emit(t, "micro_end").Add("micro", m.name).Add("ok", true);
          micros.pop_front();
          micro_started = false;
          continue;
        }
        return std::nullopt;
      }
      // Trajectory.
      Reference r = traj->Sample(te);
      r.contact_force_N = m.contact_force_N;
      vehicle->SendReference(r);
      last_ref = r;
      have_ref = true;
      if (te >= traj->Duration()) {
        const VehicleState s = State();
        const double err = (s.T_W_B.translation() - r.p_W).norm();
        const bool contact_mode = m.mode == ControlMode::kDocked || m.mode == ControlMode::kSlide;
        if (err <= opt.goal_tolerance_m || contact_mode) {
          log->Emit(t, "micro_end").Add("micro", m.name).Add("ok", true).Add("error_m", err);
          micros.pop_front();
          micro_started = false;
          hold_pose = Waypoint{r.p_W, r.yaw_rad};
          continue;
        }
        if (te > traj->Duration() + opt.settle_timeout_s) {
          log->Emit(t, "micro_end").Add("micro", m.name).Add("ok", false).Add("error_m", err);
          Finish(t, false, fmt::format("{}: {:.2f} m from the end of its trajectory after settling", m.name, err));
          auto res = pending_result;
          pending_result.reset();
          return res;
        }
      }
      return std::nullopt;
    }
    return std::nullopt;
  }
};

PlanSupervisor::PlanSupervisor(const mapping::VoxelGrid* grid, const Aabb& bounds, VehicleInterface* vehicle,
                               EventLog* log, const PlanSupervisorOptions& options)
    : impl_(std::make_unique<Impl>(grid, bounds, vehicle, log, options)) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
}
PlanSupervisor::~PlanSupervisor() = default;

void PlanSupervisor::Start(SimTimeNs t, const MacroAction& action) {
  ASV_CHECK(!impl_->action.has_value(), "PlanSupervisor::Start while a macro-action runs");
  impl_->action = action;
  impl_->micros.clear();
  impl_->micro_started = false;
  impl_->pending_result.reset();
  impl_->Expand(action);
  (void)t;
}

void PlanSupervisor::Cancel(SimTimeNs t, const std::string& why) {
  Impl& d = *impl_;
  if (!d.action) return;
  d.log->Emit(t, "macro_cancelled").Add("action_id", std::int64_t{d.action->id}).Add("reason", why);
  d.micros.clear();
  d.traj.reset();
  d.traj_path.clear();
  d.micro_started = false;
  d.action.reset();
  d.pending_result.reset();
  // Brake: hold where the reference is now (the controller absorbs the motion).
  const VehicleState s = d.State();
  d.hold_pose = Waypoint{s.T_W_B.translation(), YawOf(s.T_W_B)};
  d.last_ref = Reference{};
  d.last_ref.p_W = d.hold_pose.p;
  d.last_ref.yaw_rad = d.hold_pose.yaw_rad;
  d.have_ref = true;
  if (s.mode != ControlMode::kLanded && s.mode != ControlMode::kDocked) d.SwitchMode(t, ControlMode::kHover);
}

void PlanSupervisor::SetTeleop(SimTimeNs t, bool on) {
  Impl& d = *impl_;
  if (d.teleop == on) return;
  d.teleop = on;
  d.teleop_v.setZero();
  d.SwitchMode(t, on ? ControlMode::kTeleop : ControlMode::kHover);
  if (!on) {
    const VehicleState s = d.State();
    d.hold_pose = Waypoint{s.T_W_B.translation(), YawOf(s.T_W_B)};
    d.last_ref = Reference{};
    d.last_ref.p_W = d.hold_pose.p;
    d.last_ref.yaw_rad = d.hold_pose.yaw_rad;
  }
}

void PlanSupervisor::SetTeleopVelocity(const Eigen::Vector4d& v) { impl_->teleop_v = v; }

void PlanSupervisor::SetSpeedLimits(double vmin, double vmax) {
  impl_->opt.speed_min_mps = vmin;
  impl_->opt.speed_max_mps = vmax;
}

void PlanSupervisor::OnMapUpdated(SimTimeNs t) {
  if (!impl_->teleop && !impl_->pose_hold) impl_->Monitor(t);
}

void PlanSupervisor::SetPoseDegraded(SimTimeNs t, bool degraded) {
  Impl& d = *impl_;
  if (degraded == d.pose_degraded) return;
  d.pose_degraded = degraded;
  if (degraded) {
    d.OnPoseDegraded(t);
  } else if (d.pose_hold) {
    d.OnPoseRecovered(t);
  } else {
    d.log->Emit(t, "pose_recovered").Add("reaction", std::string("none"));
  }
}

bool PlanSupervisor::pose_degraded() const { return impl_->pose_degraded; }

std::optional<MacroResult> PlanSupervisor::Step(SimTimeNs t) { return impl_->Step(t); }

bool PlanSupervisor::busy() const { return impl_->action.has_value(); }
const SupervisorStats& PlanSupervisor::stats() const { return impl_->stats; }
Path PlanSupervisor::current_path() const { return impl_->traj_path; }

}  // namespace asv::executive
