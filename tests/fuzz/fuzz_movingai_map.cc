// Moving AI .3dmap (planning/supercover.h, ParseMovingAiMap: the parser
// LoadMovingAiMap runs on the opened file), with a voxel limit of 2^21 instead
// of the files' 2^28. Parsing and the limit check are the same code; a header
// that passed the 2^28 limit would allocate and zero up to 256 MB for each
// input (the fuzzer finds such headers within seconds), which is what the
// run would spend its time on. The benchmark map in the seeds (105 x 132 x 105,
// 1.46e6 voxels) is within 2^21; the 2^28 limit itself is unit-tested
// (planning/src/supercover_io_test.cc).
#include <sstream>

#include "asv/planning/supercover.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::int64_t kFuzzMaxVoxels = std::int64_t{1} << 21;
  std::istringstream in{std::string(asv::fuzz::AsText(data, size))};
  (void)asv::planning::ParseMovingAiMap(in, "map.3dmap", kFuzzMaxVoxels);
  return 0;
}
