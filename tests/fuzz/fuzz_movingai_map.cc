// Moving AI .3dmap (planning/supercover.h, ParseMovingAiMap: the parser
// LoadMovingAiMap runs on the opened file).
#include <sstream>

#include "asv/planning/supercover.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(asv::fuzz::AsText(data, size))};
  (void)asv::planning::ParseMovingAiMap(in, "map.3dmap");
  return 0;
}
