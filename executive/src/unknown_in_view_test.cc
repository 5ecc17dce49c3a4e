// The speed bound before unknown space the camera has seen or can be brought
// to see: held there past its look, the flight keeps those cubes out and is
// planned around them, or steps back to see space beside the body, instead
// of letting the bound go; a let-go of space the camera cannot see still
// holds before space it has seen. Ideal vehicle and a grid set up by the
// test (reactions_test_fixture.h): the test's grid never maps what a look
// faces, as a face too plain for the stereo matcher.
#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "asv/core/vehicle_body.h"
#include "reactions_test_fixture.h"
#include "stereo_view.h"
#include "supervisor_context.h"

namespace asv::executive {
namespace {

using reaction_tests::Fill;
using reaction_tests::Flight;

// Whether the event `e` has the boolean field `key` set.
bool Flag(const Event& e, const std::string& key) {
  const EventValue* v = e.Find(key);
  return v && std::holds_alternative<bool>(*v) && std::get<bool>(*v);
}

// A number field of the event (NaN when absent).
double Number(const Event& e, const std::string& key) {
  const EventValue* v = e.Find(key);
  return v != nullptr && std::holds_alternative<double>(*v) ? std::get<double>(*v) : std::nan("");
}

int CountSeenLetGos(const Flight& f) {
  int n = 0;
  for (const auto& e : f.log.events()) n += e.type == "unknown_stall" && Flag(e, "seen");
  return n;
}

// Whether the body's box at the vehicle's pose overlaps the cube of centre c
// by more than a millimetre (separating axes: the world's and the body's
// horizontal axes and z; the body only yaws).
bool BodyOverlapsCube(const Flight& f, const Eigen::Vector3d& c, double res) {
  const Transform T = f.vehicle.State().T_W_B;
  const Eigen::Vector3d d = c - T.translation();
  const Eigen::Vector3d half = 0.5 * VehicleBodySize();
  const Eigen::Vector3d ex = T.rotation().col(0), ey = T.rotation().col(1);
  const double h = 0.5 * res - 1e-3, co = std::abs(ex.x()), si = std::abs(ex.y());
  return std::abs(d.z()) < h + half.z() && std::abs(d.x()) < h + half.x() * co + half.y() * si &&
         std::abs(d.y()) < h + half.x() * si + half.y() * co && std::abs(d.dot(ex)) < half.x() + h * (co + si) &&
         std::abs(d.dot(ey)) < half.y() + h * (co + si);
}

TEST(StereoView, CoversWhatBothCamerasSeeFromTheirNearestRangeOn) {
  const StereoViewOptions o;
  const Transform T = PoseFromYaw(Eigen::Vector3d(1, 2, 1), M_PI / 2);  // facing +y
  EXPECT_TRUE(InStereoView(T, {1, 3, 1}, o));
  EXPECT_FALSE(InStereoView(T, {1, 1, 1}, o));    // behind
  EXPECT_FALSE(InStereoView(T, {1, 2.2, 1}, o));  // nearer than min_range_m
  EXPECT_FALSE(InStereoView(T, {1, 3, 1.4}, o));  // above the vertical view (0.4 at 1 m: 21.8 deg)
  EXPECT_TRUE(InStereoView(T, {1, 3, 1.25}, o));  // 14 deg above the axis
  // At 1 m the left camera sees 0.466 m to each side, the right one (0.11 m
  // to the left camera's right, i.e. towards +x here) from 0.356 m to its
  // left: a point 0.4 m to the left is seen by the left camera only.
  EXPECT_FALSE(InStereoView(T, {0.6, 3, 1}, o));
  EXPECT_TRUE(InStereoView(T, {0.7, 3, 1}, o));
}

// A plain column on the straight line to the goal: a block of unknown cubes
// (0.3 m square, floor to ceiling of the flight's band) in an otherwise
// observed-free room, which no look maps. The flight is held before it,
// looks, keeps its cubes out and flies around it: the body never overlaps a
// cube of the block, and the bound is never let go for space it has seen.
TEST(UnknownInView, APlainColumnHeldInViewIsKeptOutAndFlownAround) {
  Flight f(true, {1, 2, 1}, {6, 2, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  const Eigen::Vector3d lo(3.05, 1.85, 0.45), hi(3.35, 2.15, 1.55);
  Fill(&f.grid, lo, hi, mapping::CellState::kUnknown);
  f.Start();
  bool overlapped = false;
  const double res = f.grid.resolution();
  f.Run(SecondsToNs(200), [&](SimTimeNs) {
    for (double x = lo.x(); x <= hi.x() + 1e-9; x += res)
      for (double y = lo.y(); y <= hi.y() + 1e-9; y += res)
        for (double z = lo.z(); z <= hi.z() + 1e-9; z += res)
          overlapped = overlapped || BodyOverlapsCube(f, {x, y, z}, res);
  });
  EXPECT_GE(f.Count("unknown_keep_out"), 1);
  EXPECT_EQ(CountSeenLetGos(f), 0);
  EXPECT_FALSE(overlapped) << "the flight entered the column";
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
}

// A strip of unknown cubes beside the body at the start (0.35 m to its left,
// the camera has never had it in view), with the room behind observed free:
// held by it, the vehicle steps straight back until the strip is in view
// (unknown_step_back) instead of letting the bound go. Mapped free from
// there (as the stereo would), the flight goes on with no let-go; left
// unknown, it is kept out and flown around. The body never enters it
// while it is unknown.
TEST(UnknownInView, UnknownBesideTheBodyIsSeenFromAStepBack) {
  for (const bool mapped_from_step_back : {true, false}) {
    Flight f(true, {1.5, 2, 1}, {6, 2, 1});
    Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
    const Eigen::Vector3d lo(1.85, 2.35, 0.95), hi(2.15, 2.35, 1.05);
    Fill(&f.grid, lo, hi, mapping::CellState::kUnknown);
    f.Start();
    bool entered_unknown = false, mapped = false;
    const double res = f.grid.resolution();
    f.Run(SecondsToNs(200), [&](SimTimeNs) {
      if (mapped_from_step_back && !mapped && f.Count("unknown_step_back") > 0 && f.Count("micro_start") > 0 &&
          f.vehicle.State().v_W.norm() < 1e-3) {
        Fill(&f.grid, lo, hi, mapping::CellState::kFree);
        mapped = true;
      }
      if (mapped) return;
      for (double x = lo.x(); x <= hi.x() + 1e-9; x += res)
        entered_unknown = entered_unknown || BodyOverlapsCube(f, {x, lo.y(), lo.z()}, res) ||
                          BodyOverlapsCube(f, {x, hi.y(), hi.z()}, res);
    });
    EXPECT_GE(f.Count("unknown_step_back"), 1);
    EXPECT_EQ(f.Count("unknown_stall"), 0);
    EXPECT_EQ(f.Count("unknown_keep_out") > 0, !mapped_from_step_back);
    EXPECT_FALSE(entered_unknown);
    ASSERT_TRUE(f.result.has_value());
    EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  }
}

// Held by unknown space beside the body at close range, out of the view,
// that a look cannot show (the hold is of a turn on the spot whose sweep
// meets it, where the look's own turn would sweep it too, with no room to
// move out first), the vehicle steps straight back until it is in view
// (unknown_step_back) before anything else.
TEST(UnknownInView, ATurnsSweepNoLookCanShowIsSeenFromAStepBack) {
  // The first turn, towards the goal along the wall, sweeps the start's own
  // unknown cubes, and so would the look's; no room to move out of them
  // without entering unknown space.
  Flight f(true, reaction_tests::kHemmedInStart, reaction_tests::kHemmedInGoal);
  reaction_tests::FillHemmedInBesideAWall(&f.grid);
  f.Start();
  f.Run(SecondsToNs(60));
  std::string first;
  for (const auto& e : f.log.events())
    if (first.empty() && (e.type == "unknown_step_back" || e.type == "unknown_keep_out" || e.type == "unknown_stall"))
      first = e.type;
  EXPECT_EQ(first, "unknown_step_back");
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
}

// A let-go of unknown space out of the view (a strip beside the body at the
// start, with unknown space right behind it, so no step back shows it to the
// camera) still holds before unknown space in the view: a cube on the line
// 3.5 m on is kept out and flown around instead of entered.
TEST(UnknownInView, ALetGoOutOfViewStillHoldsBeforeUnknownSpaceInView) {
  Flight f(true, {1, 2, 1}, {6, 2, 1});
  Fill(&f.grid, {0.75, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  Fill(&f.grid, {1.35, 2.35, 0.95}, {1.75, 2.35, 1.05}, mapping::CellState::kUnknown);
  const Eigen::Vector3d cube(4.55, 2.05, 1.05);
  f.grid.SetState(cube, mapping::CellState::kUnknown);
  f.Start();
  bool entered = false;
  f.Run(SecondsToNs(200), [&](SimTimeNs) { entered = entered || BodyOverlapsCube(f, cube, f.grid.resolution()); });
  EXPECT_GE(f.Count("unknown_stall") - CountSeenLetGos(f), 1) << "the strip beside the start is let go";
  EXPECT_EQ(CountSeenLetGos(f), 0);
  // The let-go says what it let go: the translation east, held by the strip
  // on its left (north, at the body's height, within a metre).
  for (const auto& e : f.log.events()) {
    if (e.type != "unknown_stall") continue;
    const EventValue* hold = e.Find("hold");
    ASSERT_NE(hold, nullptr);
    EXPECT_EQ(std::get<std::string>(*hold), "translation");
    EXPECT_GT(Number(e, "bearing_deg"), 0.0);
    EXPECT_LT(Number(e, "bearing_deg"), 180.0);
    EXPECT_LT(std::abs(Number(e, "elevation_deg")), 15.0);
    EXPECT_LT(Number(e, "distance_m"), 1.0);
    break;
  }
  EXPECT_GE(f.Count("unknown_keep_out"), 1);
  EXPECT_FALSE(entered);
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
}

// While the camera measures nothing (an odometry drop-out, a blackout: the
// pose carried by the IMU), a flight held before unknown space neither looks
// nor lets go: the map takes in nothing, so a let-go would fly blind. Once
// the camera measures again the hold runs its usual course: the strip beside
// the start is let go and the flight arrives.
TEST(UnknownInView, AHoldWaitsForTheCameraInsteadOfLettingGoBlind) {
  Flight f(true, {1, 2, 1}, {6, 2, 1});
  Fill(&f.grid, {0.75, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  Fill(&f.grid, {1.35, 2.35, 0.95}, {1.75, 2.35, 1.05}, mapping::CellState::kUnknown);
  const Eigen::Vector3d start = f.p();
  f.Start();
  f.ps->SetVisionMeasuring(false);
  // Five times the let-go's 1.5 s hold.
  f.Run(SecondsToNs(7.5));
  EXPECT_EQ(f.Count("unknown_stall"), 0);
  EXPECT_EQ(f.Count("unknown_ahead"), 0) << "no look while the camera is blind";
  EXPECT_LT((f.p() - start).norm(), 0.05) << "held before the strip";
  f.ps->SetVisionMeasuring(true);
  f.Run(SecondsToNs(200));
  EXPECT_GE(f.Count("unknown_stall"), 1);
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
}

}  // namespace
}  // namespace asv::executive
