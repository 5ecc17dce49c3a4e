// The test set-up shared by the plan supervisor's reaction tests: an ideal
// vehicle (it is where its last reference put it, at the reference's
// velocity, plus a constant offset), a grid the test fills, and a flight (a
// MoveTo macro-action) stepped at 100 Hz with a 15 Hz perception callback.
// No simulator. Frames: world W, metres.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/executive/plan_supervisor.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::executive::reaction_tests {

class IdealVehicle final : public VehicleInterface {
 public:
  explicit IdealVehicle(const Eigen::Vector3d& p) { state_.T_W_B = PoseFromYaw(p, 0.0); }
  VehicleState State() const override { return state_; }
  Status SetMode(ControlMode m) override {
    state_.mode = m;
    return Status::Ok();
  }
  void SendReference(const Reference& r) override {
    // The brake stops where it is; every other mode tracks the reference.
    if (state_.mode == ControlMode::kBrake) {
      state_.v_W.setZero();
      return;
    }
    state_.T_W_B = PoseFromYaw(r.p_W + offset, r.yaw_rad);
    state_.v_W = r.v_W;
  }
  // A constant tracking error: the vehicle sits this far from its reference.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();

 private:
  VehicleState state_;
};

inline constexpr SimTimeNs kTick = 10'000'000;  // 100 Hz
inline constexpr SimTimeNs kFrame = 66'666'667;  // 15 Hz perception

inline const Aabb kBounds{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(8, 4, 3)};

inline mapping::VoxelGridOptions GridOptions(bool keeps_unknown) {
  mapping::VoxelGridOptions g;
  g.max_distance_m = 2.0;
  if (keeps_unknown) g.initial_state = mapping::CellState::kUnknown;
  return g;
}

// Marks every cube of the box [lo, hi] with state s.
inline void Fill(mapping::VoxelGrid* grid, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, mapping::CellState s) {
  std::vector<Eigen::Vector3d> pts;
  const double h = grid->resolution();
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += h)
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += h)
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += h) pts.emplace_back(x, y, z);
  grid->SetStates(pts, s);
}

// A start 0.30 m from a wall (the obstacle layer at x = 1.35) whose own cubes
// are unknown (a body that has not mapped its own space), the room on the
// start's side of the wall observed free; the goal lies 2 m along the wall.
inline const Eigen::Vector3d kHemmedInStart{1.0, 1.0, 1.0}, kHemmedInGoal{1.0, 3.0, 1.0};
inline void FillHemmedInBesideAWall(mapping::VoxelGrid* grid) {
  Fill(grid, {0.05, 0.05, 0.05}, {1.25, 3.95, 2.95}, mapping::CellState::kFree);
  Fill(grid, {1.35, 0.05, 0.05}, {1.35, 3.95, 2.95}, mapping::CellState::kObstacle);
  Fill(grid, {0.85, 0.85, 0.95}, {1.15, 1.15, 1.05}, mapping::CellState::kUnknown);
}

struct Flight {
  Flight(bool keeps_unknown, const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
         PlanSupervisorOptions o = {})
      : vehicle(start), grid(GridOptions(keeps_unknown)) {
    o.seed = 5;
    EXPECT_TRUE(vehicle.SetMode(ControlMode::kHover).ok());
    ps = std::make_unique<PlanSupervisor>(&grid, kBounds, &vehicle, &log, o);
    action.id = 1;
    action.kind = MacroKind::kMoveTo;
    action.goal = GoalKind::kGoTo;
    action.args.pose = Waypoint{goal, 0.0};
  }
  void Start() { ps->Start(t, action); }
  // Runs until `until` (or the macro-action's end); `each_frame` at 15 Hz.
  template <typename F>
  void Run(SimTimeNs until, F each_frame) {
    for (; t < until && !result; t += kTick) {
      if (t >= next_frame) {
        each_frame(t);
        ps->OnMapUpdated(t);
        next_frame += kFrame;
      }
      result = ps->Step(t);
    }
  }
  void Run(SimTimeNs until) {
    Run(until, [](SimTimeNs) {});
  }
  int Count(const std::string& type) const { return log.Count(type); }
  Eigen::Vector3d p() const { return vehicle.State().T_W_B.translation(); }

  IdealVehicle vehicle;
  mapping::VoxelGrid grid;
  EventLog log;
  std::unique_ptr<PlanSupervisor> ps;
  MacroAction action;
  SimTimeNs t = 0;
  SimTimeNs next_frame = 0;
  std::optional<MacroResult> result;
};

}  // namespace asv::executive::reaction_tests
