// The grid against its peers on real data: PCL (Stanford bunny), OctoMap (the
// real scan shipped with liboctomap-dev, geb079.bt), and the file formats.
#include "asv/mapping/map_io.h"

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include "asv/core/io.h"
#include "asv/mapping/octomap_baseline.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::mapping {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using Key = std::tuple<int, int, int>;

const fs::path kOctomapData = "/usr/share/doc/liboctomap-dev/examples/data";
const fs::path kBunny = fs::path(ASV_SHARED_DATA_DIR) / "pcl" / "bun0.pcd";

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("asv_mapping_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::set<Key> Occupied(const VoxelGrid& g) {
  std::set<Key> s;
  g.ForEachCube([&](const CubeInfo& c) {
    if (c.state == CellState::kObstacle || c.state == CellState::kOccupied) s.insert({c.index.x(), c.index.y(), c.index.z()});
  });
  return s;
}

std::set<Key> ToSet(const std::vector<Eigen::Vector3i>& v) {
  std::set<Key> s;
  for (const auto& c : v) s.insert({c.x(), c.y(), c.z()});
  return s;
}

std::set<Key> OccupiedLeaves(const octomap::OcTree& t) {
  std::set<Key> s;
  const int depth = static_cast<int>(t.getTreeDepth());
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    if (!t.isNodeOccupied(*it)) continue;
    const int n = 1 << (depth - static_cast<int>(it.getDepth()));
    const octomap::OcTreeKey k = it.getIndexKey();
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) s.insert({k[0] + x - 32768, k[1] + y - 32768, k[2] + z - 32768});
  }
  return s;
}

TEST(MapIo, BunnyAtTwoCentimetresGivesPclsVoxelCount) {
  auto scans = ReadCloudFile(kBunny);
  ASSERT_TRUE(scans.ok()) << scans.status().ToString();
  ASSERT_EQ(scans->size(), 1u);
  ASSERT_EQ((*scans)[0].points_W.size(), 397u);
  VoxelGridOptions o;
  o.resolution_m = 0.02;
  VoxelGrid g(o);
  const Vector3d origin = Vector3d(0, 0, 1);  // the bunny lies within 0.3 m of the origin
  g.InsertPoints((*scans)[0].points_W, origin, 0, 0.0);
  const auto n = g.CountByState();
  // One insert = one camera position: every hit cube holds one inlier (occupied).
  EXPECT_EQ(n[static_cast<int>(CellState::kOccupied)], 103u);
  EXPECT_EQ(n[static_cast<int>(CellState::kObstacle)], 0u);
  // PCL's VoxelGrid on the same file, here, agrees (and the data README says 103).
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  ASSERT_EQ(pcl::io::loadPCDFile(kBunny.string(), *cloud), 0);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(cloud);
  vg.setLeafSize(0.02f, 0.02f, 0.02f);
  pcl::PointCloud<pcl::PointXYZ> out;
  vg.filter(out);
  EXPECT_EQ(out.size(), 103u);
  // FilterCloud wraps the same filter.
  CloudFilterOptions fo;
  fo.voxel_leaf_m = 0.02;
  EXPECT_EQ(FilterCloud((*scans)[0].points_W, fo).size(), 103u);
}

TEST(MapIo, StatisticalOutlierFilterDropsAFarPoint) {
  auto scans = ReadCloudFile(kBunny);
  ASSERT_TRUE(scans.ok());
  std::vector<Vector3d> pts = (*scans)[0].points_W;
  pts.emplace_back(5.0, 5.0, 5.0);
  CloudFilterOptions fo;
  fo.outlier_mean_k = 8;
  const auto out = FilterCloud(pts, fo);
  EXPECT_LT(out.size(), pts.size());
  for (const Vector3d& p : out) EXPECT_LT(p.norm(), 1.0);
}

// The real scan (88,206 points, taken from the origin, as OctoMap's own tests
// insert it) at 0.1 m: the occupied set of this grid (endpoint cubes, each with an
// inlier) against OctoMap's insertPointCloud (endpoints occupied, rays free; for
// one scan its occupied leaves are exactly the endpoint cells). Like with like:
// both with free-space ray casting, both with maxrange unlimited.
TEST(MapIo, RealScanOccupiedCubesAgreeWithOctoMap) {
  const fs::path dir = TempDir("scan");
  const fs::path dat = dir / "scan.dat";
  const std::string cmd = "bzip2 -dc '" + (kOctomapData / "scan.dat.bz2").string() + "' > '" + dat.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  auto scans = ReadCloudFile(dat);
  ASSERT_TRUE(scans.ok()) << scans.status().ToString();
  ASSERT_EQ(scans->size(), 1u);
  const std::vector<Vector3d>& pts = (*scans)[0].points_W;
  ASSERT_EQ(pts.size(), 88206u);
  double max_r = 0;
  for (const Vector3d& p : pts) max_r = std::max(max_r, p.norm());
  VoxelGridOptions o;
  o.resolution_m = 0.1;
  o.max_range_m = max_r + 1.0;
  o.max_distance_m = 0.5;
  VoxelGrid g(o);
  const InsertStats st = g.InsertPoints(pts, Vector3d::Zero(), 0, 0.0);
  EXPECT_EQ(st.skipped_range + st.skipped_nonfinite, 0u);
  OctoMapBaseline om(0.1, -1.0);
  const double om_ms = om.InsertPointCloud(pts, Vector3d::Zero());
  const std::set<Key> a = Occupied(g), b = ToSet(om.OccupiedCubes());
  std::size_t both = 0;
  for (const Key& k : a) both += b.count(k);
  const double agreement = static_cast<double>(both) / static_cast<double>(a.size() + b.size() - both);
  std::printf("scan.dat: ours %zu cubes in %.1f ms, octomap %zu in %.1f ms, agreement %.5f\n", a.size(), st.time_ms,
              b.size(), om_ms, agreement);
  // Differences can only come from OctoMap's float coordinates at cube borders.
  EXPECT_GE(agreement, 0.99);
  fs::remove_all(dir);
}

TEST(MapIo, ScanGraphReadsEveryScanWithItsOrigin) {
  auto scans = ReadCloudFile(kOctomapData / "spherical_scan.graph");
  ASSERT_TRUE(scans.ok()) << scans.status().ToString();
  octomap::ScanGraph graph;
  ASSERT_TRUE(graph.readBinary((kOctomapData / "spherical_scan.graph").string()));
  ASSERT_EQ(scans->size(), graph.size());
  std::size_t k = 0;
  for (auto it = graph.begin(); it != graph.end(); ++it, ++k) {
    const octomap::ScanNode* n = *it;
    ASSERT_EQ((*scans)[k].points_W.size(), n->scan->size());
    EXPECT_TRUE((*scans)[k].has_origin);
    EXPECT_NEAR((*scans)[k].origin_W.x(), n->pose.trans().x(), 1e-6);
  }
  // Endpoint-only insertion of every scan (threshold 1, no rays, no hover guard)
  // against OctoMap's updateNode loop: the same occupied cubes.
  VoxelGridOptions o;
  o.obstacle_threshold = 1;
  o.ray_clearing = false;
  o.max_distance_m = 0.5;
  VoxelGrid g(o);
  OctoMapBaseline om(0.1, -1.0);
  for (const Scan& s : *scans) {
    g.InsertPoints(s.points_W, s.origin_W, 0, 0.0);
    om.UpdateEndpoints(s.points_W);
  }
  const std::set<Key> a = Occupied(g), b = ToSet(om.OccupiedCubes());
  std::size_t both = 0;
  for (const Key& key : a) both += b.count(key);
  EXPECT_GE(static_cast<double>(both) / static_cast<double>(a.size() + b.size() - both), 0.99);
}

TEST(MapIo, Geb079ImportsAndExportsBackWithTheSameOccupiedSet) {
  const fs::path src = kOctomapData / "geb079.bt";
  octomap::OcTree original(0.1);
  ASSERT_TRUE(original.readBinary(src.string()));
  VoxelGridOptions o;
  o.resolution_m = original.getResolution();  // 0.08 m
  o.max_distance_m = 2 * o.resolution_m;
  VoxelGrid g(o);
  OctoMapImportOptions io;
  io.import_free = false;  // the occupied set is what is compared
  auto st = ImportOctoMapBinary(src, io, &g);
  ASSERT_TRUE(st.ok()) << st.status().ToString();
  const fs::path dir = TempDir("geb");
  ASSERT_TRUE(ExportOctoMapBinary(g, dir / "map.bt").ok());
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary((dir / "map.bt").string()));
  EXPECT_DOUBLE_EQ(back.getResolution(), original.getResolution());
  const std::set<Key> a = OccupiedLeaves(original), b = OccupiedLeaves(back);
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a.size(), st->occupied_cubes);
  EXPECT_EQ(a, b);
  fs::remove_all(dir);
}

TEST(MapIo, ExportsReadBackInOctoMapAndPcl) {
  VoxelGridOptions o;
  o.initial_state = CellState::kUnknown;
  o.hover_guard_m = -1;
  VoxelGrid g(o);
  const Vector3d wall(2.05, 0.05, 0.05);
  for (int i = 0; i < 4; ++i) g.InsertPoints({wall, Vector3d(2.05, 0.55, 0.05)}, Vector3d(0.05, 0.05, 0.05), i, 0);
  g.MarkTarget(Vector3d(0.05, 1.05, 0.05), {});
  const fs::path dir = TempDir("export");
  auto bt = ExportOctoMapBinary(g, dir / "map.bt");
  ASSERT_TRUE(bt.ok());
  EXPECT_EQ(bt->occupied, 2u);
  octomap::OcTree t(0.1);
  ASSERT_TRUE(t.readBinary((dir / "map.bt").string()));
  octomap::OcTreeNode* n = t.search(wall.x(), wall.y(), wall.z());
  ASSERT_NE(n, nullptr);
  EXPECT_TRUE(t.isNodeOccupied(n));
  octomap::OcTreeNode* f = t.search(1.05, 0.05, 0.05);  // on the ray: observed free
  ASSERT_NE(f, nullptr);
  EXPECT_FALSE(t.isNodeOccupied(f));
  EXPECT_EQ(t.search(1.05, 3.05, 0.05), nullptr);  // never observed: unknown
  ASSERT_TRUE(ExportColorOctoMap(g, dir / "map.ot").ok());
  std::unique_ptr<octomap::AbstractOcTree> at(octomap::AbstractOcTree::read((dir / "map.ot").string()));
  ASSERT_NE(at, nullptr);
  auto* ct = dynamic_cast<octomap::ColorOcTree*>(at.get());
  ASSERT_NE(ct, nullptr);
  octomap::ColorOcTreeNode* cn = ct->search(0.05, 1.05, 0.05);
  ASSERT_NE(cn, nullptr);
  EXPECT_EQ(cn->getColor().g, kStateColors[static_cast<int>(CellState::kTarget)][1]);
  auto npts = ExportObstacleCloud(g, dir / "cloud.pcd");
  ASSERT_TRUE(npts.ok());
  EXPECT_EQ(*npts, 2u);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile((dir / "cloud.pcd").string(), cloud), 0);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_FLOAT_EQ(cloud[0].intensity, 4.0f);
  EXPECT_NEAR(cloud[0].x, 2.05f, 1e-5);
  fs::remove_all(dir);
}

TEST(MapIo, BadCloudFilesAreReportedNamingTheFile) {
  const fs::path dir = TempDir("bad");
  auto missing = ReadCloudFile(dir / "nope.pcd");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("nope.pcd"), std::string::npos);
  // A binary PCD cut in the middle of its data.
  pcl::PointCloud<pcl::PointXYZ> c;
  for (int i = 0; i < 100; ++i) c.push_back(pcl::PointXYZ(i * 0.1f, 0, 0));
  ASSERT_EQ(pcl::io::savePCDFileBinary((dir / "full.pcd").string(), c), 0);
  auto full = ReadFile(dir / "full.pcd");
  ASSERT_TRUE(full.ok());
  ASSERT_TRUE(WriteFileAtomic(dir / "cut.pcd", full->substr(0, full->size() - 200)).ok());
  auto cut = ReadCloudFile(dir / "cut.pcd");
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(cut.status().message().find("cut.pcd"), std::string::npos);
  // A truncated scan graph.
  auto graph = ReadFile(kOctomapData / "spherical_scan.graph");
  ASSERT_TRUE(graph.ok());
  ASSERT_TRUE(WriteFileAtomic(dir / "cut.graph", graph->substr(0, graph->size() / 2)).ok());
  auto cg = ReadCloudFile(dir / "cut.graph");
  ASSERT_FALSE(cg.ok());
  EXPECT_NE(cg.status().message().find("cut.graph"), std::string::npos);
  // Text: a line cut after two numbers; NaN / inf parse and are skipped by the grid.
  ASSERT_TRUE(WriteFileAtomic(dir / "cut.xyz", "1 2 3\n4 5 6\n7 8").ok());
  auto ct = ReadCloudFile(dir / "cut.xyz");
  ASSERT_FALSE(ct.ok());
  EXPECT_NE(ct.status().message().find("cut.xyz:3"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(dir / "nan.xyz", "# x y z\n1 2 3\nnan 0 0\n0 inf 0\n").ok());
  auto nan = ReadCloudFile(dir / "nan.xyz");
  ASSERT_TRUE(nan.ok());
  VoxelGrid g{VoxelGridOptions{}};
  const InsertStats st = g.InsertPoints((*nan)[0].points_W, Vector3d::Zero(), 0, 0);
  EXPECT_EQ(st.skipped_nonfinite, 2u);
  EXPECT_EQ(st.counted, 1u);
  // A truncated .bt import.
  auto bt = ReadFile(kOctomapData / "geb079.bt");
  ASSERT_TRUE(bt.ok());
  ASSERT_TRUE(WriteFileAtomic(dir / "cut.bt", bt->substr(0, bt->size() / 3)).ok());
  auto imp = ImportOctoMapBinary(dir / "cut.bt", {}, &g);
  ASSERT_FALSE(imp.ok());
  EXPECT_NE(imp.status().message().find("cut.bt"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace asv::mapping
