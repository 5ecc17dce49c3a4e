#include "asv/core/vehicle_interface.h"

namespace asv {

std::string_view ControlModeName(ControlMode mode) {
  switch (mode) {
    case ControlMode::kLanded: return "landed";
    case ControlMode::kTakeOff: return "take_off";
    case ControlMode::kHover: return "hover";
    case ControlMode::kFreeFlight: return "free_flight";
    case ControlMode::kApproach: return "approach";
    case ControlMode::kDocked: return "docked";
    case ControlMode::kSlide: return "slide";
    case ControlMode::kUndock: return "undock";
    case ControlMode::kBrake: return "brake";
    case ControlMode::kTeleop: return "teleop";
    case ControlMode::kLand: return "land";
  }
  return "unknown";
}

}  // namespace asv
