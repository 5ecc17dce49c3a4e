#include "reaction_controller.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "turn_sweep.h"

namespace asv::executive {

namespace {

planning::RepTimeEstimator FixedRepTime(double s) {
  planning::RepTimeEstimator::Options o;
  o.min_s = o.max_s = o.initial_s = s;
  return planning::RepTimeEstimator(o);
}

// Every sample (half a cube apart) of the path at an arc length beyond the
// vehicle radius keeps UnknownClearance() from unknown cubes.
bool PathClearOfUnknown(const SupervisorContext& c, const Path& path) {
  const double h = 0.5 * c.grid->resolution();
  double s0 = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d a = path[i - 1].p, b = path[i].p;
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / h)));
    for (int k = 0; k <= n; ++k) {
      if (s0 + len * k / n < c.opt.vehicle_radius_m) continue;
      if (!c.ClearOfUnknown(a + (b - a) * (static_cast<double>(k) / n))) return false;
    }
    s0 += len;
  }
  return true;
}

}  // namespace

Status ReactionControllerOptions::Validate() const {
  ASV_RETURN_IF_ERROR(monitor.Validate());
  ASV_RETURN_IF_ERROR(policy.Validate());
  ASV_RETURN_IF_ERROR(teleop.Validate());
  if (!(replan_time_s > 0) || !(brake_decel_mps2 > 0) || !(brake_settle_s >= 0) || !(hover_after_brake_s >= 0) ||
      !(look_dwell_s >= 0) || !(lost_retreat_after_s >= 0) || !(lost_retreat_m >= 0) ||
      !(lost_retreat_speed_mps > 0) || !(lost_retreat_yaw_rate > 0))
    return Status::InvalidInput(
        "reactions: t_rp, the brake deceleration and the retreat speed and yaw rate > 0; settle, hover, look and retreat times "
        "and the retreat distance >= 0");
  return Status::Ok();
}

ReactionController::ReactionController(SupervisorContext* ctx, const ReactionControllerOptions& options)
    : ctx_(ctx),
      options_(options),
      monitor_(options.monitor),
      rep_estimator_(FixedRepTime(options.replan_time_s)),
      teleman_(ctx->grid, options.teleop) {
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
}

double ReactionController::BrakeTime(double v_mps) const {
  return v_mps / options_.brake_decel_mps2 + options_.brake_settle_s;
}

QueueEdit ReactionController::BrakeThenHover(bool pop_front, std::optional<MicroSpec> then) const {
  QueueEdit e;
  e.pop_front = pop_front;
  MicroSpec stop = HoldMicro("brake", ControlMode::kBrake, BrakeTime(ctx_->last_ref.v_W.norm()));
  stop.at_vehicle = true;
  MicroSpec hover = HoldMicro("hover_after_brake", ControlMode::kHover, options_.hover_after_brake_s);
  hover.at_vehicle = true;
  e.push_front = {stop, hover};
  if (then) e.push_front.push_back(*then);
  return e;
}

QueueEdit ReactionController::DropEscape(SimTimeNs t, const std::string& why) {
  SupervisorContext& c = *ctx_;
  ++c.stats.n_brake;
  ++c.stats.nr;
  const double v = c.last_ref.v_W.norm();
  c.log->Emit(t, "brake")
      .Add("speed_mps", v)
      .Add("stop_distance_m", v * v / (2 * options_.brake_decel_mps2))
      .Add("escape_dropped", why);
  return BrakeThenHover(true, std::nullopt);
}

std::optional<QueueEdit> ReactionController::OnMapUpdated(SimTimeNs t) {
  SupervisorContext& c = *ctx_;
  if (c.micros.empty() || !c.micro_started || !c.traj) return std::nullopt;
  const MicroSpec& m = c.micros.front();
  if (!m.monitored || !m.has_goal) return std::nullopt;
  const size_t next = static_cast<size_t>(c.TrajectorySegment(t)) + 1;
  const auto& knots = c.traj->Knots();
  if (next >= knots.size()) return std::nullopt;
  // An escape target the map now holds closer to an obstacle than the
  // planner's clearance is dropped before the vehicle gets there: the
  // monitor's clearance is smaller and would let the path end beside an object.
  if (c.FrontIsEscapeBeforePlan() && c.map.DistanceToObstacle(m.goal.p) < c.checker->required_clearance())
    return DropEscape(t, "target_too_close");
  if (auto e = CheckHullClearance(t)) return e;
  // v_mean: the speed along the path now (the reference's), at least the
  // minimum speed; the whole trajectory's average would include the
  // acceleration phases and overstate t_ttc.
  const double v_mean = std::max(c.opt.speed_min_mps, c.last_ref.v_W.norm());
  monitor_.SetPath(knots, v_mean);
  monitor_.SetNextWaypoint(next);
  const auto hit = monitor_.CheckObstacles(*c.grid, c.last_ref.p_W);
  if (!hit) return std::nullopt;
  const planning::ReactionDecision d = planning::DecideReaction(hit->d_obs_m, v_mean, options_.policy);
  const Eigen::Vector3d q_c = c.last_ref.p_W;
  c.stats.replan_points.push_back(q_c);
  c.log->Emit(t, "obstacle_on_path")
      .Add("q_obs", Xyz(hit->q_obs))
      .Add("d_obs_m", hit->d_obs_m)
      .Add("t_ttc_s", d.ttc_s)
      .Add("reaction", std::string(planning::ReactionName(d.reaction)));
  // An obstacle on an escape path: the target was drawn in space the map had
  // not seen and may lie beside or inside the object now seen.
  if (c.FrontIsEscapeBeforePlan()) return DropEscape(t, "obstacle_on_path");
  Path old_path;
  old_path.push_back(Waypoint{q_c, c.last_ref.yaw_rad});
  for (size_t i = next; i < knots.size(); ++i) old_path.push_back(Waypoint{knots[i], 0.0});
  old_path.back() = m.goal;
  planning::Reaction r = d.reaction;
  if (r == planning::Reaction::kReplan) {
    if (auto e = TryReplan(t, *hit, old_path, d.ttc_s, v_mean)) return e;
    // Beyond T_e there is time to stop and plan again from rest on the map as
    // it is now; an escape (a random retreat target) is for the band between
    // T_b and T_e, and would fly into space the map may not have seen.
    r = d.ttc_s > options_.policy.escape_time_s ? planning::Reaction::kBrake : planning::Reaction::kEscape;
  }
  if (r == planning::Reaction::kEscape) {
    if (auto e = TryEscape(t, *hit)) return e;
  }
  // Brake: stop on the current heading, hover, then plan again.
  ++c.stats.n_brake;
  ++c.stats.nr;
  const double v = c.last_ref.v_W.norm();
  c.log->Emit(t, "brake").Add("speed_mps", v).Add("stop_distance_m", v * v / (2 * options_.brake_decel_mps2));
  return BrakeThenHover(true, PlanToMicro(m.goal, m.cautious));
}

QueueEdit ReactionController::PlanAgainAfter(std::vector<MicroSpec> moves) {
  SupervisorContext& c = *ctx_;
  const MicroSpec& m = c.micros.front();
  ++c.stats.nr;
  c.stats.replan_points.push_back(c.last_ref.p_W);
  QueueEdit e;
  e.pop_front = true;
  e.push_front = std::move(moves);
  if (!c.FrontIsEscapeBeforePlan()) e.push_front.push_back(PlanToMicro(m.goal, m.cautious));
  return e;
}

QueueEdit ReactionController::LookAtUnknown(SimTimeNs t) {
  SupervisorContext& c = *ctx_;
  const Eigen::Vector3d q = *c.look_at;
  c.look_at.reset();
  c.looked_at.push_back(q);
  const MicroSpec& m = c.micros.front();
  const Eigen::Vector3d p = c.last_ref.p_W;
  const Eigen::Vector2d d = (q - p).head<2>();
  const double yaw = d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : c.last_ref.yaw_rad;
  c.log->Emit(t, "unknown_ahead")
      .Add("at", Xyz(q))
      .Add("micro", m.name)
      .Add("yaw_deg", yaw * 180.0 / M_PI)
      .Add("look", static_cast<std::int64_t>(c.looked_at.size()))
      .Add("reaction", std::string("look"));
  std::vector<MicroSpec> moves;
  // The turn must not sweep the body's corners through unknown space: move
  // out of it first (straight, on the heading the vehicle has), or, where
  // there is no room, do not turn.
  std::optional<Eigen::Vector3d> from = p;
  if (const auto room = c.CheckTurnRoom(t, p, c.last_ref.yaw_rad, yaw, "look"); room.blocked) {
    from = room.move_to;
    if (from) {
      moves.push_back(
          StraightMicro("back_off", ControlMode::kFreeFlight, *from, c.last_ref.yaw_rad, c.opt.speed_max_mps));
    }
  }
  if (from) {
    moves.push_back(StraightMicro("look", ControlMode::kHover, *from, yaw, c.opt.speed_min_mps));
    moves.push_back(HoldMicro("look_dwell", ControlMode::kHover, options_.look_dwell_s));
  }
  return PlanAgainAfter(std::move(moves));
}

QueueEdit ReactionController::KeepOutUnknown(SimTimeNs t) {
  SupervisorContext& c = *ctx_;
  const Eigen::Vector3d q = *c.keep_out_at;
  c.keep_out_at.reset();
  const MicroSpec& m = c.micros.front();
  std::int64_t added = 0;
  for (const Eigen::Vector3d& p : c.KeepOutCandidates(q, m.goal.p)) added += c.map.KeepOut(p) ? 1 : 0;
  c.log->Emit(t, "unknown_keep_out")
      .Add("at", Xyz(q))
      .Add("micro", m.name)
      .Add("cubes", added)
      .Add("kept_out", static_cast<std::int64_t>(c.map.NumKeptOut()))
      .Add("reaction", std::string("replan"));
  return PlanAgainAfter({});
}

QueueEdit ReactionController::StepBackToSee(SimTimeNs t) {
  SupervisorContext& c = *ctx_;
  const Eigen::Vector3d to = *c.step_back_to;
  c.step_back_to.reset();
  c.log->Emit(t, "unknown_step_back")
      .Add("at", Xyz(c.stepped_back_for.back()))
      .Add("to", Xyz(to))
      .Add("micro", c.micros.front().name)
      .Add("step_back", static_cast<std::int64_t>(c.stepped_back_for.size()))
      .Add("reaction", std::string("step_back"));
  return PlanAgainAfter({StraightMicro("step_back", ControlMode::kFreeFlight, to, c.last_ref.yaw_rad, c.opt.speed_max_mps),
                         HoldMicro("look_dwell", ControlMode::kHover, options_.look_dwell_s)});
}

std::optional<QueueEdit> ReactionController::CheckHullClearance(SimTimeNs t) {
  SupervisorContext& c = *ctx_;
  if (!c.MapKeepsUnknown()) return std::nullopt;
  const double md = c.SegmentMinDistance(t);
  if (md < 0) return std::nullopt;
  const Eigen::Vector3d p = c.State().T_W_B.translation();
  const double d = c.map.DistanceToObstacle(p);
  const double clearance = d - c.opt.vehicle_radius_m;
  // Below md the trajectory slows down (micro_executors.cc); inside the
  // planner's clearance as well, the vehicle brakes, hovers and plans again
  // from where it stopped, backing off first.
  if (!(clearance < md) || !(d < c.checker->required_clearance())) return std::nullopt;
  // Unless the deficit is the flight's own position error: the reference
  // still keeps the segment's md on the map (the plan is as valid as when it
  // was made) and the body is within kTrackingSlackM of it. The slow-down
  // stands and the controller brings the body back; braking there would stop
  // the body inside the deficit and plan the same way again (at a goal beside
  // a surface, again and again).
  const double ref_clearance = c.map.DistanceToObstacle(c.last_ref.p_W) - c.opt.vehicle_radius_m;
  if (c.have_ref && ref_clearance >= md && (p - c.last_ref.p_W).norm() <= kTrackingSlackM) return std::nullopt;
  const MicroSpec& m = c.micros.front();
  const bool escape = c.FrontIsEscapeBeforePlan();
  ++c.stats.n_brake;
  ++c.stats.nr;
  c.stats.replan_points.push_back(p);
  c.log->Emit(t, "clearance_low")
      .Add("clearance_m", clearance)
      .Add("md_m", md)
      .Add("micro", m.name)
      .Add("reaction", std::string("brake_back_off"));
  c.clearance_low = false;
  if (escape) return BrakeThenHover(true, std::nullopt);  // the plan to the goal is queued after the escape
  return BrakeThenHover(true, PlanToMicro(m.goal, m.cautious));
}

std::optional<QueueEdit> ReactionController::TryReplan(SimTimeNs t, const PathEvent& hit, const Path& old_path,
                                                       double ttc_s, double v_mean) {
  SupervisorContext& c = *ctx_;
  const MicroSpec& m = c.micros.front();
  c.map.Refresh();
  planning::ReplanOptions ro;
  ro.refine.seed = DeriveSeed(c.opt.seed, fmt::format("replan{}", c.query++));
  ro.refine.max_solves = c.opt.plan_max_solves;
  const auto t0 = WallClock::now();
  auto rp = planning::Replan(*c.solver, *c.checker, *c.cost, rep_estimator_, c.last_ref.p_W, m.goal, old_path,
                             hit.q_obs, ttc_s, v_mean, ro);
  const double wall = WallSeconds(t0, WallClock::now());
  c.stats.tr_s += wall;
  c.stats.tpp_s += wall;
  if (!rp.ok()) {
    c.log->Emit(t, "replan_failed").Add("reason", rp.status().message());
    return std::nullopt;
  }
  ++c.stats.nr;
  c.log->Emit(t, "replan")
      .Add("t_rp_s", rp->t_rp_s)
      .Add("deviation", Xyz(rp->deviation.waypoint.p))
      .Add("length_m", PathLength(rp->joined))
      .Add("wall_s", wall);
  c.stats.planned_paths.push_back(rp->joined);
  const double speed = m.cautious ? c.opt.speed_min_mps : c.opt.speed_max_mps;
  MicroSpec follow = FollowPathMicro(rp->joined, m.goal, m.cautious, speed);
  follow.from_motion = true;
  QueueEdit e;
  e.pop_front = true;
  e.push_front = {follow};
  e.in_reaction = false;
  return e;
}

std::optional<QueueEdit> ReactionController::TryEscape(SimTimeNs t, const PathEvent& hit) {
  SupervisorContext& c = *ctx_;
  const MicroSpec& m = c.micros.front();
  c.map.Refresh();
  planning::EscapeOptions eo;
  eo.seed = DeriveSeed(c.opt.seed, fmt::format("escape{}", c.query++));
  // As many seeded solves as a plan's: each ends when it finds a path, so the
  // escape's path does not depend on the machine's speed (the timeout is a bound).
  eo.plan_timeout_s = c.opt.plan_timeout_s;
  eo.plan_max_solves = c.opt.plan_max_solves;
  // In a map that keeps unknown space a target in unknown space may lie
  // beside an object the camera has not seen: targets in cubes the camera's
  // rays crossed (observed free) come first.
  const mapping::VoxelGrid* grid = c.grid;
  if (grid->options().initial_state == mapping::CellState::kUnknown)
    eo.preferred = [grid](const Eigen::Vector3d& p) { return grid->StateAt(p) == mapping::CellState::kFree; };
  if (c.MapKeepsUnknown()) {
    // Nothing flies into space it has not seen: the target lies in an
    // observed-free cube and keeps the clearance from unknown cubes out to the
    // stop distance, and so does every point of the path beyond the hull's own
    // sphere at the start. No such escape: the caller brakes and hovers.
    const SupervisorContext* cp = &c;
    eo.admissible = [grid, cp](const Eigen::Vector3d& p) {
      return grid->StateAt(p) == mapping::CellState::kFree && cp->ClearOfUnknown(p);
    };
    eo.path_admissible = [cp](const Path& path) { return PathClearOfUnknown(*cp, path); };
  }
  const auto t0 = WallClock::now();
  auto es = planning::Escape(*c.solver, *c.checker, *c.cost, c.last_ref.p_W, c.last_ref.yaw_rad, hit.q_obs, eo);
  const double wall = WallSeconds(t0, WallClock::now());
  c.stats.tr_s += wall;
  c.stats.tpp_s += wall;
  if (!es.ok()) {
    c.log->Emit(t, "escape_failed").Add("reason", es.status().message());
    return std::nullopt;
  }
  ++c.stats.n_escape;
  ++c.stats.nr;
  c.log->Emit(t, "escape")
      .Add("target", Xyz(es->target.p))
      .Add("observed_free", grid->StateAt(es->target.p) == mapping::CellState::kFree)
      .Add("wall_s", wall);
  c.stats.planned_paths.push_back(es->path);
  // Stop first (the brake controller), then fly the escape path from rest: a
  // quintic that starts with the forward velocity and ends behind would
  // overshoot towards the obstacle. Watched like any free flight: the escape
  // path runs into space the map may not have seen yet.
  const double speed = m.cautious ? c.opt.speed_min_mps : c.opt.speed_max_mps;
  MicroSpec flee = FollowPathMicro(es->path, es->target, m.cautious, speed);
  flee.name = "escape";
  flee.monitored = true;
  flee.points.insert(flee.points.begin(), es->path.front().p);
  flee.yaws.insert(flee.yaws.begin(), es->path.front().yaw_rad);
  MicroSpec stop = HoldMicro("brake", ControlMode::kBrake, BrakeTime(c.last_ref.v_W.norm()));
  stop.at_vehicle = true;
  QueueEdit e;
  e.pop_front = true;
  e.push_front = {stop, flee, PlanToMicro(m.goal, m.cautious)};
  return e;
}

bool ReactionController::SuspendsOnDegradedPose() const {
  const ControlMode mode = ctx_->State().mode;
  if (mode == ControlMode::kLanded || mode == ControlMode::kDocked || mode == ControlMode::kSlide ||
      mode == ControlMode::kTeleop) {
    return false;
  }
  return ctx_->micros.empty() || ctx_->micros.front().kind != MicroKind::kPrimitive;
}

void ReactionController::OnPoseDegraded(SimTimeNs t, bool teleop) {
  SupervisorContext& c = *ctx_;
  if (teleop || !SuspendsOnDegradedPose()) {
    c.log->Emit(t, "pose_degraded")
        .Add("reaction", std::string("none (") + std::string(ControlModeName(c.State().mode)) + ")");
    return;
  }
  pose_hold_ = true;
  hovering_ = false;
  const double v = c.have_ref ? c.last_ref.v_W.norm() : c.State().v_W.norm();
  const bool moving = v > 1e-3;
  brake_end_ = moving ? t + SecondsToNs(BrakeTime(v)) : t;
  if (moving) c.RequestMode(t, ControlMode::kBrake);
  c.log->Emit(t, "pose_degraded")
      .Add("reaction", std::string(moving ? "brake_and_hover" : "hover"))
      .Add("speed_mps", v)
      .Add("micro", c.micros.empty() ? std::string("none") : c.micros.front().name);
  if (moving) ++c.stats.n_brake;
  c.hold_pose = c.Pose();
}

void ReactionController::StepPoseHold(SimTimeNs t) {
  SupervisorContext& c = *ctx_;
  const double dt = hovering_ ? std::max(0.0, NsToSeconds(t - hold_step_t_)) : 0.0;
  hold_step_t_ = t;
  if (!hovering_ && t >= brake_end_) {
    // Hover where the vehicle stopped (the estimate it was last given).
    c.hold_pose = c.Pose();
    c.RequestMode(t, ControlMode::kHover);
    hovering_ = true;
    hover_since_ = t;
    retreat_tried_ = false;
    retreat_to_.reset();
  }
  if (hovering_ && !retreat_tried_ && options_.lost_retreat_after_s > 0 &&
      NsToSeconds(t - hover_since_) >= options_.lost_retreat_after_s) {
    retreat_tried_ = true;
    std::string why = "none";
    retreat_to_ = RetreatTarget(&why);
    c.log->Emit(t, "pose_lost_retreat")
        .Add("from", Xyz(c.hold_pose.p))
        .Add("to", retreat_to_ ? Xyz(retreat_to_->p) : std::string("none"))
        .Add("turn_deg", retreat_to_ ? WrapAngle(retreat_to_->yaw_rad - c.hold_pose.yaw_rad) * 180.0 / M_PI : 0.0)
        .Add("reaction", why)
        .Add("lost_s", NsToSeconds(t - hover_since_));
  }
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double yaw_rate = 0.0;
  if (retreat_to_) {
    // Creep the held pose towards the end (the reference carries the rates).
    const Eigen::Vector3d d = retreat_to_->p - c.hold_pose.p;
    const double step = options_.lost_retreat_speed_mps * dt;
    if (d.norm() <= step) {
      c.hold_pose.p = retreat_to_->p;
    } else {
      c.hold_pose.p += d.normalized() * step;
      v = d.normalized() * options_.lost_retreat_speed_mps;
    }
    const double dyaw = WrapAngle(retreat_to_->yaw_rad - c.hold_pose.yaw_rad);
    const double ystep = options_.lost_retreat_yaw_rate * dt;
    if (std::abs(dyaw) <= ystep) {
      c.hold_pose.yaw_rad = retreat_to_->yaw_rad;
    } else {
      c.hold_pose.yaw_rad = WrapAngle(c.hold_pose.yaw_rad + std::copysign(ystep, dyaw));
      yaw_rate = std::copysign(options_.lost_retreat_yaw_rate, dyaw);
    }
    if (v.isZero() && yaw_rate == 0.0) retreat_to_.reset();  // arrived
  }
  if (!retreat_to_) {
    c.SendHold(0.0);
  } else {
    Reference r;
    r.p_W = c.hold_pose.p;
    r.v_W = v;
    r.yaw_rad = c.hold_pose.yaw_rad;
    r.yaw_rate = yaw_rate;
    c.vehicle->SendReference(r);
    c.have_ref = true;
  }
  c.last_ref = Reference{};
  c.last_ref.p_W = c.hold_pose.p;
  c.last_ref.yaw_rad = c.hold_pose.yaw_rad;
}

void ReactionController::NoteGoodPose(SimTimeNs t, const Waypoint& pose) {
  good_views_.emplace_back(t, pose);
  while (good_views_.size() > 1 && NsToSeconds(t - good_views_.front().first) > kGoodViewsS) good_views_.pop_front();
}

std::optional<Waypoint> ReactionController::RetreatTarget(std::string* why) const {
  const SupervisorContext& c = *ctx_;
  const Waypoint& h = c.hold_pose;
  if (!good_views_.empty() &&
      std::abs(WrapAngle(good_views_.front().second.yaw_rad - h.yaw_rad)) > 5.0 * M_PI / 180.0) {
    const Waypoint& g = good_views_.front().second;
    const bool go_back = (g.p - h.p).norm() <= options_.lost_retreat_m && c.bounds.Contains(g.p) &&
                         c.checker->StateValid(g.p) && c.BackOffSegmentClear(h.p, g.p);
    const Eigen::Vector3d at = go_back ? g.p : h.p;
    if (!c.TurnSweep(at, h.yaw_rad, g.yaw_rad)) {
      *why = "turn_back";
      return Waypoint{at, g.yaw_rad};
    }
  }
  if (!(options_.lost_retreat_m > 0)) return std::nullopt;
  const Eigen::Vector3d back(-std::cos(h.yaw_rad), -std::sin(h.yaw_rad), 0.0);
  for (const double f : {1.0, 0.75, 0.5, 0.25}) {
    const Eigen::Vector3d q = h.p + back * (f * options_.lost_retreat_m);
    if (c.bounds.Contains(q) && c.checker->StateValid(q) && c.BackOffSegmentClear(h.p, q)) {
      *why = "back_away";
      return Waypoint{q, h.yaw_rad};
    }
  }
  return std::nullopt;
}

void ReactionController::OnPoseRecovered(SimTimeNs t, bool has_action) {
  SupervisorContext& c = *ctx_;
  if (!pose_hold_) return;
  pose_hold_ = false;
  // Resume from where the vehicle is now (its estimate), at rest.
  c.hold_pose = c.Pose();
  c.RestAt(c.hold_pose);
  c.have_ref = true;
  c.RequestMode(t, ControlMode::kHover);
  std::string reaction = "hover";
  if (has_action && !c.micros.empty() && c.micro_started) {
    MicroSpec& m = c.micros.front();
    reaction = "resume";
    if (m.kind == MicroKind::kTrajectory && m.monitored && m.has_goal) {
      // Plan again on the current map: the vehicle is not where the old path
      // put it. An interrupted escape is dropped: the plan to the goal queued
      // after it starts from here.
      if (c.FrontIsEscapeBeforePlan()) {
        c.micros.pop_front();
      } else {
        m = PlanToMicro(m.goal, m.cautious);
      }
      ++c.stats.nr;
      c.in_reaction = true;
      reaction = "replan";
    } else if (m.kind == MicroKind::kTrajectory && c.traj) {
      // Fly the waypoints not reached yet (knots after the current segment).
      const auto& knots = c.traj->Knots();
      const size_t next = static_cast<size_t>(c.TrajectorySegment(t)) + 1;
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
    }
    c.micro_started = false;
    c.traj.reset();
  }
  c.log->Emit(t, "pose_recovered").Add("reaction", reaction);
}

void ReactionController::StartTeleop(SimTimeNs t) {
  teleman_.Reset(ctx_->State());
  teleop_t_ = t;
}

void ReactionController::StepTeleop(SimTimeNs t, const Eigen::Vector4d& v) {
  SupervisorContext& c = *ctx_;
  TeleopCommand cmd{v.x(), v.y(), v.z(), v[3]};
  const Reference& r = teleman_.Step(cmd, NsToSeconds(t - teleop_t_));
  teleop_t_ = t;
  const bool blocked = teleman_.blocked();
  if (blocked != teleop_blocked_) {
    c.log->Emit(t, blocked ? "teleop_blocked" : "teleop_clear");
    teleop_blocked_ = blocked;
  }
  c.vehicle->SendReference(r);
  c.last_ref = r;
  c.last_ref.v_W.setZero();
  c.have_ref = true;
}

}  // namespace asv::executive
