#include "supervisor_context.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "asv/core/pose.h"
#include "asv/core/random.h"
#include "asv/core/vehicle_body.h"
#include "asv/planning/refine_rrt.h"
#include "asv/planning/stop_condition.h"
#include "stereo_view.h"
#include "turn_sweep.h"

namespace asv::executive {

std::string Xyz(const Eigen::Vector3d& p) { return fmt::format("{:.2f},{:.2f},{:.2f}", p.x(), p.y(), p.z()); }

namespace {

PrimitiveSupervisorOptions PrimitiveOptions(const PlanSupervisorOptions& o) {
  PrimitiveSupervisorOptions po;
  po.trajectory.max_acc_mps2 = o.max_acc_mps2;
  po.trajectory.max_yaw_rate = o.max_yaw_rate;
  return po;
}

// See SupervisorContext::MapKeepsUnknown.
bool KeepsUnknown(const mapping::VoxelGrid& grid, const PlanSupervisorOptions& o) {
  return o.keep_out_of_unknown && grid.options().initial_state == mapping::CellState::kUnknown;
}

}  // namespace

double WallSeconds(WallClock::time_point a, WallClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

SupervisorContext::SupervisorContext(const mapping::VoxelGrid* g, const Aabb& b, VehicleInterface* v, EventLog* l,
                                     const PlanSupervisorOptions& o)
    : grid(g), bounds(b), vehicle(v), log(l), opt(o),
      map(g, b, 0.5,
          o.surface_distances && KeepsUnknown(*g, o) ? planning::ObstacleDistance::kCubeSurfaces
                                                     : planning::ObstacleDistance::kCubeCentres),
      cm({}, v->State().mode), prim(v, &cm, PrimitiveOptions(o)) {
  planning::ValidityOptions vo;
  vo.vehicle_radius_m = o.vehicle_radius_m;
  vo.min_distance_free_flight_m = o.min_distance_m;
  vo.min_distance_approach_m = o.approach_min_distance_m;
  if (KeepsUnknown(*g, o)) {
    vo.max_pitch_unknown_rad = o.unknown_max_pitch_rad;
    vo.max_descent_unknown_rad = o.unknown_max_descent_rad;
    vo.unknown_probe_half_height_m = 0.5 * VehicleBodySize().z();
    vo.unknown_probe_radius_m = 0.5 * VehicleBodySize().head<2>().norm();
  }
  checker = std::make_unique<planning::ClearanceValidityChecker>(&map, b, vo);
  planning::CostOptions co;
  co.required_clearance_m = checker->required_clearance();
  cost = std::make_unique<planning::CostModel>(&map, co);
  solver = planning::MakeRrtConnectSolver(checker.get());
}

Waypoint SupervisorContext::Pose() const {
  const VehicleState s = State();
  return Waypoint{s.T_W_B.translation(), YawOf(s.T_W_B)};
}

Waypoint SupervisorContext::RefPose() const {
  return have_ref ? Waypoint{last_ref.p_W, last_ref.yaw_rad} : Pose();
}

Status SupervisorContext::SwitchMode(SimTimeNs t, ControlMode m) {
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

void SupervisorContext::RequestMode(SimTimeNs t, ControlMode m) {
  (void)SwitchMode(t, m);  // the refusal is in the event log; nothing else to do (see the header)
}

void SupervisorContext::LogModeChange(SimTimeNs t, ControlMode before) {
  const ControlMode now = State().mode;
  if (now == before) return;
  log->Emit(t, "mode_switch")
      .Add("from", std::string(ControlModeName(before)))
      .Add("to", std::string(ControlModeName(now)))
      .Add("ok", true)
      .Add("message", std::string("primitive supervisor"));
}

void SupervisorContext::SendHold(double force_N) {
  Reference r;
  r.p_W = hold_pose.p;
  r.yaw_rad = hold_pose.yaw_rad;
  r.contact_force_N = force_N;
  vehicle->SendReference(r);
  last_ref = r;
  have_ref = true;
}

void SupervisorContext::RestAt(const Waypoint& p) {
  last_ref = Reference{};
  last_ref.p_W = p.p;
  last_ref.yaw_rad = p.yaw_rad;
}

planning::TrajectoryStart SupervisorContext::CurrentStart(bool from_motion) const {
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

namespace {

// The point p + (x, y, z) * step nearest to p, |x|, |y|, |z| <= n and within
// n * step of p, for which accept(q) holds (z outermost, then y, then x; ties
// go to the first); nullopt when none. (2n + 1)^3 candidates.
template <typename Accept>
std::optional<Eigen::Vector3d> NearestOnLattice(const Eigen::Vector3d& p, int n, double step, Accept&& accept) {
  const double radius = n * step;
  std::optional<Eigen::Vector3d> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int z = -n; z <= n; ++z) {
    for (int y = -n; y <= n; ++y) {
      for (int x = -n; x <= n; ++x) {
        const Eigen::Vector3d off = Eigen::Vector3d(x, y, z) * step;
        const double d = off.norm();
        if (d > radius + 1e-12 || d >= best_d) continue;
        if (!accept(p + off)) continue;
        best = p + off;
        best_d = d;
      }
    }
  }
  return best;
}

}  // namespace

std::optional<Eigen::Vector3d> SupervisorContext::NearestValidGoal(const Eigen::Vector3d& g) const {
  const int n = 6;  // steps of the tolerance / 6 per axis
  return NearestOnLattice(g, n, opt.goal_tolerance_m / n,
                          [this](const Eigen::Vector3d& q) { return checker->StateValid(q); });
}

Result<Path> SupervisorContext::PlanPath(SimTimeNs t, const Waypoint& from, const Waypoint& wanted, bool cautious,
                                         int attempt, double* wall_s) {
  map.Refresh();
  Waypoint goal = wanted;
  if (!checker->StateValid(goal.p)) {
    if (const auto q = NearestValidGoal(goal.p)) {
      log->Emit(t, "goal_relaxed")
          .Add("goal", fmt::format("{:.3f},{:.3f},{:.3f}", goal.p.x(), goal.p.y(), goal.p.z()))
          .Add("to", fmt::format("{:.3f},{:.3f},{:.3f}", q->x(), q->y(), q->z()))
          .Add("moved_m", (*q - goal.p).norm());
      goal.p = *q;
    }
  }
  planning::RefineOptions ro;
  ro.seed = DeriveSeed(opt.seed, fmt::format("plan{}", query++));
  ro.max_solves = opt.plan_max_solves * (cautious ? 2 : 1) * (attempt + 1);
  const double budget = opt.plan_timeout_s * (cautious ? 2 : 1) * (attempt + 1);
  const auto t0 = WallClock::now();
  planning::RefineResult r =
      planning::RefineRrt(*solver, *checker, *cost, from, goal, planning::StopCondition::Timeout(budget), ro);
  *wall_s = WallSeconds(t0, WallClock::now());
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

namespace {

// The straight way p-q (sampled every half cube) keeps the obstacle distance
// at least the smaller of p's and the vehicle radius and, with
// `sphere_off_unknown`, passes no unknown cube and comes no closer to one than
// the smaller of p's distance and the vehicle radius.
bool BackOffWayKeepsFloors(const SupervisorContext& c, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                           bool sphere_off_unknown) {
  const double h = 0.5 * c.grid->resolution();
  const double floor_m = std::min(c.map.DistanceToObstacle(p), c.opt.vehicle_radius_m);
  // Unknown space may hold a surface the camera has not seen: the hull's
  // sphere comes no closer to it than it is at the start.
  const double r = c.opt.vehicle_radius_m;
  const double floor_u = sphere_off_unknown ? std::min(c.grid->DistanceToUnknown(p, r), r) : 0.0;
  const int n = std::max(1, static_cast<int>(std::ceil((q - p).norm() / h)));
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d s = p + (q - p) * (static_cast<double>(k) / n);
    if (c.map.DistanceToObstacle(s) < floor_m) return false;
    if (sphere_off_unknown &&
        (c.grid->StateAt(s) == mapping::CellState::kUnknown || c.grid->DistanceToUnknown(s, r) < floor_u))
      return false;
  }
  return true;
}

}  // namespace

bool SupervisorContext::BackOffSegmentClear(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const {
  return BackOffWayKeepsFloors(*this, p, q, MapKeepsUnknown());
}

bool SupervisorContext::BackOffSweepClear(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double yaw) const {
  return BackOffWayKeepsFloors(*this, p, q, false) && (!MapKeepsUnknown() || !TranslationSweepUnknown(*grid, p, q, yaw));
}

std::optional<Eigen::Vector3d> SupervisorContext::BackOffTarget(const Eigen::Vector3d& p, double yaw) const {
  if (checker->StateValid(p)) return std::nullopt;
  const double h = 0.5 * grid->resolution();
  const int n = static_cast<int>(std::round(kBackOffMaxM / h));
  auto q = NearestOnLattice(p, n, h, [this, &p](const Eigen::Vector3d& c) {
    return bounds.Contains(c) && checker->StateValid(c) && BackOffSegmentClear(p, c);
  });
  if (q || !MapKeepsUnknown()) return q;
  q = NearestOnLattice(p, n, h, [this, &p, yaw](const Eigen::Vector3d& c) {
    return bounds.Contains(c) && checker->StateValid(c) && BackOffSweepClear(p, c, yaw);
  });
  return q ? q : NudgeTarget(p, yaw);
}

std::optional<Eigen::Vector3d> SupervisorContext::NudgeTarget(const Eigen::Vector3d& p, double yaw) const {
  const double deficit = checker->required_clearance() - map.DistanceToObstacle(p);
  if (!(deficit > 0 && deficit <= kNudgeMaxM)) return std::nullopt;
  // The shortest accepted move first (in steps of kNudgeStepM), and of those
  // the one ending farthest from the obstacles; the 26 lattice directions in a
  // fixed order, ties keeping the first.
  for (double len = kNudgeStepM; len <= kNudgeMaxMoveM + 1e-12; len += kNudgeStepM) {
    std::optional<Eigen::Vector3d> best;
    double best_d = -std::numeric_limits<double>::infinity();
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          if (x == 0 && y == 0 && z == 0) continue;
          const Eigen::Vector3d c = p + Eigen::Vector3d(x, y, z).normalized() * len;
          if (!bounds.Contains(c) || !checker->StateValid(c) || !BackOffSweepClear(p, c, yaw)) continue;
          const double d = map.DistanceToObstacle(c);
          if (d > best_d) {
            best = c;
            best_d = d;
          }
        }
    if (best) return best;
  }
  return std::nullopt;
}

std::optional<Eigen::Vector3d> SupervisorContext::TurnRoomTarget(const Eigen::Vector3d& p, double yaw_from,
                                                                double yaw_to) const {
  const double step = grid->resolution();
  const int n = static_cast<int>(std::round(kBackOffMaxM / step));
  // Level points only (a climb just flown is not given back), nearest first;
  // ties in a fixed order (the lattice's), so the choice is deterministic.
  std::vector<Eigen::Vector3d> offsets;
  for (int y = -n; y <= n; ++y)
    for (int x = -n; x <= n; ++x) {
      const Eigen::Vector3d off = Eigen::Vector3d(x, y, 0) * step;
      if (off.squaredNorm() > 0 && off.norm() <= kBackOffMaxM + 1e-12) offsets.push_back(off);
    }
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.norm() < b.norm(); });
  for (const auto& off : offsets) {
    const Eigen::Vector3d q = p + off;
    if (bounds.Contains(q) && checker->StateValid(q) && BackOffSegmentClear(p, q) &&
        !TurnSweep(q, yaw_from, yaw_to))
      return q;
  }
  return std::nullopt;
}

SupervisorContext::TurnRoomCheck SupervisorContext::CheckTurnRoom(SimTimeNs t, const Eigen::Vector3d& p,
                                                                 double yaw_from, double yaw_to,
                                                                 const std::string& micro) const {
  TurnRoomCheck c;
  const auto hit = TurnSweep(p, yaw_from, yaw_to);
  if (!hit) return c;
  c.blocked = true;
  c.move_to = TurnRoomTarget(p, yaw_from, yaw_to);
  log->Emit(t, "turn_room")
      .Add("from", Xyz(p))
      .Add("to", c.move_to ? Xyz(*c.move_to) : std::string("none"))
      .Add("unknown_at", Xyz(*hit))
      .Add("turn_deg", WrapAngle(yaw_to - yaw_from) * 180.0 / M_PI)
      .Add("micro", micro);
  return c;
}

bool SupervisorContext::FrontIsEscapeBeforePlan() const {
  return !micros.empty() && micros.front().name == "escape" && micros.size() > 1 &&
         micros[1].kind == MicroKind::kPlanTo;
}

int SupervisorContext::TrajectorySegment(SimTimeNs t) const {
  return traj ? traj->SegmentAt(NsToSeconds(t - micro_t0)) : 0;
}

void SupervisorContext::ClearTrajectory() {
  traj.reset();
  traj_path.clear();
  traj_cst.clear();
  governor_t = -1;
  governor_stall_s = 0.0;
  governor_released = false;
  governor_released_all = false;
  governor_release_segment = -1;
  knot_turn_segment = -1;
  knot_turn_hit.reset();
  look_at.reset();
  keep_out_at.reset();
  step_back_to.reset();
  clearance_low = false;
}

bool SupervisorContext::MapKeepsUnknown() const { return KeepsUnknown(*grid, opt); }

double SupervisorContext::StopDistance() const {
  return opt.speed_max_mps * opt.speed_max_mps / (2.0 * opt.brake_decel_mps2);
}

double SupervisorContext::UnknownClearance() const { return checker->required_clearance() + StopDistance(); }

bool SupervisorContext::ClearOfUnknown(const Eigen::Vector3d& p) const {
  const double need = UnknownClearance();
  return grid->DistanceToUnknown(p, need + grid->resolution()) >= need;
}

namespace {

// How far above and below the body the cross-section reaches at most,
// metres: a cube. Farther, every unobserved ceiling and floor region within
// the margin would hold level flights (the forward camera sees 16.6 degrees
// above and below its axis).
constexpr double kSectionMarginUpDownMaxM = 0.1;

// The first point of the hull's cross-section at `q` (across the unit
// direction `d`) in an unknown cube, searched from the path outwards; see
// FreeDistanceAhead.
template <typename Counts>
std::optional<Eigen::Vector3d> SectionUnknownPoint(const mapping::VoxelGrid& grid, const Eigen::Vector3d& q,
                                                   const Eigen::Vector3d& d, double yaw_rad, double side_margin_m,
                                                   const Counts& counts) {
  const Eigen::Vector2d dh = d.head<2>();
  const Eigen::Vector2d u = dh.norm() > 1e-6 ? Eigen::Vector2d(dh.normalized())
                                             : Eigen::Vector2d(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector3d side(-u.y(), u.x(), 0.0);
  const Eigen::Vector3d body = VehicleBodySize();
  const double h = 0.5 * grid.resolution();
  const double half_w = 0.5 * body.y() + side_margin_m;
  // Above and below by the margin too, up to a cube (a crate's top, a pipe
  // overhead); strictly inside that height: a cube that only touches its top
  // or bottom face is not in the way.
  const double half_z = 0.5 * body.z() + std::min(side_margin_m, kSectionMarginUpDownMaxM) - 1e-3;
  const int nw = static_cast<int>(std::ceil(half_w / h));
  const int nz = std::max(1, static_cast<int>(std::ceil(half_z / h)));
  for (int w = 0; w <= 2 * nw; ++w) {
    const int iw = (w % 2 == 0) ? w / 2 : -(w + 1) / 2;  // 0, -1, 1, -2, 2, ...
    for (int iz = -nz; iz <= nz; ++iz) {
      const Eigen::Vector3d p = q + side * (half_w * iw / nw) + Eigen::Vector3d(0, 0, half_z * iz / nz);
      if (grid.StateAt(p) == mapping::CellState::kUnknown && counts(p)) return p;
    }
  }
  return std::nullopt;
}

}  // namespace

double SupervisorContext::FreeDistanceAhead(SimTimeNs t, double look_m, double side_margin_m,
                                            Eigen::Vector3d* blocking, bool seen_only) const {
  const auto counts = [this, seen_only](const Eigen::Vector3d& p) { return !seen_only || SeenInRecentViews(p); };
  if (!traj) return std::numeric_limits<double>::infinity();
  const auto& knots = traj->Knots();
  const double skip = opt.vehicle_radius_m;
  const double h = 0.5 * grid->resolution();
  const Eigen::Vector3d origin = traj_path.empty() ? last_ref.p_W : traj_path.front().p;
  Eigen::Vector3d a = last_ref.p_W;
  double yaw_a = last_ref.yaw_rad;
  double s0 = 0.0;
  for (size_t i = static_cast<size_t>(TrajectorySegment(t)) + 1; i < knots.size() && s0 <= look_m; ++i) {
    const Eigen::Vector3d b = knots[i];
    const double len = (b - a).norm();
    const int seg = static_cast<int>(i) - 1;
    const double yaw_b = traj->Sample(traj->SegmentStartTime(seg) + traj->SegmentDuration(seg)).yaw_rad;
    // A turn on the spot (not the one where the trajectory began, which the
    // plan checked): the vehicle stops before it when the turn would sweep
    // unknown space.
    if (!seen_only && len < 1e-3 && (b - origin).norm() >= 1e-3) {
      if (auto u = TurnSweep(b, yaw_a, yaw_b)) {
        if (blocking) *blocking = *u;
        return s0;
      }
    }
    yaw_a = yaw_b;
    const Eigen::Vector3d dir = len > 1e-9 ? Eigen::Vector3d((b - a) / len) : Eigen::Vector3d::Zero();
    const int n = std::max(1, static_cast<int>(std::ceil(len / h)));
    for (int k = 1; k <= n && len > 1e-9; ++k) {
      const double s = s0 + len * k / n;
      if (s > look_m) break;
      const Eigen::Vector3d q = a + (b - a) * (static_cast<double>(k) / n);
      if ((q - origin).norm() < skip) continue;  // the hull's sphere where the trajectory began
      if (auto u = SectionUnknownPoint(*grid, q, dir, last_ref.yaw_rad, side_margin_m, counts)) {
        if (blocking) *blocking = *u;
        return std::max(0.0, s - skip);
      }
    }
    s0 += len;
    a = b;
  }
  return std::numeric_limits<double>::infinity();
}

namespace {

// The stereo rig the options describe.
StereoViewOptions RigView(const PlanSupervisorOptions& o) {
  StereoViewOptions v;
  v.half_hfov_rad = o.camera_half_hfov_rad;
  v.half_vfov_rad = o.camera_half_vfov_rad;
  v.baseline_m = o.stereo_baseline_m;
  v.min_range_m = o.stereo_min_range_m;
  v.max_range_m = o.stereo_max_range_m;
  return v;
}

}  // namespace

bool SupervisorContext::InCameraViewFrom(const Transform& T_W_B, const Eigen::Vector3d& p) const {
  return InStereoView(T_W_B, p, RigView(opt));
}

void SupervisorContext::NoteView() {
  recent_views.push_back(State().T_W_B);
  while (static_cast<int>(recent_views.size()) > kViewFrames) recent_views.pop_front();
}

bool SupervisorContext::SeenInRecentViews(const Eigen::Vector3d& p) const {
  const StereoViewOptions v = RigView(opt);
  int n = 0;
  for (const Transform& T : recent_views)
    if (InStereoView(T, p, v) && ++n >= kSeenFrames) return true;
  return false;
}

std::optional<Eigen::Vector3d> SupervisorContext::StepBackTarget(const Eigen::Vector3d& p, double yaw,
                                                                const Eigen::Vector3d& q) const {
  const Eigen::Vector3d back = -Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  const int n = static_cast<int>(std::round(kStepBackMaxM / kStepBackStepM));
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d c = p + back * (kStepBackStepM * i);
    if (!InCameraViewFrom(PoseFromYaw(c, yaw), q)) continue;
    if (bounds.Contains(c) && checker->StateValid(c) && BackOffSweepClear(p, c, yaw)) return c;
    return std::nullopt;  // farther back only crosses the same refusal
  }
  return std::nullopt;
}

std::vector<Eigen::Vector3d> SupervisorContext::KeepOutCandidates(const Eigen::Vector3d& q,
                                                                  const Eigen::Vector3d& goal) const {
  const double r = grid->resolution();
  const double near_goal = checker->required_clearance() + r;
  const Eigen::Vector3d c = grid->CubeCenter(grid->CubeIndex(q));
  const int n = static_cast<int>(std::round(kKeepOutRadiusM / r));
  std::vector<Eigen::Vector3d> out;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        const Eigen::Vector3d o(i, j, k);
        if (o.norm() > n + 1e-9) continue;
        const Eigen::Vector3d p = c + r * o;
        if (grid->StateAt(p) != mapping::CellState::kUnknown || map.IsKeptOut(p)) continue;
        if ((p - goal).norm() < near_goal) continue;
        out.push_back(p);
      }
  return out;
}

bool SupervisorContext::KeepOutLeavesRoom(const std::vector<Eigen::Vector3d>& cubes, const Eigen::Vector3d& p,
                                          double yaw) {
  const std::size_t before = map.NumKeptOut();
  for (const Eigen::Vector3d& c : cubes) map.KeepOut(c);
  const bool room = checker->StateValid(p) || BackOffTarget(p, yaw).has_value();
  map.DropKeptOutFrom(before);
  return room;
}

planning::ConstraintOptions SupervisorContext::SegmentConstraintOptions() const {
  planning::ConstraintOptions co;
  co.speed_min_mps = opt.speed_min_mps;
  co.speed_max_mps = opt.speed_max_mps;
  return co;
}

double SupervisorContext::TurnMarginAt(const Eigen::Vector3d& p) const {
  return planning::ConstraintFromDistance(std::max(0.0, map.DistanceToObstacle(p) - opt.vehicle_radius_m),
                                          SegmentConstraintOptions())
      .min_distance_m;
}

std::optional<Eigen::Vector3d> SupervisorContext::TurnSweep(const Eigen::Vector3d& p, double yaw_from,
                                                            double yaw_to) const {
  return TurnSweepUnknown(*grid, p, yaw_from, yaw_to, TurnMarginAt(p));
}

double SupervisorContext::SegmentMinDistance(SimTimeNs t) const {
  if (!traj || traj_cst.empty()) return -1.0;
  const size_t seg = std::min(static_cast<size_t>(TrajectorySegment(t)), traj_cst.size() - 1);
  return traj_cst[seg].min_distance_m;
}

}  // namespace asv::executive
