#include "asv/sim/sensor_faults.h"

#include <gtest/gtest.h>

namespace asv::sim {
namespace {

TEST(SensorFaults, ParsesABlackout) {
  auto f = ParseSensorFault("blackout:30:2.5", 100.0);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_EQ(f->kind, SensorFaultKind::kCameraBlackout);
  EXPECT_DOUBLE_EQ(f->start_s, 30.0);
  EXPECT_DOUBLE_EQ(f->duration_s, 2.5);
  EXPECT_EQ(f->start_ns(), 30'000'000'000);
  EXPECT_EQ(f->end_ns(), 32'500'000'000);
  EXPECT_FALSE(f->Active(29'999'999'999));
  EXPECT_TRUE(f->Active(30'000'000'000));
  EXPECT_FALSE(f->Active(32'500'000'000));
  EXPECT_EQ(SensorFaultName(f->kind), "blackout");
}

TEST(SensorFaults, MalformedValuesSayWhatIsWrong) {
  struct Case {
    const char* text;
    const char* says;
  };
  for (const Case& c : {Case{"", "unknown fault kind"}, Case{"dropout:1:2", "unknown fault kind 'dropout'"},
                        Case{"blackout", "missing start time"}, Case{"blackout:3", "missing duration"},
                        Case{"blackout:x:2", "start time 'x' is not a number"},
                        Case{"blackout:3:", "duration '' is not a number"}, Case{"blackout:1:2:3", "too many"},
                        Case{"blackout:-1:2", ">= 0"}, Case{"blackout:1:0", "> 0"}, Case{"blackout:1:nan", "not a number"},
                        Case{"blackout:inf:1", "not a number"}, Case{"blackout:1e400:1", "not a number"},
                        Case{"blackout:1e10:1", "start time 10000000000 s is not before the end of the run at 100 s"},
                        Case{"blackout:100:1", "not before the end of the run"},
                        Case{"blackout:1:1e10", "duration 10000000000 s is longer than the run's limit of 100 s"}}) {
    auto f = ParseSensorFault(c.text, 100.0);
    ASSERT_FALSE(f.ok()) << c.text;
    EXPECT_EQ(f.status().code(), StatusCode::kInvalidInput) << c.text;
    EXPECT_NE(f.status().message().find(c.says), std::string::npos) << c.text << ": " << f.status().message();
    EXPECT_NE(f.status().message().find("blackout:T:D"), std::string::npos) << c.text;
  }
}

TEST(SensorFaults, AFaultMayLastToTheEndOfTheRun) {
  auto f = ParseSensorFault("blackout:99.5:100", 100.0);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_TRUE(f->Active(99'999'000'000));
}

TEST(SensorFaults, BlackoutsMayOverlap) {
  const std::vector<SensorFault> faults = {*ParseSensorFault("blackout:1:1", 100.0), *ParseSensorFault("blackout:1.5:1", 100.0)};
  EXPECT_FALSE(CameraBlackedOut(faults, 999'000'000));
  EXPECT_TRUE(CameraBlackedOut(faults, 1'000'000'000));
  EXPECT_TRUE(CameraBlackedOut(faults, 2'200'000'000));
  EXPECT_FALSE(CameraBlackedOut(faults, 2'500'000'000));
  EXPECT_FALSE(CameraBlackedOut({}, 0));
}

}  // namespace
}  // namespace asv::sim
