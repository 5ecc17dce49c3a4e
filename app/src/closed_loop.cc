#include "closed_loop.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <iostream>
#include <limits>
#include <thread>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "asv/core/io.h"
#include "asv/core/pose.h"
#include "asv/datasets/trajectory.h"
#include "asv/executive/method_library.h"
#include "asv/executive/plan_supervisor.h"
#include "asv/executive/task_planner.h"
#include "asv/executive/user_module.h"
#include "asv/mapping/map_io.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/render/stereo_renderer.h"
#include "asv/sim/oracle_perception.h"
#include "asv/sim/sim_vehicle.h"
#include "asv/vision/pose_source.h"
#include "asv/vision/stereo_cloud.h"
#include "closed_loop_report.h"

namespace asv::app {

namespace {

using Clock = std::chrono::steady_clock;
using executive::EventLog;

constexpr SimTimeNs kControlStepNs = 10'000'000;  // 100 Hz
constexpr double kCameraHz = 15.0;
// The vehicle's circumscribed radius (0.50 x 0.50 x 0.20 m box): clearance is
// measured from the body centre to the nearest surface minus this.
constexpr double kVehicleRadiusM = 0.367;
// The oracle reveals in batches of this much travel, each batch out to the
// horizon plus this distance, so every cube within the horizon is revealed by
// the time the vehicle is within the horizon of it (sim/oracle_perception.h).
// Every map update costs a distance-field wavefront: plant-HH seed 1 takes
// 518 s of wall clock with an update per camera frame, 57 s with 1 m batches
// and 28 s with 3 m batches (6 m: 34 s, the larger shell adds cubes). 3 m is
// 6 s at the plants' 0.5 m/s, small against their 15 m and 25 m horizons.
constexpr double kOracleUpdateStepM = 3.0;
// Half the hull height plus the free-flight tracking tolerance, metres.
constexpr double kHullZMarginM = 0.10 + 0.15;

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

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Wall-clock seconds per stage of the loop (report.json stage_wall_s), for
// profiling: render (main thread), vision_wait (main thread waiting for the
// worker after rendering), vision_worker (VO, mapping cloud and map insertion
// on the second thread; vision_worker_cloud and vision_worker_insert are the
// latter two's shares), oracle_map (oracle reveal and SetStates, distance field included),
// monitor (path monitor and reactions after a map update), executive (user
// module, task planner, plan supervisor tick incl. planning), sim (dynamics).
struct StageSeconds {
  double render = 0, wait = 0, worker = 0, map = 0, monitor = 0, executive = 0, sim = 0;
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

// Distance from p to the nearest visible object's surface (signed; negative inside).
double Clearance(const Scenario& sc, const std::vector<bool>& visible, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < sc.objects.size(); ++i) {
    if (visible[i]) best = std::min(best, sc.objects[i].shape.SignedDistance(p));
  }
  return best;
}

// Distance along `path` (from p) until the vehicle would touch `shape`;
// +inf when the path stays clear of it.
double DistanceAlongUntilContact(const Path& path, const Eigen::Vector3d& p, const Shape& shape) {
  if (path.size() < 2) return std::numeric_limits<double>::infinity();
  // Start at the closest point of the path to p.
  size_t best_seg = 0;
  double best_d = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_q = path[0].p;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d a = path[i].p, b = path[i + 1].p;
    const double L2 = (b - a).squaredNorm();
    const double s = L2 > 0 ? std::clamp((p - a).dot(b - a) / L2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d q = a + s * (b - a);
    if ((q - p).norm() < best_d) {
      best_d = (q - p).norm();
      best_seg = i;
      best_q = q;
    }
  }
  double along = 0.0;
  Eigen::Vector3d cur = best_q;
  constexpr double kStep = 0.05;  // m
  for (size_t i = best_seg; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d b = path[i + 1].p;
    const double L = (b - cur).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(L / kStep)));
    for (int k = 1; k <= n; ++k) {
      const Eigen::Vector3d q = cur + (b - cur) * (static_cast<double>(k) / n);
      if (shape.SignedDistance(q) < kVehicleRadiusM) return along + L * k / n;
    }
    along += L;
    cur = b;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

Status ClosedLoopOptions::Validate() const {
  if (perception != "oracle" && perception != "vision") {
    return Status::InvalidInput("--perception must be vision or oracle, got '" + perception + "'");
  }
  if (pose != "vo" && pose != "mocap") return Status::InvalidInput("--pose must be vo or mocap, got '" + pose + "'");
  if (pose == "vo" && perception != "vision") {
    return Status::InvalidInput("--pose vo needs --perception vision (VO runs on the rendered images)");
  }
  if (out_dir.empty()) return Status::InvalidInput("no output folder");
  for (size_t i = 0; i < capture_times_s.size(); ++i) {
    if (!(capture_times_s[i] >= 0) || (i > 0 && capture_times_s[i] < capture_times_s[i - 1])) {
      return Status::InvalidInput("capture times must be >= 0 and ascending");
    }
  }
  return scenario.Validate();
}

vision::VoPoseSourceOptions ClosedLoopVoOptions(const Scenario& sc, const StereoRig& rig,
                                               const Transform& T_W_B_start) {
  vision::VoPoseSourceOptions vo;
  vo.T_W_B_initial = T_W_B_start;
  // The executive brakes and hovers on a degraded pose: the filter holds the
  // last estimate instead of extrapolating the old velocity.
  vo.hold_when_lost = true;
  // The disparity range covers the nearest surface the mission flies to (the
  // body centre carries the camera; f = 806 px, b = 0.11 m). The paper's
  // indoor target lies 0.50 m from the east wall: 192 px (f b / 192 = 0.46 m)
  // keeps the wall in range while the vehicle turns there (128 px reaches only
  // 0.69 m, and VO was lost there). A visual or physical inspection flies at
  // its standoff on the VO estimate, which the tracking tolerance can bring
  // closer: wall-vi seed 1 came to 0.461 m from the wall, where every stereo
  // point lay beyond 192 px and the VO stayed lost. There the range reaches
  // standoff - kStandoffToleranceM (0.35 m: 256 px). Not wider elsewhere: with
  // 256 px indoor-test1 seeds 2 and 3 failed (more wrong stereo candidates on
  // the repeated brick rows: a keyframe whose motion the gate rejected for the
  // rest of the run, and a phantom obstacle at the target).
  constexpr double kStandoffToleranceM = 0.15;
  double max_disparity_px = 192.0;
  if (sc.mission.task == TaskKind::kVisualInspect || sc.mission.task == TaskKind::kPhysicalInspect) {
    const double nearest_m = std::max(sc.mission.standoff_m - kStandoffToleranceM, 0.1);
    const double needed_px = rig.camera.fx * rig.baseline_m / nearest_m;
    max_disparity_px = std::max(max_disparity_px, 16.0 * std::ceil(needed_px / 16.0));
  }
  vo.odometry.stereo.max_disparity_px = max_disparity_px;
  vo.odometry.circular.max_disparity_px = max_disparity_px;
  // The missions fly at most 0.5 m/s and 0.5 rad/s (plan supervisor limits);
  // a measurement beyond twice that since the last estimate is rejected.
  vo.max_speed_mps = 1.0;
  vo.max_rate_rad_s = 1.0;
  return vo;
}

Result<ClosedLoopResult> RunClosedLoop(const ClosedLoopOptions& o) {
  ASV_RETURN_IF_ERROR(o.Validate());
  const Scenario& sc = o.scenario;
  auto staged = StagedDirectory::Create(o.out_dir);
  if (!staged.ok()) return staged.status();
  const auto wall0 = Clock::now();
  EventLog log;
  RunRecord rec;
  rec.scenario = sc.name;
  rec.seed = o.seed;
  rec.perception = o.perception;
  rec.pose = o.pose;

  // Pre-flight check of the mission's target: a target inside or too close to
  // an object is reported by name; the run still happens (the planner refuses
  // it and the report says what did happen).
  std::string target_problem;
  if (sc.mission.task == TaskKind::kInspect || sc.mission.task == TaskKind::kGoTo) {
    const Eigen::Vector3d tp = sc.mission.target.p;
    if (!sc.bounds.Contains(tp)) {
      target_problem = fmt::format("target ({:.2f}, {:.2f}, {:.2f}) is outside the scenario bounds", tp.x(), tp.y(), tp.z());
    }
    for (const auto& obj : sc.objects) {
      const double d = obj.shape.SignedDistance(tp);
      if (d < kVehicleRadiusM) {
        target_problem = fmt::format("target ({:.2f}, {:.2f}, {:.2f}) is {} object '{}' ({:.2f} m from its surface; the "
                                     "vehicle needs {:.2f} m)",
                                     tp.x(), tp.y(), tp.z(), d < 0 ? "inside" : "too close to", obj.name, d,
                                     kVehicleRadiusM);
        break;
      }
    }
    if (!target_problem.empty()) log.Emit(0, "target_check").Add("problem", target_problem);
  }

  // Map: the paper's inlier-count grid, 0.10 m cubes, initially free.
  mapping::VoxelGridOptions gopt;
  gopt.resolution_m = 0.10;
  gopt.max_distance_m = 2.0;
  gopt.max_range_m = 8.0;
  // The vehicle stays inside the bounds (the planner keeps its hull inside): the
  // distance field is not kept beyond them, so a ground plane at the bounds'
  // floor (the plant) costs its halo above the ground only.
  gopt.distance_clip_min = sc.bounds.min;
  gopt.distance_clip_max = sc.bounds.max;
  if (o.perception == "vision" && o.unknown_space) gopt.initial_state = mapping::CellState::kUnknown;
  mapping::VoxelGrid grid(gopt);

  // Vehicle.
  sim::SimOptions sopt;
  sopt.disturbances.seed = DeriveSeed(o.seed, "sim");
  const Transform T_start = PoseFromYaw(sc.mission.start.p, sc.mission.start.yaw_rad);
  sim::SimVehicle vehicle(&sc, sopt, T_start, sc.mission.start_landed);
  EstimatedVehicle est_vehicle(&vehicle);

  // Perception.
  std::vector<bool> visible(sc.objects.size());
  for (size_t i = 0; i < sc.objects.size(); ++i) visible[i] = sc.objects[i].popup_ttc_s < 0;
  sim::OraclePerceptionOptions oopt;
  oopt.resolution_m = gopt.resolution_m;
  oopt.visibility_horizon_m = sc.perception.visibility_horizon_m;
  oopt.update_step_m = kOracleUpdateStepM;
  std::optional<sim::OraclePerception> oracle;
  if (o.perception == "oracle") oracle.emplace(sc, oopt);
  std::unique_ptr<render::StereoRenderer> renderer;
  std::unique_ptr<vision::PoseSource> pose_source;
  const StereoRig rig = StereoRig::Default();
  if (o.perception == "vision" || !o.capture_times_s.empty()) {
    render::RenderOptions ropt;
    ropt.seed = DeriveSeed(o.seed, "render");
    auto r = render::StereoRenderer::Create(sc, ropt);
    if (!r.ok()) return r.status();
    renderer = std::move(*r);
  }
  // The loop manages the two cores itself (rendering on this thread, vision
  // on the worker): OpenCV's own thread pool (StereoBM's stripes, for one)
  // would only contend with them. Restored when the run ends.
  struct CvThreads {
    int saved = cv::getNumThreads();
    CvThreads() { cv::setNumThreads(1); }
    ~CvThreads() { cv::setNumThreads(saved); }
  };
  std::optional<CvThreads> cv_threads;
  if (o.perception == "vision") cv_threads.emplace();
  std::optional<vision::StereoCloudBuilder> cloud_builder;
  if (o.perception == "vision" && o.stereo_cloud) cloud_builder.emplace(rig, vision::StereoCloudOptions{});
  {
    const vision::VoPoseSourceOptions vo = ClosedLoopVoOptions(sc, rig, T_start);
    vision::MocapPoseSourceOptions mo;
    mo.seed = DeriveSeed(o.seed, "mocap");
    auto ps = vision::MakePoseSource(o.pose, rig, vo, mo);
    if (!ps.ok()) return ps.status();
    pose_source = std::move(*ps);
  }

  // Executive.
  executive::TaskPlanner tp(&executive::MethodLibrary::Default(), &log);
  executive::UserModule us(o.commands, &log, sc.mission.standoff_m, sc.mission.scan_step_m);
  executive::PlanSupervisorOptions popt;
  popt.speed_min_mps = sc.mission.speed_min_mps;
  popt.speed_max_mps = sc.mission.speed_max_mps;
  popt.seed = DeriveSeed(o.seed, "planner");
  // The planner's space: the scenario's bounds less, at the top and bottom,
  // half the hull's 0.20 m height plus the free-flight tracking tolerance
  // (0.15 m), so the hull stays within the bounds' height even where the map
  // has not seen the floor or the ceiling (vision runs: an escape target at
  // z = 2.95 m under indoor-test2's unseen 3 m ceiling hit it). Horizontally
  // the bounds are kept: the paper's indoor target lies 0.20 m inside them.
  Aabb plan_bounds = sc.bounds;
  plan_bounds.min.z() = std::min(sc.bounds.min.z() + kHullZMarginM, sc.mission.start.p.z());
  plan_bounds.max.z() = std::max(sc.bounds.max.z() - kHullZMarginM, sc.mission.start.p.z());
  executive::PlanSupervisor ps(&grid, plan_bounds, &est_vehicle, &log, popt);
  tp.PostGoal(0, MissionGoal(sc), false);

  std::atomic<bool> stop_stdin{false};
  if (o.interactive) {
    std::thread([&us] {
      std::string line;
      while (std::getline(std::cin, line)) us.Push(line);
    }).detach();
  }

  double max_t = o.max_sim_time_s;
  if (max_t <= 0) {
    double dist = (sc.mission.target.p - sc.mission.start.p).norm();
    if (sc.mission.task == TaskKind::kVisualInspect || sc.mission.task == TaskKind::kPhysicalInspect) {
      dist = (sc.mission.surface_center - sc.mission.start.p).norm() + (sc.mission.line_end - sc.mission.line_start).norm() +
             2 * (sc.mission.surface_width_m + 1) * (sc.mission.surface_height_m + 1) / std::max(0.1, sc.mission.scan_step_m);
    }
    max_t = 120.0 + 4.0 * dist / sc.mission.speed_max_mps;
    if (!o.commands.empty()) max_t += NsToSeconds(o.commands.back().t);
  }
  const SimTimeNs t_end = SecondsToNs(max_t);

  datasets::Trajectory traj_gt, traj_est;
  std::vector<Eigen::Vector3d> executed;
  std::vector<double> vo_ms;
  std::int64_t vision_frame = 0;  // frames the vision worker processed (worker only)
  double cloud_s = 0.0, insert_s = 0.0;  // vision worker: wall seconds of the mapping cloud, map insertion
  double min_clearance = std::numeric_limits<double>::infinity();
  std::int64_t frame = 0;
  std::optional<vision::PoseSourceInput> prev_frame;
  SimTimeNs next_frame = 0;
  SimTimeNs t = 0;
  double odometer = 0.0;
  Eigen::Vector3d last_p = T_start.translation();
  std::string stop_reason;
  bool achieved = false;
  int collisions_seen = 0;
  int popup_collisions = 0;
  std::vector<bool> popup_touching(sc.objects.size(), false);
  std::string last_pose_mode;
  StageSeconds stage;
  double worker_s = 0.0;  // written by the vision worker, read after get()
  std::vector<CapturedFrame> captured;
  size_t next_capture = 0;

  auto print = [&](const std::string& s) {
    if (o.print) std::printf("%s\n", s.c_str());
  };
  print(fmt::format("asv run: {} seed {} perception {} pose {}", sc.name, o.seed, o.perception, o.pose));

  for (; t <= t_end; t += kControlStepNs) {
    const VehicleState truth = vehicle.TrueState();
    const Eigen::Vector3d p_true = truth.T_W_B.translation();
    odometer += (p_true - last_p).norm();
    last_p = p_true;

    // Perception and mapping at the camera rate.
    if (t >= next_frame) {
      vision::PoseSourceInput in;
      in.t_ns = t;
      in.T_W_B_true = truth.T_W_B;
      std::optional<Result<vision::PoseEstimate>> est;
      const bool capture = next_capture < o.capture_times_s.size() && NsToSeconds(t) >= o.capture_times_s[next_capture] - 1e-9;
      if (o.perception == "vision") {
        // Two cores: vision works on the previous frame on a second thread
        // (VO, then the map insertion of its points) while this thread
        // renders the current one; the estimate (and its points) therefore
        // arrive one camera period late, always the same way, so the run stays
        // deterministic. Nothing else touches the grid or the pose source
        // until get() returns.
        std::future<Result<vision::PoseEstimate>> vo;
        if (prev_frame) {
          vo = std::async(std::launch::async, [&] {
            const auto w0 = Clock::now();
            Result<vision::PoseEstimate> r = pose_source->Update(*prev_frame);
            // Only measured poses build the map: a degraded frame's points
            // would be placed by a pose that is a hold, not a measurement.
            if (r.ok() && !r->degraded) {
              std::vector<Eigen::Vector3d> points = r->points_W;
              // The mapping cloud at every second frame: at 0.3 m/s the camera
              // moves 2 cm per frame and a cube counts a new inlier only every
              // 5 cm of camera travel (the grid's hover guard), so the skipped
              // frames would add few counts; it saves half the cloud's cost on
              // the worker, whose period bounds the loop (acceptance 6).
              if (cloud_builder && vision_frame % 2 == 0) {
                auto cloud = cloud_builder->Compute(prev_frame->left, prev_frame->right);
                if (cloud.ok()) {
                  const Transform T_W_C = r->T_W_B * rig.T_B_C0;
                  points.reserve(points.size() + cloud->points_C.size());
                  for (const Eigen::Vector3d& p : cloud->points_C) points.push_back(T_W_C * p);
                  cloud_s += cloud->time_ms / 1e3;
                }
              }
              if (!points.empty()) {
                const auto i0 = Clock::now();
                grid.InsertPoints(points, r->camera_origin_W, r->t_ns, odometer);
                insert_s += Seconds(i0, Clock::now());
              }
            }
            ++vision_frame;
            worker_s = Seconds(w0, Clock::now());
            return r;
          });
        }
        const auto r0 = Clock::now();
        auto img = renderer->Render(truth.T_W_B, false, static_cast<std::uint64_t>(frame));
        const auto r1 = Clock::now();
        stage.render += Seconds(r0, r1);
        if (prev_frame) {
          est = vo.get();
          stage.wait += Seconds(r1, Clock::now());
          stage.worker += worker_s;
        }
        if (!img.ok()) return img.status();
        if (capture) captured.push_back(CapturedFrame{NsToSeconds(t), img->left.clone()});
        in.left = img->left;
        in.right = img->right;
        if (prev_frame) {
          traj_gt.Add(NsToSeconds(prev_frame->t_ns), *prev_frame->T_W_B_true);
        }
        // A degraded estimate (VO lost or re-initialised) is not fed to the
        // vehicle: the correction of the last measured frame stays, so the
        // vehicle brakes and hovers on its last good estimate (the plan
        // supervisor's reaction below) instead of following a prediction.
        if (est && est->ok() && !(*est)->degraded) est_vehicle.SetEstimate((*est)->T_W_B, *prev_frame->T_W_B_true);
        prev_frame = in;
      } else {
        if (capture) {
          auto img = renderer->Render(truth.T_W_B, false, static_cast<std::uint64_t>(frame));
          if (!img.ok()) return img.status();
          captured.push_back(CapturedFrame{NsToSeconds(t), img->left});
        }
        est = pose_source->Update(in);
        traj_gt.Add(NsToSeconds(t), truth.T_W_B);
        if (est->ok()) est_vehicle.SetEstimate((*est)->T_W_B, truth.T_W_B);
      }
      if (est) {
        if (!est->ok()) return est->status();
        const vision::PoseEstimate& e = **est;
        vo_ms.push_back(e.timings.total_ms);
        if (e.mode != last_pose_mode) {
          // Tracking state changes of the pose source (VO lost / relocalised),
          // at the time of the frame they belong to.
          log.Emit(e.t_ns, "pose_mode").Add("mode", e.mode).Add("degraded", e.degraded);
          last_pose_mode = e.mode;
        }
        traj_est.Add(NsToSeconds(e.t_ns), e.T_W_B);
        ps.SetPoseDegraded(t, e.degraded);
        if (!oracle && !renderer && !e.points_W.empty()) {
          grid.InsertPoints(e.points_W, e.camera_origin_W, e.t_ns, odometer);
        }
      }
      const auto m0 = Clock::now();
      if (oracle) {
        const std::vector<Eigen::Vector3d> new_cubes = oracle->Update(p_true);
        if (!new_cubes.empty()) grid.SetStates(new_cubes, mapping::CellState::kObstacle);
      }
      const auto m1 = Clock::now();
      ps.OnMapUpdated(t);
      stage.map += Seconds(m0, m1);
      stage.monitor += Seconds(m1, Clock::now());
      while (capture && next_capture < o.capture_times_s.size() && NsToSeconds(t) >= o.capture_times_s[next_capture] - 1e-9) {
        ++next_capture;
      }
      ++frame;
      next_frame = static_cast<SimTimeNs>(std::llround(static_cast<double>(frame) * 1e9 / kCameraHz));
    }

    // Pop-up obstacles: shown when the time to collision along the flown path
    // falls to popup_ttc_s (speed: the current one, at least the minimum).
    for (size_t i = 0; i < sc.objects.size(); ++i) {
      if (visible[i]) continue;
      const double d = DistanceAlongUntilContact(ps.current_path(), p_true, sc.objects[i].shape);
      const double v = std::max(truth.v_W.norm(), sc.mission.speed_min_mps);
      if (d / v <= sc.objects[i].popup_ttc_s) {
        visible[i] = true;
        if (renderer) renderer->SetObjectVisible(i, true);
        if (oracle) {
          auto cubes = oracle->Reveal(static_cast<int>(i));
          grid.SetStates(cubes, mapping::CellState::kObstacle);
        }
        log.Emit(t, "popup").Add("object", sc.objects[i].name).Add("ttc_s", d / v).Add("distance_m", d);
        print(fmt::format("[{:7.2f} s] pop-up obstacle '{}' at time to collision {:.2f} s", NsToSeconds(t),
                          sc.objects[i].name, d / v));
        ps.OnMapUpdated(t);
      }
    }

    // User module, then one task-planner cycle.
    const auto x0 = Clock::now();
    executive::UserEffects fx = us.Poll(t, &tp);
    if (tp.teleop() != (est_vehicle.State().mode == ControlMode::kTeleop)) ps.SetTeleop(t, tp.teleop());
    if (fx.teleop_velocity) ps.SetTeleopVelocity(*fx.teleop_velocity);
    if (fx.speed_limits) ps.SetSpeedLimits(fx.speed_limits->first, fx.speed_limits->second);

    const VehicleState vs = est_vehicle.State();
    executive::Beliefs b;
    b.landed = vs.mode == ControlMode::kLanded;
    b.docked = vs.mode == ControlMode::kDocked || vs.mode == ControlMode::kSlide;
    b.pose = Waypoint{vs.T_W_B.translation(), YawOf(vs.T_W_B)};
    const size_t n_events = log.events().size();
    executive::Decision d = tp.Cycle(t, b);
    if (d.cancel_current) ps.Cancel(t, "preempted by the task planner");
    if (d.start) {
      ps.Start(t, *d.start);
      log.Emit(t, "macro_start")
          .Add("action_id", std::int64_t{d.start->id})
          .Add("action", std::string(executive::MacroName(d.start->kind)))
          .Add("goal", std::string(executive::GoalName(d.start->goal)))
          .Add("method", d.start->method);
      std::string plan;
      for (const auto& s : tp.PreviewPlan(b)) plan += (plan.empty() ? "" : " > ") + s;
      print(fmt::format("[{:7.2f} s] start {:<9} ({} / {})   plan: {}", NsToSeconds(t),
                        executive::MacroName(d.start->kind), executive::GoalName(d.start->goal), d.start->method, plan));
    }
    if (auto r = ps.Step(t)) {
      tp.ReportResult(t, r->action_id, r->success, r->message);
      log.Emit(t, "macro_end").Add("action_id", std::int64_t{r->action_id}).Add("success", r->success).Add("message", r->message);
      print(fmt::format("[{:7.2f} s] end   action {} {}{}", NsToSeconds(t), r->action_id, r->success ? "ok" : "FAILED: ",
                        r->success ? "" : r->message));
    }
    for (size_t i = n_events; i < log.events().size(); ++i) {
      const auto& e = log.events()[i];
      if (e.type == "user_command" || e.type == "user_command_rejected") {
        const auto* c = e.Find("command");
        const auto* why = e.Find("reason");
        print(fmt::format("[{:7.2f} s] user: {}{}", NsToSeconds(e.t), c ? std::get<std::string>(*c) : "",
                          why ? " (rejected: " + std::get<std::string>(*why) + ")" : ""));
      } else if (e.type == "goal_end") {
        print(fmt::format("[{:7.2f} s] goal {} {}: {}", NsToSeconds(e.t), std::get<std::string>(*e.Find("goal")),
                          std::get<std::string>(*e.Find("outcome")), std::get<std::string>(*e.Find("reason"))));
      } else if (e.type == "replan" || e.type == "escape" || e.type == "brake") {
        print(fmt::format("[{:7.2f} s] {}", NsToSeconds(e.t), e.type));
      }
    }

    // Clearance and collisions. The simulator's contact model counts
    // collisions with the permanent objects; it leaves pop-up objects out, so
    // their contacts are counted here with its hull test (episodes: entering
    // contact counts once).
    min_clearance = std::min(min_clearance, Clearance(sc, visible, p_true) - kVehicleRadiusM);
    for (size_t i = 0; i < sc.objects.size(); ++i) {
      if (sc.objects[i].popup_ttc_s < 0) continue;
      Eigen::Vector3d n, deepest;
      const bool touching = sim::SimVehicle::Penetration(sc.objects[i].shape, sopt.vehicle.size_m, p_true,
                                                         YawOf(truth.T_W_B), &n, &deepest) > 0;
      if (touching && !popup_touching[i]) {
        ++popup_collisions;
        log.Emit(t, "collision").Add("object", sc.objects[i].name).Add("speed_mps", truth.v_W.norm());
      }
      popup_touching[i] = touching;
    }
    executed.push_back(p_true);
    if (static_cast<int>(vehicle.Collisions().size()) > collisions_seen) {
      for (size_t i = collisions_seen; i < vehicle.Collisions().size(); ++i) {
        const auto& c = vehicle.Collisions()[i];
        log.Emit(c.t, "collision").Add("object", c.object).Add("speed_mps", c.speed_mps);
      }
      collisions_seen = static_cast<int>(vehicle.Collisions().size());
    }

    if (tp.Idle() && !ps.busy() && us.ScriptDone() && !o.interactive) {
      achieved = !tp.outcomes().empty() && tp.outcomes().back().kind == executive::GoalOutcomeKind::kAchieved;
      if (!achieved) stop_reason = tp.outcomes().empty() ? "no goal" : tp.outcomes().back().reason;
      break;
    }
    const auto x1 = Clock::now();
    stage.executive += Seconds(x0, x1);
    vehicle.StepTo(t + kControlStepNs);
    stage.sim += Seconds(x1, Clock::now());
    if (o.interactive) {
      const auto due = wall0 + std::chrono::nanoseconds(t + kControlStepNs);
      std::this_thread::sleep_until(due);
    }
  }
  if (t > t_end) stop_reason = fmt::format("simulated time limit of {:.0f} s reached", max_t);
  stop_stdin = true;

  // The report.
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  const VehicleState final_state = vehicle.TrueState();
  rec.te_s = NsToSeconds(std::min(t, t_end));
  rec.wall_s = wall_s;
  rec.collisions = static_cast<int>(vehicle.Collisions().size()) + popup_collisions;
  rec.min_clearance_m = min_clearance;
  rec.stats = ps.stats();
  rec.executed = executed;
  rec.lp_m = 0;
  for (size_t i = 1; i < executed.size(); ++i) rec.lp_m += (executed[i] - executed[i - 1]).norm();
  if (sc.mission.task == TaskKind::kInspect || sc.mission.task == TaskKind::kGoTo) {
    rec.goal_error_m = (final_state.T_W_B.translation() - sc.mission.target.p).norm();
    rec.goal_yaw_error_deg = std::abs(RadToDeg(WrapAngle(YawOf(final_state.T_W_B) - sc.mission.target.yaw_rad)));
  }
  rec.inspection = sc.mission.task == TaskKind::kVisualInspect || sc.mission.task == TaskKind::kPhysicalInspect ||
                   sc.mission.task == TaskKind::kInspect;
  rec.vision = o.perception == "vision";
  rec.vo_ms = vo_ms;
  rec.success = achieved && rec.collisions == 0 && target_problem.empty();
  if (rec.success) {
    rec.status = "success";
  } else if (!target_problem.empty()) {
    rec.status = "failed: " + target_problem;
  } else if (rec.collisions > 0 && achieved) {
    rec.status = fmt::format("failed: {} collision(s)", rec.collisions);
  } else {
    rec.status = "failed: " + (stop_reason.empty() ? std::string("mission not completed") : stop_reason);
  }
  rec.n_events = log.events().size();
  rec.stage_wall_s = {{"render", stage.render},       {"vision_wait", stage.wait}, {"vision_worker", stage.worker},
                      {"vision_worker_cloud", cloud_s}, {"vision_worker_insert", insert_s},
                      {"oracle_map", stage.map},      {"monitor", stage.monitor},  {"executive", stage.executive},
                      {"sim", stage.sim}};
  ASV_RETURN_IF_ERROR(WriteRunOutputs(staged->path(), sc, rec, log, traj_gt, traj_est, grid));
  if (!captured.empty()) {
    const std::filesystem::path dir = staged->path() / "frames";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return Status::IoError("cannot create " + dir.string() + ": " + ec.message());
    for (const CapturedFrame& f : captured) {
      const auto file = dir / fmt::format("left_{:06d}.png", std::llround(f.t_s * 1000.0));
      if (!cv::imwrite(file.string(), f.left)) return Status::IoError("cannot write " + file.string());
    }
  }
  ASV_RETURN_IF_ERROR(staged->Commit());
  if (o.print) PrintSummary(rec, o.out_dir);
  ClosedLoopResult res;
  res.success = rec.success;
  res.status = rec.status;
  res.te_s = rec.te_s;
  res.realtime_factor = rec.te_s / std::max(1e-9, wall_s);
  res.out_dir = o.out_dir;
  res.frames = std::move(captured);
  return res;
}

}  // namespace asv::app
