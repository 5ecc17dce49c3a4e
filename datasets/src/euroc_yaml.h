// EuRoC sensor.yaml and file helpers shared by the camera (euroc.cc) and IMU
// (euroc_imu.cc) readers. Errors name the file and, where known, the line.
#pragma once

#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "asv/core/pose.h"
#include "asv/core/status.h"

namespace asv::datasets::internal {

// "<file>:<line>: <message>" from a yaml-cpp mark (no line when unknown).
Status YamlError(const std::filesystem::path& file, const YAML::Mark& mark, const std::string& message);
// The scalar under `key`; an error when missing or not a scalar.
Status ReadScalar(const std::filesystem::path& file, const YAML::Node& parent, const std::string& key,
                  std::string* out);
// T_BS (rows: 4, cols: 4, data: 16 numbers row-major), checked rigid.
Result<Transform> ReadTbs(const std::filesystem::path& file, const YAML::Node& root);
// The `data:` list of a T_BS block: 16 numbers row-major, one matrix row a line
// (continuation lines indented to the list's opening bracket).
std::string TbsData(const Transform& T_B_S);

}  // namespace asv::datasets::internal
