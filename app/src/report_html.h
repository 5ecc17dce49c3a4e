// report.html of `asv run` (ARCHITECTURE.md): one self-contained page (inline
// CSS and generated SVG, html_svg.h; no script, no network) with
//   - the map seen from above (x-y) and from the side (x-z): the scenario's
//     objects (the truth), the map's obstacle cubes at the end of the run
//     (those within one cube of a plane object left out: floors and walls), the
//     planned paths, the flown path, start and target, and the reactions at the
//     flown position of their time: replans, brakes, escapes, clearance
//     violations, collisions;
//   - time plots of altitude, speed, hull clearance and estimate error
//     (RunRecord::ticks) with the reactions as vertical markers;
//   - for vision runs, VO inliers and the pose step's time per frame
//     (RunRecord::pose_frames);
//   - the event timeline (lanes: macro-actions, modes, reactions, safety, user
//     commands, faults / pose) and the full event list (the events.jsonl lines);
//   - the metrics table (report.json's fields).
// Deterministic for a run's content: no wall-clock value is drawn except the
// metrics that are wall-clock in report.json and the pose step's time.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "asv/core/scenario.h"
#include "asv/executive/events.h"
#include "closed_loop_report.h"

namespace asv::mapping {
class VoxelGrid;
}

namespace asv::app {

// The page; `report` is ReportJson's object for the same run.
std::string RunReportHtml(const Scenario& sc, const RunRecord& rec, const executive::EventLog& log,
                          const nlohmann::json& report, const mapping::VoxelGrid& grid);

// The two views of the map. kTop: x right, y up; kSide: x right, z up.
enum class MapView { kTop, kSide };

// Largest number of map-cube rectangles drawn in one view (cubes are merged
// into runs along x first); beyond it the cube layer is left out and the view
// says so, so a page stays small on a large map.
inline constexpr std::size_t kMaxMapRects = 6000;

// One <svg class="mapview"> of the view. Elements: <path class="object"> per
// object outline (planes seen edge-on are lines, a plane facing the view is
// left out: it would cover everything), <rect class="cube"> per merged run of
// obstacle cubes, <path class="planned"> per planned path, one <path
// class="flown">, <circle class="reaction m-KIND"> per reaction (KIND replan,
// brake, escape, violation, collision), <circle class="start">, <path
// class="target"> (Inspect / GoTo tasks). The view box is the scenario's bounds
// (widened to every drawn point), at most kMapPx user units across.
inline constexpr double kMapPx = 640;
std::string MapViewSvg(MapView view, const Scenario& sc, const RunRecord& rec, const executive::EventLog& log,
                       const mapping::VoxelGrid& grid);

// A reaction of the run at the flown position of its time.
struct Reaction {
  double t_s = 0;
  std::string kind;  // "replan", "brake", "escape", "violation", "collision"
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};
// The reactions in event order; the position is RunRecord::executed at the
// last tick at or before the event (the first when the event precedes all).
std::vector<Reaction> ReactionsOf(const RunRecord& rec, const executive::EventLog& log);

}  // namespace asv::app
