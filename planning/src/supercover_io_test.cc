// The Moving AI map reader on hostile headers (a size that would allocate
// gigabytes before one voxel is read) and on the real benchmark map.
#include <unistd.h>

#include <filesystem>
#include <fstream>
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

}  // namespace
}  // namespace asv::planning
