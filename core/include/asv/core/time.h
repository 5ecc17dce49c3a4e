// Simulated time: an integer count of nanoseconds since the start of a run.
#pragma once

#include <cmath>
#include <cstdint>

namespace asv {

using SimTimeNs = std::int64_t;

constexpr SimTimeNs kNsPerSecond = 1'000'000'000;

inline double NsToSeconds(SimTimeNs t) { return static_cast<double>(t) * 1e-9; }
// Rounds to the nearest nanosecond.
inline SimTimeNs SecondsToNs(double s) { return static_cast<SimTimeNs>(std::llround(s * 1e9)); }

}  // namespace asv
