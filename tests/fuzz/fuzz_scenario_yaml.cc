// Scenario YAML (core/scenario.h): any text gives a scenario or an error status.
#include "asv/core/scenario.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::ParseScenario(std::string(asv::fuzz::AsText(data, size)), "fuzz.yaml");
  return 0;
}
