// EuRoC ASL ("MAV") sequence writer and reader.
//
// Layout (as in the EuRoC MAV data set, ETH Zurich ASL):
//   <dir>/mav0/cam0|cam1/data/<t_ns>.png   8-bit grayscale images
//   <dir>/mav0/cam0|cam1/data.csv          #timestamp [ns],filename
//   <dir>/mav0/cam0|cam1/sensor.yaml       %YAML:1.0 sensor file: sensor_type,
//       comment, T_BS (4x4: rows, cols, data row-major), rate_hz, resolution,
//       camera_model, intrinsics [fu, fv, cu, cv], distortion_model,
//       distortion_coefficients
//   <dir>/mav0/state_groundtruth_estimate0/data.csv   #timestamp, p_RS_R_x [m], ...,
//       q_RS_w [], q_RS_x [], ..., v_RS_R_x [m s^-1], ..., b_w_RS_S_x [rad s^-1], ...,
//       b_a_RS_S_x [m s^-2], ...   (R = world W, S = body B)
//   <dir>/mav0/depth0/data/<t_ns>.png      16-bit depth of cam0, millimetres (0 = none)
//   <dir>/mav0/depth0/data.csv, sensor.yaml (same camera as cam0)
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/core/time.h"
#include "asv/datasets/sequence.h"

namespace cv {
class Mat;
}

namespace asv::datasets {

// Writes a rendered stereo sequence in the EuRoC layout. Frames must come in
// strictly increasing time. Images go to disk as they are added; the csv files
// and the ground truth are written by Finish() (each through WriteFileAtomic).
// For all-or-nothing output, give a StagedDirectory's path as `dir` and commit
// it after Finish().
class EurocWriter {
 public:
  // Creates dir/mav0/{cam0,cam1}/data and writes both sensor.yaml files: the
  // rig's intrinsics with zero radial-tangential distortion, T_BS of cam0 =
  // rig.T_B_C0, of cam1 = rig.T_B_C1(). `rate_hz` is the nominal frame rate.
  static Result<EurocWriter> Create(const std::filesystem::path& dir, const StereoRig& rig,
                                    double rate_hz);

  EurocWriter(EurocWriter&&) noexcept;
  EurocWriter& operator=(EurocWriter&&) noexcept;
  ~EurocWriter();

  // Adds one frame at time t (ns). left/right: CV_8UC1 of the rig's size.
  // depth_m_f32: CV_32FC1 metres of the left camera, or empty for no depth0
  // (the first frame decides whether the sequence has depth; later frames must
  // agree). Depth is stored as round(1000 * z) millimetres, saturated to
  // [0, 65535]; non-finite or non-positive depth becomes 0 (no depth).
  // T_W_B: true body pose at t.
  Status Add(SimTimeNs t, const cv::Mat& left_gray8, const cv::Mat& right_gray8,
             const cv::Mat& depth_m_f32, const Transform& T_W_B);

  // Writes the data.csv files and state_groundtruth_estimate0/data.csv
  // (velocities by finite differences of the positions, biases zero).
  Status Finish();

  int frames() const;

 private:
  struct State;
  explicit EurocWriter(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

// Writes one EuRoC sensor.yaml (the %YAML:1.0 format above) for a camera.
Status WriteEurocCameraYaml(const std::filesystem::path& path, const CameraCalibration& cam);

// Reads a EuRoC camera sensor.yaml (with or without the "%YAML:1.0" directive).
// Errors name the file and, where known, the line. Reads the file (at most 1 GiB)
// and parses it with ParseEurocCameraYaml.
Result<CameraCalibration> ReadEurocCameraYaml(const std::filesystem::path& path);
// The same from the file's text; `path` names the file in messages.
Result<CameraCalibration> ParseEurocCameraYaml(std::string_view text, const std::filesystem::path& path);

// One line of an image list (mav0/<camera>/data.csv).
struct EurocImageEntry {
  SimTimeNs t_ns = 0;     // time stamp, ns, >= 0
  std::string file_name;  // a bare file name in the list's data/ folder (no folders, not "." or "..")
  int line = 0;           // 1-based line in the csv
};
// Parses an image list's text ("#timestamp [ns],filename" lines; '#' lines are
// comments). Time stamps must strictly increase. Errors are "<csv>:<line>: ...";
// `csv` only names the file. ReadEuroc reads each list and parses it with this.
Result<std::vector<EurocImageEntry>> ParseEurocImageCsv(std::string_view text, const std::filesystem::path& csv);

// Reads a EuRoC sequence. `dir` is the folder holding mav0/, or mav0/ itself.
// Needs cam0 and cam1 (data.csv and sensor.yaml). Ground truth is taken from
// state_groundtruth_estimate0/data.csv when present, else from vicon0/data.csv
// or, in TUM-VI's EuRoC-like layout, mocap0/data.csv (marker pose, moved to the
// body with that folder's sensor.yaml T_BS when it has one); leica0 gives
// positions only and is not used. depth0 is read when present. Left and right frames are matched by equal
// time stamps. A malformed csv line is an error naming file and line.
Result<StereoSequence> ReadEuroc(const std::filesystem::path& dir);

// Reads EuRoC ground truth (state_groundtruth_estimate0/data.csv format:
// timestamp ns, p_RS_R xyz, q_RS wxyz, then any further columns).
Result<std::vector<PoseStamped>> ReadEurocGroundTruth(const std::filesystem::path& csv);

}  // namespace asv::datasets
