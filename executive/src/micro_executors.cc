#include "micro_executors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "asv/core/pose.h"
#include "turn_sweep.h"

namespace asv::executive {

namespace {

// Common start of the kinds that switch the vehicle's mode themselves.
MicroOutcome SwitchAndLog(SupervisorContext& ctx, SimTimeNs t, const MicroSpec& m) {
  Status st = ctx.SwitchMode(t, m.mode);
  if (!st.ok()) {
    return {MicroStatus::kFailed,
            fmt::format("{}: controller mode {} refused: {}", m.name, ControlModeName(m.mode), st.message())};
  }
  ctx.log->Emit(t, "micro_start").Add("micro", m.name).Add("mode", std::string(ControlModeName(m.mode)));
  ctx.ClearTrajectory();
  return {MicroStatus::kRunning, {}};
}

double Elapsed(const SupervisorContext& ctx, SimTimeNs t) { return NsToSeconds(t - ctx.micro_t0); }

class HoldExecutor final : public MicroExecutor {
 public:
  MicroOutcome Start(SupervisorContext& ctx, SimTimeNs t) const override {
    const MicroSpec& m = ctx.micros.front();
    MicroOutcome o = SwitchAndLog(ctx, t, m);
    if (o.status != MicroStatus::kRunning) return o;
    ctx.hold_pose = (ctx.have_ref && !m.at_vehicle) ? Waypoint{ctx.last_ref.p_W, ctx.last_ref.yaw_rad} : ctx.Pose();
    if (m.at_vehicle) ctx.RestAt(ctx.hold_pose);
    return o;
  }
  MicroOutcome Step(SupervisorContext& ctx, SimTimeNs t) const override {
    const MicroSpec& m = ctx.micros.front();
    ctx.SendHold(m.contact_force_N);
    if (Elapsed(ctx, t) + 1e-9 < m.hold_s) return {MicroStatus::kRunning, {}};
    ctx.log->Emit(t, "micro_end").Add("micro", m.name).Add("ok", true);
    return {MicroStatus::kDone, {}};
  }
};

// Speed bound of a monitored flight in a map that keeps unknown space (the
// trajectory's clock is slowed by the ratio of bounded to planned speed;
// micro_t0 moves on):
//  - stop inside observed-free space: v <= sqrt(2 a d_free), d_free the
//    observed-free distance ahead of the hull's cross-section widened by the
//    segment's md (FreeDistanceAhead; md at least kUnknownSideMinM and at most
//    kUnknownSideMaxM; above and below up to a cube), a the smaller of the
//    brake deceleration and the trajectory's acceleration limit (a gentle
//    stop: a hard one pitches the camera and costs the odometry its track);
//  - held still by unknown space for kLookAfterS, the governor asks for a
//    look (ctx.look_at: the reaction controller turns the camera there and
//    plans again), at most kMaxLooks per macro-action and not twice at the
//    same cube (NearAny of the looks); past those, held still
//    for kGovernorStallS:
//    - before unknown space the camera has had in its view (in 3 of the last
//      45 frames, SeenInRecentViews: a surface too plain for the stereo
//      matcher, which no look maps), the bound does not let go: the unknown
//      cubes there are kept out as obstacles and the flight is planned
//      around them (ctx.keep_out_at, ReactionController::KeepOutUnknown;
//      event unknown_keep_out), kMaxKeepOuts times per macro-action, where
//      the flight keeps a start to plan from (KeepOutLeavesRoom);
//    - before unknown space beside the body at close range, which the
//      camera's 50 degrees never cover (nearer than about 0.6 m), held by a
//      translation or by a turn's sweep, where a straight step back of at
//      most 0.75 m brings the point into the view, the vehicle steps back,
//      maps it and plans again (ctx.step_back_to,
//      ReactionController::StepBackToSee; event unknown_step_back),
//      kMaxStepBacks times per macro-action and once per cube; held there
//      again while it stays unknown, it is kept out as above;
//    - otherwise the bound lets go (event unknown_stall): the camera cannot
//      see there (above a climb, behind a turn). The let-go releases unknown
//      space the camera has not seen only: the bound still holds before
//      unknown space it has (FreeDistanceAhead's seen_only), unless the
//      keep-outs ran out (then it releases all of it). The let-go is for
//      the space that held it: once the reference has moved farther than
//      that point plus the vehicle radius from where it was let go, at the
//      next knot (on another segment of the trajectory) the bound holds
//      again (event unknown_bound_rearmed).
//    A descent steeper than the camera sees (pitch < -camera_half_vfov_rad) is
//    not let go: it would lower the body onto what nobody has seen. Held
//    there, the vehicle looks and plans again instead, and a let-go bound
//    resumes when the trajectory starts such a descent (event
//    unknown_bound_resumed), kMaxDescentReplans times per macro-action (then
//    descents are let go as the rest);
//  - a turn on the spot at a knot (follow-path flights turn to each segment's
//    heading before flying it; the first turn too, flown where the plan found
//    no room for it) is held while the box's sweep from the reference's
//    heading to the knot's meets unknown space (TurnSweepUnknown, checked
//    every kKnotTurnCheckS), with the same ladder of looks and let-go as a
//    speed bound held at zero (event knot_turn_held on entry), after a
//    let-go too when the turn lies on a later segment than the let-go's.
//    The bound alone stops the vehicle at such a knot (FreeDistanceAhead),
//    but the turn itself moves no distance for it to hold;
//  - the clearance reaction's slow-down: while the hull's clearance on the map
//    (estimated pose) is below the segment's md, v <= ms of that clearance (the
//    segment-constraint rule, section 1.2; at least the cautious speed),
//    event clearance_low on entry.
// The time held counts only while the camera measures the pose
// (ctx.vision_measuring): through an odometry drop-out or a camera blackout
// the map takes in nothing, so a hold waits for the camera instead of looking
// or letting go blind.
// Held still, the map takes in what the camera sees from there within a few
// frames (kLookAfterS is 15 frames at 15 Hz, as long as a look dwells), and
// a hovering camera adds nothing after that (the map's hovering guard): the
// let-go waits half a second past the look's time, not longer.
constexpr double kGovernorStallS = 1.5;
constexpr double kLookAfterS = 1.0;
constexpr int kMaxLooks = 6;
constexpr int kMaxDescentReplans = 2;
constexpr int kMaxKeepOuts = 4;
constexpr int kMaxStepBacks = 4;
constexpr double kUnknownSideMinM = 0.05;
constexpr double kUnknownSideMaxM = 0.30;
constexpr double kKnotTurnCheckS = 0.1;

double ClearanceSpeed(const SupervisorContext& ctx, SimTimeNs t, bool* low) {
  *low = false;
  const double md = ctx.SegmentMinDistance(t);
  if (md < 0) return std::numeric_limits<double>::infinity();
  const double clearance = ctx.map.DistanceToObstacle(ctx.State().T_W_B.translation()) - ctx.opt.vehicle_radius_m;
  if (!(clearance < md)) return std::numeric_limits<double>::infinity();
  *low = true;
  // At least the mission's cautious speed: ms falls to 0 at the hull bound,
  // and stopping there is the brake-and-back-off reaction's job, not a stall.
  return std::max(ctx.opt.speed_min_mps,
                  planning::ConstraintFromDistance(std::max(0.0, clearance), ctx.SegmentConstraintOptions()).max_speed_mps);
}

// Whether one of `points` (a look's or a step back's of this macro-action)
// lies in the cube of `q` or one beside it: doing it again from where the
// vehicle stands would not map it.
bool NearAny(const SupervisorContext& ctx, const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& q) {
  const double near = 1.5 * ctx.grid->resolution();
  for (const auto& p : points)
    if ((p - q).norm() < near) return true;
  return false;
}

// The pitch of the way ahead, radians: from the reference to the first knot
// of the running trajectory past it by more than a cube (the same whether the
// clock is held at a knot or moving; 0 when none is).
double ReferencePitch(const SupervisorContext& ctx, SimTimeNs t) {
  const auto& knots = ctx.traj->Knots();
  const Eigen::Vector3d& p = ctx.last_ref.p_W;
  for (size_t i = static_cast<size_t>(ctx.TrajectorySegment(t)) + 1; i < knots.size(); ++i) {
    const Eigen::Vector3d d = knots[i] - p;
    if (d.norm() > ctx.grid->resolution()) return std::atan2(d.z(), d.head<2>().norm());
  }
  return 0.0;
}

// Whether the unknown cubes at q can be kept out: there are some, and the
// flight still has a start to plan from with them held out.
bool KeepOutPossible(SupervisorContext& ctx, const Eigen::Vector3d& q, const Eigen::Vector3d& goal) {
  const auto cubes = ctx.KeepOutCandidates(q, goal);
  return !cubes.empty() && ctx.KeepOutLeavesRoom(cubes, ctx.last_ref.p_W, ctx.last_ref.yaw_rad);
}

// The reaction to a flight held still by unknown space at `blocking` for
// ctx.governor_stall_s (of a translation, or of a turn on the spot when
// `turn`): a look there, a descent planned again, a keep-out, a step back or
// the let-go. Returns whether it let go now. The let-go's event says what
// was held and where the point lay from the reference: its bearing from the
// heading (degrees, left positive), its elevation (degrees, up positive)
// and its distance (metres).
bool HeldByUnknown(SupervisorContext& ctx, SimTimeNs t, const Eigen::Vector3d& blocking, bool turn = false) {
  const MicroSpec& m = ctx.micros.front();
  if (!ctx.vision_measuring) return false;  // nothing mapped now: wait for the camera
  if (ctx.governor_stall_s >= kLookAfterS && static_cast<int>(ctx.looked_at.size()) < kMaxLooks && m.has_goal &&
      !NearAny(ctx, ctx.looked_at, blocking)) {
    ctx.look_at = blocking;
  } else if (ctx.governor_stall_s >= kGovernorStallS && m.has_goal && ctx.descent_replans < kMaxDescentReplans &&
             ReferencePitch(ctx, t) < -ctx.opt.camera_half_vfov_rad) {
    // A descent steeper than the camera sees, held by unknown space below:
    // not let go (it would lower the body onto what nobody has seen); look
    // and plan again, where the planner's descent rule knows those cubes.
    ++ctx.descent_replans;
    ctx.look_at = blocking;
  } else if (ctx.governor_stall_s >= kGovernorStallS && m.has_goal && ctx.keep_outs < kMaxKeepOuts &&
             (ctx.SeenInRecentViews(blocking) || NearAny(ctx, ctx.stepped_back_for, blocking)) &&
             KeepOutPossible(ctx, blocking, m.goal.p)) {
    // Seen (on the way, or from a step back) and still unknown: a surface
    // the stereo cannot match. Plan around it.
    ++ctx.keep_outs;
    ctx.keep_out_at = blocking;
  } else if (ctx.governor_stall_s >= kGovernorStallS && m.has_goal &&
             static_cast<int>(ctx.stepped_back_for.size()) < kMaxStepBacks &&
             !NearAny(ctx, ctx.stepped_back_for, blocking) &&
             (ctx.step_back_to = ctx.StepBackTarget(ctx.last_ref.p_W, ctx.last_ref.yaw_rad, blocking))) {
    // Beside the body at close range, where the camera never looks: step
    // back until it is in view, map it, and plan again.
    ctx.stepped_back_for.push_back(blocking);
  } else if (ctx.governor_stall_s >= kGovernorStallS) {
    const bool seen = ctx.SeenInRecentViews(blocking);
    ctx.governor_released_all = ctx.governor_released_all || seen;
    ctx.governor_released = true;
    ctx.governor_release_p = ctx.last_ref.p_W;
    ctx.governor_release_segment = ctx.TrajectorySegment(t);
    const Eigen::Vector3d d = blocking - ctx.last_ref.p_W;  // the held point from the reference
    ctx.governor_release_reach_m = d.norm() + ctx.opt.vehicle_radius_m;
    ctx.log->Emit(t, "unknown_stall")
        .Add("micro", m.name)
        .Add("held_s", ctx.governor_stall_s)
        .Add("unknown_at", Xyz(blocking))
        .Add("seen", seen)
        .Add("hold", std::string(turn ? "turn" : "translation"))
        .Add("bearing_deg", RadToDeg(WrapAngle(std::atan2(d.y(), d.x()) - ctx.last_ref.yaw_rad)))
        .Add("elevation_deg", RadToDeg(std::atan2(d.z(), d.head<2>().norm())))
        .Add("distance_m", d.norm());
    return true;
  }
  return false;
}

// The point in unknown space that the turn on the spot the trajectory flies
// at t sweeps (from the reference's heading to the knot's), if it is one and
// such a point exists; the answer is kept for kKnotTurnCheckS of the same segment.
std::optional<Eigen::Vector3d> BlockedKnotTurn(SupervisorContext& ctx, SimTimeNs t) {
  const int seg = ctx.TrajectorySegment(t);
  if (seg + 1 >= static_cast<int>(ctx.traj_path.size())) return std::nullopt;
  const Waypoint& a = ctx.traj_path[static_cast<size_t>(seg)];
  const Waypoint& b = ctx.traj_path[static_cast<size_t>(seg) + 1];
  if ((b.p - a.p).norm() > 1e-3) return std::nullopt;
  if (seg == ctx.knot_turn_segment && t - ctx.knot_turn_t < SecondsToNs(kKnotTurnCheckS)) return ctx.knot_turn_hit;
  ctx.knot_turn_segment = seg;
  ctx.knot_turn_t = t;
  ctx.knot_turn_hit = ctx.TurnSweep(b.p, ctx.last_ref.yaw_rad, b.yaw_rad);
  return ctx.knot_turn_hit;
}

// Returns the rate of the trajectory's clock this tick (1: not slowed).
double Govern(SupervisorContext& ctx, SimTimeNs t) {
  const MicroSpec& m = ctx.micros.front();
  const SimTimeNs prev = ctx.governor_t;
  ctx.governor_t = t;
  if (!m.monitored || !ctx.MapKeepsUnknown() || prev < 0 || t <= prev) return 1.0;
  const double dt = NsToSeconds(t - prev);
  // Time held counts only while the camera measures (it maps what holds the
  // flight): a hold through an odometry drop-out or a blackout waits.
  const double held_dt = ctx.vision_measuring ? dt : 0.0;
  // A let-go covers the segment it was made on: a turn on the spot on a later
  // one sweeps other space and is held as before.
  if (!ctx.governor_released || ctx.TrajectorySegment(t) != ctx.governor_release_segment) {
    if (const auto hit = BlockedKnotTurn(ctx, t)) {
      if (ctx.governor_stall_s == 0.0) {
        ctx.log->Emit(t, "knot_turn_held").Add("micro", m.name).Add("unknown_at",
            Xyz(*hit));
      }
      ctx.micro_t0 += SecondsToNs(dt);
      ctx.governor_stall_s += held_dt;
      // A turn let go is on the segment the hold found it on (the clock the
      // hold has just set back may read the one before).
      if (HeldByUnknown(ctx, t, *hit, true)) ctx.governor_release_segment = ctx.knot_turn_segment;
      return 0.0;
    }
  }
  const double a = std::min(ctx.opt.brake_decel_mps2, ctx.opt.max_acc_mps2);
  const double v = ctx.traj->Sample(Elapsed(ctx, t)).v_W.norm();
  double v_free = std::numeric_limits<double>::infinity();
  Eigen::Vector3d blocking = Eigen::Vector3d::Zero();
  if (ctx.governor_released && ctx.TrajectorySegment(t) != ctx.governor_release_segment &&
      (ctx.last_ref.p_W - ctx.governor_release_p).norm() > ctx.governor_release_reach_m) {
    // The let-go was for the space that held it: once the hull is past that
    // point, at the next knot, the trajectory flies elsewhere (or turns
    // there) and the bound holds again.
    ctx.governor_released = false;
    ctx.governor_released_all = false;
    ctx.governor_stall_s = 0.0;
    ctx.log->Emit(t, "unknown_bound_rearmed")
        .Add("micro", m.name)
        .Add("moved_m", (ctx.last_ref.p_W - ctx.governor_release_p).norm());
  }
  if (ctx.governor_released && ctx.descent_replans < kMaxDescentReplans &&
      ReferencePitch(ctx, t) < -ctx.opt.camera_half_vfov_rad) {
    ctx.governor_released = false;
    ctx.governor_released_all = false;
    ctx.governor_stall_s = 0.0;
    ctx.log->Emit(t, "unknown_bound_resumed")
        .Add("micro", m.name)
        .Add("moved_m", (ctx.last_ref.p_W - ctx.governor_release_p).norm());
  }
  if (!ctx.governor_released_all) {
    // After a let-go, unknown space the camera has seen still bounds.
    const double look = ctx.opt.vehicle_radius_m + v * v / (2 * a) + ctx.grid->resolution();
    const double side = std::clamp(ctx.SegmentMinDistance(t), kUnknownSideMinM, kUnknownSideMaxM);
    v_free = std::sqrt(2 * a * std::max(0.0, ctx.FreeDistanceAhead(t, look, side, &blocking, ctx.governor_released)));
  }
  bool low = false;
  const double v_clear = ClearanceSpeed(ctx, t, &low);
  if (low && !ctx.clearance_low) {
    ctx.log->Emit(t, "clearance_low").Add("micro", m.name).Add("md_m", ctx.SegmentMinDistance(t))
        .Add("speed_mps", v_clear).Add("reaction", std::string("slow_down"));
  }
  ctx.clearance_low = low;
  const double v_allow = std::min(v_free, v_clear);
  if (!(v > v_allow)) {
    ctx.governor_stall_s = 0.0;
    return 1.0;
  }
  const double rate = v_allow / v;
  ctx.micro_t0 += SecondsToNs(dt * (1.0 - rate));
  ctx.governor_stall_s = (rate < 1e-3 && v_free <= v_clear) ? ctx.governor_stall_s + held_dt : 0.0;
  HeldByUnknown(ctx, t, blocking);
  return rate;
}

class TrajectoryExecutor final : public MicroExecutor {
 public:
  MicroOutcome Start(SupervisorContext& ctx, SimTimeNs t) const override {
    MicroSpec& m = ctx.micros.front();
    MicroOutcome o = SwitchAndLog(ctx, t, m);
    if (o.status != MicroStatus::kRunning) return o;
    planning::TrajectoryOptions to;
    to.max_speed_mps = m.speed_mps;
    to.max_acc_mps2 = ctx.opt.max_acc_mps2;
    to.max_yaw_rate = ctx.opt.max_yaw_rate;
    const auto t0 = WallClock::now();
    const planning::TrajectoryStart start = ctx.CurrentStart(m.from_motion);
    auto built = planning::QuinticTrajectory::Build(m.points, m.yaws, {}, to, start);
    ctx.stats.tm_s += WallSeconds(t0, WallClock::now());
    if (!built.ok()) {
      // A trajectory to where the vehicle already is: nothing to fly.
      if ((m.points.back() - start.p_W).norm() < 1e-3) {
        ctx.hold_pose = Waypoint{m.points.back(), m.yaws.back()};
        m = HoldMicro(m.name, m.mode, 0.0, m.contact_force_N);
        return o;
      }
      return {MicroStatus::kFailed, m.name + ": trajectory generation failed: " + built.status().message()};
    }
    ctx.traj = *built;
    ctx.traj_path.push_back(Waypoint{start.p_W, start.yaw_rad});
    for (size_t i = 0; i < m.points.size(); ++i) ctx.traj_path.push_back(Waypoint{m.points[i], m.yaws[i]});
    if (m.mode == ControlMode::kFreeFlight || m.mode == ControlMode::kApproach) {
      ctx.stats.moved = true;
      Path knots;
      for (const auto& k : ctx.traj->Knots()) knots.push_back(Waypoint{k, 0.0});
      ctx.traj_cst = planning::ComputeSegmentConstraints(knots, *ctx.checker, ctx.SegmentConstraintOptions());
    }
    if (m.monitored) ctx.stats.moved = true;
    return o;
  }
  MicroOutcome Step(SupervisorContext& ctx, SimTimeNs t) const override {
    const MicroSpec& m = ctx.micros.front();
    const double rate = Govern(ctx, t);
    const double te = Elapsed(ctx, t);
    Reference r = ctx.traj->Sample(te);
    if (rate < 1.0) {
      // Slowed: the reference moves at the bounded speed.
      r.v_W *= rate;
      r.a_W *= rate * rate;
      r.yaw_rate *= rate;
    }
    r.contact_force_N = m.contact_force_N;
    ctx.vehicle->SendReference(r);
    ctx.last_ref = r;
    ctx.have_ref = true;
    if (te < ctx.traj->Duration()) return {MicroStatus::kRunning, {}};
    const double err = (ctx.State().T_W_B.translation() - r.p_W).norm();
    const bool contact_mode = m.mode == ControlMode::kDocked || m.mode == ControlMode::kSlide;
    if (err <= ctx.opt.goal_tolerance_m || contact_mode) {
      ctx.log->Emit(t, "micro_end").Add("micro", m.name).Add("ok", true).Add("error_m", err);
      ctx.hold_pose = Waypoint{r.p_W, r.yaw_rad};
      return {MicroStatus::kDone, {}};
    }
    if (te > ctx.traj->Duration() + ctx.opt.settle_timeout_s) {
      ctx.log->Emit(t, "micro_end").Add("micro", m.name).Add("ok", false).Add("error_m", err);
      return {MicroStatus::kFailed,
              fmt::format("{}: {:.2f} m from the end of its trajectory after settling", m.name, err)};
    }
    return {MicroStatus::kRunning, {}};
  }
};

// Plans a path and puts the flight along it in its own place; a start closer
// to an obstacle than the planner's clearance is backed off from first, and
// in a map that keeps unknown space a start where the flight's first turn on
// the spot would sweep unknown space is moved out of first (once per plan).
class PlanToExecutor final : public MicroExecutor {
 public:
  MicroOutcome Start(SupervisorContext& ctx, SimTimeNs t) const override {
    MicroSpec& m = ctx.micros.front();
    const Waypoint from = ctx.RefPose();
    if (!m.backed_off) {
      if (const auto q = ctx.BackOffTarget(from.p, from.yaw_rad)) {
        // Fly straight out of the obstacles' clearance first (slowly, on the
        // heading it has), then plan from there.
        m.backed_off = true;
        ctx.log->Emit(t, "back_off")
            .Add("from", Xyz(from.p))
            .Add("to", Xyz(*q))
            .Add("clearance_m", ctx.map.DistanceToObstacle(from.p));
        ctx.micros.push_front(
            StraightMicro("back_off", ControlMode::kFreeFlight, *q, from.yaw_rad, ctx.opt.speed_min_mps));
        return {MicroStatus::kReplaced, {}};
      }
    }
    double wall = 0;
    auto path = ctx.PlanPath(t, from, m.goal, m.cautious, m.attempts, &wall);
    if (!ctx.stats.moved) ctx.stats.tp_s += wall;
    else if (ctx.in_reaction) ctx.stats.tr_s += wall;
    if (!path.ok()) {
      if (m.attempts > 0) return {MicroStatus::kFailed, path.status().message()};
      // Ask the path planner for another path (fresh seed, larger budget).
      ++m.attempts;
      ctx.log->Emit(t, "micro_retry").Add("micro", m.name).Add("reason", path.status().message());
      return {MicroStatus::kReplaced, {}};
    }
    ctx.stats.planned_paths.push_back(*path);
    const double speed = m.cautious ? ctx.opt.speed_min_mps : ctx.opt.speed_max_mps;
    MicroSpec follow = FollowPathMicro(*path, m.goal, m.cautious, speed);
    if (!m.made_turn_room && ctx.MapKeepsUnknown() && !follow.yaws.empty()) {
      // The flight turns to its first heading on the spot: where that turn
      // would sweep the body's corners through unknown space, move out of it
      // first (straight and level, without turning), then plan again from
      // there. Without such room the flight turns where it is.
      const auto q = ctx.CheckTurnRoom(t, from.p, from.yaw_rad, follow.yaws.front(), m.name).move_to;
      if (q) {
        m.made_turn_room = true;
        ctx.micros.push_front(
            StraightMicro("back_off", ControlMode::kFreeFlight, *q, from.yaw_rad, ctx.opt.speed_max_mps));
        return {MicroStatus::kReplaced, {}};
      }
    }
    ctx.in_reaction = false;
    m = follow;
    return {MicroStatus::kReplaced, {}};
  }
  MicroOutcome Step(SupervisorContext&, SimTimeNs) const override {
    // Start always replaces a plan with its flight (or fails).
    return {MicroStatus::kFailed, "plan_path stepped before it was planned"};
  }
};

class PrimitiveExecutor final : public MicroExecutor {
 public:
  MicroOutcome Start(SupervisorContext& ctx, SimTimeNs t) const override {
    const MicroSpec& m = ctx.micros.front();
    const ControlMode before = ctx.State().mode;
    ctx.cm.Reset(before);
    const Status ps = ctx.prim.Start(m.primitive, t);
    ctx.LogModeChange(t, before);
    if (!ps.ok()) return {MicroStatus::kFailed, fmt::format("{}: {}", m.name, ps.message())};
    ctx.log->Emit(t, "micro_start").Add("micro", m.name).Add("mode", std::string(ControlModeName(ctx.cm.mode())));
    ctx.ClearTrajectory();
    return {MicroStatus::kRunning, {}};
  }
  MicroOutcome Step(SupervisorContext& ctx, SimTimeNs t) const override {
    const MicroSpec& m = ctx.micros.front();
    const ControlMode before = ctx.State().mode;
    const PrimitiveStatus ps = ctx.prim.Step(t);
    ctx.LogModeChange(t, before);
    ctx.last_ref = ctx.prim.last_reference();
    ctx.have_ref = true;
    if (ps.state == PrimitiveState::kRunning) return {MicroStatus::kRunning, {}};
    const bool ok = ps.state == PrimitiveState::kSucceeded;
    ctx.log->Emit(t, "micro_end").Add("micro", m.name).Add("ok", ok).Add("message", ps.reason);
    if (!ok) return {MicroStatus::kFailed, ps.reason};
    // Hold where the primitive ended, at rest (its last reference).
    ctx.last_ref.v_W.setZero();
    ctx.last_ref.a_W.setZero();
    ctx.last_ref.yaw_rate = 0.0;
    ctx.hold_pose = Waypoint{ctx.last_ref.p_W, ctx.last_ref.yaw_rad};
    return {MicroStatus::kDone, {}};
  }
};

}  // namespace

const char* MicroStatusName(MicroStatus s) {
  switch (s) {
    case MicroStatus::kRunning: return "running";
    case MicroStatus::kDone: return "done";
    case MicroStatus::kReplaced: return "replaced";
    case MicroStatus::kFailed: return "failed";
  }
  return "?";
}

const MicroExecutor& ExecutorFor(MicroKind kind) {
  static const TrajectoryExecutor trajectory;
  static const HoldExecutor hold;
  static const PlanToExecutor plan_to;
  static const PrimitiveExecutor primitive;
  static const std::array<const MicroExecutor*, kMicroKindCount> table = {&trajectory, &hold, &plan_to, &primitive};
  return *table[static_cast<int>(kind)];
}

}  // namespace asv::executive
