// The Moving AI map reader on hostile headers (a size that would allocate
// gigabytes before one voxel is read) and on the real benchmark map.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "asv/planning/supercover.h"

namespace asv::planning {
namespace {

namespace fs = std::filesystem;

fs::path WriteMap(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("asv_movingai_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(LoadMovingAiMap, RefusesHeadersDeclaringMoreVoxelsThanTheLimitBeforeAllocating) {
  // 105 x 132 x 150150 = 2.08e9 voxels: the fuzzer's out-of-memory input.
  for (const std::string header : {"voxel 105 132 150150\n", "voxel 2048 2048 2048\n", "voxel 65536 65536 1\n"}) {
    const fs::path p = WriteMap("big.3dmap", header + "1 2 3\n");
    auto m = LoadMovingAiMap(p);
    ASSERT_FALSE(m.ok()) << header;
    EXPECT_NE(m.status().message().find(p.string() + ":1:"), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find("at most"), std::string::npos);
    fs::remove(p);
  }
  const fs::path ok = WriteMap("edge.3dmap", "voxel 512 512 1024\n1 2 3\n");  // exactly the limit
  EXPECT_TRUE(LoadMovingAiMap(ok).ok());
  fs::remove(ok);
}

TEST(LoadMovingAiMap, ReadsTheRealBenchmarkMap) {
  auto m = LoadMovingAiMap(fs::path(ASV_SHARED_DATA_DIR) / "movingai" / "Simple.3dmap");
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(m->nx(), 105);
  EXPECT_EQ(m->ny(), 132);
  EXPECT_EQ(m->nz(), 105);
}

TEST(ParseMovingAiMap, ParsesTheTextLoadMovingAiMapReads) {
  std::istringstream good("voxel 4 3 2\n\n1 2 1\n3 0 0\n");
  auto m = ParseMovingAiMap(good, "m.3dmap");
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(m->nx(), 4);
  EXPECT_EQ(m->CountBlocked(), 2);
  EXPECT_TRUE(m->Blocked(1, 2, 1));
  EXPECT_FALSE(m->Blocked(1, 2, 0));
  std::istringstream outside("voxel 4 3 2\n1 2 1\n4 0 0\n");
  auto bad = ParseMovingAiMap(outside, "m.3dmap");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("m.3dmap:3: voxel (4, 0, 0) outside the 4x3x2 map"), std::string::npos)
      << bad.status().message();
  std::istringstream over("voxel 4 3 2\n");
  auto refused = ParseMovingAiMap(over, "m.3dmap", 23);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("m.3dmap:1:"), std::string::npos) << refused.status().message();
  EXPECT_NE(refused.status().message().find("at most 23 voxels"), std::string::npos) << refused.status().message();
}

}  // namespace
}  // namespace asv::planning
