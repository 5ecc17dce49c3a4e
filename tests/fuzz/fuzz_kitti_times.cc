// KITTI odometry times.txt, read through ReadKittiOdometry on a sequence with a
// valid calib.txt and empty image folders (datasets/kitti.h).
#include "asv/datasets/kitti.h"
#include "fuzz_input.h"

namespace {
const char kCalib[] =
    "P0: 718.856 0 607.1928 0 0 718.856 185.2157 0 0 0 1 0\n"
    "P1: 718.856 0 607.1928 -386.1448 0 718.856 185.2157 0 0 0 1 0\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using asv::fuzz::WriteInput;
  static const bool once = [] {
    WriteInput(reinterpret_cast<const std::uint8_t*>(kCalib), sizeof(kCalib) - 1, "seq/calib.txt");
    std::filesystem::create_directories(asv::fuzz::WorkDir() / "seq" / "image_0");
    std::filesystem::create_directories(asv::fuzz::WorkDir() / "seq" / "image_1");
    return true;
  }();
  (void)once;
  WriteInput(data, size, "seq/times.txt");
  (void)asv::datasets::ReadKittiOdometry(asv::fuzz::WorkDir() / "seq", {});
  return 0;
}
