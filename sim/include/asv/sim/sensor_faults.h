// Injected sensor faults of a simulated run. A camera blackout makes both
// camera images black (all zero, of the normal size and type: the frame
// arrives, it shows nothing) from simulated time start_s for duration_s
// seconds, [start_s, start_s + duration_s). Several faults may overlap.
// Command-line form: "blackout:T:D" (seconds).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "asv/core/status.h"
#include "asv/core/time.h"

namespace asv::sim {

enum class SensorFaultKind { kCameraBlackout };

struct SensorFault {
  SensorFaultKind kind = SensorFaultKind::kCameraBlackout;
  double start_s = 0.0;     // simulated seconds, >= 0
  double duration_s = 0.0;  // > 0
  Status Validate() const;
  SimTimeNs start_ns() const { return SecondsToNs(start_s); }
  SimTimeNs end_ns() const { return SecondsToNs(start_s + duration_s); }
  bool Active(SimTimeNs t) const { return t >= start_ns() && t < end_ns(); }
};

// "blackout" for kCameraBlackout.
std::string_view SensorFaultName(SensorFaultKind kind);

// Parses "blackout:T:D" for a run of at most `run_limit_s` simulated seconds
// (> 0). InvalidInput names what is wrong: unknown kind, missing or non-numeric
// (or non-finite) field, T < 0, D <= 0, T >= run_limit_s (the fault would never
// happen), D > run_limit_s (longer than the run; a blackout to the end of the
// run is any D that reaches it).
Result<SensorFault> ParseSensorFault(std::string_view text, double run_limit_s);

// True when any camera blackout covers time t.
bool CameraBlackedOut(const std::vector<SensorFault>& faults, SimTimeNs t);

}  // namespace asv::sim
