#include "asv/core/config.h"

#include <gtest/gtest.h>

namespace asv {
namespace {

TEST(ConfigDocument, UnknownKeyIsAnErrorNamingFileLineAndKey) {
  auto doc = ConfigDocument::Parse("a: 1\nchild:\n  b: 2\n  typo: 3\n", "test.yaml");
  ASSERT_TRUE(doc.ok());
  ConfigReader r = doc->Root();
  int a = 0, b = 0;
  r.Required("a", &a);
  r.Child("child").Required("b", &b);
  Status s = doc->Finish();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("test.yaml:4"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("child.typo"), std::string::npos) << s.message();
}

TEST(ConfigDocument, WrongTypeNamesTheKey) {
  auto doc = ConfigDocument::Parse("speed: fast\n", "f.yaml");
  ASSERT_TRUE(doc.ok());
  double v = 0;
  doc->Root().Required("speed", &v);
  Status s = doc->Finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("f.yaml:1: key 'speed': expected a number"), std::string::npos) << s.message();
}

TEST(ConfigDocument, MissingRequiredKeyAndMalformedYamlAreErrors) {
  auto doc = ConfigDocument::Parse("x: 1\n", "m.yaml");
  ASSERT_TRUE(doc.ok());
  ConfigReader r = doc->Root();
  int x = 0;
  std::string name;
  r.Required("x", &x);
  r.Required("name", &name);
  EXPECT_NE(doc->Finish().message().find("missing required key"), std::string::npos);
  auto bad = ConfigDocument::Parse("a: [1, 2\n", "bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.yaml"), std::string::npos);
}

TEST(ConfigDocument, OptionalKeepsDefaultAndReadsSequences) {
  auto doc = ConfigDocument::Parse("items:\n  - {v: 1.5}\n  - {v: 2.5}\n", "s.yaml");
  ASSERT_TRUE(doc.ok());
  ConfigReader r = doc->Root();
  double absent = 7.0;
  r.Optional("absent", &absent);
  double sum = 0;
  for (ConfigReader item : r.Sequence("items")) {
    double v = 0;
    item.Required("v", &v);
    sum += v;
  }
  EXPECT_TRUE(doc->Finish().ok());
  EXPECT_EQ(absent, 7.0);
  EXPECT_EQ(sum, 4.0);
}

}  // namespace
}  // namespace asv
