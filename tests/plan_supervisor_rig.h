// Test rig for the plan supervisor alone (no perception): indoor-test1's
// simulated vehicle hovering at a start pose, an initially free voxel grid the
// test writes obstacles into, an event log and a supervisor flying one GoTo
// macro-action. Used by tests/executive_*_test.cc.
#pragma once

#include <memory>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/core/scenario_catalog.h"
#include "asv/executive/events.h"
#include "asv/executive/plan_supervisor.h"
#include "asv/mapping/voxel_grid.h"
#include "asv/sim/sim_vehicle.h"

namespace asv::testing {

struct PlanSupervisorRig {
  // Start and goal: world frame, metres, yaw 0. Seeds: the simulator's
  // disturbances 3, the planner 5.
  PlanSupervisorRig(const Eigen::Vector3d& start, const Eigen::Vector3d& goal)
      : scenario(*ResolveScenario("indoor-test1")),
        vehicle(&scenario, DefaultSimOptions(), PoseFromYaw(start, 0.0), false),
        grid(mapping::VoxelGridOptions{}) {
    executive::PlanSupervisorOptions popt;
    popt.seed = 5;
    ps = std::make_unique<executive::PlanSupervisor>(&grid, scenario.bounds, &vehicle, &log, popt);
    action.id = 1;
    action.kind = executive::MacroKind::kMoveTo;
    action.goal = executive::GoalKind::kGoTo;
    action.args.pose = Waypoint{goal, 0.0};
    ps->Start(0, action);
  }

  static sim::SimOptions DefaultSimOptions() {
    sim::SimOptions o;
    o.disturbances.seed = 3;
    return o;
  }

  Scenario scenario;
  sim::SimVehicle vehicle;
  mapping::VoxelGrid grid;
  executive::EventLog log;
  std::unique_ptr<executive::PlanSupervisor> ps;
  executive::MacroAction action;
};

}  // namespace asv::testing
