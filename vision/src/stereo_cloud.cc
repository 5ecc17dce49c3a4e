// Mapping cloud from reduced-resolution block matching (see stereo_cloud.h).
#include "asv/vision/stereo_cloud.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <future>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "asv/core/check.h"
#include "wall_clock.h"

namespace asv::vision {

Status StereoCloudOptions::Validate() const {
  if (downsample < 1 || downsample > 8) return Status::InvalidInput("stereo cloud: downsample must be in [1, 8]");
  if (num_disparities < 16 || num_disparities % 16 != 0) {
    return Status::InvalidInput("stereo cloud: num_disparities must be a positive multiple of 16");
  }
  if (block_size < 5 || block_size % 2 == 0 || block_size > 255) {
    return Status::InvalidInput("stereo cloud: block_size must be odd and in [5, 255]");
  }
  if (texture_threshold < 0 || uniqueness_ratio < 0 || speckle_window < 0 || speckle_range_px < 0) {
    return Status::InvalidInput("stereo cloud: StereoBM thresholds must be >= 0");
  }
  if (grid_step_px < 1) return Status::InvalidInput("stereo cloud: grid_step_px must be >= 1");
  if (!(min_range_m > 0) || !(max_range_m > min_range_m)) {
    return Status::InvalidInput("stereo cloud: need 0 < min_range_m < max_range_m");
  }
  if (!(far_ray_min_factor >= 1) || !std::isfinite(far_ray_min_factor) || !(far_ray_max_depth_m >= 0) ||
      !std::isfinite(far_ray_max_depth_m)) {
    return Status::InvalidInput("stereo cloud: need far_ray_min_factor >= 1 and a finite far_ray_max_depth_m >= 0");
  }
  return Status::Ok();
}

struct StereoCloudBuilder::Impl {
  StereoRig rig;
  StereoCloudOptions opt;
  cv::Ptr<cv::StereoBM> bm, bm_mirrored;  // one matcher per pass: a StereoBM keeps state
  cv::Mat small_left, small_right, disparity;  // reused buffers
  cv::Mat padded_left, padded_right, padded_disparity;
  cv::Mat flipped_left, flipped_right, padded_flipped_left, padded_flipped_right, padded_right_disparity,
      right_disparity;  // the mirrored pass
};

namespace {

// A matcher with the options' search range, window and filters.
cv::Ptr<cv::StereoBM> MakeMatcher(const StereoCloudOptions& o) {
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(o.num_disparities, o.block_size);
  bm->setMinDisparity(0);
  bm->setTextureThreshold(o.texture_threshold);
  bm->setUniquenessRatio(o.uniqueness_ratio);
  bm->setSpeckleWindowSize(o.speckle_window);
  // StereoBM filters speckles on its 16x fixed-point disparities.
  bm->setSpeckleRange(16 * o.speckle_range_px);
  return bm;
}

// StereoBM on a rectified pair whose left image is `left`, padded on the left
// by a textureless band of num_disparities - 1 columns: StereoBM leaves that
// many first columns without a disparity, and the band gives them their
// search range (a match can only fall in the band for a point the right
// camera does not see, and the band's flat zeros fail the texture test
// there). Writes a CV_16S disparity (4 fractional bits) of left's size.
void MatchPadded(cv::StereoBM& bm, const cv::Mat& left, const cv::Mat& right, cv::Mat* pl, cv::Mat* pr,
                 cv::Mat* padded_disparity, cv::Mat* disparity) {
  const int pad = bm.getNumDisparities() - 1;
  cv::copyMakeBorder(left, *pl, 0, 0, pad, 0, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::copyMakeBorder(right, *pr, 0, 0, pad, 0, cv::BORDER_CONSTANT, cv::Scalar(0));
  bm.compute(*pl, *pr, *padded_disparity);
  *disparity = padded_disparity->colRange(pad, padded_disparity->cols);
}

}  // namespace

StereoCloudBuilder::StereoCloudBuilder(const StereoRig& rig, const StereoCloudOptions& options)
    : impl_(std::make_unique<Impl>()) {
  ASV_CHECK(rig.Validate().ok(), rig.Validate().message());
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
  impl_->rig = rig;
  impl_->opt = options;
  impl_->bm = MakeMatcher(options);
  impl_->bm_mirrored = MakeMatcher(options);
}

StereoCloudBuilder::~StereoCloudBuilder() = default;
StereoCloudBuilder::StereoCloudBuilder(StereoCloudBuilder&&) noexcept = default;
StereoCloudBuilder& StereoCloudBuilder::operator=(StereoCloudBuilder&&) noexcept = default;

Result<StereoCloud> StereoCloudBuilder::Compute(const cv::Mat& left, const cv::Mat& right) {
  const auto t0 = internal::Clock::now();
  Impl& d = *impl_;
  const PinholeCamera& cam = d.rig.camera;
  for (const cv::Mat* m : {&left, &right}) {
    if (m->type() != CV_8UC1 || m->cols != cam.width || m->rows != cam.height) {
      return Status::InvalidInput(fmt::format("stereo cloud: expected a {}x{} CV_8UC1 image, got {}x{} type {}",
                                              cam.width, cam.height, m->cols, m->rows, m->type()));
    }
  }
  const int s = d.opt.downsample;
  if (s > 1) {
    cv::resize(left, d.small_left, cv::Size(cam.width / s, cam.height / s), 0, 0, cv::INTER_AREA);
    cv::resize(right, d.small_right, cv::Size(cam.width / s, cam.height / s), 0, 0, cv::INTER_AREA);
  } else {
    d.small_left = left;
    d.small_right = right;
  }
  const bool lr = d.opt.lr_check_px >= 0;
  // Mirrored, the right image is the left one of a pair whose disparities
  // are the right image's; mirrored back, right_disparity(v, u_r) is the
  // disparity of the right pixel u_r.
  auto mirrored_pass = [&d] {
    cv::flip(d.small_right, d.flipped_right, 1);
    cv::flip(d.small_left, d.flipped_left, 1);
    MatchPadded(*d.bm_mirrored, d.flipped_right, d.flipped_left, &d.padded_flipped_left, &d.padded_flipped_right,
                &d.padded_right_disparity, &d.right_disparity);
    cv::flip(d.right_disparity, d.right_disparity, 1);
  };
  std::future<void> mirrored;
  if (lr && d.opt.concurrent_lr_check) mirrored = std::async(std::launch::async, mirrored_pass);
  MatchPadded(*d.bm, d.small_left, d.small_right, &d.padded_left, &d.padded_right, &d.padded_disparity,
              &d.disparity);
  if (mirrored.valid()) {
    mirrored.get();
  } else if (lr) {
    mirrored_pass();
  }
  const int lr_tol = 16 * std::max(0, d.opt.lr_check_px);

  StereoCloud out;
  const double fb = cam.fx * d.rig.baseline_m;  // px m at full resolution
  // Reduced pixel u' covers full pixels [s u', s u' + s): its centre is
  // s u' + (s - 1) / 2; a reduced disparity d' is s d' full pixels.
  const double half = 0.5 * (s - 1);
  const int step = d.opt.grid_step_px;
  const double far_min = d.opt.far_ray_min_factor * d.opt.max_range_m;
  for (int v = 0; v < d.disparity.rows; ++v) {
    const std::int16_t* row = d.disparity.ptr<std::int16_t>(v);
    for (int u = 0; u < d.disparity.cols; ++u) {
      if (row[u] <= 0) continue;
      if (lr) {
        const int ur = u - (row[u] + 8) / 16;
        if (ur < 0) continue;
        const std::int16_t dr = d.right_disparity.at<std::int16_t>(v, ur);
        if (dr <= 0 || std::abs(dr - row[u]) > lr_tol) continue;
      }
      ++out.valid_pixels;
      if (v % step != 0 || u % step != 0) continue;
      const double disp = s * row[u] / 16.0;
      const double z = fb / disp;
      const double uf = s * u + half, vf = s * v + half;
      if (z >= far_min && z <= d.opt.far_ray_max_depth_m) {
        const double zc = d.opt.max_range_m;
        out.far_rays_C.emplace_back((uf - cam.cx) * zc / cam.fx, (vf - cam.cy) * zc / cam.fy, zc);
        continue;
      }
      if (z < d.opt.min_range_m || z > d.opt.max_range_m) continue;
      out.points_C.emplace_back((uf - cam.cx) * z / cam.fx, (vf - cam.cy) * z / cam.fy, z);
    }
  }
  out.time_ms = internal::MsSince(t0);
  return out;
}

}  // namespace asv::vision
