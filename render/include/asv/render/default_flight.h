// A default inspection flight through a scenario, for `asv render` without a
// trajectory file and for the vision engineers' drift measurements.
//
// The flight is a closed loop at one altitude, repeated for the duration: an
// ellipse around the middle of the bounds pulled into shape by an elastic band
// (smoothing + a spring to the ellipse + repulsion from every object that
// crosses the flight altitude) until it keeps `margin_m` from every object,
// then sampled at constant speed with a C1 (Catmull-Rom) curve. The body looks
// along the direction of travel (yaw from the curve's tangent, roll = pitch =
// 0), so the forward camera sees the walls and obstacles ahead.
#pragma once

#include <utility>
#include <vector>

#include "asv/core/pose.h"
#include "asv/core/scenario.h"
#include "asv/core/status.h"
#include "asv/core/time.h"

namespace asv::render {

struct FlightOptions {
  double duration_s = 60.0;
  double rate_hz = 15.0;  // samples per second (the camera rate)
  // Minimum distance from the body centre to every object, metres (checked on
  // every sample; the vehicle's half width is 0.25 m).
  double margin_m = 0.4;
  // <= 0: the scenario's speed_max_mps or 3 % of the smaller horizontal extent
  // of the bounds per second, whichever is larger (0.3 m/s in a 4 m room,
  // 3 m/s over a 100 m plant).
  double speed_mps = 0.0;
  Status Validate() const;
};

struct FlightSample {
  SimTimeNs t = 0;
  Transform T_W_B = Transform::Identity();
};

// Fails (kFailed) when no loop keeping the margin inside the bounds is found.
Result<std::vector<FlightSample>> DefaultFlight(const Scenario& scenario, const FlightOptions& options);

// The brief's shape: duration and rate only, the other options at defaults.
Result<std::vector<std::pair<SimTimeNs, Transform>>> DefaultFlight(const Scenario& scenario, double duration_s,
                                                                   double rate_hz);

}  // namespace asv::render
