// The speed bound before unknown space in the camera's view: held there
// after its look, the vehicle steps back before any let-go, and a let-go of
// unknown space out of the view still holds before unknown space in it.
// Ideal vehicle and a grid set up by the test (reactions_test_fixture.h).
#include <algorithm>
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

int CountInViewLetGos(const Flight& f) {
  int n = 0;
  for (const auto& e : f.log.events()) n += e.type == "unknown_stall" && Flag(e, "in_view");
  return n;
}

TEST(StereoView, CoversWhatBothCamerasSeeFromTheirNearestRangeOn) {
  const StereoViewOptions o;
  const Transform T = PoseFromYaw(Eigen::Vector3d(1, 2, 1), M_PI / 2);  // facing +y
  EXPECT_TRUE(InStereoView(T, {1, 3, 1}, o));
  EXPECT_FALSE(InStereoView(T, {1, 1, 1}, o));        // behind
  EXPECT_FALSE(InStereoView(T, {1, 2.2, 1}, o));      // nearer than min_range_m
  EXPECT_FALSE(InStereoView(T, {1, 3, 1.4}, o));      // above the vertical view (0.4 at 1 m: 21.8 deg)
  EXPECT_TRUE(InStereoView(T, {1, 3, 1.25}, o));      // 14 deg above the axis
  // At 1 m the left camera sees 0.466 m to each side, the right one (0.11 m
  // to the left camera's right, i.e. towards +x here) from 0.356 m to its
  // left: a point 0.4 m to the left is seen by the left camera only.
  EXPECT_FALSE(InStereoView(T, {0.6, 3, 1}, o));
  EXPECT_TRUE(InStereoView(T, {0.7, 3, 1}, o));
}

// A level flight towards a wall of unknown cubes across the room that no
// look maps (a face too plain to match, filling the view). Held before it,
// the vehicle looks, then steps back twice (unknown_in_view), each time
// planning again from farther; only then does the bound let go (of all
// unknown space: unknown_stall with in_view). The body's front never reaches
// the wall before that let-go.
TEST(UnknownInView, AHoldInTheCamerasViewStepsBackBeforeLettingGo) {
  Flight f(true, {1, 2, 1}, {6, 2, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  Fill(&f.grid, {3.05, 0.05, 0.05}, {3.05, 3.95, 2.95}, mapping::CellState::kUnknown);
  f.Start();
  const double front = 0.5 * VehicleBodySize().x();
  double max_x_before = 0.0, x_at_step = 0.0, min_x_after_step = 10.0;
  int steps_seen = 0;
  f.Run(SecondsToNs(200), [&](SimTimeNs) {
    const double x = f.p().x();
    if (CountInViewLetGos(f) == 0) max_x_before = std::max(max_x_before, x);
    if (f.Count("unknown_in_view") > steps_seen) {
      steps_seen = f.Count("unknown_in_view");
      if (steps_seen == 1) x_at_step = x;
    }
    if (steps_seen == 1) min_x_after_step = std::min(min_x_after_step, x);
  });
  EXPECT_EQ(f.Count("unknown_in_view"), 2);
  EXPECT_EQ(CountInViewLetGos(f), 1);
  EXPECT_LE(max_x_before + front, 3.0);
  // The step back is kStepBackM straight back (the room is observed free behind).
  EXPECT_NEAR(x_at_step - min_x_after_step, SupervisorContext::kStepBackM, 0.02);
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
}

// A strip of unknown cubes beside a level flight's line (out of the view
// once the vehicle faces its way again) and a cube on the line 1 m past it:
// the strip is looked at and let go (it cannot be seen from the line), but
// the let-go is for space out of the view only, so the vehicle is held again
// before the cube on the line, steps back from it, and enters it only once
// the bound has let go of unknown space in view as well.
TEST(UnknownInView, ALetGoOutOfViewStillHoldsBeforeUnknownSpaceInView) {
  Flight f(true, {1, 2, 1}, {6, 2, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  Fill(&f.grid, {3.05, 2.25, 0.95}, {3.45, 2.25, 1.05}, mapping::CellState::kUnknown);
  const Eigen::Vector3d cube(4.55, 2.05, 1.05);
  f.grid.SetState(cube, mapping::CellState::kUnknown);
  f.Start();
  bool entered_unheld = false;
  int out_of_view_let_gos = 0;
  f.Run(SecondsToNs(200), [&](SimTimeNs) {
    out_of_view_let_gos = f.Count("unknown_stall") - CountInViewLetGos(f);
    const Eigen::Vector3d b = f.vehicle.State().T_W_B.inverse() * cube;
    if ((b.cwiseAbs() - 0.5 * VehicleBodySize()).maxCoeff() < 0 && CountInViewLetGos(f) == 0) entered_unheld = true;
  });
  EXPECT_GE(out_of_view_let_gos, 1) << "the strip beside the line is let go";
  EXPECT_GE(f.Count("unknown_in_view"), 1);
  EXPECT_FALSE(entered_unheld);
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
}

}  // namespace
}  // namespace asv::executive
