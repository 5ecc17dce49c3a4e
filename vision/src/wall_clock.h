// The wall clock the vision steps time themselves with (their *_ms timings:
// measurements, never inputs to a computation).
#pragma once

#include <chrono>

namespace asv::vision::internal {

using Clock = std::chrono::steady_clock;

// Milliseconds of wall clock since t0.
inline double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace asv::vision::internal
