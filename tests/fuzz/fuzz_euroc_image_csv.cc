// EuRoC image list cam0/data.csv (datasets/euroc.h, ParseEurocImageCsv: the
// parser ReadEuroc runs on each list after reading the file).
#include "asv/datasets/euroc.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::datasets::ParseEurocImageCsv(asv::fuzz::AsText(data, size), "data.csv");
  return 0;
}
