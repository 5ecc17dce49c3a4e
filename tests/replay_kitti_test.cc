// `asv replay` on real KITTI odometry frames (../shared/data/kitti_odometry/
// snippet_a, 51 frames, about 60 m driven) as a mapping tool: the map.bt it
// writes loads in OctoMap's own reader, its obstacle cubes lie at the
// triangulated points, and the space between each camera and its points is
// mapped free. Also the per-frame status totals and the KITTI segment errors.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include "cli_runner.h"
#include "replay_pipeline.h"

namespace {

namespace fs = std::filesystem;

const fs::path kSnippet = fs::path(ASV_SHARED_DATA_DIR) / "kitti_odometry/snippet_a/sequences/00";

// The x y z rows of an ASCII PCD (the replay's cloud.pcd).
std::vector<Eigen::Vector3d> ReadAsciiPcd(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("DATA", 0) != 0) {
  }
  std::vector<Eigen::Vector3d> pts;
  Eigen::Vector3d p;
  while (in >> p.x() >> p.y() >> p.z()) pts.push_back(p);
  return pts;
}

class ReplayKitti : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new fs::path(fs::temp_directory_path() / ("asv_replay_kitti_" + std::to_string(::getpid())));
    fs::remove_all(*out_);
    asv::app::ReplayOptions o;
    o.dataset = kSnippet.string();
    o.format = "kitti";
    o.out = out_->string();
    o.quiet = true;
    summary_ = new asv::app::ReplaySummary(asv::app::RunReplayPipeline(o));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*out_);
    delete out_;
    delete summary_;
  }
  static fs::path* out_;
  static asv::app::ReplaySummary* summary_;
};
fs::path* ReplayKitti::out_ = nullptr;
asv::app::ReplaySummary* ReplayKitti::summary_ = nullptr;

TEST_F(ReplayKitti, MapBtLoadsInOctoMapWithObstaclesAtThePointsAndFreeSpaceBeforeThem) {
  ASSERT_EQ(summary_->status, asv::app::ReplayStatus::kCompleted) << summary_->error.message();
  const double res = 0.10, max_range = 10.0;  // the replay's map defaults
  octomap::OcTree tree(res);
  ASSERT_TRUE(tree.readBinary((*out_ / "map.bt").string()));
  EXPECT_DOUBLE_EQ(tree.getResolution(), res);

  // The points the map was built from: cloud.pcd split by frame, each within
  // max_range of its frame's camera origin.
  const std::vector<Eigen::Vector3d> cloud = ReadAsciiPcd(*out_ / "cloud.pcd");
  ASSERT_EQ(summary_->cloud_counts.size(), summary_->camera_origins_W.size());
  // ray_end[j]: inserted[j] is the first point of its frame in its cube, the
  // one the grid casts that cube's ray to (one ray per end cube and frame).
  std::vector<Eigen::Vector3d> inserted, origins;
  std::vector<bool> ray_end;
  std::size_t k = 0;
  for (std::size_t f = 0; f < summary_->cloud_counts.size(); ++f) {
    std::set<std::tuple<long, long, long>> end_cubes;
    for (int i = 0; i < summary_->cloud_counts[f]; ++i, ++k) {
      ASSERT_LT(k, cloud.size());
      if ((cloud[k] - summary_->camera_origins_W[f]).norm() > max_range) continue;
      inserted.push_back(cloud[k]);
      origins.push_back(summary_->camera_origins_W[f]);
      const Eigen::Vector3d c = (cloud[k] / res).array().floor();
      ray_end.push_back(end_cubes.emplace(std::lround(c.x()), std::lround(c.y()), std::lround(c.z())).second);
    }
  }
  EXPECT_EQ(k, cloud.size());
  ASSERT_GT(inserted.size(), 200u);

  // Every obstacle cube (a pruned leaf stands for its cubes of `res`) lies
  // within one cube of an inserted point: a cube holding a point has its
  // centre within sqrt(3) / 2 cubes of it.
  std::size_t occupied = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const int n = static_cast<int>(std::lround(it.getSize() / res));
    const octomap::point3d c0 = it.getCoordinate();
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int d = 0; d < n; ++d) {
          const Eigen::Vector3d c(c0.x() + (a - 0.5 * (n - 1)) * res, c0.y() + (b - 0.5 * (n - 1)) * res,
                                  c0.z() + (d - 0.5 * (n - 1)) * res);
          double best = 1e9;
          for (const auto& p : inserted) best = std::min(best, (p - c).norm());
          EXPECT_LE(best, res) << "obstacle cube at " << c.transpose() << " far from every point";
          ++occupied;
        }
  }
  EXPECT_GT(occupied, 100u);

  // Between the camera and each ray's end (the ray's midpoint, for ends at
  // least 1 m away) the map is observed; it is free unless another point's
  // obstacle cube lies there (rays never clear obstacle cubes). A second point
  // in an end cube has no ray of its own: its midpoint may lie beside the
  // cast ray's cubes.
  std::size_t samples = 0, unknown = 0, free = 0;
  for (std::size_t i = 0; i < inserted.size(); ++i) {
    if (!ray_end[i] || (inserted[i] - origins[i]).norm() < 1.0) continue;
    const Eigen::Vector3d q = 0.5 * (inserted[i] + origins[i]);
    const octomap::OcTreeNode* node = tree.search(q.x(), q.y(), q.z());
    ++samples;
    if (node == nullptr) {
      ++unknown;
    } else if (!tree.isNodeOccupied(node)) {
      ++free;
    }
  }
  RecordProperty("ray_midpoints", static_cast<int>(samples));
  RecordProperty("ray_midpoints_free", static_cast<int>(free));
  RecordProperty("obstacle_cubes", static_cast<int>(occupied));
  ASSERT_GT(samples, 200u);
  EXPECT_EQ(unknown, 0u);
  EXPECT_GE(static_cast<double>(free) / samples, 0.95) << free << " of " << samples;

  std::ifstream stats_in(*out_ / "stats.json");
  const nlohmann::json stats = nlohmann::json::parse(stats_in);
  EXPECT_EQ(stats["cubes_by_state"]["obstacle"].get<std::size_t>(), occupied);
  EXPECT_EQ(stats["points"].get<std::size_t>(), cloud.size());
}

TEST_F(ReplayKitti, MetricsCountEveryFrameByStatusAndGiveTheKittiSegmentErrors) {
  ASSERT_EQ(summary_->status, asv::app::ReplayStatus::kCompleted) << summary_->error.message();
  const nlohmann::json& m = summary_->metrics;
  const int frames = m["frames"].get<int>();
  EXPECT_EQ(frames, 51);
  const int tracked = m["tracked_frames"], reloc = m["relocalised_frames"];
  const int reinit = m["reinitialised_frames"], lost = m["lost_frames"];
  // The first frame is "initialised"; every other is one of the four (no motion gate in replay).
  EXPECT_EQ(tracked + reloc + reinit + lost, frames - 1);
  EXPECT_EQ(m["vo_failures"].get<int>(), reinit + lost);
  // 60 m: the 10 m segments, one from every frame that has 10 m of path after it.
  ASSERT_TRUE(m.contains("kitti_t_rel_pct"));
  EXPECT_EQ(m["kitti_segment_lengths_m"], nlohmann::json::array({10.0}));
  EXPECT_GT(m["kitti_segments"].get<int>(), 30);
  EXPECT_LT(m["kitti_segments"].get<int>(), frames);
  // About 1 % drift (the end-point error, bench/RESULTS.md): well below 5 %.
  EXPECT_GT(m["kitti_t_rel_pct"].get<double>(), 0.0);
  EXPECT_LT(m["kitti_t_rel_pct"].get<double>(), 5.0);
}

TEST(BenchVoDataset, TimesARecordedSequenceAndRefusesAMissingOne) {
  const auto r = asv::testing::RunAsv("bench vo --dataset " + kSnippet.string() + " --frames 6 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"].get<int>(), 5);  // the first frame (no motion) is not timed
  EXPECT_EQ(j["dataset"], kSnippet.string());
  EXPECT_GT(j["inliers_median"].get<double>(), 20.0);
  EXPECT_GT(j["vo_ms_median"].get<double>(), 0.0);
  const auto bad = asv::testing::RunAsv("bench vo --dataset /nonexistent/seq --format kitti --json");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("/nonexistent/seq"), std::string::npos) << bad.err;
}

}  // namespace
