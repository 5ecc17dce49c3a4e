// A recorded stereo sequence, the common result of the EuRoC and KITTI readers.
// Images are not loaded here: frames carry file paths and
// LoadGrayImage / LoadDepthImage read them on demand, so replay can skip and
// count a single missing or unreadable frame.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/core/time.h"

namespace cv {
class Mat;
}

namespace asv::datasets {

// One camera of a recorded rig, as EuRoC's sensor.yaml describes it.
struct CameraCalibration {
  // Intrinsics (fu = fx, fv = fy, cu = cx, cv = cy, pixels) and resolution.
  PinholeCamera camera;
  // "radial-tangential" (k1, k2, p1, p2[, k3], OpenCV order), "equidistant"
  // (k1..k4) or "none" (already rectified images, e.g. KITTI).
  std::string distortion_model = "none";
  std::vector<double> distortion;
  // Sensor (camera) frame S in the body frame B: p_B = T_B_S * p_S.
  Transform T_B_S = Transform::Identity();
  double rate_hz = 0.0;
  std::string sensor_type = "camera";
  std::string comment;
};

// A stereo frame: left and right images taken at the same time stamp.
struct StereoFrame {
  SimTimeNs t_ns = 0;
  std::filesystem::path left;
  std::filesystem::path right;
};

// A body pose at a time stamp: T_W_B maps body points into the world frame.
struct PoseStamped {
  SimTimeNs t_ns = 0;
  Transform T_W_B = Transform::Identity();
};

// A metric depth image of the left camera (EuRoC depth0: 16-bit millimetre PNG).
struct DepthFrame {
  SimTimeNs t_ns = 0;
  std::filesystem::path path;
};

struct StereoSequence {
  std::string format;          // "euroc" or "kitti"
  std::filesystem::path root;  // the folder the reader was given
  CameraCalibration cam0;      // left
  CameraCalibration cam1;      // right
  // True when the images are already rectified (KITTI); EuRoC images are raw.
  bool rectified = false;
  // Frames in time order; only time stamps present in both cameras.
  std::vector<StereoFrame> frames;
  // Left or right images whose time stamp has no partner in the other camera.
  int unmatched_left = 0;
  int unmatched_right = 0;
  // Ground truth body poses in time order (empty when the sequence has none).
  std::vector<PoseStamped> ground_truth;
  std::vector<DepthFrame> depth;
  // True when the reader had no time stamps and assumed them (KITTI without
  // times.txt: 10 Hz from t = 0, the benchmark's camera rate).
  bool times_assumed = false;

  // Baseline of the rig, metres: |t| of T_C0_C1 = T_B_S(cam0)^-1 * T_B_S(cam1).
  double BaselineM() const;
};

// Reads an 8-bit grayscale image (colour images are converted). NotFound when the
// file does not exist, IoError when it cannot be decoded; both name the path.
Status LoadGrayImage(const std::filesystem::path& path, cv::Mat* gray8);

// Reads a 16-bit millimetre depth PNG into a CV_32F image in metres; 0 stays 0
// (no depth).
Status LoadDepthImage(const std::filesystem::path& path, cv::Mat* depth_m_f32);

}  // namespace asv::datasets
