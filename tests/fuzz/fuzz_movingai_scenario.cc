// Moving AI .3dscen (planning/supercover.h, LoadMovingAiScenario).
#include "asv/planning/supercover.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::planning::LoadMovingAiScenario(asv::fuzz::WriteInput(data, size, "map.3dscen"));
  return 0;
}
