// KITTI odometry calib.txt (datasets/kitti.h, ReadKittiCalibration).
#include "asv/datasets/kitti.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::datasets::ReadKittiCalibration(asv::fuzz::WriteInput(data, size, "calib.txt"));
  return 0;
}
