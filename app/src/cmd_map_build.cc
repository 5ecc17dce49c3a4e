// `asv map build --cloud FILE [--origin x,y,z] [--resolution R] [--max-range M] --out DIR`:
// a voxel map (paper section 1.3) from a point cloud file: PCD, OctoMap scan graph
// (.graph, each scan from its own origin) or "x y z" text (optionally with OctoMap
// log "NODE x y z r p y" origin lines). Writes DIR/map.bt, map.ot, cloud.pcd and
// stats.json through a staged folder, so a failed run leaves nothing behind.
// Exit 2 for a missing, truncated or malformed file (the message names it).
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "asv/core/io.h"
#include "asv/mapping/map_io.h"
#include "asv/mapping/voxel_grid.h"
#include "command.h"
#include "json_text.h"
#include "voxel_map_files.h"

namespace asv::app {
namespace {

struct MapBuildArgs {
  std::string cloud;
  std::string origin;
  std::string out;
  bool force = false;
  double resolution_m = 0.10;
  double max_range_m = 10.0;
  int threshold = 1;
  double hover_guard_m = 0.05;
  bool no_rays = false;
  std::string initial = "unknown";
  double voxel_filter_m = 0.0;
  int outlier_k = 0;
};

Result<Eigen::Vector3d> ParseVector(const std::string& s, const std::string& flag) {
  Eigen::Vector3d v;
  std::string t = s;
  for (char& c : t) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(t);
  std::string rest;
  if (!(in >> v.x() >> v.y() >> v.z()) || (in >> rest) || !v.allFinite() || v.cwiseAbs().maxCoeff() > 1e9) {
    return Status::InvalidInput(flag + " expects x,y,z (three finite numbers, |v| <= 1e9), got '" + s + "'");
  }
  return v;
}

int Run(const MapBuildArgs& a) {
  const std::string cmd = "map build";
  mapping::VoxelGridOptions o;
  o.resolution_m = a.resolution_m;
  o.max_range_m = a.max_range_m;
  o.obstacle_threshold = a.threshold;
  o.hover_guard_m = a.hover_guard_m;
  o.ray_clearing = !a.no_rays;
  o.max_distance_m = 0.5;  // the distance field is not exported; keep its halo small
  if (a.initial == "unknown") {
    o.initial_state = mapping::CellState::kUnknown;
  } else if (a.initial == "free") {
    o.initial_state = mapping::CellState::kFree;
  } else {
    return ReportStatus(cmd, Status::InvalidInput("--initial must be free or unknown, got '" + a.initial + "'"));
  }
  if (Status s = o.Validate(); !s.ok()) return ReportStatus(cmd, s);
  mapping::CloudFilterOptions fo;
  fo.voxel_leaf_m = a.voxel_filter_m;
  fo.outlier_mean_k = a.outlier_k;
  if (Status s = fo.Validate(); !s.ok()) return ReportStatus(cmd, s);
  std::optional<Eigen::Vector3d> origin;
  if (!a.origin.empty()) {
    auto v = ParseVector(a.origin, "--origin");
    if (!v.ok()) return ReportStatus(cmd, v.status());
    origin = *v;
  }
  auto scans = mapping::ReadCloudFile(a.cloud);
  if (!scans.ok()) return ReportStatus(cmd, scans.status());
  if (Status s = mapping::CheckCloudExtent(*scans, origin.value_or(Eigen::Vector3d::Zero()), o.resolution_m, a.cloud,
                                           "--origin");
      !s.ok()) {
    return ReportStatus(cmd, s);
  }
  // Refused before the work: an existing output, or one that is the cloud itself.
  auto staged = StagedDirectory::Create(a.out, a.force, {a.cloud});
  if (!staged.ok()) return ReportStatus(cmd, staged.status());

  mapping::VoxelGrid grid(o);
  mapping::InsertStats total;
  double insert_ms = 0.0;
  std::size_t filtered_out = 0;
  for (const mapping::Scan& s : *scans) {
    // The file's own origins win; --origin is for files without one (default 0,0,0).
    const Eigen::Vector3d o_W = s.has_origin ? s.origin_W : origin.value_or(Eigen::Vector3d::Zero());
    const std::vector<Eigen::Vector3d>* pts = &s.points_W;
    std::vector<Eigen::Vector3d> filtered;
    if (fo.voxel_leaf_m > 0.0 || fo.outlier_mean_k > 0) {
      filtered = mapping::FilterCloud(s.points_W, fo);
      filtered_out += s.points_W.size() - filtered.size();
      pts = &filtered;
    }
    const mapping::InsertStats st = grid.InsertPoints(*pts, o_W, 0, 0.0);
    total.points += st.points;
    total.skipped_nonfinite += st.skipped_nonfinite;
    total.skipped_range += st.skipped_range;
    total.counted += st.counted;
    total.became_obstacle += st.became_obstacle;
    insert_ms += st.time_ms;
  }

  const auto& dir = staged->path();
  auto map_stats = WriteVoxelMapFiles(grid, dir, ObstacleCloudFile::kWrite);
  if (!map_stats.ok()) return ReportStatus(cmd, map_stats.status());
  nlohmann::json j = std::move(map_stats).value();
  j["insert_ms"] = insert_ms;
  j["cloud"] = a.cloud;
  j["scans"] = scans->size();
  j["points"] = total.points;
  j["skipped_nonfinite"] = total.skipped_nonfinite;
  j["skipped_range"] = total.skipped_range;
  j["filtered_out"] = filtered_out;
  if (Status s = WriteFileAtomic(dir / "stats.json", JsonText(j, 2) + "\n"); !s.ok()) return ReportStatus(cmd, s);
  if (Status s = staged->Commit(); !s.ok()) return ReportStatus(cmd, s);
  std::printf("%s\n", JsonText(j).c_str());
  return 0;
}

}  // namespace

void AddMapBuildCommand(CLI::App& root, CommandTable& table) {
  CLI::App* group = FindOrAddSubcommand(root, "map", "Voxel maps");
  CLI::App* sub = group->add_subcommand("build", "A voxel map (map.bt, map.ot, cloud.pcd, stats.json) from a point cloud");
  auto a = std::make_shared<MapBuildArgs>();
  sub->add_option("--cloud", a->cloud, "point cloud: .pcd, OctoMap .graph, or x y z text")->required();
  sub->add_option("--origin", a->origin, "sensor origin x,y,z for files without one (default 0,0,0)");
  sub->add_option("--resolution", a->resolution_m, "cube size, m")->capture_default_str()->check(CLI::Range(0.001, 100.0));
  sub->add_option("--max-range", a->max_range_m, "points farther from the origin are skipped, m")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e5));
  sub->add_option("--out", a->out, "output folder")->required();
  sub->add_flag("--force", a->force, "replace an existing output folder");
  sub->add_option("--threshold", a->threshold,
                  "inliers (from distinct origins) for an obstacle; 1: every hit cube (like OctoMap on one scan)")
      ->capture_default_str();
  sub->add_option("--hover-guard", a->hover_guard_m, "hover guard, m (negative: off)")->capture_default_str();
  sub->add_option("--initial", a->initial, "state of unobserved space: unknown or free")->capture_default_str();
  sub->add_flag("--no-rays", a->no_rays, "endpoints only: no free-space ray clearing");
  sub->add_option("--voxel-filter", a->voxel_filter_m, "PCL VoxelGrid leaf before insertion, m (0: off)")
      ->check(CLI::Range(0.0, 100.0));
  sub->add_option("--outlier-k", a->outlier_k, "PCL StatisticalOutlierRemoval neighbours (0: off)")
      ->check(CLI::Range(0, 1000));
  table.Add(sub, [a] { return Run(*a); });
}

}  // namespace asv::app
