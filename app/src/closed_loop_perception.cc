#include "closed_loop_perception.h"

#include <chrono>
#include <cmath>
#include <future>
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "asv/core/random.h"
#include "asv/core/vehicle_body.h"
#include "asv/mapping/body_clearing.h"
#include "asv/mapping/lone_cubes.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/render/stereo_renderer.h"
#include "asv/sim/oracle_perception.h"
#include "asv/vision/stereo_cloud.h"

namespace asv::app {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

constexpr double kCameraHz = 15.0;
// The mapping cloud's period in camera frames (5 Hz; see VisionWork).
constexpr std::int64_t kCloudEveryFrames = 3;
// The oracle reveals in batches of this much travel, each batch out to the
// horizon plus this distance, so every cube within the horizon is revealed by
// the time the vehicle is within the horizon of it (sim/oracle_perception.h).
// Every map update costs a distance-field wavefront, so fewer, larger batches
// are cheaper up to the point where the larger shell adds cubes; 3 m is 6 s at
// the plants' 0.5 m/s, small against their 15 m and 25 m horizons
// (bench/RESULTS.md has the wall-clock figures).
constexpr double kOracleUpdateStepM = 3.0;

// The loop manages the two cores itself (rendering on this thread, vision on
// the worker): OpenCV's own thread pool (StereoBM's stripes, for one) would
// only contend with them. Restored when the stage ends.
struct CvThreads {
  int saved = cv::getNumThreads();
  CvThreads() { cv::setNumThreads(1); }
  ~CvThreads() { cv::setNumThreads(saved); }
  CvThreads(const CvThreads&) = delete;
  CvThreads& operator=(const CvThreads&) = delete;
};

}  // namespace

struct PerceptionStage::Impl {
  StereoRig rig = StereoRig::Default();
  std::optional<sim::OraclePerception> oracle;
  std::unique_ptr<render::StereoRenderer> renderer;
  std::unique_ptr<vision::PoseSource> pose_source;
  std::optional<vision::StereoCloudBuilder> cloud_builder;
  std::optional<CvThreads> cv_threads;
  std::optional<vision::PoseSourceInput> prev_frame;
  std::int64_t vision_frame = 0;  // frames the vision worker processed (worker only)
  double worker_s = 0.0;          // written by the worker, read after get()
  std::size_t lone_discarded = 0;  // written by the worker, read after get()
};

PerceptionStage::PerceptionStage(const ClosedLoopOptions& options, mapping::VoxelGrid* grid)
    : impl_(std::make_unique<Impl>()), options_(options), grid_(grid) {}

PerceptionStage::~PerceptionStage() = default;

Result<std::unique_ptr<PerceptionStage>> PerceptionStage::Create(const ClosedLoopOptions& o,
                                                                 const Transform& T_W_B_start,
                                                                 mapping::VoxelGrid* grid) {
  const Scenario& sc = o.scenario;
  std::unique_ptr<PerceptionStage> st(new PerceptionStage(o, grid));
  Impl& m = *st->impl_;
  const bool vision = o.perception == PerceptionMode::kVision;
  if (!vision) {
    sim::OraclePerceptionOptions oopt;
    oopt.resolution_m = grid->options().resolution_m;
    oopt.visibility_horizon_m = sc.perception.visibility_horizon_m;
    oopt.update_step_m = kOracleUpdateStepM;
    m.oracle.emplace(sc, oopt);
  }
  if (vision || !o.capture_times_s.empty()) {
    render::RenderOptions ropt;
    ropt.seed = DeriveSeed(o.seed, "render");
    // Two rasterizer threads: the pair is drawn while the worker runs the
    // odometry and the cloud, and the loop waits for whichever ends last, so
    // a core the worker leaves idle draws. llvmpipe's images do not depend on
    // the thread count.
    ropt.threads = 2;
    auto r = render::StereoRenderer::Create(sc, ropt);
    if (!r.ok()) return r.status();
    m.renderer = std::move(*r);
  }
  if (vision) m.cv_threads.emplace();
  if (vision && o.stereo_cloud) m.cloud_builder.emplace(m.rig, vision::StereoCloudOptions{});
  vision::VoPoseSourceOptions vo = ClosedLoopVoOptions(sc, m.rig, T_W_B_start);
  vo.use_imu = o.imu;
  vision::MocapPoseSourceOptions mo;
  mo.seed = DeriveSeed(o.seed, "mocap");
  auto ps = vision::MakePoseSource(PoseModeName(o.pose), m.rig, vo, mo);
  if (!ps.ok()) return ps.status();
  m.pose_source = std::move(*ps);
  if (vision && grid->options().initial_state == mapping::CellState::kUnknown && !sc.mission.start_landed) {
    mapping::ClearUnknownInCylinder(grid, T_W_B_start.translation(), kStartTurnRadiusM, kStartTurnHalfHeightM);
  }
  return st;
}

Result<PerceptionFrame> PerceptionStage::Frame(SimTimeNs t, const Transform& T_W_B_true, double odometer,
                                               std::vector<ImuSample> imu, bool black, bool capture) {
  vision::PoseSourceInput in;
  in.t_ns = t;
  in.T_W_B_true = T_W_B_true;
  in.imu = std::move(imu);
  if (options_.perception == PerceptionMode::kVision) return VisionFrame(std::move(in), odometer, black, capture);
  return OracleFrame(std::move(in), capture);
}

Result<vision::PoseEstimate> PerceptionStage::VisionWork(const vision::PoseSourceInput& frame, double odometer) {
  Impl& m = *impl_;
  const auto w0 = Clock::now();
  m.lone_discarded = 0;
  // The mapping cloud at every kCloudEveryFrames-th frame: a cube counts a
  // new inlier (or loses one to a ray) only from a camera position 5 cm
  // from the last one it counted (the grid's hover guard), and at the
  // indoor 0.3 m/s the camera moves 2 cm per frame, 6 cm per cloud: every
  // cloud still counts, where clouds 4 cm apart counted at every second one.
  // The worker's period bounds the loop's speed, and the cloud is most of it:
  // it needs the images only, so it runs beside the odometry (its points are
  // placed by the frame's pose once both are done).
  std::future<Result<vision::StereoCloud>> cloud_job;
  if (m.cloud_builder && m.vision_frame % kCloudEveryFrames == 0) {
    cloud_job = std::async(std::launch::async,
                           [&m, &frame] { return m.cloud_builder->Compute(frame.left, frame.right); });
  }
  Result<vision::PoseEstimate> r = m.pose_source->Update(frame);
  std::optional<Result<vision::StereoCloud>> cloud;
  if (cloud_job.valid()) cloud.emplace(cloud_job.get());
  // Only measured poses build the map: a degraded frame's points would be
  // placed by a pose that is a hold or a prediction, not a measurement.
  if (r.ok() && !r->degraded) {
    std::vector<Eigen::Vector3d> points = r->points_W;
    std::vector<Eigen::Vector3d> free_ends;
    if (cloud && cloud->ok()) {
      const vision::StereoCloud& c = **cloud;
      const Transform T_W_C = r->T_W_B * m.rig.T_B_C0;
      points.reserve(points.size() + c.points_C.size());
      for (const Eigen::Vector3d& p : c.points_C) points.push_back(T_W_C * p);
      free_ends.reserve(c.far_rays_C.size());
      for (const Eigen::Vector3d& p : c.far_rays_C) free_ends.push_back(T_W_C * p);
      timings_.worker_cloud += c.time_ms / 1e3;
    }
    if (!points.empty() || !free_ends.empty()) {
      const auto i0 = Clock::now();
      grid_->InsertPoints(points, r->camera_origin_W, r->t_ns, odometer, free_ends);
      timings_.worker_insert += Seconds(i0, Clock::now());
    }
    if (grid_->options().initial_state == mapping::CellState::kUnknown) {
      mapping::ClearUnknownInBox(grid_, r->T_W_B, VehicleBodySize(), kBodyClearInsetM);
    }
    const MissionSpec& mission = options_.scenario.mission;
    if (mission.task == TaskKind::kInspect || mission.task == TaskKind::kGoTo) {
      m.lone_discarded = mapping::DiscardLoneObstacles(grid_, mission.target.p, kTargetLoneCubeRadiusM);
    }
  }
  ++m.vision_frame;
  m.worker_s = Seconds(w0, Clock::now());
  return r;
}

Result<PerceptionFrame> PerceptionStage::VisionFrame(vision::PoseSourceInput in, double odometer, bool black,
                                                     bool capture) {
  Impl& m = *impl_;
  PerceptionFrame out;
  std::future<Result<vision::PoseEstimate>> worker;
  if (m.prev_frame) {
    worker = std::async(std::launch::async, [this, odometer] { return VisionWork(*impl_->prev_frame, odometer); });
  }
  const auto r0 = Clock::now();
  auto img = m.renderer->Render(*in.T_W_B_true, false, static_cast<std::uint64_t>(frame_));
  const auto r1 = Clock::now();
  timings_.render += Seconds(r0, r1);
  std::optional<Result<vision::PoseEstimate>> est;
  if (m.prev_frame) {
    est = worker.get();
    timings_.wait += Seconds(r1, Clock::now());
    timings_.worker += m.worker_s;
    out.lone_cubes_discarded = m.lone_discarded;
  }
  if (!img.ok()) return img.status();
  if (black) {
    img->left = cv::Mat::zeros(img->left.size(), img->left.type());
    img->right = cv::Mat::zeros(img->right.size(), img->right.type());
  }
  if (capture) out.captured = CapturedFrame{NsToSeconds(in.t_ns), img->left.clone()};
  in.left = img->left;
  in.right = img->right;
  if (m.prev_frame) {
    out.gt.emplace(NsToSeconds(m.prev_frame->t_ns), *m.prev_frame->T_W_B_true);
    if (!est->ok()) return est->status();
    out.est = std::move(**est);
    out.T_W_B_true_of_est = *m.prev_frame->T_W_B_true;
    // An estimate that may not drive the controller (VO lost or re-initialised
    // without an inertial propagation good enough) is not fed to the vehicle:
    // the correction of the last usable frame stays, so the vehicle brakes and
    // hovers on its last good estimate (the plan supervisor's reaction)
    // instead of following a prediction. With the IMU the propagated pose
    // keeps steering it while its uncertainty is small.
    out.steer = out.est->usable_for_control;
  }
  m.prev_frame = std::move(in);
  return out;
}

Result<PerceptionFrame> PerceptionStage::OracleFrame(vision::PoseSourceInput in, bool capture) {
  Impl& m = *impl_;
  PerceptionFrame out;
  if (capture) {
    auto img = m.renderer->Render(*in.T_W_B_true, false, static_cast<std::uint64_t>(frame_));
    if (!img.ok()) return img.status();
    out.captured = CapturedFrame{NsToSeconds(in.t_ns), img->left};
  }
  auto est = m.pose_source->Update(in);
  out.gt.emplace(NsToSeconds(in.t_ns), *in.T_W_B_true);
  if (!est.ok()) return est.status();
  out.est = std::move(*est);
  out.T_W_B_true_of_est = *in.T_W_B_true;
  out.steer = true;
  return out;
}

void PerceptionStage::UpdateOracleMap(const Eigen::Vector3d& p_true) {
  Impl& m = *impl_;
  const auto m0 = Clock::now();
  if (m.oracle) {
    const std::vector<Eigen::Vector3d> new_cubes = m.oracle->Update(p_true);
    if (!new_cubes.empty()) grid_->SetStates(new_cubes, mapping::CellState::kObstacle);
  }
  timings_.oracle_map += Seconds(m0, Clock::now());
}

void PerceptionStage::Advance() {
  ++frame_;
  next_frame_ = static_cast<SimTimeNs>(std::llround(static_cast<double>(frame_) * 1e9 / kCameraHz));
}

void PerceptionStage::ShowObject(std::size_t object) {
  Impl& m = *impl_;
  if (m.renderer) m.renderer->SetObjectVisible(object, true);
  if (m.oracle) {
    auto cubes = m.oracle->Reveal(static_cast<int>(object));
    grid_->SetStates(cubes, mapping::CellState::kObstacle);
  }
}

}  // namespace asv::app
