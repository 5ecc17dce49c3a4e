// EuRoC ground truth / trajectory data.csv (datasets/euroc.h, ReadEurocGroundTruth;
// also the eval traj --format euroc reader).
#include "asv/datasets/euroc.h"
#include "asv/datasets/trajectory.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = asv::fuzz::WriteInput(data, size, "data.csv");
  (void)asv::datasets::ReadEurocGroundTruth(path);
  (void)asv::datasets::ReadTrajectory(path, asv::datasets::TrajectoryFormat::kEuroc);
  return 0;
}
