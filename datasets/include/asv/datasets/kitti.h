// KITTI odometry sequence reader.
//
// Layout (KITTI Vision Benchmark, odometry):
//   <root>/sequences/NN/image_0/000000.png ...   left grayscale, rectified
//   <root>/sequences/NN/image_1/000000.png ...   right grayscale, rectified
//   <root>/sequences/NN/calib.txt   "P0: 12 numbers" ... "P3: ..." (3 x 4 projection
//                                   matrices of the rectified cameras, row-major;
//                                   other lines such as "Tr:" are ignored), or the
//                                   same rows of 12 numbers without the labels
//                                   (taken as P0, P1, ... in order; not mixed
//                                   with labelled rows)
//   <root>/sequences/NN/times.txt   optional: one time stamp per frame, seconds;
//                                   without it the frames are the consecutive
//                                   image_0/NNNNNN.png from 000000 at 10 Hz from
//                                   t = 0 (StereoSequence::times_assumed)
//   Images: 8-bit grayscale or colour PNGs (colour is converted to grey).
//   <root>/poses/NN.txt             optional ground truth: 3 x 4 pose of camera 0
//                                   in the first camera frame, one line per frame
// Frames: KITTI's body frame is camera 0 (x right, y down, z forward), so
// cam0.T_B_S = identity, cam1.T_B_S = translation (baseline, 0, 0) with
// baseline = -P1(0,3) / P1(0,0), and the ground truth poses are T_W_B directly.
#pragma once

#include <array>
#include <filesystem>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/datasets/sequence.h"

namespace asv::datasets {

struct KittiCalibration {
  std::array<Eigen::Matrix<double, 3, 4>, 4> P;  // P0..P3
  int count = 0;                                 // how many of P0..P3 the file had
};

// Reads calib.txt; needs at least P0 and P1. Errors name file and line.
Result<KittiCalibration> ReadKittiCalibration(const std::filesystem::path& path);

// Reads one sequence. `sequence_dir` is <root>/sequences/NN. `poses_file`
// overrides where the ground truth is looked for (default <root>/poses/NN.txt,
// used when present). The image size is taken from the first left image.
Result<StereoSequence> ReadKittiOdometry(const std::filesystem::path& sequence_dir,
                                         const std::filesystem::path& poses_file = {});

}  // namespace asv::datasets
