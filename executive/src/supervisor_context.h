// The plan supervisor's shared state: the vehicle, the map and the planners,
// the queue of micro-actions and the reference last sent. Owned by the plan
// supervisor; its micro-action executors (micro_executors.h) and its reaction
// controller (reaction_controller.h) act on it. Single-threaded.
// World frame W, metres, seconds, radians.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "asv/core/geometry.h"
#include "asv/core/status.h"
#include "asv/core/time.h"
#include "asv/core/vehicle_interface.h"
#include "asv/executive/control_manager.h"
#include "asv/executive/events.h"
#include "asv/executive/plan_supervisor.h"
#include "asv/executive/primitive_supervisor.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/planning/cost.h"
#include "asv/planning/quintic_trajectory.h"
#include "asv/planning/rrt.h"
#include "asv/planning/segment_constraints.h"
#include "asv/planning/validity.h"
#include "asv/planning/voxel_grid_map.h"
#include "micro_action.h"

namespace asv::executive {

using WallClock = std::chrono::steady_clock;
double WallSeconds(WallClock::time_point a, WallClock::time_point b);
// A point as the events write it: "x,y,z" in metres, two decimals.
std::string Xyz(const Eigen::Vector3d& p);

// A change of the queue's front made by a reaction: the front is popped when
// `pop_front`, then `push_front` goes in front in its order (its first element
// becomes the front); the new front is started at once when `start_now`.
struct QueueEdit {
  bool pop_front = false;
  std::vector<MicroSpec> push_front;
  bool start_now = true;
  bool in_reaction = true;  // the next plan is a reaction's (its time counts as replanning)
};

struct SupervisorContext {
  SupervisorContext(const mapping::VoxelGrid* grid, const Aabb& bounds, VehicleInterface* vehicle, EventLog* log,
                    const PlanSupervisorOptions& options);

  // Wiring (not owned).
  const mapping::VoxelGrid* grid;
  Aabb bounds;
  VehicleInterface* vehicle;
  EventLog* log;
  PlanSupervisorOptions opt;
  // Path planning on the grid.
  planning::VoxelGridMap map;
  std::unique_ptr<planning::ClearanceValidityChecker> checker;
  std::unique_ptr<planning::CostModel> cost;
  std::unique_ptr<planning::RrtSolver> solver;
  // The low-level layer of contact work: the control manager's automaton and
  // the primitive supervisor over the same vehicle. Other micro-actions switch
  // the vehicle's mode directly; the manager is re-synchronised with the
  // vehicle before each primitive starts.
  ControlManager cm;
  PrimitiveSupervisor prim;
  SupervisorStats stats;

  // The running micro-actions: the front one runs.
  std::deque<MicroSpec> micros;
  bool micro_started = false;
  SimTimeNs micro_t0 = 0;
  std::optional<planning::QuinticTrajectory> traj;  // the running trajectory
  Path traj_path;  // its path (monitor, drawing)
  // Segment constraints of the running trajectory's knot segments (free flight only).
  std::vector<planning::SegmentConstraint> traj_cst;
  Waypoint hold_pose;
  Reference last_ref;
  bool have_ref = false;
  std::uint64_t query = 0;  // counter of seeded planning queries
  bool in_reaction = false;
  // Speed bound of the running trajectory (StepGoverned): the time of the
  // previous tick, how long it has been held still, and whether it was let go
  // (where, on which of the trajectory's segments, and how far from there the
  // point in unknown space that held it lay).
  SimTimeNs governor_t = -1;
  double governor_stall_s = 0.0;
  // Whether the last camera frame was a visual measurement of the pose (not
  // a frame the odometry lost, or one of a camera blackout). While it is
  // not, the map takes in nothing: a hold before unknown space does not
  // count towards its look or let-go (PlanSupervisor::SetVisionMeasuring).
  bool vision_measuring = true;
  bool governor_released = false;
  // A let-go releases the bound for unknown space the camera has not seen
  // only (SeenInRecentViews: the space no look or step back maps from
  // there), unless this is set: for all of it (held by seen space once no
  // keep-out was left).
  bool governor_released_all = false;
  Eigen::Vector3d governor_release_p = Eigen::Vector3d::Zero();
  int governor_release_segment = -1;
  double governor_release_reach_m = 0.0;
  // The governor's last sweep check of a turn on the spot at a knot: the
  // trajectory segment, when, and the unknown point it met (if any).
  int knot_turn_segment = -1;
  SimTimeNs knot_turn_t = 0;
  std::optional<Eigen::Vector3d> knot_turn_hit;
  // The look reaction (ReactionController::LookAtUnknown): where the governor
  // was held by unknown space it wants the camera to look, and the points the
  // running macro-action has looked at (their count is its number of looks).
  std::optional<Eigen::Vector3d> look_at;
  std::vector<Eigen::Vector3d> looked_at;
  int descent_replans = 0;  // descents held by unknown space planned again (this macro-action)
  // The keep-out reaction (ReactionController::KeepOutUnknown): where the
  // governor was held, past its look, by unknown space the camera has seen
  // (or stepped back to see), and how many times the running macro-action
  // kept such space out.
  std::optional<Eigen::Vector3d> keep_out_at;
  int keep_outs = 0;
  // The step back (ReactionController::StepBackToSee): held, past its look,
  // by unknown space out of the camera's view that a step straight back
  // brings into it (the body's sides at close range, which the camera never
  // faces), the vehicle steps back to step_back_to to map it and plans
  // again; stepped_back_for holds the points it did so for (this
  // macro-action; their count is its number of step backs).
  std::optional<Eigen::Vector3d> step_back_to;
  std::vector<Eigen::Vector3d> stepped_back_for;
  bool clearance_low = false;  // the hull's clearance is below the segment's md

  VehicleState State() const { return vehicle->State(); }
  Waypoint Pose() const;
  // The pose of the last reference, else the vehicle's.
  Waypoint RefPose() const;
  // Switches the vehicle's controller mode (logged when it changes).
  Status SwitchMode(SimTimeNs t, ControlMode m);
  // A best-effort switch (brake, hover, teleop, made by a reaction, not asked for
  // by a micro-action): a refusal is logged by SwitchMode (mode_switch, ok =
  // false), the vehicle keeps its mode and the caller carries on.
  void RequestMode(SimTimeNs t, ControlMode m);
  // Logs a mode switch made by the primitive supervisor.
  void LogModeChange(SimTimeNs t, ControlMode before);
  // Sends a reference at rest at hold_pose with the normal force `force_N`.
  void SendHold(double force_N);
  // Resets the reference to rest at `p`.
  void RestAt(const Waypoint& p);
  // The start of a trajectory: the last reference (with its motion when
  // `from_motion`), else the vehicle's pose at rest.
  planning::TrajectoryStart CurrentStart(bool from_motion) const;
  // Refine_RRT from `from` to `goal`: the budget is the options' (doubled for
  // cautious flights, times attempt + 1), seeded per query. A goal the map
  // holds inside the planner's clearance (map noise, or a surface first seen
  // beside it) is replaced by NearestValidGoal when there is one (event
  // goal_relaxed): the flight counts as arrived within the goal tolerance
  // anyway. Logs path_planned.
  Result<Path> PlanPath(SimTimeNs t, const Waypoint& from, const Waypoint& goal, bool cautious, int attempt,
                        double* wall_s);
  // The valid point nearest to g within the options' goal tolerance (searched
  // on a grid of a sixth of it per axis, 13^3 points), nullopt when none.
  std::optional<Eigen::Vector3d> NearestValidGoal(const Eigen::Vector3d& g) const;
  // Where to back off to when the planner refuses `p` as a start (closer to
  // an obstacle than its clearance, after a reaction near an object): the
  // nearest state the planner accepts within kBackOffMaxM, searched on a grid
  // of half a cube (21^3 points, the nearest accepted one wins),
  // reachable in a straight line along which the obstacle distance stays at
  // least the smaller of p's and the vehicle radius and (in a map that keeps
  // unknown space) no sample is in an unknown cube or closer to one than the
  // smaller of p's distance and the vehicle radius (BackOffSegmentClear).
  // nullopt when p is a valid start or no such point exists.
  // Where no such point exists (the hull's sphere is hemmed in by unknown
  // cubes, one of them perhaps overlapping the body), the nearest accepted
  // state to which the body's box, flown straight at `yaw` without turning,
  // enters no unknown cube (TranslationSweepUnknown) and along which the
  // obstacle distance stays as above (BackOffSweepClear).
  // Where neither finds one and the start is refused by a deficit of at most
  // kNudgeMaxM (the planner's clearance less the obstacle distance: the size
  // of the tracking and estimate errors, a hull a few millimetres inside the
  // bound after a brake), the nudge (NudgeTarget).
  static constexpr double kBackOffMaxM = 0.5;
  std::optional<Eigen::Vector3d> BackOffTarget(const Eigen::Vector3d& p, double yaw) const;
  // The nudge out of a small deficit: the shortest straight move, in steps of
  // kNudgeStepM up to kNudgeMaxMoveM along the 26 lattice directions, to an
  // accepted, in-bounds state whose box sweep enters no unknown cube beyond
  // kTurnSweepToleranceM (BackOffSweepClear), ending farthest from the
  // obstacles among those of that length; nullopt when the deficit is larger
  // or none is accepted. (The distance field is held per cube, so the move
  // that clears a deficit is the one into a neighbouring cube.) A move that
  // short stays about within the tolerance the sweeps allow for position
  // errors. Cost: at most 6 x 26 validity queries and box sweeps.
  static constexpr double kNudgeMaxM = 0.02;
  static constexpr double kNudgeStepM = 0.005;
  static constexpr double kNudgeMaxMoveM = 0.03;
  std::optional<Eigen::Vector3d> NudgeTarget(const Eigen::Vector3d& p, double yaw) const;
  bool BackOffSegmentClear(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const;
  bool BackOffSweepClear(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double yaw) const;
  // Where to step back to from p, level and against the heading `yaw`
  // without turning, so that the point q is in the camera's view
  // (InStereoView from there at `yaw`): the nearest of kStepBackStepM,
  // 2 kStepBackStepM, ... up to kStepBackMaxM that is in the bounds, that the
  // planner accepts and that the box flown straight reaches without entering
  // unknown space (BackOffSweepClear). nullopt when none is. Cost: up to
  // kStepBackMaxM / kStepBackStepM validity queries and sweeps.
  static constexpr double kStepBackStepM = 0.15;
  static constexpr double kStepBackMaxM = 0.75;
  std::optional<Eigen::Vector3d> StepBackTarget(const Eigen::Vector3d& p, double yaw, const Eigen::Vector3d& q) const;
  // The clearance a turn on the spot at p keeps from unknown space, metres:
  // the md a segment at p gets (ComputeSegmentConstraints of a zero-length
  // segment: the sphere's obstacle distance less the tracking error at its
  // speed), what the turn must keep from every surface.
  double TurnMarginAt(const Eigen::Vector3d& p) const;
  // The segment constraints' options of this mission (its speed range, the
  // gains' defaults): one place for the trajectories' cst, the clearance
  // speed and the turn margin.
  planning::ConstraintOptions SegmentConstraintOptions() const;
  // TurnSweepUnknown (turn_sweep.h) of a turn at p with TurnMarginAt(p): every
  // turn on the spot of the executive is checked through this.
  std::optional<Eigen::Vector3d> TurnSweep(const Eigen::Vector3d& p, double yaw_from, double yaw_to) const;
  // Where to move before a turn on the spot from yaw_from to yaw_to whose sweep
  // at p meets unknown space (TurnSweep): the nearest
  // level point, on a lattice of a cube's step within kBackOffMaxM searched
  // nearest first, that the planner accepts, that is reachable from p in a
  // straight line flown without turning (BackOffSegmentClear) and where the
  // same turn sweeps no unknown cube. nullopt when no such point exists.
  // Cost: up to 80 points, each a validity query, a segment check and a
  // sweep (TurnSweepUnknown's cost).
  std::optional<Eigen::Vector3d> TurnRoomTarget(const Eigen::Vector3d& p, double yaw_from, double yaw_to) const;
  // The check before a turn on the spot that `micro` is about to make at p
  // from yaw_from to yaw_to: blocked when its sweep meets unknown space
  // (TurnSweep), and then where to move first (TurnRoomTarget, nullopt
  // when there is no room); a blocked turn logs event turn_room.
  struct TurnRoomCheck {
    bool blocked = false;
    std::optional<Eigen::Vector3d> move_to;
  };
  TurnRoomCheck CheckTurnRoom(SimTimeNs t, const Eigen::Vector3d& p, double yaw_from, double yaw_to,
                              const std::string& micro) const;
  // The front micro is an escape with the plan to the goal queued after it.
  bool FrontIsEscapeBeforePlan() const;
  // Index of the running trajectory's segment at the current time.
  int TrajectorySegment(SimTimeNs t) const;
  // Clears the running trajectory (and its path and constraints).
  void ClearTrajectory();

  // True when the map keeps unknown space (never-observed cubes are unknown:
  // vision runs) and the options ask to keep out of it; the reactions that
  // keep away from unknown space apply then.
  bool MapKeepsUnknown() const;
  // The distance the vehicle needs to stop from the mission's top speed with
  // its brake, metres: v_max^2 / (2 brake_decel).
  double StopDistance() const;
  // Clearance a target or path point keeps from unknown cubes: the planner's
  // required clearance out to the stop distance, metres.
  double UnknownClearance() const;
  // Whether the grid holds no unknown cube within UnknownClearance() of p.
  bool ClearOfUnknown(const Eigen::Vector3d& p) const;
  // Observed-free distance ahead along the rest of the running trajectory
  // from the reference, metres: the arc length to the first sample (every
  // half cube) whose hull cross-section holds an unknown cube, less the
  // vehicle radius, 0 when closer; +inf when none lies within `look_m`.
  // The cross-section at a sample is the body box's section across the
  // direction of motion: its height (VehicleBodySize().z) widened by
  // `side_margin_m` up to a cube above and below (strictly inside) times its
  // width widened by `side_margin_m` on each side, turned to the
  // segment's heading (the reference's yaw on a vertical segment); the box's
  // length is covered by the sweep itself. Samples inside the hull's sphere
  // where the trajectory began (which a forward camera cannot have observed)
  // are skipped. `blocking`, when given, receives the first point found in an
  // unknown cube (of the nearest section, from the path outwards).
  // `seen_only`: only unknown points the camera has had in view
  // (SeenInRecentViews) count, and turns on the spot are not checked (the
  // bound after a let-go).
  // Cost: O(look_m / h * width / h * height / h) cube lookups, h half a cube.
  double FreeDistanceAhead(SimTimeNs t, double look_m, double side_margin_m,
                           Eigen::Vector3d* blocking = nullptr, bool seen_only = false) const;
  // Whether the stereo rig of a body at T_W_B can triangulate p (InStereoView
  // with the options' rig).
  bool InCameraViewFrom(const Transform& T_W_B, const Eigen::Vector3d& p) const;
  // The poses of the last kViewFrames map updates with a good pose (NoteView
  // records the vehicle's pose now), and whether p was in the camera's view
  // from at least kSeenFrames of them: a point that is still unknown then is
  // a surface the stereo matcher cannot match (or one hidden behind what it
  // did map), not space the camera has not faced. Cost: O(kViewFrames).
  static constexpr int kViewFrames = 45;  // 3 s at 15 Hz
  static constexpr int kSeenFrames = 3;
  std::deque<Transform> recent_views;
  void NoteView();
  bool SeenInRecentViews(const Eigen::Vector3d& p) const;
  // The cubes the keep-out reaction holds out for a hold at q (a point the
  // camera has seen, or stepped back to see, that stayed unknown): the
  // unknown cubes whose centres lie within kKeepOutRadiusM of q's (a plain
  // column or pipe is a few cubes across), but for those nearer the
  // macro-action's goal than the planner's clearance plus a cube (a kept-out
  // cube there would make the goal invalid). Empty: none. Cost: O((2 r / h)^3)
  // cube lookups, h the cube size.
  static constexpr double kKeepOutRadiusM = 0.2;
  std::vector<Eigen::Vector3d> KeepOutCandidates(const Eigen::Vector3d& q, const Eigen::Vector3d& goal) const;
  // Whether holding `cubes` out leaves the flight a start to plan from at p
  // (heading yaw): p stays valid for the planner, or a back-off from it
  // exists (BackOffTarget). The map is left as it was. Cost: one
  // BackOffTarget with the cubes held out.
  bool KeepOutLeavesRoom(const std::vector<Eigen::Vector3d>& cubes, const Eigen::Vector3d& p, double yaw);
  // md of the running trajectory's segment now, negative when it has no constraints.
  double SegmentMinDistance(SimTimeNs t) const;
};

}  // namespace asv::executive
