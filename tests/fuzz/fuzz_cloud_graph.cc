// Point-cloud file (.graph) of asv map build (mapping/map_io.h, ReadCloudFile),
// then the extent check every cloud goes through.
#include "asv/mapping/map_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = asv::fuzz::WriteInput(data, size, "cloud.graph");
  auto scans = asv::mapping::ReadCloudFile(path);
  if (scans.ok()) (void)asv::mapping::CheckCloudExtent(*scans, Eigen::Vector3d::Zero(), 0.1, "cloud", "--origin");
  return 0;
}
