// Stereo calibration from chessboard pairs (OpenCV calib3d), after OpenCV's
// stereo_calib sample; EuRoC-style sensor.yaml output.
#include "asv/vision/calibration.h"

#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace asv::vision {

namespace fs = std::filesystem;

Status ChessboardOptions::Validate() const {
  if (inner_corners_x < 2 || inner_corners_y < 2) {
    return Status::InvalidInput("board must have at least 2 x 2 inner corners");
  }
  if (!(square_size_m > 0.0)) return Status::InvalidInput("square size must be positive");
  return Status::Ok();
}

Result<std::vector<std::pair<fs::path, fs::path>>> ReadStereoImageList(const fs::path& xml) {
  std::error_code ec;
  if (!fs::is_regular_file(xml, ec)) return Status::NotFound(xml.string() + ": no such file");
  std::vector<std::string> names;
  try {
    cv::FileStorage store(xml.string(), cv::FileStorage::READ);
    if (!store.isOpened()) return Status::InvalidInput(xml.string() + ": cannot be parsed");
    const cv::FileNode list = store.getFirstTopLevelNode();
    if (list.type() != cv::FileNode::SEQ) {
      return Status::InvalidInput(xml.string() + ": first node is not an image list sequence");
    }
    for (const auto& n : list) {
      if (!n.isString()) return Status::InvalidInput(xml.string() + ": image list holds a non-string");
      names.push_back(static_cast<std::string>(n));
    }
  } catch (const cv::Exception& e) {
    return Status::InvalidInput(xml.string() + ": " + e.what());
  }
  if (names.empty() || names.size() % 2 != 0) {
    return Status::InvalidInput(xml.string() + ": image list must hold left/right pairs (" +
                                std::to_string(names.size()) + " entries)");
  }
  const fs::path base = xml.parent_path();
  std::vector<std::pair<fs::path, fs::path>> pairs;
  for (std::size_t i = 0; i < names.size(); i += 2) {
    pairs.emplace_back(base / names[i], base / names[i + 1]);
  }
  return pairs;
}

namespace {

bool FindBoard(const cv::Mat& grey, const cv::Size& board, std::vector<cv::Point2f>* corners) {
  if (!cv::findChessboardCorners(grey, board, *corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return false;
  }
  cv::cornerSubPix(grey, *corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  return true;
}

CameraCalibration ToCalibration(const cv::Mat& K, const cv::Mat& D, const cv::Size& size) {
  CameraCalibration c;
  c.fx = K.at<double>(0, 0);
  c.fy = K.at<double>(1, 1);
  c.cx = K.at<double>(0, 2);
  c.cy = K.at<double>(1, 2);
  c.width = size.width;
  c.height = size.height;
  for (int i = 0; i < 4; ++i) c.distortion[i] = D.at<double>(i);
  return c;
}

}  // namespace

Result<StereoCalibrationResult> CalibrateStereo(const std::vector<std::pair<fs::path, fs::path>>& pairs,
                                                const ChessboardOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  const cv::Size board(options.inner_corners_x, options.inner_corners_y);
  std::vector<std::vector<cv::Point2f>> pts0, pts1;
  StereoCalibrationResult result;
  cv::Size size;
  for (const auto& [lp, rp] : pairs) {
    const cv::Mat l = cv::imread(lp.string(), cv::IMREAD_GRAYSCALE);
    if (l.empty()) return Status::InvalidInput(lp.string() + ": image missing or unreadable");
    const cv::Mat r = cv::imread(rp.string(), cv::IMREAD_GRAYSCALE);
    if (r.empty()) return Status::InvalidInput(rp.string() + ": image missing or unreadable");
    if (l.size() != r.size() || (!size.empty() && l.size() != size)) {
      return Status::InvalidInput(lp.string() + " / " + rp.string() +
                                  ": image size differs from the other images");
    }
    size = l.size();
    std::vector<cv::Point2f> c0, c1;
    if (FindBoard(l, board, &c0) && FindBoard(r, board, &c1)) {
      pts0.push_back(std::move(c0));
      pts1.push_back(std::move(c1));
    } else {
      result.pairs_rejected.push_back(lp.string());
    }
  }
  if (pts0.size() < 3) {
    std::string names;
    for (const auto& n : result.pairs_rejected) names += " " + n;
    return Status::InvalidInput("a " + std::to_string(board.width) + " x " +
                                std::to_string(board.height) +
                                " chessboard was found in both images of only " +
                                std::to_string(pts0.size()) + " pairs (3 needed); rejected:" + names);
  }
  std::vector<cv::Point3f> board_pts;
  for (int y = 0; y < board.height; ++y) {
    for (int x = 0; x < board.width; ++x) {
      board_pts.emplace_back(static_cast<float>(x * options.square_size_m),
                             static_cast<float>(y * options.square_size_m), 0.0f);
    }
  }
  const std::vector<std::vector<cv::Point3f>> obj(pts0.size(), board_pts);
  // k3 fixed at zero: EuRoC's radial-tangential model has k1 k2 p1 p2 only.
  int flags = cv::CALIB_FIX_K3;
  if (options.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  cv::Mat K0 = cv::Mat::eye(3, 3, CV_64F), K1 = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat D0 = cv::Mat::zeros(5, 1, CV_64F), D1 = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rv, tv;
  result.rms_left_px = cv::calibrateCamera(obj, pts0, size, K0, D0, rv, tv, flags);
  result.rms_right_px = cv::calibrateCamera(obj, pts1, size, K1, D1, rv, tv, flags);
  cv::Mat R, T, E, F;
  result.rms_stereo_px = cv::stereoCalibrate(
      obj, pts0, pts1, K0, D0, K1, D1, size, R, T, E, F, cv::CALIB_FIX_INTRINSIC,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  result.pairs_used = static_cast<int>(pts0.size());
  result.calibration.cam0 = ToCalibration(K0, D0, size);
  result.calibration.cam1 = ToCalibration(K1, D1, size);
  // OpenCV's R, T map cam0 points into cam1 (T_C1_C0); the body frame is cam0.
  Eigen::Matrix3d R_C1_C0;
  Eigen::Vector3d t_C1_C0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R_C1_C0(i, j) = R.at<double>(i, j);
    t_C1_C0(i) = T.at<double>(i);
  }
  result.calibration.cam0.T_B_S = Transform::Identity();
  result.calibration.cam1.T_B_S = MakeTransform(R_C1_C0, t_C1_C0).inverse();
  return result;
}

std::string EurocSensorYaml(const CameraCalibration& cam, const std::string& comment,
                            double rate_hz) {
  const Eigen::Matrix4d T = cam.T_B_S.matrix();
  std::string s = "%YAML:1.0\n# General sensor definitions.\nsensor_type: camera\ncomment: " +
                  comment + "\n\n# Sensor extrinsics wrt. the body-frame.\nT_BS:\n  cols: 4\n  rows: 4\n  data: [";
  char buf[64];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      std::snprintf(buf, sizeof(buf), "%.12g", T(i, j));
      s += buf;
      if (i * 4 + j < 15) s += (j == 3) ? ",\n         " : ", ";
    }
  }
  s += "]\n\n# Camera specific definitions.\n";
  std::snprintf(buf, sizeof(buf), "rate_hz: %g\n", rate_hz);
  s += buf;
  s += "resolution: [" + std::to_string(cam.width) + ", " + std::to_string(cam.height) + "]\n";
  s += "camera_model: pinhole\n";
  char line[256];
  std::snprintf(line, sizeof(line), "intrinsics: [%.10g, %.10g, %.10g, %.10g] #fu, fv, cu, cv\n",
                cam.fx, cam.fy, cam.cx, cam.cy);
  s += line;
  s += "distortion_model: radial-tangential\n";
  std::snprintf(line, sizeof(line), "distortion_coefficients: [%.10g, %.10g, %.10g, %.10g]\n",
                cam.distortion[0], cam.distortion[1], cam.distortion[2], cam.distortion[3]);
  s += line;
  return s;
}

}  // namespace asv::vision
