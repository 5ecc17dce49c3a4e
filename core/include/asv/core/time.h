// Simulated time: an integer count of nanoseconds since the start of a run.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace asv {

using SimTimeNs = std::int64_t;

constexpr SimTimeNs kNsPerSecond = 1'000'000'000;

// The largest time in seconds a SimTimeNs holds (2^63 ns, about 292 years);
// parsers check times against it (FitsSimTime) and refuse larger ones.
constexpr double kMaxSimTimeNsAsSeconds = 9.223372036854775e9;

// True when `s` is finite and |s| fits the nanosecond clock.
inline bool FitsSimTime(double s) { return std::isfinite(s) && std::abs(s) < kMaxSimTimeNsAsSeconds; }

inline double NsToSeconds(SimTimeNs t) { return static_cast<double>(t) * 1e-9; }
// Rounds to the nearest nanosecond. Saturates at the int64 range (NaN gives 0):
// callers check user times with FitsSimTime first; this only keeps an
// unchecked value from being undefined behaviour.
inline SimTimeNs SecondsToNs(double s) {
  if (std::isnan(s)) return 0;
  if (!FitsSimTime(s)) return s > 0 ? std::numeric_limits<SimTimeNs>::max() : std::numeric_limits<SimTimeNs>::min();
  return static_cast<SimTimeNs>(std::llround(s * 1e9));
}

}  // namespace asv
