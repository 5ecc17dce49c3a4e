// EuRoC image list cam0/data.csv, read through ReadEuroc on a sequence whose
// other files are valid (datasets/euroc.h).
#include "asv/datasets/euroc.h"
#include "fuzz_input.h"

namespace {
const char kSensorYaml[] =
    "sensor_type: camera\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
    "rate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\nintrinsics: [458, 457, 367, 248]\n"
    "distortion_model: radial-tangential\ndistortion_coefficients: [0, 0, 0, 0]\n";
const char kCsv[] = "#timestamp [ns],filename\n1,1.png\n2,2.png\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using asv::fuzz::WriteInput;
  static const bool once = [] {
    WriteInput(reinterpret_cast<const std::uint8_t*>(kSensorYaml), sizeof(kSensorYaml) - 1, "seq/mav0/cam0/sensor.yaml");
    WriteInput(reinterpret_cast<const std::uint8_t*>(kSensorYaml), sizeof(kSensorYaml) - 1, "seq/mav0/cam1/sensor.yaml");
    WriteInput(reinterpret_cast<const std::uint8_t*>(kCsv), sizeof(kCsv) - 1, "seq/mav0/cam1/data.csv");
    return true;
  }();
  (void)once;
  WriteInput(data, size, "seq/mav0/cam0/data.csv");
  (void)asv::datasets::ReadEuroc(asv::fuzz::WorkDir() / "seq");
  return 0;
}
