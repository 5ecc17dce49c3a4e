#include "asv/datasets/sequence.h"

#include <system_error>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace asv::datasets {

double StereoSequence::BaselineM() const {
  return (cam0.T_B_S.inverse() * cam1.T_B_S).translation().norm();
}

namespace {
Status ReadImage(const std::filesystem::path& path, int flags, cv::Mat* out) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::NotFound(fmt::format("{}: image file not found", path.string()));
  }
  try {
    *out = cv::imread(path.string(), flags);
  } catch (const cv::Exception& e) {
    return Status::IoError(fmt::format("{}: cannot decode image: {}", path.string(), e.what()));
  }
  if (out->empty()) return Status::IoError(fmt::format("{}: cannot decode image", path.string()));
  return Status::Ok();
}
}  // namespace

Status LoadGrayImage(const std::filesystem::path& path, cv::Mat* gray8) {
  cv::Mat img;
  ASV_RETURN_IF_ERROR(ReadImage(path, cv::IMREAD_UNCHANGED, &img));
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 256.0);
  if (img.depth() != CV_8U) {
    return Status::IoError(fmt::format("{}: unsupported pixel depth for a grayscale image", path.string()));
  }
  if (img.channels() == 3) {
    cv::cvtColor(img, *gray8, cv::COLOR_BGR2GRAY);
  } else if (img.channels() == 4) {
    cv::cvtColor(img, *gray8, cv::COLOR_BGRA2GRAY);
  } else if (img.channels() == 1) {
    *gray8 = img;
  } else {
    return Status::IoError(fmt::format("{}: unsupported channel count {}", path.string(), img.channels()));
  }
  return Status::Ok();
}

Status LoadDepthImage(const std::filesystem::path& path, cv::Mat* depth_m_f32) {
  cv::Mat img;
  ASV_RETURN_IF_ERROR(ReadImage(path, cv::IMREAD_UNCHANGED, &img));
  if (img.type() != CV_16UC1) {
    return Status::IoError(fmt::format("{}: a depth image must be 16-bit single channel (millimetres)",
                                       path.string()));
  }
  img.convertTo(*depth_m_f32, CV_32F, 1e-3);
  return Status::Ok();
}

}  // namespace asv::datasets
