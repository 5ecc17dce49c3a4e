// Moving AI .3dmap (planning/supercover.h, LoadMovingAiMap).
#include "asv/planning/supercover.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::planning::LoadMovingAiMap(asv::fuzz::WriteInput(data, size, "map.3dmap"));
  return 0;
}
