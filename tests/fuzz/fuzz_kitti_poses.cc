// KITTI poses (3 x 4 per line; datasets/trajectory.h, ReadKittiPoses).
#include "asv/datasets/trajectory.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::datasets::ReadKittiPoses(asv::fuzz::WriteInput(data, size, "poses.txt"));
  return 0;
}
