// `asv calibrate`: stereo calibration from chessboard pairs (OpenCV), writing
// EuRoC-style sensor.yaml files for cam0 and cam1.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "asv/core/io.h"
#include "asv/vision/calibration.h"
#include "command.h"

namespace asv::app {
namespace {

struct CalibrateArgs {
  std::string list;
  std::string board = "9x6";
  double square_m = 0.025;
  std::string out;
  bool force = false;
};

Status ParseBoard(const std::string& s, vision::ChessboardOptions* o) {
  const auto x = s.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument(s);
    std::size_t n1 = 0, n2 = 0;
    o->inner_corners_x = std::stoi(s.substr(0, x), &n1);
    o->inner_corners_y = std::stoi(s.substr(x + 1), &n2);
    if (n1 != x || n2 != s.size() - x - 1) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    return Status::InvalidInput("--board " + s + ": expected WxH inner corners, e.g. 9x6");
  }
  return o->Validate();
}

int RunCalibrate(const CalibrateArgs& a) {
  const char* cmd = "calibrate";
  vision::ChessboardOptions board;
  board.square_size_m = a.square_m;
  if (Status s = ParseBoard(a.board, &board); !s.ok()) return ReportStatus(cmd, s);
  auto pairs = vision::ReadStereoImageList(a.list);
  if (!pairs.ok()) return ReportStatus(cmd, pairs.status());
  auto result = vision::CalibrateStereo(*pairs, board);
  if (!result.ok()) {
    return ReportStatus(cmd, Status::InvalidInput(a.list + ": " + result.status().message()));
  }
  // Everything is written into a staging folder and moved into place at the end,
  // so a failure leaves nothing behind.
  auto staged = StagedDirectory::Create(a.out, a.force, {a.list});
  if (!staged.ok()) return ReportStatus(cmd, staged.status());
  const std::filesystem::path root = staged->path();
  std::error_code ec;
  std::filesystem::create_directories(root / "cam0", ec);
  std::filesystem::create_directories(root / "cam1", ec);
  if (ec) return ReportStatus(cmd, Status::IoError(a.out + ": " + ec.message()));
  const auto& c = result->calibration;
  if (Status s = WriteFileAtomic(root / "cam0" / "sensor.yaml",
                                 vision::EurocSensorYaml(c.cam0, "cam0 (asv calibrate, left)"));
      !s.ok()) {
    return ReportStatus(cmd, s);
  }
  if (Status s = WriteFileAtomic(root / "cam1" / "sensor.yaml",
                                 vision::EurocSensorYaml(c.cam1, "cam1 (asv calibrate, right)"));
      !s.ok()) {
    return ReportStatus(cmd, s);
  }
  if (Status s = staged->Commit(); !s.ok()) return ReportStatus(cmd, s);
  std::printf("pairs used: %d of %zu\n", result->pairs_used, pairs->size());
  for (const auto& r : result->pairs_rejected) std::printf("board not found in: %s\n", r.c_str());
  std::printf("rms left: %.4f px\nrms right: %.4f px\nrms stereo: %.4f px\n", result->rms_left_px,
              result->rms_right_px, result->rms_stereo_px);
  std::printf("left fx %.4f fy %.4f cx %.4f cy %.4f\n", c.cam0.fx, c.cam0.fy, c.cam0.cx, c.cam0.cy);
  std::printf("right fx %.4f fy %.4f cx %.4f cy %.4f\n", c.cam1.fx, c.cam1.fy, c.cam1.cx, c.cam1.cy);
  std::printf("baseline: %.5f m\n", c.cam1.T_B_S.translation().norm());
  std::printf("wrote %s/cam0/sensor.yaml and %s/cam1/sensor.yaml\n", a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace

void AddCalibrateCommand(CLI::App& root, CommandTable& table) {
  CLI::App* sub = root.add_subcommand("calibrate", "Stereo calibration from chessboard pairs");
  auto args = std::make_shared<CalibrateArgs>();
  sub->add_option("--list", args->list, "OpenCV stereo_calib.xml image list (paths relative to it)")
      ->required();
  sub->add_option("--board", args->board, "inner corners WxH, e.g. 9x6")->required();
  sub->add_option("--square", args->square_m, "square size in metres")->required()->check(CLI::Range(1e-4, 10.0));
  sub->add_option("--out", args->out, "output folder (gets cam0/sensor.yaml, cam1/sensor.yaml)")
      ->required();
  sub->add_flag("--force", args->force, "replace an existing output folder");
  table.Add(sub, [args] { return RunCalibrate(*args); });
}

}  // namespace asv::app
