// Stereo calibration from chessboard pairs (OpenCV), as in OpenCV's stereo_calib
// sample: corners with sub-pixel refinement, each camera calibrated alone with a
// fixed aspect ratio, then the stereo extrinsics with the intrinsics fixed.
// Results are written as EuRoC-style sensor.yaml files (body frame = cam0).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "asv/core/status.h"
#include "asv/vision/rectification.h"

namespace asv::vision {

struct ChessboardOptions {
  int inner_corners_x = 9;    // inner corners per row (board width W)
  int inner_corners_y = 6;    // inner corners per column (board height H)
  double square_size_m = 0.025;
  // cv::calibrateCamera with CALIB_FIX_ASPECT_RATIO (fx = fy) as the OpenCV
  // sample does; radial-tangential k1 k2 p1 p2 (k3 fixed at 0, the EuRoC model).
  bool fix_aspect_ratio = true;
  Status Validate() const;
};

struct StereoCalibrationResult {
  StereoCalibration calibration;  // cam0 T_B_S = identity, cam1 T_B_S = T_C0_C1
  double rms_left_px = 0.0;       // cv::calibrateCamera RMS reprojection error
  double rms_right_px = 0.0;
  double rms_stereo_px = 0.0;     // cv::stereoCalibrate RMS over both images
  int pairs_used = 0;             // pairs where the board was found in both images
  std::vector<std::string> pairs_rejected;  // left image of each pair without the board
};

// Reads OpenCV's stereo_calib.xml image list (<imagelist> of alternating left /
// right paths, relative to the xml's folder). NotFound / InvalidInput name the file.
Result<std::vector<std::pair<std::filesystem::path, std::filesystem::path>>> ReadStereoImageList(
    const std::filesystem::path& xml);

// Calibrates from image pairs. InvalidInput names the file when an image cannot be
// read, sizes differ, or the board is found in fewer than 3 pairs.
Result<StereoCalibrationResult> CalibrateStereo(
    const std::vector<std::pair<std::filesystem::path, std::filesystem::path>>& pairs,
    const ChessboardOptions& options);

// The content of a EuRoC sensor.yaml (%YAML:1.0, T_BS, resolution, intrinsics,
// radial-tangential distortion) for one camera.
std::string EurocSensorYaml(const CameraCalibration& cam, const std::string& comment,
                            double rate_hz = 20.0);

}  // namespace asv::vision
