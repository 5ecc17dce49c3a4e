#include "asv/planning/validity.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "asv/core/random.h"
#include "asv/planning/supercover.h"
#include "test_worlds.h"

namespace asv::planning {
namespace {

using testing::Box;
using testing::BoxWorld;
using V = Eigen::Vector3d;

ValidityOptions Opts() {
  ValidityOptions o;
  o.vehicle_radius_m = 0.367;
  o.min_distance_free_flight_m = 0.10;
  o.min_distance_approach_m = 0.05;
  return o;
}

TEST(ClearanceValidityChecker, RequiredClearanceIsTheBoundingSphereAndTheModeDistance) {
  ValidityOptions o = Opts();
  EXPECT_NEAR(o.RequiredClearance(), 0.467, 1e-12);
  o.mode = OperativeMode::kApproach;
  EXPECT_NEAR(o.RequiredClearance(), 0.417, 1e-12);
  // The default sphere bounds the ducted fan: a disc 0.50 m across, 0.20 m tall.
  EXPECT_GE(ValidityOptions{}.vehicle_radius_m, std::hypot(0.25, 0.10) - 1e-3);
}

TEST(ClearanceValidityChecker, StatesCloserThanTheClearanceOrOutsideTheBoundsAreInvalid) {
  BoxWorld world(Box(0, 0, 0, 10, 10, 10));
  world.AddBox(V(4, 4, 0), V(6, 6, 10));
  ClearanceValidityChecker c(&world, world.Bounds(), Opts());
  EXPECT_FALSE(c.StateValid(V(5, 5, 5)));         // inside
  EXPECT_FALSE(c.StateValid(V(3.6, 5, 5)));       // 0.4 m < 0.467 m
  EXPECT_TRUE(c.StateValid(V(3.5, 5, 5)));        // 0.5 m
  EXPECT_NEAR(c.Clearance(V(3.5, 5, 5)), 0.033, 1e-9);
  EXPECT_FALSE(c.StateValid(V(-0.1, 5, 5)));      // outside the search space
  // The approach mode keeps a smaller distance: 0.44 m is fine there.
  ValidityOptions a = Opts();
  a.mode = OperativeMode::kApproach;
  ClearanceValidityChecker ca(&world, world.Bounds(), a);
  EXPECT_TRUE(ca.StateValid(V(3.56, 5, 5)));
  EXPECT_FALSE(c.StateValid(V(3.56, 5, 5)));
}

TEST(ClearanceValidityChecker, MotionThroughAThinWallIsInvalidAtCubeResolution) {
  BoxWorld world(Box(0, 0, 0, 10, 10, 10));
  world.AddBox(V(5.0, 0, 0), V(5.02, 10, 10));  // 2 cm wall, thinner than a cube
  ClearanceValidityChecker c(&world, world.Bounds(), Opts());
  EXPECT_TRUE(c.StateValid(V(1, 5, 5)));
  EXPECT_TRUE(c.StateValid(V(9, 5, 5)));
  EXPECT_FALSE(c.MotionValid(V(1, 5, 5), V(9, 5, 5)));
  EXPECT_TRUE(c.MotionValid(V(1, 5, 5), V(4, 5, 5)));
}

TEST(ClearanceValidityChecker, PitchLimitRejectsSteepSegments) {
  BoxWorld world(Box(0, 0, 0, 10, 10, 10));
  ValidityOptions o = Opts();
  o.max_pitch_rad = 30.0 * std::numbers::pi / 180.0;
  ClearanceValidityChecker c(&world, world.Bounds(), o);
  EXPECT_TRUE(c.MotionValid(V(1, 1, 1), V(3, 1, 2)));    // 26.6 degrees
  EXPECT_FALSE(c.MotionValid(V(1, 1, 1), V(2, 1, 2)));   // 45 degrees
  EXPECT_FALSE(c.MotionValid(V(2, 1, 2), V(1, 1, 1)));   // descending counts too
  EXPECT_NEAR(SegmentPitch(V(0, 0, 0), V(1, 0, 1)), std::numbers::pi / 4, 1e-12);
}

TEST(ClearanceValidityChecker, UnknownSpaceIsForbiddenOnlyByOption) {
  BoxWorld world(Box(0, 0, 0, 10, 10, 10));
  world.SetUnknown(V(4, 0, 0), V(6, 10, 10));
  ValidityOptions o = Opts();
  ClearanceValidityChecker allow(&world, world.Bounds(), o);
  o.unknown = UnknownPolicy::kForbid;
  ClearanceValidityChecker forbid(&world, world.Bounds(), o);
  EXPECT_TRUE(allow.StateValid(V(5, 5, 5)));
  EXPECT_FALSE(forbid.StateValid(V(5, 5, 5)));
  EXPECT_FALSE(forbid.StateValid(V(3.8, 5, 5)));  // the sphere reaches into it
  EXPECT_TRUE(allow.MotionValid(V(1, 5, 5), V(9, 5, 5)));
  EXPECT_FALSE(forbid.MotionValid(V(1, 5, 5), V(9, 5, 5)));
}

TEST(ClearanceValidityChecker, SteepSegmentsIntoUnknownSpaceAreInvalid) {
  BoxWorld world(Box(0, 0, 0, 10, 10, 10));
  world.SetUnknown(V(0, 0, 5), V(10, 10, 10));  // nothing above 5 m has been seen
  ValidityOptions o = Opts();
  o.max_pitch_unknown_rad = 10.0 * std::numbers::pi / 180.0;
  ClearanceValidityChecker c(&world, world.Bounds(), o);
  EXPECT_FALSE(c.MotionValid(V(1, 1, 4), V(2, 1, 6)));      // 63 degrees up into it
  EXPECT_FALSE(c.MotionValid(V(2, 1, 6), V(1, 1, 4)));      // and down out of it
  EXPECT_TRUE(c.MotionValid(V(1, 1, 1), V(2, 1, 3)));       // as steep, in observed space
  EXPECT_TRUE(c.MotionValid(V(1, 1, 4.8), V(7, 1, 5.6)));   // 7.6 degrees into it
  // The centre line stays 0.05 m below the unknown space; the body's top enters it.
  EXPECT_FALSE(c.MotionValid(V(1, 1, 4.0), V(1.2, 1, 4.95)));
  o.unknown_probe_half_height_m = 0.0;
  ClearanceValidityChecker centre_only(&world, world.Bounds(), o);
  EXPECT_TRUE(centre_only.MotionValid(V(1, 1, 4.0), V(1.2, 1, 4.95)));
  // Off by default.
  ClearanceValidityChecker off(&world, world.Bounds(), Opts());
  EXPECT_TRUE(off.MotionValid(V(1, 1, 4), V(2, 1, 6)));
}

// An object seen only from the side: the top of the box [3, 4] x [3, 4] x [0, 1]
// was never observed (unknown). A steep descent that lowers the body (reach
// 0.354 m, bottom 0.10 m below the centre) onto it or to within the mode's
// distance (0.10 m) of it is refused; one that stops above that or passes beside it, a steep descent away from unknown space above,
// a shallow descent the camera watches and a climb are not.
TEST(ClearanceValidityChecker, SteepDescentsOntoUnknownSpaceAreInvalid) {
  BoxWorld world(Box(0, 0, 0, 10, 10, 10));
  world.SetUnknown(V(3, 3, 0), V(4, 4, 1));
  ValidityOptions o = Opts();
  o.max_descent_unknown_rad = 10.0 * std::numbers::pi / 180.0;
  ClearanceValidityChecker c(&world, world.Bounds(), o);
  EXPECT_FALSE(c.MotionValid(V(3.5, 3.5, 2.5), V(3.5, 3.5, 1.05)));  // bottom ends 0.05 m inside
  EXPECT_FALSE(c.MotionValid(V(3.5, 3.5, 2.5), V(3.5, 3.5, 1.15)));  // 0.05 m above: inside md
  EXPECT_TRUE(c.MotionValid(V(3.5, 3.5, 2.5), V(3.5, 3.5, 1.25)));   // 0.15 m above
  EXPECT_FALSE(c.MotionValid(V(4.3, 3.5, 2.0), V(4.3, 3.5, 0.5)));   // reach 0.05 m over its side
  EXPECT_TRUE(c.MotionValid(V(4.4, 3.5, 2.0), V(4.4, 3.5, 0.5)));    // 0.05 m beside it
  EXPECT_FALSE(c.MotionValid(V(2.2, 3.5, 1.5), V(4.8, 3.5, 0.7)));   // 17 degrees, into it
  EXPECT_TRUE(c.MotionValid(V(3.5, 3.5, 1.05), V(3.5, 3.5, 2.5)));   // the climb out of it
  EXPECT_TRUE(c.MotionValid(V(1.0, 3.5, 1.1), V(9.0, 3.5, 0.8)));    // 2 degrees: watched
  // Unknown space above a descent is left behind: only the lower half counts.
  BoxWorld above(Box(0, 0, 0, 10, 10, 10));
  above.SetUnknown(V(0, 0, 3), V(10, 10, 10));
  ClearanceValidityChecker c_above(&above, above.Bounds(), o);
  EXPECT_TRUE(c_above.MotionValid(V(2, 2, 2.95), V(2, 2, 1.0)));
  // Off by default.
  ClearanceValidityChecker off(&world, world.Bounds(), Opts());
  EXPECT_TRUE(off.MotionValid(V(3.5, 3.5, 2.5), V(3.5, 3.5, 1.05)));
}

TEST(YawChange, IsTheWrappedHeadingDifference) {
  EXPECT_NEAR(YawChange(V(0, 0, 0), V(1, 0, 0), V(1, 1, 0)), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(YawChange(V(0, 0, 0), V(1, 0, 0), V(0, 0.001, 0)), std::numbers::pi - 0.001, 1e-6);
  EXPECT_NEAR(YawChange(V(0, 0, 0), V(0, 0, 1), V(1, 0, 1)), 0.0, 1e-12);  // vertical: no heading
}

// Brute force: voxel (i, j, k) is met by the segment when the closed cube
// intersects it (slab test with closed intervals).
bool CubeMeetsSegment(const Eigen::Vector3i& v, const V& a, const V& b) {
  double t0 = 0.0, t1 = 1.0;
  for (int ax = 0; ax < 3; ++ax) {
    const double lo = v[ax], hi = v[ax] + 1.0, d = b[ax] - a[ax];
    if (std::abs(d) < 1e-15) {
      if (a[ax] < lo - 1e-9 || a[ax] > hi + 1e-9) return false;
      continue;
    }
    double ta = (lo - a[ax]) / d, tb = (hi - a[ax]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 + 1e-9;
}

TEST(Supercover, MatchesBruteForceOnRandomAndGridAlignedSegments) {
  RandomStream rng(42);
  for (int trial = 0; trial < 300; ++trial) {
    V a, b;
    if (trial % 3 == 0) {
      // Between voxel centres: the benchmark's moves, exercising edge and corner touches.
      a = V(rng.UniformInt(0, 5), rng.UniformInt(0, 5), rng.UniformInt(0, 5)) + V::Constant(0.5);
      b = V(rng.UniformInt(0, 5), rng.UniformInt(0, 5), rng.UniformInt(0, 5)) + V::Constant(0.5);
    } else {
      a = V(rng.Uniform(0, 6), rng.Uniform(0, 6), rng.Uniform(0, 6));
      b = V(rng.Uniform(0, 6), rng.Uniform(0, 6), rng.Uniform(0, 6));
    }
    const auto cells = SupercoverVoxels(a, b);
    int expected = 0;
    for (int i = -1; i <= 6; ++i) {
      for (int j = -1; j <= 6; ++j) {
        for (int k = -1; k <= 6; ++k) {
          const Eigen::Vector3i v(i, j, k);
          const bool meets = CubeMeetsSegment(v, a, b);
          expected += meets;
          const bool listed = std::find(cells.begin(), cells.end(), v) != cells.end();
          ASSERT_EQ(meets, listed) << "trial " << trial << " voxel " << v.transpose();
        }
      }
    }
    EXPECT_EQ(static_cast<int>(cells.size()), expected);
  }
}

TEST(SupercoverValidityChecker, DiagonalMovesMayNotCutCorners) {
  OccupancyVoxels vox(4, 4, 4);
  SupercoverValidityChecker c(&vox);
  const V a(0.5, 0.5, 0.5), b(1.5, 1.5, 0.5), d(1.5, 1.5, 1.5);
  EXPECT_TRUE(c.MotionValid(a, b));
  vox.SetBlocked(1, 0, 0, true);  // a corner voxel of the move's bounding box
  EXPECT_FALSE(c.MotionValid(a, b));
  vox.SetBlocked(1, 0, 0, false);
  vox.SetBlocked(0, 1, 1, true);  // for the 3D diagonal every voxel of the 2x2x2 box counts
  EXPECT_FALSE(c.MotionValid(a, d));
  EXPECT_TRUE(c.MotionValid(a, b));
  EXPECT_FALSE(c.StateValid(V(0.5, 1.5, 1.5)));
  EXPECT_FALSE(c.StateValid(V(-0.5, 0.5, 0.5)));  // outside the map
}

}  // namespace
}  // namespace asv::planning
