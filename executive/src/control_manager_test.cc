#include "asv/executive/control_manager.h"

#include <set>

#include <gtest/gtest.h>

namespace asv::executive {
namespace {

using M = ControlMode;

constexpr M kAll[] = {M::kLanded, M::kTakeOff, M::kHover, M::kFreeFlight, M::kApproach, M::kDocked,
                      M::kSlide,  M::kUndock,  M::kBrake, M::kTeleop,     M::kLand};

// Guard inputs that satisfy the guard of the edge from -> to (the vehicle at
// rest, at the right height, near or in contact with the surface as needed).
GuardInput Satisfying(M from, M to) {
  GuardInput in;
  in.state.mode = from;
  in.height_above_ground_m = 1.0;
  in.surface_distance_m = 1.0;
  if (to == M::kDocked && from == M::kApproach) in.surface_distance_m = 0.5;
  if (to == M::kSlide) {
    in.state.in_contact = true;
    in.state.contact_force_W = Eigen::Vector3d(5, 0, 0);
    in.surface_distance_m = 0.0;
  }
  if (to == M::kLanded) in.height_above_ground_m = 0.01;
  return in;
}

// Acceptance 3, allowed half: every edge of the automaton is taken when its
// guard holds.
TEST(ControlManager, EveryEdgeIsAllowedWhenItsGuardHolds) {
  const auto edges = ControlManager::Edges();
  EXPECT_EQ(edges.size(), 32u);
  for (const auto& [from, to] : edges) {
    ControlManager cm({}, from);
    const Status st = cm.Switch(to, Satisfying(from, to));
    EXPECT_TRUE(st.ok()) << ControlModeName(from) << " -> " << ControlModeName(to) << ": " << st.message();
    EXPECT_EQ(cm.mode(), to);
  }
}

// Acceptance 3, refused half: every pair that is not an edge is refused with a
// reason and leaves the mode unchanged; staying is always allowed.
TEST(ControlManager, EveryNonEdgeIsRefusedWithAReason) {
  int refused = 0;
  for (M from : kAll) {
    for (M to : kAll) {
      ControlManager cm({}, from);
      const Status st = cm.Switch(to, Satisfying(from, to));
      if (from == to) {
        EXPECT_TRUE(st.ok());
      } else if (!ControlManager::IsEdge(from, to)) {
        ++refused;
        EXPECT_FALSE(st.ok()) << ControlModeName(from) << " -> " << ControlModeName(to);
        EXPECT_NE(st.message().find("is not a transition"), std::string::npos) << st.message();
        EXPECT_EQ(cm.mode(), from);
      }
    }
  }
  EXPECT_EQ(refused, 11 * 10 - 32);
}

Status Try(M from, M to, GuardInput in) {
  ControlManager cm({}, from);
  const Status st = cm.Switch(to, in);
  if (!st.ok()) {
    EXPECT_EQ(cm.mode(), from);
  }
  return st;
}

// Acceptance 3, guards: every guarded edge is refused when its guard fails,
// with the failing quantity in the message.
TEST(ControlManager, DockingNeedsApproachCloseAndSlow) {
  GuardInput in = Satisfying(M::kApproach, M::kDocked);
  EXPECT_TRUE(Try(M::kApproach, M::kDocked, in).ok());
  in.surface_distance_m = 0.8;  // dock_max_distance 0.60
  Status st = Try(M::kApproach, M::kDocked, in);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("surface at 0.800 m"), std::string::npos) << st.message();
  in.surface_distance_m = 0.5;
  in.state.v_W = Eigen::Vector3d(0.1, 0, 0);  // dock_max_speed 0.05
  st = Try(M::kApproach, M::kDocked, in);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("speed 0.100"), std::string::npos) << st.message();
  // Not from free flight or hover even when close and slow.
  EXPECT_FALSE(Try(M::kFreeFlight, M::kDocked, Satisfying(M::kApproach, M::kDocked)).ok());
  EXPECT_FALSE(Try(M::kHover, M::kDocked, Satisfying(M::kApproach, M::kDocked)).ok());
}

TEST(ControlManager, SlideNeedsContactAndForce) {
  GuardInput in = Satisfying(M::kDocked, M::kSlide);
  in.state.in_contact = false;
  EXPECT_NE(Try(M::kDocked, M::kSlide, in).message().find("not in contact"), std::string::npos);
  in.state.in_contact = true;
  in.state.contact_force_W = Eigen::Vector3d(0.5, 0, 0);  // slide_min_force 1 N
  EXPECT_NE(Try(M::kDocked, M::kSlide, in).message().find("contact force"), std::string::npos);
  // Slide -> docked only when slow.
  GuardInput fast = Satisfying(M::kSlide, M::kDocked);
  fast.state.v_W = Eigen::Vector3d(0, 0.2, 0);
  EXPECT_FALSE(Try(M::kSlide, M::kDocked, fast).ok());
}

TEST(ControlManager, UndockEndsFreeOfTheSurface) {
  for (M to : {M::kApproach, M::kHover}) {
    GuardInput in = Satisfying(M::kUndock, to);
    in.state.in_contact = true;
    EXPECT_NE(Try(M::kUndock, to, in).message().find("still in contact"), std::string::npos);
    in.state.in_contact = false;
    in.surface_distance_m = 0.01;  // undock_min_distance 0.05
    EXPECT_NE(Try(M::kUndock, to, in).message().find("surface at"), std::string::npos);
  }
}

TEST(ControlManager, TakeOffLandAndRestGuards) {
  GuardInput low = Satisfying(M::kTakeOff, M::kHover);
  low.height_above_ground_m = 0.1;  // takeoff_min_height 0.30
  EXPECT_NE(Try(M::kTakeOff, M::kHover, low).message().find("height"), std::string::npos);
  GuardInput high = Satisfying(M::kLand, M::kLanded);
  high.height_above_ground_m = 0.3;  // land_max_height 0.05
  EXPECT_FALSE(Try(M::kLand, M::kLanded, high).ok());
  GuardInput moving = Satisfying(M::kLand, M::kLanded);
  moving.state.v_W = Eigen::Vector3d(0, 0, -0.3);
  EXPECT_FALSE(Try(M::kLand, M::kLanded, moving).ok());
  GuardInput fast = Satisfying(M::kHover, M::kLand);
  fast.state.v_W = Eigen::Vector3d(0.3, 0, 0);  // hover_max_speed 0.10
  EXPECT_FALSE(Try(M::kHover, M::kLand, fast).ok());
  // Brake / teleop / take-off end in hover only at rest.
  for (M from : {M::kBrake, M::kTeleop, M::kTakeOff}) {
    GuardInput in = Satisfying(from, M::kHover);
    in.state.v_W = Eigen::Vector3d(0.3, 0, 0);
    EXPECT_FALSE(Try(from, M::kHover, in).ok()) << ControlModeName(from);
  }
  // Free flight -> approach only below the approach speed limit (0.20).
  GuardInput ff = Satisfying(M::kFreeFlight, M::kApproach);
  ff.state.v_W = Eigen::Vector3d(0.4, 0, 0);
  EXPECT_FALSE(Try(M::kFreeFlight, M::kApproach, ff).ok());
  // Approach -> free flight refused in contact.
  GuardInput touching = Satisfying(M::kApproach, M::kFreeFlight);
  touching.state.in_contact = true;
  EXPECT_FALSE(Try(M::kApproach, M::kFreeFlight, touching).ok());
}

TEST(ControlManager, InvariantsAndModeSpecs) {
  ControlManager cm({}, M::kFreeFlight);
  GuardInput in;
  in.state.v_W = Eigen::Vector3d(0.5, 0, 0);
  EXPECT_TRUE(cm.CheckInvariant(in).ok());
  in.state.v_W = Eigen::Vector3d(0.7, 0, 0);  // > 1.25 * 0.5
  EXPECT_FALSE(cm.CheckInvariant(in).ok());
  in.state.v_W.setZero();
  in.state.in_contact = true;
  EXPECT_NE(cm.CheckInvariant(in).message().find("unexpected contact"), std::string::npos);
  cm.Reset(M::kSlide);
  in.state.in_contact = false;
  EXPECT_NE(cm.CheckInvariant(in).message().find("contact lost"), std::string::npos);
  // Every mode states a tolerance and a speed limit; contact modes are the most precise.
  for (M m : kAll) EXPECT_GT(cm.Spec(m).tracking_tolerance_m, 0.0);
  EXPECT_LT(cm.Spec(M::kSlide).tracking_tolerance_m, cm.Spec(M::kFreeFlight).tracking_tolerance_m);
  EXPECT_DOUBLE_EQ(cm.Spec(M::kFreeFlight).speed_limit_mps, 0.5);
}

}  // namespace
}  // namespace asv::executive
