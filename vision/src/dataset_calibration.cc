#include "asv/vision/dataset_calibration.h"

#include <string>

namespace asv::vision {

Result<CameraCalibration> FromDatasetCalibration(const datasets::CameraCalibration& c, std::string_view what) {
  const std::string w(what);
  CameraCalibration v;
  v.fx = c.camera.fx;
  v.fy = c.camera.fy;
  v.cx = c.camera.cx;
  v.cy = c.camera.cy;
  v.width = c.camera.width;
  v.height = c.camera.height;
  v.T_B_S = c.T_B_S;
  if (c.distortion_model == "radial-tangential") {
    if (c.distortion.size() < 4 || c.distortion.size() > 5) {
      return Status::InvalidInput(w + ": radial-tangential needs 4 coefficients, got " +
                                  std::to_string(c.distortion.size()));
    }
    if (c.distortion.size() == 5 && c.distortion[4] != 0.0) {
      return Status::InvalidInput(w + ": k3 distortion is not supported");
    }
    for (int i = 0; i < 4; ++i) v.distortion[i] = c.distortion[i];
  } else if (c.distortion_model != "none") {
    return Status::InvalidInput(w + ": distortion model '" + c.distortion_model + "' is not supported");
  }
  const Status s = v.Validate();
  if (!s.ok()) return Status::InvalidInput(w + ": " + s.message());
  return v;
}

}  // namespace asv::vision
