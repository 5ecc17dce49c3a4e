// The margin a monitored flight keeps from unknown space above and below the
// hull (a crate's top, a pipe overhead: a forward camera sees them only from a
// distance, and a plain face may stay unknown), as beside it.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "asv/core/vehicle_body.h"
#include "reactions_test_fixture.h"

namespace asv::executive {
namespace {

using reaction_tests::Fill;
using reaction_tests::Flight;

// The gap between the body box at s's pose and the axis-aligned cube of
// centre c and edge res, metres (0 when they touch or overlap), over the
// box's points on a 5 cm lattice (corners and faces included): at most the
// lattice's half diagonal in the box's faces (3.5 cm) more than the true gap.
double BoxGapToCube(const VehicleState& s, const Eigen::Vector3d& c, double res) {
  const Eigen::Vector3d half = 0.5 * VehicleBodySize();
  double gap = std::numeric_limits<double>::infinity();
  for (double x = -half.x(); x <= half.x() + 1e-9; x += 0.05)
    for (double y = -half.y(); y <= half.y() + 1e-9; y += 0.05)
      for (double z = -half.z(); z <= half.z() + 1e-9; z += 0.05) {
        const Eigen::Vector3d p = s.T_W_B * Eigen::Vector3d(x, y, z);
        const Eigen::Vector3d d = ((p - c).cwiseAbs() - Eigen::Vector3d::Constant(0.5 * res)).cwiseMax(0.0);
        gap = std::min(gap, d.norm());
      }
  return gap;
}

// A 0.3 x 0.3 m patch of unknown cubes resting on the hull's top (their lower
// faces at its height), over the straight line to the goal, in an otherwise
// observed-free room (nothing within the map's distance reach, so the
// segments' md is large). A section of the body's own height passes under it,
// touching it. The flight is held before it instead: until a let-go (there is
// none when the ladder of looks, step backs and keep-outs maps or avoids it)
// the body stays more than 5 cm from it (the section's 0.1 m above the body,
// less the lattice's error and the tracking's), and the flight arrives.
TEST(UnknownMargin, UnknownSpaceRightAboveTheHullHoldsTheFlight) {
  Flight f(true, {1, 2, 1}, {6, 2, 1});
  Fill(&f.grid, {0.05, 0.05, 0.05}, {7.95, 3.95, 2.95}, mapping::CellState::kFree);
  const Eigen::Vector3d lo(3.35, 1.85, 1.15), hi(3.65, 2.15, 1.15);
  Fill(&f.grid, lo, hi, mapping::CellState::kUnknown);
  f.Start();
  const double res = f.grid.resolution();
  double min_gap = std::numeric_limits<double>::infinity();
  f.Run(SecondsToNs(150), [&](SimTimeNs) {
    if (f.Count("unknown_stall") > 0) return;
    for (double x = lo.x(); x <= hi.x() + 1e-9; x += res)
      for (double y = lo.y(); y <= hi.y() + 1e-9; y += res)
        if (f.grid.StateAt({x, y, lo.z()}) == mapping::CellState::kUnknown)
          min_gap = std::min(min_gap, BoxGapToCube(f.vehicle.State(), {x, y, lo.z()}, res));
  });
  ASSERT_TRUE(f.result.has_value());
  EXPECT_EQ(f.result->status, MacroStatus::kSucceeded) << f.result->message;
  EXPECT_GE(f.Count("unknown_ahead"), 1) << "held and looked at";
  EXPECT_GT(min_gap, 0.05);
}

}  // namespace
}  // namespace asv::executive
