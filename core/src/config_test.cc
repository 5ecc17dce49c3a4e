#include "asv/core/config.h"

#include <string>
#include <utility>
#include <vector>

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

TEST(ConfigDocument, AStringListTakesOneScalarOrAListOfScalarsAndRefusesAMap) {
  auto doc = ConfigDocument::Parse("one: 1-3\nmany: [a, 2, c]\nbad: {x: 1}\n", "s.yaml");
  ASSERT_TRUE(doc.ok());
  ConfigReader r = doc->Root();
  std::vector<std::string> one, many, bad = {"kept"};
  r.Optional("one", &one);
  r.Optional("many", &many);
  EXPECT_EQ(one, std::vector<std::string>({"1-3"}));
  EXPECT_EQ(many, std::vector<std::string>({"a", "2", "c"}));
  r.Optional("bad", &bad);
  EXPECT_EQ(bad, std::vector<std::string>({"kept"}));
  const Status s = doc->Finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("s.yaml:3"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("bad"), std::string::npos) << s.message();
}

TEST(ConfigDocument, AQuotedStringThatDoesNotCloseOnItsLineIsNamedAtItsLine) {
  const std::pair<std::string, std::string> bad[] = {
      {"a: 1\nname: \"wall\nbounds: {min: [0, 0, 0]}\n", "q.yaml:2: unterminated quoted string"},
      {"a: 1\nname: 'wall\nb: 2\n", "q.yaml:2: unterminated quoted string"},
      {"list:\n  - ok\n  - \"open\n", "q.yaml:3: unterminated quoted string"},
      {"\"key: 1\nb: 2\n", "q.yaml:1: unterminated quoted string"},
      {"a: \"multi\n  line\"\n", "q.yaml:1: unterminated quoted string"},
      {"a: \"escaped line \\\n  break\"\n", "q.yaml:1: unterminated quoted string"},
      // Ends at the next quote, then yaml-cpp fails on line 3: the cause is line 1.
      {"name: \"wall\nb: 1\nc: \"x y\"\n", "q.yaml:1: unterminated quoted string"},
      {"\xEF\xBB\xBF" "a: 1\nb: \"x\n", "q.yaml:2: unterminated quoted string"}};
  for (const auto& [text, message] : bad) {
    auto doc = ConfigDocument::Parse(text, "q.yaml");
    ASSERT_FALSE(doc.ok()) << text;
    EXPECT_NE(doc.status().message().find(message), std::string::npos) << text << "\n" << doc.status().message();
  }
  auto good = ConfigDocument::Parse(
      "a: \"x \\\" y\"  # a comment with a \" in it\nb: 'it''s'\nc: [\"p, q\", 'r']\nd: don't\n\"e\": 1\n", "g.yaml");
  ASSERT_TRUE(good.ok()) << good.status().message();
  std::string a, b, d;
  ConfigReader r = good->Root();
  r.Required("a", &a);
  r.Required("b", &b);
  r.Required("d", &d);
  EXPECT_EQ(a, "x \" y");
  EXPECT_EQ(b, "it's");
  EXPECT_EQ(d, "don't");
  // A malformed file without a quote keeps yaml-cpp's own message.
  auto other = ConfigDocument::Parse("a: [1, 2\nb: 'ok'\n", "m.yaml");
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.status().message().find("malformed YAML"), std::string::npos) << other.status().message();
}

}  // namespace
}  // namespace asv
