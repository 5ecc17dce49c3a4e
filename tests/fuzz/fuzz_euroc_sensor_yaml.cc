// EuRoC camera sensor.yaml (datasets/euroc.h, ParseEurocCameraYaml: the parser
// ReadEurocCameraYaml runs after reading the file).
#include "asv/datasets/euroc.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::datasets::ParseEurocCameraYaml(asv::fuzz::AsText(data, size), "sensor.yaml");
  return 0;
}
