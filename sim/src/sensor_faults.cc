#include "asv/sim/sensor_faults.h"

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include <fmt/format.h>

namespace asv::sim {
namespace {

// A finite number filling the whole field, or nullopt.
std::optional<double> ParseNumber(std::string_view field) {
  if (field.empty()) return std::nullopt;
  const std::string s(field);
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

}  // namespace

Status SensorFault::Validate() const {
  if (!(start_s >= 0) || !std::isfinite(start_s)) return Status::InvalidInput("fault start time must be >= 0 s");
  if (!(duration_s > 0) || !std::isfinite(duration_s)) return Status::InvalidInput("fault duration must be > 0 s");
  return Status::Ok();
}

std::string_view SensorFaultName(SensorFaultKind kind) {
  switch (kind) {
    case SensorFaultKind::kCameraBlackout: return "blackout";
  }
  return "unknown";
}

Result<SensorFault> ParseSensorFault(std::string_view text, double run_limit_s) {
  const std::string shown(text);
  const auto bad = [&shown](const std::string& why) {
    return Status::InvalidInput("'" + shown + "': " + why + " (expected blackout:T:D, seconds)");
  };
  const size_t c1 = text.find(':');
  const std::string_view kind = text.substr(0, c1);
  if (kind != "blackout") return bad("unknown fault kind '" + std::string(kind) + "'");
  if (c1 == std::string_view::npos) return bad("missing start time T and duration D");
  const std::string_view rest = text.substr(c1 + 1);
  const size_t c2 = rest.find(':');
  if (c2 == std::string_view::npos) return bad("missing duration D");
  const std::string_view t_field = rest.substr(0, c2), d_field = rest.substr(c2 + 1);
  if (d_field.find(':') != std::string_view::npos) return bad("too many fields");
  const auto T = ParseNumber(t_field);
  if (!T) return bad("start time '" + std::string(t_field) + "' is not a number");
  const auto D = ParseNumber(d_field);
  if (!D) return bad("duration '" + std::string(d_field) + "' is not a number");
  SensorFault f;
  f.kind = SensorFaultKind::kCameraBlackout;
  f.start_s = *T;
  f.duration_s = *D;
  if (Status s = f.Validate(); !s.ok()) return bad(s.message());
  if (!(f.start_s < run_limit_s)) {
    return bad(fmt::format("start time {} s is not before the end of the run at {} s (it would never happen)",
                           f.start_s, run_limit_s));
  }
  if (f.duration_s > run_limit_s) {
    return bad(fmt::format("duration {} s is longer than the run's limit of {} s", f.duration_s, run_limit_s));
  }
  return f;
}

bool CameraBlackedOut(const std::vector<SensorFault>& faults, SimTimeNs t) {
  for (const SensorFault& f : faults) {
    if (f.kind == SensorFaultKind::kCameraBlackout && f.Active(t)) return true;
  }
  return false;
}

}  // namespace asv::sim
