// Tests of the cloud-file readers on hostile input (headers that lie about
// their size, junk lines, non-finite origins), against PCL on a real cloud, and
// of the OctoMap export's extent.
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "asv/core/io.h"
#include "asv/mapping/map_io.h"
#include "asv/mapping/voxel_grid.h"

namespace asv::mapping {
namespace {

namespace fs = std::filesystem;

// This process's scratch folder, removed when the process ends.
const fs::path& ScratchDir() {
  struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("asv_cloud_files_" + std::to_string(::getpid()));
    ~Scratch() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

fs::path Write(const std::string& name, const std::string& content) {
  const fs::path& dir = ScratchDir();
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << content;
  return dir / name;
}

const std::string kHead = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

// The message of a refused file, "" when it was read.
std::string Refusal(const std::string& name, const std::string& content) {
  auto r = ReadCloudFile(Write(name, content));
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput) << r.status().message();
  EXPECT_NE(r.status().message().find(name), std::string::npos) << r.status().message();
  return r.status().message();
}

TEST(ReadCloudFile, ReadsPclsAsciiAndBinaryLayoutsWithFieldsInAnyOrder) {
  auto a = ReadCloudFile(Write("a.pcd", "VERSION 0.7\nFIELDS intensity z y x\nSIZE 4 4 8 4\nTYPE F F F F\n"
                                        "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n9 3 2 1\n9 6 5 4\n"));
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ((*a)[0].points_W.size(), 2u);
  EXPECT_EQ((*a)[0].points_W[1], Eigen::Vector3d(4, 5, 6));
  std::string bin = "VERSION 0.7\nFIELDS rgb x y z\nSIZE 4 4 8 4\nTYPE U F F F\nWIDTH 1\nHEIGHT 1\nDATA binary\n";
  const std::uint32_t rgb = 7;
  const float x = 1.5f, z = -2.0f;
  const double y = 0.25;
  bin.append(reinterpret_cast<const char*>(&rgb), 4).append(reinterpret_cast<const char*>(&x), 4);
  bin.append(reinterpret_cast<const char*>(&y), 8).append(reinterpret_cast<const char*>(&z), 4);
  auto b = ReadCloudFile(Write("b.pcd", bin));
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ((*b)[0].points_W.at(0), Eigen::Vector3d(1.5, 0.25, -2.0));
}

TEST(ReadCloudFile, AgreesWithPclOnTheRealBunny) {
  const fs::path bunny = fs::path(ASV_SHARED_DATA_DIR) / "pcl" / "bun0.pcd";
  auto ours = ReadCloudFile(bunny);
  ASSERT_TRUE(ours.ok()) << ours.status().message();
  pcl::PointCloud<pcl::PointXYZ> theirs;
  ASSERT_EQ(pcl::io::loadPCDFile(bunny.string(), theirs), 0);
  ASSERT_EQ((*ours)[0].points_W.size(), theirs.size());
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    // PCL stores floats; ours are the same text read as doubles.
    EXPECT_NEAR((*ours)[0].points_W[i].x(), theirs[i].x, 1e-6);
    EXPECT_NEAR((*ours)[0].points_W[i].z(), theirs[i].z, 1e-6);
  }
}

TEST(ReadCloudFile, RefusesPcdHeadersThatLieAboutTheirSizeBeforeAllocating) {
  EXPECT_NE(Refusal("wide.pcd", kHead + "WIDTH 4000000000\nHEIGHT 1\nDATA binary\n").find("WIDTH"),
            std::string::npos);
  EXPECT_NE(Refusal("tall.pcd", kHead + "WIDTH 100000\nHEIGHT 100000\nDATA binary\n").find("WIDTH x HEIGHT"),
            std::string::npos);
  EXPECT_NE(Refusal("mismatch.pcd", kHead + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n").find("POINTS 3"),
            std::string::npos);
  EXPECT_NE(Refusal("short.pcd", kHead + "WIDTH 10\nDATA binary\n" + std::string(119, '\0')).find("truncated"),
            std::string::npos);
  std::string bomb = kHead + "WIDTH 1000\nHEIGHT 1\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {16, 0xffffffffu};
  bomb.append(reinterpret_cast<const char*>(sizes), 8).append(16, 'z');
  EXPECT_NE(Refusal("bomb.pcd", bomb).find("compressed"), std::string::npos);
  EXPECT_NE(Refusal("morse.pcd", kHead + "WIDTH 1\nDATA morse\n").find("morse.pcd:7"), std::string::npos);
  EXPECT_NE(Refusal("junk.pcd", "%%%\n@@@ ###\n").find("junk.pcd:1"), std::string::npos);
  EXPECT_NE(Refusal("nodata.pcd", kHead + "WIDTH 1\n").find("no DATA"), std::string::npos);
  // DATA as the file's last line, without a newline: no data follows.
  EXPECT_NE(Refusal("eof.pcd", kHead + "WIDTH 4\nDATA binary").find("truncated"), std::string::npos);
  EXPECT_NE(Refusal("eofz.pcd", kHead + "WIDTH 4\nDATA binary_compressed").find("compressed"), std::string::npos);
  EXPECT_NE(Refusal("eofa.pcd", kHead + "WIDTH 4\nDATA ascii").find("truncated"), std::string::npos);
  EXPECT_NE(Refusal("noxyz.pcd", "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n").find("x y z"),
            std::string::npos);
  EXPECT_NE(Refusal("size3.pcd", "FIELDS x y z\nSIZE 3 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n").find("SIZE"),
            std::string::npos);
}

TEST(ReadCloudFile, RefusesAsciiPcdDataThatDoesNotMatchItsHeader) {
  const std::string h = kHead + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n";
  EXPECT_EQ(Refusal("ok.pcd", h + "1 2 3\n4 5 6\n"), "");
  EXPECT_NE(Refusal("cols.pcd", h + "1 2 3\n4 5 6 7\n").find("cols.pcd:11"), std::string::npos);
  EXPECT_NE(Refusal("word.pcd", h + "1 2 3\n4 five 6\n").find("'five'"), std::string::npos);
  EXPECT_NE(Refusal("few.pcd", h + "1 2 3\n").find("truncated"), std::string::npos);
  EXPECT_NE(Refusal("many.pcd", h + "1 2 3\n4 5 6\n7 8 9\n").find("more data lines"), std::string::npos);
}

TEST(ReadCloudFile, TextCloudsTakeNumericColumnsOnlyAndFiniteOrigins) {
  EXPECT_EQ(Refusal("extra.xyz", "1 2 3 0.5 7\n# comment\n4 5 6\n"), "");
  EXPECT_NE(Refusal("junk.xyz", "1 2 3\n1 2 3abc\n").find("junk.xyz:2"), std::string::npos);
  EXPECT_NE(Refusal("two.xyz", "1 2\n").find("two.xyz:1"), std::string::npos);
  EXPECT_NE(Refusal("node3.xyz", "NODE 0 0 1\n1 2 3\n").find("NODE x y z roll pitch yaw"), std::string::npos);
  EXPECT_NE(Refusal("nodenan.xyz", "NODE nan 0 1 0 0 0\n1 2 3\n").find("not finite"), std::string::npos);
  // Non-finite points stay (the grid skips and counts them).
  auto r = ReadCloudFile(Write("nanpt.xyz", "nan 0 0\ninf 1 1\n1 2 3\n"));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ((*r)[0].points_W.size(), 3u);
}

TEST(CheckCloudExtent, RefusesOriginsAndPointsBeyondOctoMapsKeysAtTheResolution) {
  const double r = 0.1;
  const double edge = OctoMapExtentM(r) - r;  // 3276.7 m
  std::vector<Scan> scans(1);
  scans[0].points_W = {{1, 2, 3}, {std::nan(""), 0, 0}, {edge - 0.01, 0, 0}};
  EXPECT_TRUE(CheckCloudExtent(scans, Eigen::Vector3d::Zero(), r, "c.xyz", "--origin").ok());
  scans[0].points_W.push_back({0, -edge - 0.01, 0});
  const Status far = CheckCloudExtent(scans, Eigen::Vector3d::Zero(), r, "c.xyz", "--origin");
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.message().find("c.xyz: point 4 of scan 1"), std::string::npos) << far.message();
  scans[0].points_W.pop_back();
  const Status origin = CheckCloudExtent(scans, Eigen::Vector3d(5e5, 4e6, 5), r, "c.xyz", "--origin");
  ASSERT_FALSE(origin.ok());
  EXPECT_NE(origin.message().find("--origin"), std::string::npos);
  // Ten times coarser cubes: ten times the extent.
  EXPECT_TRUE(CheckCloudExtent(scans, Eigen::Vector3d(30000, 0, 0), 1.0, "c.xyz", "--origin").ok());
}

TEST(ExportColorOctoMap, AGridWhoseCubesAreAllBeyondTheKeysExportsAnEmptyTree) {
  VoxelGridOptions o;
  VoxelGrid grid(o);
  grid.SetStates({Eigen::Vector3d(5000, 0, 0)}, CellState::kObstacle);
  const fs::path& dir = ScratchDir();
  fs::create_directories(dir);
  auto ot = ExportColorOctoMap(grid, dir / "map.ot");
  ASSERT_TRUE(ot.ok()) << ot.status().message();
  EXPECT_EQ(ot->skipped, 1u);
  EXPECT_EQ(ot->occupied + ot->free, 0u);
  auto bt = ExportOctoMapBinary(grid, dir / "map.bt");
  ASSERT_TRUE(bt.ok());
  EXPECT_EQ(bt->skipped, 1u);
}

}  // namespace
}  // namespace asv::mapping
