#include "closed_loop.h"

#include <algorithm>
#include <map>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <thread>

#include <fmt/format.h>

#include "asv/core/interrupt.h"
#include "asv/core/io.h"
#include "asv/core/pose.h"
#include "asv/core/vehicle_body.h"
#include "asv/datasets/trajectory.h"
#include "asv/executive/method_library.h"
#include "asv/executive/plan_supervisor.h"
#include "asv/executive/task_planner.h"
#include "asv/executive/user_module.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/sim/world.h"
#include "closed_loop_console.h"
#include "closed_loop_perception.h"
#include "closed_loop_report.h"
#include "mission_check.h"

namespace asv::app {

namespace {

using Clock = std::chrono::steady_clock;
using executive::EventLog;

constexpr SimTimeNs kControlStepNs = 10'000'000;  // 100 Hz
// Half the hull height plus the free-flight tracking tolerance, metres.
constexpr double kHullZMarginM = 0.10 + 0.15;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// The vehicle as the executive sees it: the simulated vehicle in the frame of
// the pose estimate. The correction T_est_true (estimate times inverse truth,
// at the last perception frame) maps the true state into the estimated frame,
// and references back, so the vehicle's controller effectively tracks the
// estimate (what a real controller fed by VO or mocap does).
class EstimatedVehicle final : public VehicleInterface {
 public:
  explicit EstimatedVehicle(sim::SimVehicle* v) : v_(v) {}
  VehicleState State() const override {
    VehicleState s = v_->State();
    s.T_W_B = T_est_true_ * s.T_W_B;
    s.v_W = T_est_true_.linear() * s.v_W;
    return s;
  }
  Status SetMode(ControlMode mode) override { return v_->SetMode(mode); }
  void SendReference(const Reference& ref) override {
    Reference r = ref;
    const Transform inv = T_est_true_.inverse();
    r.p_W = inv * ref.p_W;
    r.v_W = inv.linear() * ref.v_W;
    r.a_W = inv.linear() * ref.a_W;
    r.yaw_rad = WrapAngle(ref.yaw_rad - dyaw_);
    v_->SendReference(r);
  }
  void SetEstimate(const Transform& T_W_B_est, const Transform& T_W_B_true) {
    T_est_true_ = T_W_B_est * T_W_B_true.inverse();
    dyaw_ = WrapAngle(YawOf(T_W_B_est) - YawOf(T_W_B_true));
  }

 private:
  sim::SimVehicle* v_;
  Transform T_est_true_ = Transform::Identity();
  double dyaw_ = 0.0;
};

// Wall-clock seconds per stage of the loop (report.json stage_wall_s), for
// profiling: map (oracle reveal and SetStates, distance field included),
// monitor (path monitor and reactions after a map update), executive (user
// module, task planner, plan supervisor tick incl. planning, world
// observation), sim (dynamics and IMU); the perception stage keeps its own.
struct StageSeconds {
  double monitor = 0, executive = 0, sim = 0;
};

executive::Goal MissionGoal(const Scenario& sc) {
  executive::Goal g;
  g.origin = "mission";
  const MissionSpec& m = sc.mission;
  g.args.standoff_m = m.standoff_m;
  g.args.scan_step_m = m.scan_step_m;
  g.args.pose = m.target;
  g.args.surface_center = m.surface_center;
  g.args.surface_normal = m.surface_normal;
  g.args.surface_width_m = m.surface_width_m;
  g.args.surface_height_m = m.surface_height_m;
  g.args.line_start = m.line_start;
  g.args.line_end = m.line_end;
  switch (m.task) {
    case TaskKind::kInspect: g.kind = executive::GoalKind::kInspect; break;
    case TaskKind::kGoTo: g.kind = executive::GoalKind::kGoTo; break;
    case TaskKind::kVisualInspect: g.kind = executive::GoalKind::kVisualInspect; break;
    case TaskKind::kPhysicalInspect: g.kind = executive::GoalKind::kPhysicalInspect; break;
    case TaskKind::kNone: g.kind = executive::GoalKind::kHover; break;
  }
  return g;
}

}  // namespace

mapping::VoxelGridOptions ClosedLoopMapOptions(const ClosedLoopOptions& o) {
  const Scenario& sc = o.scenario;
  mapping::VoxelGridOptions gopt;
  gopt.resolution_m = 0.10;
  gopt.max_distance_m = 2.0;
  gopt.max_range_m = 8.0;
  // The body's centre stays inside the bounds; its hull and the clearances it
  // keeps reach beyond them.
  gopt.distance_clip_min = sc.bounds.min - Eigen::Vector3d(kDistanceClipMarginM, kDistanceClipMarginM, 0.0);
  gopt.distance_clip_max = sc.bounds.max + Eigen::Vector3d::Constant(kDistanceClipMarginM);
  if (o.perception == PerceptionMode::kVision && o.unknown_space) gopt.initial_state = mapping::CellState::kUnknown;
  return gopt;
}

namespace {

// The planner's space: the scenario's bounds less, at the top and bottom, half
// the hull's height plus the free-flight tracking tolerance, so the hull stays
// within the bounds' height even where the map has not seen the floor or the
// ceiling. Horizontally the bounds are kept: the paper's indoor target lies
// 0.20 m inside them.
Aabb PlanBounds(const Scenario& sc) {
  Aabb b = sc.bounds;
  b.min.z() = std::min(sc.bounds.min.z() + kHullZMarginM, sc.mission.start.p.z());
  b.max.z() = std::max(sc.bounds.max.z() - kHullZMarginM, sc.mission.start.p.z());
  return b;
}

// A fault's progress over the run.
struct FaultState {
  bool started = false, ended = false;
  double est_error_m = std::numeric_limits<double>::quiet_NaN();
};

// One run: the stages wired on the simulated clock. Per control tick t (the
// vehicle at t): perception at the camera rate, pop-ups, the executive, the
// world's observation of collisions and clearance, then the dynamics to t + dt.
class ClosedLoop {
 public:
  ClosedLoop(const ClosedLoopOptions& o, StagedDirectory staged)
      : o_(o), sc_(o.scenario), staged_(std::move(staged)), grid_(ClosedLoopMapOptions(o)), faults_(o.faults.size()) {}

  Status Init();
  Result<ClosedLoopResult> Run();

 private:
  Status PerceptionTick(SimTimeNs t, const VehicleState& truth);
  void FaultTick(SimTimeNs t, const PerceptionFrame* frame);
  void PopupStage(SimTimeNs t);
  void ExecutiveStage(SimTimeNs t);
  void PrintEvents(std::size_t from);
  void WorldStage(SimTimeNs t);
  double RequiredClearance() const;
  bool MissionOver();
  Result<ClosedLoopResult> Finish(SimTimeNs t, SimTimeNs t_end);
  void Print(const std::string& s) const {
    if (o_.print) std::printf("%s\n", s.c_str());
  }

  const ClosedLoopOptions& o_;
  const Scenario& sc_;
  StagedDirectory staged_;
  Clock::time_point wall0_ = Clock::now();
  EventLog log_;
  mapping::VoxelGrid grid_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<EstimatedVehicle> est_vehicle_;
  std::unique_ptr<PerceptionStage> perception_;
  std::unique_ptr<executive::TaskPlanner> tp_;
  std::unique_ptr<executive::UserModule> us_;
  std::unique_ptr<executive::PlanSupervisor> ps_;

  datasets::Trajectory traj_gt_, traj_est_;
  std::vector<Eigen::Vector3d> executed_;
  std::vector<TickSample> ticks_;             // report.html's time plots
  std::vector<PoseFrameSample> pose_frames_;  // report.html's pose-source plots
  std::vector<double> vo_ms_;
  // Frames per pose status, and the frames without an accepted VO measurement
  // (lost, re-initialised: tracking and relocalisation failed, rejected).
  std::map<std::string, int> pose_status_counts_;
  int vo_failures_ = 0;
  std::vector<CapturedFrame> captured_;
  std::size_t next_capture_ = 0;
  std::vector<FaultState> faults_;
  double odometer_ = 0.0;
  Eigen::Vector3d last_p_ = Eigen::Vector3d::Zero();
  std::string last_pose_mode_;
  std::string stop_reason_;
  bool achieved_ = false;
  bool interrupted_ = false;  // SIGINT / SIGTERM: stopped at a tick (asv/core/interrupt.h)
  StageSeconds stage_;
  EventStream events_;          // events.jsonl as events occur
  RunConsole console_;          // --interactive
  bool console_ended_ = false;  // quit typed or the input ended
};

Status ClosedLoop::Init() {
  ASV_RETURN_IF_ERROR(events_.Open(staged_.path() / "events.jsonl"));

  sim::WorldOptions wopt;
  wopt.vehicle.disturbances.seed = DeriveSeed(o_.seed, "sim");
  wopt.vehicle.vehicle.size_m = VehicleBodySize();
  wopt.popup_speed_min_mps = sc_.mission.speed_min_mps;
  wopt.imu = o_.imu;
  wopt.imu_model.seed = DeriveSeed(o_.seed, "imu");
  ASV_RETURN_IF_ERROR(wopt.Validate());
  const Transform T_start = PoseFromYaw(sc_.mission.start.p, sc_.mission.start.yaw_rad);
  world_ = std::make_unique<sim::World>(&sc_, wopt, T_start, sc_.mission.start_landed);
  est_vehicle_ = std::make_unique<EstimatedVehicle>(&world_->vehicle());
  last_p_ = T_start.translation();

  auto perception = PerceptionStage::Create(o_, T_start, &grid_);
  if (!perception.ok()) return perception.status();
  perception_ = std::move(*perception);

  tp_ = std::make_unique<executive::TaskPlanner>(&executive::MethodLibrary::Default(), &log_);
  us_ = std::make_unique<executive::UserModule>(o_.commands, &log_, sc_.mission.standoff_m, sc_.mission.scan_step_m);
  executive::PlanSupervisorOptions popt;
  popt.speed_min_mps = sc_.mission.speed_min_mps;
  popt.speed_max_mps = sc_.mission.speed_max_mps;
  popt.seed = DeriveSeed(o_.seed, "planner");
  popt.brake_decel_mps2 = wopt.vehicle.gains.brake_decel_mps2;
  if (o_.perception == PerceptionMode::kVision) popt.max_yaw_rate = kVisionMaxYawRate;
  ps_ = std::make_unique<executive::PlanSupervisor>(&grid_, PlanBounds(sc_), est_vehicle_.get(), &log_, popt);
  tp_->PostGoal(0, MissionGoal(sc_), false);
  return Status::Ok();
}

Status ClosedLoop::PerceptionTick(SimTimeNs t, const VehicleState& truth) {
  const bool capture =
      next_capture_ < o_.capture_times_s.size() && NsToSeconds(t) >= o_.capture_times_s[next_capture_] - 1e-9;
  FaultTick(t, nullptr);
  const bool black = sim::CameraBlackedOut(o_.faults, t);
  auto f = perception_->Frame(t, truth.T_W_B, odometer_, world_->TakeImu(t), black, capture);
  if (!f.ok()) return f.status();
  if (f->captured) captured_.push_back(std::move(*f->captured));
  if (f->gt) traj_gt_.Add(f->gt->first, f->gt->second);
  if (f->lone_cubes_discarded > 0) {
    log_.Emit(t, "lone_cubes_discarded")
        .Add("cubes", static_cast<int>(f->lone_cubes_discarded))
        .Add("near", fmt::format("{:.2f},{:.2f},{:.2f}", sc_.mission.target.p.x(), sc_.mission.target.p.y(),
                                 sc_.mission.target.p.z()));
  }
  if (f->est) {
    const vision::PoseEstimate& e = *f->est;
    if (f->steer) est_vehicle_->SetEstimate(e.T_W_B, f->T_W_B_true_of_est);
    vo_ms_.push_back(e.timings.total_ms);
    pose_frames_.push_back({NsToSeconds(e.t_ns), e.stats.inliers, e.timings.total_ms});
    ++pose_status_counts_[vision::ToString(e.status)];
    if (vision::IsVoFailure(e.status)) ++vo_failures_;
    if (e.mode != last_pose_mode_) {
      // Tracking state changes of the pose source (VO lost / relocalised), at
      // the time of the frame they belong to.
      log_.Emit(e.t_ns, "pose_mode").Add("mode", e.mode).Add("degraded", e.degraded);
      last_pose_mode_ = e.mode;
    }
    traj_est_.Add(NsToSeconds(e.t_ns), e.T_W_B);
    // The executive stops for a pose unfit to steer (the IMU bridges drop-outs).
    ps_->SetPoseDegraded(t, e.degraded && !e.usable_for_control);
    ps_->SetVisionMeasuring(!e.degraded);
  }
  FaultTick(t, &*f);
  perception_->UpdateOracleMap(truth.T_W_B.translation());
  const auto m1 = Clock::now();
  ps_->OnMapUpdated(t);
  stage_.monitor += Seconds(m1, Clock::now());
  while (capture && next_capture_ < o_.capture_times_s.size() &&
         NsToSeconds(t) >= o_.capture_times_s[next_capture_] - 1e-9) {
    ++next_capture_;
  }
  perception_->Advance();
  return Status::Ok();
}

// Fault events at a camera tick: fault_start before the frame (frame null),
// fault_end after it, with the error of the estimate that arrived at the first
// tick at or after the fault's end (vision: that of the last frame before it).
void ClosedLoop::FaultTick(SimTimeNs t, const PerceptionFrame* frame) {
  for (size_t i = 0; i < o_.faults.size(); ++i) {
    const sim::SensorFault& f = o_.faults[i];
    FaultState& s = faults_[i];
    const std::string kind(sim::SensorFaultName(f.kind));
    if (!frame && !s.started && t >= f.start_ns()) {
      s.started = true;
      log_.Emit(t, "fault_start").Add("kind", kind).Add("start_s", f.start_s).Add("duration_s", f.duration_s);
      Print(fmt::format("[{:7.2f} s] fault: camera {} for {:.2f} s", NsToSeconds(t), kind, f.duration_s));
    }
    if (frame && s.started && !s.ended && t >= f.end_ns()) {
      s.ended = true;
      if (frame->est) s.est_error_m = (frame->est->T_W_B.translation() - frame->T_W_B_true_of_est.translation()).norm();
      log_.Emit(t, "fault_end").Add("kind", kind).Add("est_error_m", s.est_error_m);
      Print(fmt::format("[{:7.2f} s] fault end: camera {}, estimate error {:.3f} m", NsToSeconds(t), kind,
                        s.est_error_m));
    }
  }
}

// Pop-up obstacles: shown when the time to collision along the flown path
// falls to their popup_ttc_s (sim/world.h); the map and the path monitor learn
// of them at once.
void ClosedLoop::PopupStage(SimTimeNs t) {
  for (const sim::PopupReveal& r : world_->RevealPopups(ps_->current_path())) {
    perception_->ShowObject(r.object);
    const std::string& name = sc_.objects[r.object].name;
    log_.Emit(t, "popup").Add("object", name).Add("ttc_s", r.ttc_s).Add("distance_m", r.distance_m);
    Print(fmt::format("[{:7.2f} s] pop-up obstacle '{}' at time to collision {:.2f} s", NsToSeconds(t), name,
                      r.ttc_s));
    ps_->OnMapUpdated(t);
  }
}

// User module, then one task-planner cycle and the plan supervisor's tick.
void ClosedLoop::ExecutiveStage(SimTimeNs t) {
  const size_t n_before_user = log_.events().size();
  if (o_.interactive) console_ended_ = console_.Deliver(us_.get());
  executive::UserEffects fx = us_->Poll(t, tp_.get());
  if (tp_->teleop() != (est_vehicle_->State().mode == ControlMode::kTeleop)) ps_->SetTeleop(t, tp_->teleop());
  if (fx.teleop_velocity) ps_->SetTeleopVelocity(*fx.teleop_velocity);
  if (fx.speed_limits) ps_->SetSpeedLimits(fx.speed_limits->first, fx.speed_limits->second);

  const VehicleState vs = est_vehicle_->State();
  executive::Beliefs b;
  b.landed = vs.mode == ControlMode::kLanded;
  b.docked = vs.mode == ControlMode::kDocked || vs.mode == ControlMode::kSlide;
  b.pose = Waypoint{vs.T_W_B.translation(), YawOf(vs.T_W_B)};
  const size_t n_events = log_.events().size();
  executive::Decision d = tp_->Cycle(t, b);
  if (d.cancel_current) ps_->Cancel(t, "preempted by the task planner");
  if (d.start) {
    ps_->Start(t, *d.start);
    log_.Emit(t, "macro_start")
        .Add("action_id", std::int64_t{d.start->id})
        .Add("action", std::string(executive::MacroName(d.start->kind)))
        .Add("goal", std::string(executive::GoalName(d.start->goal)))
        .Add("method", d.start->method);
    std::string plan;
    for (const auto& s : tp_->PreviewPlan(b)) plan += (plan.empty() ? "" : " > ") + s;
    Print(fmt::format("[{:7.2f} s] start {:<9} ({} / {})   plan: {}", NsToSeconds(t),
                      executive::MacroName(d.start->kind), executive::GoalName(d.start->goal), d.start->method, plan));
  }
  if (auto r = ps_->Step(t)) {
    const bool ok = r->status == executive::MacroStatus::kSucceeded;
    tp_->ReportResult(t, r->action_id, ok, r->message);
    log_.Emit(t, "macro_end").Add("action_id", std::int64_t{r->action_id}).Add("success", ok).Add("message", r->message);
    Print(fmt::format("[{:7.2f} s] end   action {} {}{}", NsToSeconds(t), r->action_id, ok ? "ok" : "FAILED: ",
                      ok ? "" : r->message));
  }
  PrintEvents(n_events);
  if (o_.interactive) console_.Answer(log_, n_before_user, *tp_, b);
}

void ClosedLoop::PrintEvents(std::size_t from) {
  for (size_t i = from; i < log_.events().size(); ++i) {
    const auto& e = log_.events()[i];
    if (e.type == "user_command" || e.type == "user_command_rejected") {
      const auto* c = e.Find("command");
      const auto* why = e.Find("reason");
      Print(fmt::format("[{:7.2f} s] user: {}{}", NsToSeconds(e.t), c ? std::get<std::string>(*c) : "",
                        why ? " (rejected: " + std::get<std::string>(*why) + ")" : ""));
    } else if (e.type == "goal_end") {
      Print(fmt::format("[{:7.2f} s] goal {} {}: {}", NsToSeconds(e.t), std::get<std::string>(*e.Find("goal")),
                        std::get<std::string>(*e.Find("outcome")), std::get<std::string>(*e.Find("reason"))));
    } else if (e.type == "replan" || e.type == "escape" || e.type == "brake") {
      Print(fmt::format("[{:7.2f} s] {}", NsToSeconds(e.t), e.type));
    }
  }
}

// The clearance the hull must keep from every true surface now: the md of the
// segment the plan supervisor flies (negative: none applies, e.g. docked or in
// teleoperation), at most ClosedLoopOptions::clearance_cap_m. md is planned on
// the map of its time (up to 1.5 m in open space); a surface first seen after
// the segment was planned is kept at the cap until the reaction replans.
double ClosedLoop::RequiredClearance() const {
  const double md = ps_->required_clearance_m();
  return md < 0 ? md : std::min(md, o_.clearance_cap_m);
}

// Collisions and clearance of the true state (sim::World), as events.
void ClosedLoop::WorldStage(SimTimeNs t) {
  const sim::WorldObservation obs = world_->Observe(t, RequiredClearance());
  executed_.push_back(world_->truth().T_W_B.translation());
  ticks_.push_back(TickSampleOf(t, world_->truth(), est_vehicle_->State(), obs.clearance_m));
  for (const sim::CollisionEvent& c : obs.collisions) {
    log_.Emit(c.t, "collision").Add("object", c.object).Add("speed_mps", c.speed_mps);
  }
  for (const sim::ClearanceViolation& v : obs.violations) {
    log_.Emit(v.t, "clearance_violation")
        .Add("object", sc_.objects[v.object].name)
        .Add("clearance", v.clearance_m)
        .Add("required", v.required_m)
        .Add("map_obstacle_distance_m", grid_.DistanceToObstacle(world_->truth().T_W_B.translation()))
        .Add("map_unknown_distance_m", grid_.DistanceToUnknown(world_->truth().T_W_B.translation(), 1.0));
  }
}

bool ClosedLoop::MissionOver() {
  const bool console_end = o_.interactive && console_ended_;
  if (!console_end && !(tp_->Idle() && !ps_->busy() && us_->ScriptDone() && !o_.interactive)) return false;
  achieved_ = tp_->Idle() && !tp_->outcomes().empty() &&
              tp_->outcomes().back().kind == executive::GoalOutcomeKind::kAchieved;
  if (!achieved_ && console_end) stop_reason_ = "ended from the console (" + console_.end_reason() + ")";
  if (!achieved_ && !console_end) stop_reason_ = tp_->outcomes().empty() ? "no goal" : tp_->outcomes().back().reason;
  return true;
}

Result<ClosedLoopResult> ClosedLoop::Run() {
  if (o_.interactive) console_.Start();
  const double max_t = TimeLimitS(o_);
  const SimTimeNs t_end = SecondsToNs(max_t);
  Print(fmt::format("asv run: {} seed {} perception {} pose {}", sc_.name, o_.seed, PerceptionModeName(o_.perception),
                    PoseModeName(o_.pose)));

  SimTimeNs t = 0;
  for (; t <= t_end; t += kControlStepNs) {
    const VehicleState truth = world_->truth();
    const Eigen::Vector3d p_true = truth.T_W_B.translation();
    odometer_ += (p_true - last_p_).norm();
    last_p_ = p_true;
    if (perception_->Due(t)) ASV_RETURN_IF_ERROR(PerceptionTick(t, truth));
    PopupStage(t);
    const auto x0 = Clock::now();
    ExecutiveStage(t);
    WorldStage(t);
    events_.Append(log_);
    if (MissionOver()) break;
    if ((interrupted_ = InterruptRequested())) break;
    const auto x1 = Clock::now();
    stage_.executive += Seconds(x0, x1);
    world_->StepTo(t + kControlStepNs);
    stage_.sim += Seconds(x1, Clock::now());
    if (o_.interactive) std::this_thread::sleep_until(wall0_ + std::chrono::nanoseconds(t + kControlStepNs));
  }
  if (t > t_end) stop_reason_ = fmt::format("simulated time limit of {:.0f} s reached", max_t);
  return Finish(t, t_end);
}

Result<ClosedLoopResult> ClosedLoop::Finish(SimTimeNs t, SimTimeNs t_end) {
  RunRecord rec;
  rec.scenario = sc_.name;
  rec.seed = o_.seed;
  rec.perception = PerceptionModeName(o_.perception);
  rec.pose = PoseModeName(o_.pose);
  const double wall_s = Seconds(wall0_, Clock::now());
  const VehicleState final_state = world_->truth();
  rec.te_s = NsToSeconds(std::min(t, t_end));
  rec.wall_s = wall_s;
  rec.collisions = world_->collisions();
  rec.min_clearance_m = world_->min_clearance_m();
  rec.min_centre_clearance_m = world_->min_centre_clearance_m();
  rec.min_free_flight_clearance_m = world_->min_free_flight_clearance_m();
  rec.clearance_violations = world_->clearance_violations();
  for (size_t i = 0; i < o_.faults.size(); ++i) {
    rec.faults.push_back(FaultRecord{std::string(sim::SensorFaultName(o_.faults[i].kind)), o_.faults[i].start_s,
                                     o_.faults[i].duration_s, faults_[i].est_error_m});
  }
  rec.stats = ps_->stats();
  rec.executed = executed_;
  rec.ticks = std::move(ticks_);
  rec.pose_frames = std::move(pose_frames_);
  rec.lp_m = 0;
  for (size_t i = 1; i < executed_.size(); ++i) rec.lp_m += (executed_[i] - executed_[i - 1]).norm();
  if (sc_.mission.task == TaskKind::kInspect || sc_.mission.task == TaskKind::kGoTo) {
    rec.goal_error_m = (final_state.T_W_B.translation() - sc_.mission.target.p).norm();
    rec.goal_yaw_error_deg = std::abs(RadToDeg(WrapAngle(YawOf(final_state.T_W_B) - sc_.mission.target.yaw_rad)));
  }
  rec.inspection = sc_.mission.task == TaskKind::kVisualInspect || sc_.mission.task == TaskKind::kPhysicalInspect ||
                   sc_.mission.task == TaskKind::kInspect;
  rec.vision = o_.perception == PerceptionMode::kVision;
  rec.vo_ms = vo_ms_;
  rec.vo_failures = vo_failures_;
  rec.pose_status_counts = pose_status_counts_;
  rec.success = achieved_ && rec.collisions == 0;
  if (rec.success) {
    rec.status = "success";
  } else if (rec.collisions > 0 && achieved_) {
    rec.status = fmt::format("failed: {} collision(s)", rec.collisions);
  } else {
    rec.status = "failed: " + (stop_reason_.empty() ? std::string("mission not completed") : stop_reason_);
  }
  if (interrupted_) rec.status = "interrupted";
  rec.n_events = log_.events().size();
  const PerceptionTimings& pt = perception_->timings();
  rec.stage_wall_s = {{"render", pt.render},
                      {"vision_wait", pt.wait},
                      {"vision_worker", pt.worker},
                      {"vision_worker_cloud", pt.worker_cloud},
                      {"vision_worker_insert", pt.worker_insert},
                      {"oracle_map", pt.oracle_map},
                      {"monitor", stage_.monitor},
                      {"executive", stage_.executive},
                      {"sim", stage_.sim}};

  ASV_RETURN_IF_ERROR(WriteRunOutputs(staged_.path(), sc_, rec, log_, traj_gt_, traj_est_, grid_));
  ASV_RETURN_IF_ERROR(WriteCapturedFrames(staged_.path() / "frames", captured_));
  ASV_RETURN_IF_ERROR(staged_.Commit());
  if (o_.print) PrintSummary(rec, o_.out_dir);
  ClosedLoopResult res;
  res.status = rec.success ? MissionStatus::kSucceeded : MissionStatus::kFailed;
  res.message = rec.status;
  res.te_s = rec.te_s;
  res.realtime_factor = rec.te_s / std::max(1e-9, wall_s);
  res.out_dir = o_.out_dir;
  res.frames = std::move(captured_);
  return res;
}

}  // namespace

Status ClosedLoopOptions::Validate() const {
  if (!(clearance_cap_m >= 0 && clearance_cap_m < 10)) return Status::InvalidInput("clearance cap must be in [0, 10) m");
  if (pose == PoseMode::kVo && perception != PerceptionMode::kVision) {
    return Status::InvalidInput("--pose vo needs --perception vision (VO runs on the rendered images)");
  }
  if (out_dir.empty()) return Status::InvalidInput("no output folder");
  for (size_t i = 0; i < capture_times_s.size(); ++i) {
    if (!(capture_times_s[i] >= 0) || (i > 0 && capture_times_s[i] < capture_times_s[i - 1])) {
      return Status::InvalidInput("capture times must be >= 0 and ascending");
    }
  }
  for (const sim::SensorFault& f : faults) {
    if (Status s = f.Validate(); !s.ok()) return Status::InvalidInput("--fault: " + s.message());
  }
  ASV_RETURN_IF_ERROR(scenario.Validate());
  if (const std::string problem = MissionProblem(scenario); !problem.empty()) {
    return Status::InvalidInput(
        fmt::format("{}: {}", scenario_source.empty() ? "scenario '" + scenario.name + "'" : scenario_source, problem));
  }
  return Status::Ok();
}

vision::VoPoseSourceOptions ClosedLoopVoOptions(const Scenario& sc, const StereoRig& rig,
                                               const Transform& T_W_B_start) {
  vision::VoPoseSourceOptions vo;
  vo.T_W_B_initial = T_W_B_start;
  // The executive brakes and hovers on a degraded pose: the filter holds the
  // last estimate instead of extrapolating the old velocity.
  vo.hold_when_lost = true;
  // The disparity range covers the nearest surface the mission flies to (the
  // body centre carries the camera; f = 806 px, b = 0.11 m): 192 px reaches
  // f b / 192 = 0.46 m, which keeps the paper's indoor target's east wall
  // (0.50 m away) in range. A visual or physical inspection flies at its
  // standoff on the estimate, which the tracking tolerance can bring closer:
  // there the range reaches standoff - kStandoffToleranceM. Not wider
  // elsewhere: a wider search finds more wrong stereo candidates on repeated
  // textures (bench/RESULTS.md).
  constexpr double kStandoffToleranceM = 0.15;
  double max_disparity_px = 192.0;
  if (sc.mission.task == TaskKind::kVisualInspect || sc.mission.task == TaskKind::kPhysicalInspect) {
    const double nearest_m = std::max(sc.mission.standoff_m - kStandoffToleranceM, 0.1);
    const double needed_px = rig.camera.fx * rig.baseline_m / nearest_m;
    max_disparity_px = std::max(max_disparity_px, 16.0 * std::ceil(needed_px / 16.0));
  }
  vo.odometry.stereo.max_disparity_px = max_disparity_px;
  vo.odometry.circular.max_disparity_px = max_disparity_px;
  // The missions fly at most 0.5 m/s and turn at most kVisionMaxYawRate (plan
  // supervisor limits); a measurement beyond twice that since the last
  // estimate is rejected.
  vo.max_speed_mps = 1.0;
  vo.max_rate_rad_s = 2.0 * kVisionMaxYawRate;
  return vo;
}

Result<ClosedLoopResult> RunClosedLoop(const ClosedLoopOptions& o) {
  ASV_RETURN_IF_ERROR(o.Validate());
  auto staged = StagedDirectory::Create(o.out_dir, o.force, o.input_paths);
  if (!staged.ok()) return staged.status();
  ClosedLoop loop(o, std::move(*staged));
  ASV_RETURN_IF_ERROR(loop.Init());
  return loop.Run();
}

}  // namespace asv::app
