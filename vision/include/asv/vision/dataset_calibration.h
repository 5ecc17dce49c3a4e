// A data set's camera calibration (datasets/sequence.h: EuRoC sensor.yaml,
// KITTI calib.txt) as the rectifier's CameraCalibration (rectification.h).
#pragma once

#include <string_view>

#include "asv/core/status.h"
#include "asv/datasets/sequence.h"
#include "asv/vision/rectification.h"

namespace asv::vision {

// Intrinsics, resolution and T_B_S copied; distortion: "none" (all zero) or
// "radial-tangential" with k1, k2, p1, p2 (a fifth coefficient k3 only when 0).
// InvalidInput naming `what` (e.g. the file) for another model, another number
// of coefficients, or a calibration that fails CameraCalibration::Validate().
Result<CameraCalibration> FromDatasetCalibration(const datasets::CameraCalibration& c, std::string_view what);

}  // namespace asv::vision
