#include "asv/executive/command_script.h"

#include <gtest/gtest.h>

namespace asv::executive {
namespace {

TEST(CommandScript, ParsesTheMixedInitiativeScript) {
  auto s = ParseCommandScript(
      "# mixed initiative\n5 suspend\n8 resume\n12 teleop on\n12.5 teleop vel 0.1 0 0 0\n16 teleop off\n"
      "\n20 speed 0.1 0.2\n21 goto 1 2 0.5 90\n",
      "cmds.txt");
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_EQ(s->size(), 7u);
  EXPECT_EQ((*s)[0].kind, CommandKind::kSuspend);
  EXPECT_EQ((*s)[0].t, 5 * kNsPerSecond);
  EXPECT_EQ((*s)[0].line, 2);
  EXPECT_EQ((*s)[3].kind, CommandKind::kTeleopVel);
  EXPECT_DOUBLE_EQ((*s)[3].values[0], 0.1);
  EXPECT_EQ((*s)[6].kind, CommandKind::kGoTo);
  EXPECT_DOUBLE_EQ((*s)[6].values[3], 90.0);
}

TEST(CommandScript, MalformedLineNamesFileAndLine) {
  auto s = ParseCommandScript("1 takeoff\n2 goto 1 2\n", "cmds.txt");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("cmds.txt:2"), std::string::npos) << s.status().message();
  EXPECT_NE(s.status().message().find("usage: goto x y z yaw_deg"), std::string::npos);
  auto t = ParseCommandScript("soon takeoff\n", "c.txt");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("c.txt:1"), std::string::npos);
  auto u = ParseCommandScript("3 takeoff\n1 land\n", "c.txt");
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.status().message().find("c.txt:2"), std::string::npos);
  auto v = ParseCommandScript("3 fly\n", "c.txt");
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.status().message().find("unknown command 'fly'"), std::string::npos);
}

TEST(CommandScript, RejectsBadValues) {
  EXPECT_FALSE(ParseCommand("speed 0.3 0.1").ok());
  EXPECT_FALSE(ParseCommand("teleop sideways").ok());
  EXPECT_FALSE(ParseCommand("goto 1 2 x 0").ok());
  EXPECT_FALSE(ParseCommand("pinspect 1 1 1 1 1 1").ok());
  EXPECT_FALSE(ParseCommand("vinspect 1 1 1 0 0 0 1 1").ok());
  EXPECT_TRUE(ParseCommand("vinspect 1 1 1 0 -1 0 1.5 1").ok());
  EXPECT_TRUE(ParseCommand("teleop off").ok());
}

}  // namespace
}  // namespace asv::executive
