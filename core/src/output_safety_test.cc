// Tests of the hostile-input edges in core: output folders that must never
// destroy data, file names from users' text, the nanosecond clock's range, and
// the YAML loader's duplicate keys, nesting and number bounds.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "asv/core/config.h"
#include "asv/core/interrupt.h"
#include "asv/core/io.h"
#include "asv/core/scenario.h"
#include "asv/core/time.h"

namespace asv {
namespace {

namespace fs = std::filesystem;

// A fresh folder under the temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "asv_safety_XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Runs f with the working folder set to dir.
template <typename F>
void InFolder(const fs::path& dir, F f) {
  const fs::path old = fs::current_path();
  fs::current_path(dir);
  f();
  fs::current_path(old);
}

TEST(StagedDirectory, RefusesTheWorkingFolderAndItsAncestorsEvenWithForce) {
  TempDir t;
  fs::create_directories(t.path() / "work");
  std::ofstream(t.path() / "work" / "keep.txt") << "data";
  InFolder(t.path() / "work", [&] {
    for (const char* out : {".", "./", "..", "../..", "/"}) {
      auto s = StagedDirectory::Create(out, /*replace_existing=*/true);
      ASSERT_FALSE(s.ok()) << out;
      EXPECT_EQ(s.status().code(), StatusCode::kInvalidInput) << out;
      EXPECT_NE(s.status().message().find("working folder"), std::string::npos) << s.status().message();
    }
  });
  EXPECT_TRUE(fs::exists(t.path() / "work" / "keep.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(t.path()), fs::directory_iterator()), 1);  // no staging left
}

TEST(StagedDirectory, RefusesAnOutputThatIsOrHoldsAnInputEvenWithForce) {
  TempDir t;
  const fs::path cloud = t.path() / "cloud.xyz";
  std::ofstream(cloud) << "1 2 3\n";
  fs::create_directories(t.path() / "seq" / "mav0");
  for (const auto& [out, in] : std::vector<std::pair<fs::path, fs::path>>{
           {cloud, cloud}, {t.path() / "seq", t.path() / "seq" / "mav0"}, {t.path() / "seq/", t.path() / "seq"}}) {
    auto s = StagedDirectory::Create(out, /*replace_existing=*/true, {in});
    ASSERT_FALSE(s.ok()) << out;
    EXPECT_NE(s.status().message().find("would replace the input"), std::string::npos) << s.status().message();
  }
  // A symbolic link to the input names it too.
  fs::create_symlink(cloud, t.path() / "link.xyz");
  EXPECT_FALSE(StagedDirectory::Create(cloud, true, {t.path() / "link.xyz"}).ok());
  EXPECT_EQ(*ReadFile(cloud), "1 2 3\n");
  // An output inside the input's folder is fine.
  auto inside = StagedDirectory::Create(t.path() / "seq" / "out", false, {t.path() / "seq"});
  EXPECT_TRUE(inside.ok()) << inside.status().message();
}

TEST(StagedDirectory, RefusesAnExistingFileWithoutForceAndUsesAnEmptyFolder) {
  TempDir t;
  std::ofstream(t.path() / "file") << "x";
  auto file = StagedDirectory::Create(t.path() / "file");
  ASSERT_FALSE(file.ok());
  EXPECT_NE(file.status().message().find("--force"), std::string::npos);
  EXPECT_EQ(*ReadFile(t.path() / "file"), "x");
  fs::create_directories(t.path() / "empty");
  auto empty = StagedDirectory::Create(t.path() / "empty");
  ASSERT_TRUE(empty.ok()) << empty.status().message();
  ASSERT_TRUE(WriteFileAtomic(empty->path() / "a.txt", "a").ok());
  ASSERT_TRUE(empty->Commit().ok());
  EXPECT_EQ(*ReadFile(t.path() / "empty" / "a.txt"), "a");
}

TEST(StagedDirectory, RemovesTheParentFoldersItCreatedWhenNotCommitted) {
  TempDir t;
  { auto s = StagedDirectory::Create(t.path() / "a" / "b" / "out"); ASSERT_TRUE(s.ok()); }
  EXPECT_FALSE(fs::exists(t.path() / "a"));
  EXPECT_TRUE(fs::is_empty(t.path()));
  // Parents that existed before stay, and so does anything else in them.
  fs::create_directories(t.path() / "a");
  std::ofstream(t.path() / "a" / "keep") << "k";
  { auto s = StagedDirectory::Create(t.path() / "a" / "b" / "c" / "out"); ASSERT_TRUE(s.ok()); }
  EXPECT_TRUE(fs::exists(t.path() / "a" / "keep"));
  EXPECT_FALSE(fs::exists(t.path() / "a" / "b"));
  // Committed: the parents stay.
  {
    auto s = StagedDirectory::Create(t.path() / "x" / "y" / "out");
    ASSERT_TRUE(s.ok());
    ASSERT_TRUE(s->Commit().ok());
  }
  EXPECT_TRUE(fs::is_directory(t.path() / "x" / "y" / "out"));
}

TEST(StagedDirectory, ForceReplacesASymbolicLinkNotItsTarget) {
  TempDir t;
  fs::create_directories(t.path() / "precious");
  std::ofstream(t.path() / "precious" / "data") << "d";
  fs::create_directory_symlink(t.path() / "precious", t.path() / "out");
  auto s = StagedDirectory::Create(t.path() / "out", /*replace_existing=*/true);
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_TRUE(s->Commit().ok());
  EXPECT_EQ(*ReadFile(t.path() / "precious" / "data"), "d");
  EXPECT_FALSE(fs::is_symlink(t.path() / "out"));
}

TEST(SafeFileName, NeverLeavesTheFolderAndStaysShort) {
  EXPECT_EQ(SafeFileName("indoor-test1"), "indoor-test1");
  EXPECT_EQ(SafeFileName("../../x"), "_.._x");
  EXPECT_EQ(SafeFileName("/etc/passwd"), "_etc_passwd");
  EXPECT_EQ(SafeFileName(".."), "unnamed");
  EXPECT_EQ(SafeFileName(""), "unnamed");
  EXPECT_EQ(SafeFileName("caf\xc3\xa9\xff"), "caf___");
  EXPECT_EQ(SafeFileName(std::string(5000, 'a')).size(), 80u);
  for (const std::string s : {"../a", "a/../../b", "/abs", ".hidden", "a\\b"}) {
    const std::string n = SafeFileName(s);
    EXPECT_EQ(n.find('/'), std::string::npos) << s;
    EXPECT_NE(n.front(), '.') << s;
    EXPECT_EQ(fs::path(n).filename().string(), n) << s;
  }
}

TEST(RemoveCreatedParents, StopsAtAFolderThatIsNotEmptyOrAtTheRoot) {
  TempDir t;
  fs::create_directories(t.path() / "r" / "a" / "b");
  std::ofstream(t.path() / "r" / "other") << "o";
  RemoveCreatedParents(t.path() / "r" / "a" / "b", t.path() / "r");
  EXPECT_FALSE(fs::exists(t.path() / "r" / "a"));
  EXPECT_TRUE(fs::exists(t.path() / "r" / "other"));
  // Not an ancestor: nothing happens.
  fs::create_directories(t.path() / "s");
  RemoveCreatedParents(t.path() / "s", t.path() / "r" / "q");
  EXPECT_TRUE(fs::exists(t.path() / "s"));
}

TEST(SimTime, SecondsBeyondTheInt64ClockAreRefusedAndNeverWrap) {
  EXPECT_TRUE(FitsSimTime(9.2e9));
  EXPECT_FALSE(FitsSimTime(9.3e9));
  EXPECT_FALSE(FitsSimTime(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(FitsSimTime(-std::numeric_limits<double>::infinity()));
  EXPECT_EQ(SecondsToNs(1e10), std::numeric_limits<SimTimeNs>::max());
  EXPECT_EQ(SecondsToNs(-1e300), std::numeric_limits<SimTimeNs>::min());
  EXPECT_EQ(SecondsToNs(1.5), 1'500'000'000);
  EXPECT_GT(SecondsToNs(9e9), 0);
}

TEST(ConfigDocument, DuplicateKeysAreErrorsWithTheirLine) {
  auto doc = ConfigDocument::Parse("a: 1\nb:\n  c: 2\n  c: 3\n", "f.yaml");
  ASSERT_FALSE(doc.ok());
  EXPECT_NE(doc.status().message().find("f.yaml:4: duplicate key 'b.c'"), std::string::npos)
      << doc.status().message();
  auto top = ConfigDocument::Parse("a: 1\na: 2\n", "g.yaml");
  ASSERT_FALSE(top.ok());
  EXPECT_NE(top.status().message().find("g.yaml:2: duplicate key 'a'"), std::string::npos);
  EXPECT_TRUE(ConfigDocument::Parse("a: {b: 1}\nc: [{b: 1}, {b: 2}]\n", "h.yaml").ok());
}

TEST(ConfigDocument, DeepNestingSaysSoInsteadOfBadFile) {
  std::string deep = "a: ";
  for (int i = 0; i < 40; ++i) deep += "[";
  for (int i = 0; i < 40; ++i) deep += "]";
  auto d = ConfigDocument::Parse(deep + "\n", "deep.yaml");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("nested deeper than"), std::string::npos) << d.status().message();
  std::string very = "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  auto v = ConfigDocument::Parse(very, "very.yaml");
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.status().message().find("nested deeper than"), std::string::npos) << v.status().message();
}

TEST(ConfigDocument, NumbersBeyondOneBillionAreRefused) {
  auto doc = ConfigDocument::Parse("x: 1e308\ny: 1e9\n", "n.yaml");
  ASSERT_TRUE(doc.ok());
  ConfigReader r = doc->Root();
  double x = 0, y = 0;
  r.Required("x", &x);
  r.Required("y", &y);
  const Status s = doc->Finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("n.yaml:1: key 'x'"), std::string::npos) << s.message();
  EXPECT_EQ(y, 1e9);
}

// A wall-vi-like scenario with one mission field replaced.
std::string VinspectScenario(const std::string& mission_extra, const std::string& surface) {
  return "name: t\nbounds: {min: [0, 0, 0], max: [6, 6, 3]}\nmission:\n  task: vinspect\n"
         "  start: [1, 3, 1.5, 0]\n  surface: " +
         surface + "\n" + mission_extra;
}

TEST(ParseScenario, RefusesInspectionsThatCannotBeFlownWithTheLine) {
  const std::string good_surface = "{center: [4, 3, 1.5], normal: [-1, 0, 0], width_m: 1.5, height_m: 1.0}";
  ASSERT_TRUE(ParseScenario(VinspectScenario("", good_surface), "s.yaml").ok());
  struct Case {
    std::string extra, surface, key;
  };
  for (const Case& c : std::vector<Case>{
           {"  scan_step_m: 0\n", good_surface, "mission.scan_step_m"},
           {"  standoff_m: -0.5\n", good_surface, "mission.standoff_m"},
           {"", "{center: [4, 3, 1.5], normal: [0, 0, 0], width_m: 1.5, height_m: 1.0}", "mission.surface.normal"},
           {"", "{center: [4, 3, 1.5], normal: [-1, 0, 0], width_m: -1.5, height_m: 1.0}", "mission.surface.width_m"},
           {"  speed: {min_mps: 1e-9, max_mps: 0.3}\n", good_surface, "mission.speed.max_mps"},
           {"  start: [1, 3, 1.5, 1e308]\n", good_surface, "mission.start"},
       }) {
    auto sc = ParseScenario(VinspectScenario(c.extra, c.surface), "s.yaml");
    ASSERT_FALSE(sc.ok()) << c.extra << c.surface;
    EXPECT_NE(sc.status().message().find("s.yaml:"), std::string::npos) << sc.status().message();
    EXPECT_NE(sc.status().message().find(c.key), std::string::npos) << sc.status().message();
  }
  const std::string pinspect =
      "name: t\nbounds: {min: [0, 0, 0], max: [6, 6, 3]}\nmission:\n  task: pinspect\n  start: [1, 3, 1.5, 0]\n"
      "  line: {start: [4, 3, 1], end: [4, 3, 1]}\n";
  auto p = ParseScenario(pinspect, "p.yaml");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("mission.line.end"), std::string::npos) << p.status().message();
  auto far = ParseScenario("name: t\nbounds: {min: [0, 0, 0], max: [5000, 6, 3]}\nmission:\n  task: none\n"
                           "  start: [1, 3, 1.5, 0]\n",
                           "b.yaml");
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.status().message().find("3000 m"), std::string::npos) << far.status().message();
}

TEST(Interrupt, WithoutTheHandlerNothingIsRequested) {
  EXPECT_FALSE(InterruptRequested());
  EXPECT_EQ(InterruptSignal(), 0);
}

TEST(ReadFile, RefusesFilesBeyondTheLimitBeforeReadingThemAndStreamsBeyondItWhileReading) {
  TempDir t;
  // A sparse file one byte over the limit: its size is checked, nothing is read.
  const fs::path big = t.path() / "big.yaml";
  std::ofstream(big) << "name: x\n";
  fs::resize_file(big, kMaxReadFileBytes + 1);
  auto r = ReadFile(big);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(r.status().message().find(big.string() + ": 1073741825 bytes, over the limit of 1073741824 bytes"),
            std::string::npos)
      << r.status().message();
  auto sc = LoadScenarioFile(big);
  ASSERT_FALSE(sc.ok());
  EXPECT_NE(sc.status().message().find(big.string() + ": 1073741825 bytes"), std::string::npos) << sc.status().message();
  const fs::path small = t.path() / "small.txt";
  std::ofstream(small) << "0123456789";
  EXPECT_EQ(*ReadFile(small, 10), "0123456789");
  EXPECT_FALSE(ReadFile(small, 9).ok());
  // A device has no size: the limit is applied while reading.
  auto zero = ReadFile("/dev/zero", 100000);
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.status().message().find("/dev/zero: over the limit of 100000 bytes"), std::string::npos)
      << zero.status().message();
  EXPECT_EQ(ReadFile("/dev/null")->size(), 0u);
}

}  // namespace
}  // namespace asv
