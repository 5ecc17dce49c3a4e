// TUM trajectory (t x y z qx qy qz qw; datasets/trajectory.h, ReadTumTrajectory).
#include "asv/datasets/trajectory.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::datasets::ReadTumTrajectory(asv::fuzz::WriteInput(data, size, "traj.tum"));
  return 0;
}
