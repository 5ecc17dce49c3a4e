// The closed loop's perception and pose modes: the flag spellings parse to the
// enums and print back the same (report.json keeps them); others are bad input.
#include <gtest/gtest.h>

#include "closed_loop.h"

namespace asv::app {
namespace {

TEST(ClosedLoopModes, ParseAndNameRoundTrip) {
  for (PerceptionMode m : {PerceptionMode::kOracle, PerceptionMode::kVision}) {
    auto p = ParsePerceptionMode(PerceptionModeName(m));
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(*p, m);
  }
  for (PoseMode m : {PoseMode::kMocap, PoseMode::kVo}) {
    auto p = ParsePoseMode(PoseModeName(m));
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(*p, m);
  }
  EXPECT_EQ(PerceptionModeName(PerceptionMode::kVision), "vision");
  EXPECT_EQ(PoseModeName(PoseMode::kVo), "vo");
}

TEST(ClosedLoopModes, OtherSpellingsAreBadInputNamingTheFlag) {
  auto p = ParsePerceptionMode("Vision");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(p.status().message().find("--perception"), std::string::npos);
  auto q = ParsePoseMode("gps");
  ASSERT_FALSE(q.ok());
  EXPECT_NE(q.status().message().find("--pose"), std::string::npos);
}

TEST(ClosedLoopModes, VoPoseNeedsVisionPerception) {
  ClosedLoopOptions o;
  o.out_dir = "unused";
  o.pose = PoseMode::kVo;
  o.perception = PerceptionMode::kOracle;
  EXPECT_EQ(o.Validate().code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace asv::app
