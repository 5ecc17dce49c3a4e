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
// A sensor.yaml's T_BS block, as EuRoC writes it: its comment line, then rows: 4,
// cols: 4 and data: 16 numbers row-major, one matrix row a line (continuation
// lines indented to the list's opening bracket); ends with a newline.
std::string TbsBlock(const Transform& T_B_S);

}  // namespace asv::datasets::internal
