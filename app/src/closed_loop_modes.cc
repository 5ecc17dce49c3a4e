// The spellings of the closed loop's perception and pose modes (closed_loop.h),
// parsed once where `asv run` reads its flags.
#include <string>

#include "closed_loop.h"

namespace asv::app {

std::string_view PerceptionModeName(PerceptionMode m) {
  switch (m) {
    case PerceptionMode::kOracle: return "oracle";
    case PerceptionMode::kVision: return "vision";
  }
  return "?";
}

std::string_view PoseModeName(PoseMode m) {
  switch (m) {
    case PoseMode::kMocap: return "mocap";
    case PoseMode::kVo: return "vo";
  }
  return "?";
}

Result<PerceptionMode> ParsePerceptionMode(std::string_view text) {
  if (text == "oracle") return PerceptionMode::kOracle;
  if (text == "vision") return PerceptionMode::kVision;
  return Status::InvalidInput("--perception must be vision or oracle, got '" + std::string(text) + "'");
}

Result<PoseMode> ParsePoseMode(std::string_view text) {
  if (text == "mocap") return PoseMode::kMocap;
  if (text == "vo") return PoseMode::kVo;
  return Status::InvalidInput("--pose must be vo or mocap, got '" + std::string(text) + "'");
}

}  // namespace asv::app
