// EuRoC camera sensor.yaml (datasets/euroc.h, ReadEurocCameraYaml).
#include "asv/datasets/euroc.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::datasets::ReadEurocCameraYaml(asv::fuzz::WriteInput(data, size, "sensor.yaml"));
  return 0;
}
