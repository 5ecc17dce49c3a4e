// topdown.png of a closed-loop run, drawn with OpenCV (x right, y up).
#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "asv/core/io.h"
#include "asv/mapping/voxel_grid.h"
#include "closed_loop_report.h"

namespace asv::app {

Status DrawTopDown(const std::filesystem::path& png, const Scenario& sc, const RunRecord& rec,
                   const mapping::VoxelGrid& grid) {
  constexpr int kMaxPx = 900, kMargin = 20;
  const Eigen::Vector3d size = sc.bounds.Size();
  const double scale = (kMaxPx - 2 * kMargin) / std::max(size.x(), size.y());  // px per metre
  const int w = static_cast<int>(size.x() * scale) + 2 * kMargin, h = static_cast<int>(size.y() * scale) + 2 * kMargin;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>(kMargin + (p.x() - sc.bounds.min.x()) * scale),
                     static_cast<int>(h - kMargin - (p.y() - sc.bounds.min.y()) * scale));
  };
  cv::rectangle(img, px(sc.bounds.min), px(sc.bounds.max), cv::Scalar(180, 180, 180), 1);
  // Obstacle cubes between the floor and the ceiling of the bounds, darker when higher.
  const int cube_px = std::max(1, static_cast<int>(grid.resolution() * scale));
  grid.ForEachCube([&](const mapping::CubeInfo& c) {
    if (c.state != mapping::CellState::kObstacle) return;
    if (c.center.z() < sc.bounds.min.z() || c.center.z() > sc.bounds.max.z()) return;
    const double f = std::clamp((c.center.z() - sc.bounds.min.z()) / std::max(1e-9, size.z()), 0.0, 1.0);
    const int g = static_cast<int>(170 - 120 * f);
    const cv::Point p = px(c.center);
    cv::rectangle(img, cv::Rect(p.x - cube_px / 2, p.y - cube_px / 2, cube_px, cube_px), cv::Scalar(g, g, g), cv::FILLED);
  });
  for (const auto& path : rec.stats.planned_paths) {
    for (size_t i = 1; i < path.size(); ++i) {
      cv::line(img, px(path[i - 1].p), px(path[i].p), cv::Scalar(230, 160, 60), 1, cv::LINE_AA);
    }
  }
  for (size_t i = 1; i < rec.executed.size(); ++i) {
    cv::line(img, px(rec.executed[i - 1]), px(rec.executed[i]), cv::Scalar(40, 160, 40), 2, cv::LINE_AA);
  }
  for (const auto& q : rec.stats.replan_points) cv::circle(img, px(q), 6, cv::Scalar(0, 0, 220), 2, cv::LINE_AA);
  cv::circle(img, px(sc.mission.start.p), 6, cv::Scalar(200, 0, 0), cv::FILLED);
  if (sc.mission.task == TaskKind::kInspect || sc.mission.task == TaskKind::kGoTo) {
    cv::drawMarker(img, px(sc.mission.target.p), cv::Scalar(0, 0, 0), cv::MARKER_CROSS, 16, 2);
  }
  cv::putText(img, sc.name + "  green: flown  blue: planned  red: reactions", cv::Point(kMargin, 15),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::vector<uchar> buf;
  if (!cv::imencode(".png", img, buf)) return Status::IoError("cannot encode " + png.string());
  return WriteFileAtomic(png, std::string(buf.begin(), buf.end()));
}

}  // namespace asv::app
