#include <limits>

#include <gtest/gtest.h>

#include "asv/sim/sim_vehicle.h"

namespace asv::sim {
namespace {

TEST(DisturbanceOptions, ValidateRejectsANegativeStdAndANonPositiveCorrelationTime) {
  DisturbanceOptions d;
  EXPECT_TRUE(d.Validate().ok());
  d.position_noise_m = -0.01;
  EXPECT_EQ(d.Validate().code(), StatusCode::kInvalidInput);
  d = DisturbanceOptions{};
  d.wind_tau_s = 0.0;
  EXPECT_FALSE(d.Validate().ok());
  d = DisturbanceOptions{};
  d.velocity_noise_mps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(d.Validate().ok());
  // SimOptions checks its disturbances.
  SimOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.disturbances.wind_sigma_N = -1.0;
  EXPECT_EQ(o.Validate().code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace asv::sim
