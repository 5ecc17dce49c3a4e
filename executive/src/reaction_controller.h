// The plan supervisor's reactions (paper section 1.2, Fig. 4 and Algorithm 2;
// section 1.4 for the path monitor and teleoperation): what the executive does
// when the map shows an obstacle on the path being flown (the path monitor's
// q_obs, d_obs; planning's DecideReaction: brake within T_b, escape within
// T_e, replan beyond), when the pose estimate degrades and recovers, and while
// the operator teleoperates (Teleman checks the commands against the map).
// Braking uses the vehicle's brake controller; the time it is given to stop is
// v / brake_decel + brake_settle_s. Single-threaded; acts on the supervisor's
// context, whose queue edits the supervisor applies.
// World frame W, metres, seconds, radians.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/core/time.h"
#include "asv/executive/path_monitor.h"
#include "asv/executive/teleop.h"
#include "asv/planning/replan.h"
#include "supervisor_context.h"

namespace asv::executive {

struct ReactionControllerOptions {
  PathMonitorOptions monitor;
  planning::ReactionOptions policy;  // T_b, T_e
  // Algorithm 2's t_rp (estimatedRepTime) as a fixed simulated budget: the
  // simulated vehicle does not move while the planner runs, so a measured
  // wall-clock estimate would only make runs unrepeatable.
  double replan_time_s = 0.5;
  double brake_decel_mps2 = 1.5;  // the vehicle's brake deceleration
  double brake_settle_s = 0.5;    // allowed beyond v / brake_decel to come to rest
  double hover_after_brake_s = 0.5;
  double look_dwell_s = 1.0;  // hover facing unknown space so the camera maps it
  // A pose that stays degraded while the vehicle hovers (the odometry cannot
  // track: the camera faces a surface too near, too plain or too far to
  // match, and hovering does not change the view): after
  // lost_retreat_after_s of hover the vehicle goes back to the view it last
  // tracked, on the inertial estimate, once per hold (event
  // pose_lost_retreat): where its heading differs from the good view's (see
  // NoteGoodPose) by more than 5 degrees it turns back to it (where that turn
  // sweeps no unknown space, TurnSweepUnknown), flying back to that view's
  // position too when it lies within lost_retreat_m along a way
  // BackOffSegmentClear accepts; otherwise it backs away without turning, against its heading,
  // by up to lost_retreat_m (the longest of 1, 3/4, 1/2, 1/4 of it that the
  // planner accepts as a state, along a way BackOffSegmentClear accepts). It
  // moves at lost_retreat_speed_mps and turns at lost_retreat_yaw_rate.
  // lost_retreat_after_s = 0: never.
  double lost_retreat_after_s = 3.0;
  double lost_retreat_m = 0.5;
  double lost_retreat_speed_mps = 0.05;
  double lost_retreat_yaw_rate = 0.25;  // rad/s
  TelemanOptions teleop;
  Status Validate() const;
};

class ReactionController {
 public:
  // `ctx` must outlive the controller. Precondition: options.Validate().ok().
  ReactionController(SupervisorContext* ctx, const ReactionControllerOptions& options);

  // Path monitor after a map update: the reaction to an obstacle on the
  // remaining path of a monitored flight to a goal (or to an escape target
  // the map now holds too close to an obstacle), nullopt when none. In a map
  // that keeps unknown space, also the reaction to the hull's clearance
  // falling below the segment's md (brake, hover, plan again with a back-off),
  // and escapes only to observed-free targets along paths clear of unknown
  // cubes (else a brake).
  std::optional<QueueEdit> OnMapUpdated(SimTimeNs t);

  // The look: the speed governor held a monitored flight still before unknown
  // space across its path (ctx.look_at, see micro_executors.cc). The vehicle
  // turns on the spot to face that point (a forward camera sees only ahead of
  // it: space beside the path stays unknown until it is faced), hovers for
  // look_dwell_s while the map takes the frames in, and plans to the goal
  // again from rest (an interrupted escape is dropped: its plan to the goal
  // follows). Where the turn would sweep the body's corners through unknown
  // space (TurnSweepUnknown) the vehicle first moves straight out of it
  // (SupervisorContext::TurnRoomTarget; event turn_room), and without such
  // room it does not turn (only plans again). Event unknown_ahead with
  // reaction "look". Precondition:
  // ctx.look_at is set and a monitored trajectory to a goal is the front.
  QueueEdit LookAtUnknown(SimTimeNs t);

  // The keep-out: the speed governor held a monitored flight still, past its
  // look, before unknown space the camera has seen or stepped back to see
  // (ctx.keep_out_at, see micro_executors.cc): a surface the stereo matcher
  // cannot match (a plain face), which a let-go would fly into. The unknown cubes there
  // (SupervisorContext::KeepOutCandidates) are held as obstacles by the
  // planner's map (planning::VoxelGridMap::KeepOut) until the grid observes
  // them or the macro-action ends, and the flight is planned again from rest
  // (backing off them first where they lie within the planner's clearance;
  // an interrupted escape is dropped: its plan to the goal follows). Event
  // unknown_keep_out with the cubes added. Precondition: ctx.keep_out_at is
  // set and a monitored trajectory to a goal is the front.
  QueueEdit KeepOutUnknown(SimTimeNs t);

  // The step back: the speed governor held a monitored flight still, past
  // its look, before unknown space beside the body that a step straight back
  // brings into the camera's view (ctx.step_back_to, see micro_executors.cc).
  // The vehicle flies there level and without turning (through observed-free
  // space only, StepBackTarget) at the mission's speed, hovers for
  // look_dwell_s while the map takes the frames in, and
  // plans to the goal again (an interrupted escape is dropped: its plan to
  // the goal follows). Event unknown_step_back. Precondition:
  // ctx.step_back_to is set and a monitored trajectory to a goal is the front.
  QueueEdit StepBackToSee(SimTimeNs t);

  // Degraded pose: brake (when moving), then hover where the vehicle stopped;
  // the front micro-action stays suspended. Flights in free-flight or approach
  // mode are suspended; contact primitives, docked, sliding, landed and
  // teleoperation are left alone (event pose_degraded with the reaction).
  void OnPoseDegraded(SimTimeNs t, bool teleop);
  bool pose_hold() const { return pose_hold_; }
  // A frame at t whose pose is good, with the estimate `pose`: the views of
  // the last kGoodViewsS of good frames are kept, and the oldest of them is
  // the view to go back to when the pose is later lost for long (the last
  // good frames were already turning or moving away from what it tracked).
  static constexpr double kGoodViewsS = 2.0;
  void NoteGoodPose(SimTimeNs t, const Waypoint& pose);
  // One tick of the hold: brake until the brake time is over, then hover
  // (backing away when the pose stays lost, see lost_retreat_after_s).
  void StepPoseHold(SimTimeNs t);
  // Recovery: resume from where the vehicle is (a monitored flight to a goal
  // is planned again, an interrupted escape is dropped, another trajectory
  // flies its remaining waypoints). `has_action`: a macro-action runs.
  void OnPoseRecovered(SimTimeNs t, bool has_action);

  // Teleoperation through Teleman: starts the reference at the vehicle.
  void StartTeleop(SimTimeNs t);
  // One tick with the operator's velocity v_W (m/s) and yaw rate (rad/s).
  void StepTeleop(SimTimeNs t, const Eigen::Vector4d& v);

  // Time allowed to the brake controller to stop from speed v (m/s), seconds.
  double BrakeTime(double v_mps) const;
  const ReactionControllerOptions& options() const { return options_; }

 private:
  // Brake (at the vehicle), hover where it stopped, then `then` (when set).
  QueueEdit BrakeThenHover(bool pop_front, std::optional<MicroSpec> then) const;
  // The end of the unknown-space reactions (look, keep-out, step back): a
  // replan counted at the reference, the front dropped, `moves` flown, then
  // the front's goal planned again from rest (unless an escape runs before
  // its plan: its plan to the goal follows).
  QueueEdit PlanAgainAfter(std::vector<MicroSpec> moves);
  QueueEdit DropEscape(SimTimeNs t, const std::string& why);
  std::optional<QueueEdit> TryReplan(SimTimeNs t, const PathEvent& hit, const Path& old_path, double ttc_s,
                                     double v_mean);
  std::optional<QueueEdit> TryEscape(SimTimeNs t, const PathEvent& hit);
  bool SuspendsOnDegradedPose() const;
  // In a map that keeps unknown space: the hull's clearance on the map from
  // the estimated pose below the running segment's md and inside the
  // planner's clearance (event clearance_low, brake and back off), unless
  // the reference keeps md and the body is within kTrackingSlackM of it.
  std::optional<QueueEdit> CheckHullClearance(SimTimeNs t);
  // The position error (tracking and estimate) a flight has anyway, metres:
  // half a cube, the resolution the map's clearances are known to.
  static constexpr double kTrackingSlackM = 0.05;

  SupervisorContext* ctx_;
  ReactionControllerOptions options_;
  PathMonitor monitor_;
  planning::RepTimeEstimator rep_estimator_;
  Teleman teleman_;
  SimTimeNs teleop_t_ = 0;
  bool teleop_blocked_ = false;
  // Degraded pose: braking until brake_end_, then hovering at the hold pose.
  bool pose_hold_ = false;
  bool hovering_ = false;
  SimTimeNs brake_end_ = 0;
  SimTimeNs hover_since_ = 0;
  SimTimeNs hold_step_t_ = 0;
  bool retreat_tried_ = false;
  std::optional<Waypoint> retreat_to_;  // the retreat's end while it is flown
  std::deque<std::pair<SimTimeNs, Waypoint>> good_views_;  // (t, estimate) of recent good frames
  // Where to retreat to from the hold pose (see lost_retreat_after_s) and
  // why ("turn_back" or "back_away").
  std::optional<Waypoint> RetreatTarget(std::string* why) const;
};

}  // namespace asv::executive
