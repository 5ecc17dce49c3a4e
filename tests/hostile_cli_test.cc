// Hostile input on the command line, by class: every case exits 2 with a
// message naming the file or flag and the problem, does not crash or hang, and
// leaves nothing in or around its output folder (no staging folder, no parent
// folder made for it, no existing file replaced). The cases are the classes of
// docs/ARCHITECTURE.md's "Exit codes" contract; each class holds several
// instances so a fix has to cover the class, not one spelling.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "asv/core/io.h"
#include "cli_runner.h"

namespace {

namespace fs = std::filesystem;
using asv::testing::CliResult;
using asv::testing::RunAsv;

// A fresh folder for one test; the test's commands run with it as their
// working folder (default output folders are relative to it).
class Sandbox {
 public:
  explicit Sandbox(const std::string& name)
      : dir_(fs::temp_directory_path() / ("asv_hostile_" + name + "_" + std::to_string(::getpid()))),
        old_cwd_(fs::current_path()) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::current_path(dir_);
  }
  ~Sandbox() {
    fs::current_path(old_cwd_);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path operator/(const std::string& p) const { return dir_ / p; }
  void Write(const std::string& name, const std::string& content) const {
    std::ofstream(dir_ / name, std::ios::binary) << content;
  }
  // Every path below the sandbox (relative), hidden ones included.
  std::set<std::string> Listing() const {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) out.insert(fs::relative(e.path(), dir_).string());
    return out;
  }

 private:
  fs::path dir_, old_cwd_;
};

// Runs `args` in the sandbox and checks the contract of a refused input:
// exit 2, every one of `named` in the message, the sandbox as it was before.
void ExpectRefused(const Sandbox& box, const std::string& args, const std::vector<std::string>& named) {
  const std::set<std::string> before = box.Listing();
  const CliResult r = RunAsv(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output();
  for (const std::string& n : named) EXPECT_NE(r.err.find(n), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(box.Listing(), before) << args << ": something was left behind or removed";
}

TEST(HostileCli, MapBeyondOctoMapsKeyRangeIsRefusedNamingTheFileOrFlag) {
  Sandbox box("extent");
  box.Write("a.xyz", "1 2 3\n1.1 2 3\n");
  box.Write("far.xyz", "1 2 3\n1e18 1 1\n");
  box.Write("utm.xyz", "500001 400002 5\n500002 400002 5\n");
  box.Write("nan_node.xyz", "NODE nan nan nan 0 0 0\n1 2 3\n");
  ExpectRefused(box, "map build --cloud a.xyz --origin 500000,4000000,5 --out m", {"--origin", "extent"});
  ExpectRefused(box, "map build --cloud far.xyz --out m", {"far.xyz", "point 2", "extent"});
  ExpectRefused(box, "map build --cloud utm.xyz --out m", {"utm.xyz", "extent"});
  ExpectRefused(box, "map build --cloud nan_node.xyz --out m", {"nan_node.xyz:1", "not finite"});
  ExpectRefused(box, "map build --cloud a.xyz --max-range 1e10 --out m", {"--max-range"});
  // At a coarser resolution the same far points fit (the extent scales with it).
  const CliResult ok = RunAsv("map build --cloud utm.xyz --resolution 20 --out m");
  EXPECT_EQ(ok.exit_code, 0) << ok.output();
}

TEST(HostileCli, InvalidUtf8InNamesAndPathsIsWrittenNotAborted) {
  Sandbox box("utf8");
  const std::string bad = "bad\xff\xfe.xyz";
  box.Write(bad, "1 2 3\n1.1 2 3\n");
  const CliResult r = RunAsv("map build --cloud '" + bad + "' --out m");
  ASSERT_EQ(r.exit_code, 0) << r.output();
  auto stats = asv::ReadFile(box / "m/stats.json");
  ASSERT_TRUE(stats.ok());
  const auto j = nlohmann::json::parse(*stats);  // valid UTF-8 JSON
  EXPECT_NE(j["cloud"].get<std::string>().find("\xef\xbf\xbd"), std::string::npos);  // U+FFFD
}

TEST(HostileCli, SizesBeyondTheDocumentedMaximaAreRefusedBeforeAllocating) {
  Sandbox box("sizes");
  ExpectRefused(box, "traj --waypoints '0,0,0;1,1,1' --rate 1e9", {"--rate"});
  ExpectRefused(box, "traj --waypoints '0,0,0;1,1,1' --rate 1e300", {"--rate"});
  ExpectRefused(box, "traj --waypoints '0,0,0;1,1,1' --max-acc 1e-12", {"--max-acc"});
  ExpectRefused(box, "traj --waypoints '0,0,0;1e7,0,0'", {"--waypoints", "1e5"});
  ExpectRefused(box, "traj --waypoints '0,0,0;90000,0,0' --max-speed 0.001", {"samples", "at most"});
  ExpectRefused(box, "render indoor-test1 --frames 2000000000 --out r", {"--frames"});
  ExpectRefused(box, "render indoor-test1 --duration 1e6 --out r", {"--duration", "at most 20000"});
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  box.Write("wide.pcd", head + "WIDTH 4000000000\nHEIGHT 1\nPOINTS 4000000000\nDATA binary\n");
  box.Write("tall.pcd", head + "WIDTH 100000000\nHEIGHT 100000\nDATA binary\n");
  box.Write("lie.pcd", head + "WIDTH 100\nHEIGHT 1\nPOINTS 100\nDATA binary\n" + std::string(40, '\0'));
  std::string compressed = head + "WIDTH 1000000\nHEIGHT 1\nPOINTS 1000000\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {300, 0xffffffffu};
  compressed.append(reinterpret_cast<const char*>(sizes), 8).append(300, 'z');
  box.Write("bomb.pcd", compressed);
  box.Write("junk.pcd", "this is\nnot a\nPCD file\n");
  box.Write("morse.pcd", head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA morse\n1 2 3\n");
  box.Write("columns.pcd", head + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n1 2 3 4 5\n");
  ExpectRefused(box, "map build --cloud wide.pcd --out m", {"wide.pcd", "WIDTH"});
  ExpectRefused(box, "map build --cloud tall.pcd --out m", {"tall.pcd", "WIDTH"});
  ExpectRefused(box, "map build --cloud lie.pcd --out m", {"lie.pcd", "truncated"});
  ExpectRefused(box, "map build --cloud bomb.pcd --out m", {"bomb.pcd", "compressed"});
  ExpectRefused(box, "map build --cloud junk.pcd --out m", {"junk.pcd:1"});
  ExpectRefused(box, "map build --cloud morse.pcd --out m", {"morse.pcd:9", "morse"});
  ExpectRefused(box, "map build --cloud columns.pcd --out m", {"columns.pcd:11", "expected 3 numbers"});
  // Files over the input limit (sparse: nothing is written): refused by their size.
  for (const std::string name : {"huge.yaml", "huge.pcd", "huge.graph"}) {
    box.Write(name, "x");
    fs::resize_file(box / name, asv::kMaxReadFileBytes + 1);
  }
  ExpectRefused(box, "run huge.yaml --out r", {"huge.yaml: 1073741825 bytes", "limit of 1073741824 bytes"});
  ExpectRefused(box, "map build --cloud huge.pcd --out m", {"huge.pcd: 1073741825 bytes", "limit"});
  ExpectRefused(box, "map build --cloud huge.graph --out m", {"huge.graph: 1073741825 bytes", "limit"});
}

TEST(HostileCli, NonFiniteAndOutOfRangeNumbersOnTheCommandLineNameTheFlag) {
  Sandbox box("numbers");
  ExpectRefused(box, "run --max-time nan --out r", {"--max-time", "finite"});
  ExpectRefused(box, "run --max-time inf --out r", {"--max-time"});
  ExpectRefused(box, "run --max-time 1e10 --out r", {"--max-time"});
  ExpectRefused(box, "run --seed -1 --out r", {"--seed"});
  ExpectRefused(box, "run --seed 18446744073709551616 --out r", {"--seed", "64 bits"});
  ExpectRefused(box, "run --capture-at 1,nan --out r", {"--capture-at"});
  ExpectRefused(box, "plan indoor-test1 --from 0.4,0.4,0.5,0 --to 3.8,3.5,0.5,90 --timeout inf", {"--timeout"});
  ExpectRefused(box, "plan indoor-test1 --from 0.4,0.4,0.5,1e308 --to 3.8,3.5,0.5,90", {"1e308"});
  ExpectRefused(box, "eval stereo --left l.png --right r.png --gt g.png --gt-scale 1 --max-disparity nan",
                {"--max-disparity"});
  ExpectRefused(box, "eval traj --gt a --est b --max-time-diff inf", {"--max-time-diff"});
  ExpectRefused(box, "map build --cloud x.xyz --resolution 1e-300 --out m", {"--resolution"});
  ExpectRefused(box, "render indoor-test1 --out r --noise nan", {"--noise"});
}

TEST(HostileCli, TimesBeyondTheLongestRunAreRefusedNotFlown) {
  Sandbox box("times");
  box.Write("late.txt", "1 hover\n1000000 land\n");
  box.Write("overflow.txt", "1e10 hover\n");
  ExpectRefused(box, "run --perception oracle --commands late.txt --out r", {"late.txt:2", "longest"});
  ExpectRefused(box, "run --perception oracle --commands overflow.txt --out r", {"overflow.txt:1"});
  ExpectRefused(box, "run --perception oracle --fault blackout:1e10:1 --out r", {"--fault", "never happen"});
  ExpectRefused(box, "run --perception oracle --max-time 60 --fault blackout:70:1 --out r", {"--fault", "at 60 s"});
  ExpectRefused(box, "run --perception oracle --fault blackout:1:1e300 --out r", {"--fault", "longer than"});
  // Without --max-time, the limit is the mission's (indoor-test1: about 181 s).
  ExpectRefused(box, "run indoor-test1 --perception oracle --fault blackout:1000:1 --out r", {"--fault", "never happen"});
  ExpectRefused(box, "run --perception oracle --fault blackout:inf:1 --out r", {"--fault", "not a number"});
  box.Write("gt.tum", "1e10 0 0 0 0 0 0 1\n1e10 1 0 0 0 0 0 1\n");
  ExpectRefused(box, "render indoor-test1 --trajectory gt.tum --out r", {"gt.tum:1", "range"});
}

// A copy of the embedded indoor-test2 with `edit` applied (first occurrence of
// `from` replaced by `to`).
std::string EditedScenario(const std::string& from, const std::string& to) {
  auto text = asv::ReadFile(fs::path(ASV_SOURCE_DIR) / "scenarios" / "indoor-test2.yaml");
  EXPECT_TRUE(text.ok());
  std::string s = *text;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(HostileCli, ScenarioFilesWithDuplicateKeysOrImpossibleValuesNameFileAndLine) {
  Sandbox box("yaml");
  box.Write("dup.yaml", EditedScenario("name: indoor-test2\n", "name: indoor-test2\nname: other\n"));
  box.Write("speed.yaml", EditedScenario("speed: {min_mps: 0.1, max_mps: 0.3}", "speed: {min_mps: 1e-9, max_mps: 0.3}"));
  box.Write("huge.yaml", EditedScenario("max: [4, 4, 3]", "max: [4, 4, 1e300]"));
  std::string deep = "name: x\nbounds: " + std::string(3000, '[') + std::string(3000, ']') + "\n";
  box.Write("deep.yaml", deep);
  ExpectRefused(box, "run dup.yaml --out r", {"dup.yaml:6", "duplicate key 'name'"});
  ExpectRefused(box, "run speed.yaml --out r", {"speed.yaml:", "min_mps"});
  ExpectRefused(box, "run huge.yaml --out r", {"huge.yaml:", "bounds.max"});
  ExpectRefused(box, "run deep.yaml --out r", {"deep.yaml:", "nested deeper"});
  ExpectRefused(box, "plan dup.yaml --from 0.4,0.4,0.5,0 --to 3.8,3.5,0.5,90", {"dup.yaml:6"});
}

// A mission no flight can fly, whatever the map shows: a start whose hull is
// inside an object, a target outside the bounds, inside an object, or nearer a
// surface than the hull's bounding sphere. Refused before the flight, with the
// oracle and with vision alike.
TEST(HostileCli, ImpossibleStartsAndUnreachableTargetsAreRefusedNamingFileAndObject) {
  Sandbox box("target");
  box.Write("outside.yaml", EditedScenario("target: [3.80, 3.50, 0.50, 90]", "target: [5.00, 3.50, 0.50, 90]"));
  box.Write("inside.yaml", EditedScenario("target: [3.80, 3.50, 0.50, 90]", "target: [1.90, 1.70, 0.50, 90]"));
  box.Write("near.yaml", EditedScenario("target: [3.80, 3.50, 0.50, 90]", "target: [2.90, 3.30, 1.50, 90]"));
  ExpectRefused(box, "run outside.yaml --out r --perception oracle", {"outside.yaml", "outside the scenario bounds"});
  ExpectRefused(box, "run inside.yaml --out r", {"inside.yaml", "inside object 'crate'"});
  ExpectRefused(box, "run near.yaml --out r", {"near.yaml", "too close to object 'column'"});
  box.Write("start-in.yaml", EditedScenario("start: [0.40, 0.40, 0.50, 0]", "start: [1.90, 1.70, 0.50, 0]"));
  box.Write("start-hull.yaml", EditedScenario("start: [0.40, 0.40, 0.50, 0]", "start: [0.80, 2.80, 0.50, 0]"));
  ExpectRefused(box, "run start-in.yaml --out r", {"start-in.yaml", "inside object 'crate'"});
  ExpectRefused(box, "run start-hull.yaml --out r --perception oracle", {"start-hull.yaml", "inside object 'cabinet'"});
  // A campaign naming one is refused as a whole before any run.
  box.Write("c.yaml", "scenarios: [indoor-test2, inside.yaml]\nseeds: 1\nperception: oracle\npose: mocap\n");
  ExpectRefused(box, "sweep c.yaml --out s", {"inside.yaml", "inside object 'crate'"});
}
TEST(HostileCli, AMissingClosingQuoteIsNamedAtTheLineWhereTheStringOpens) {
  Sandbox box("quote");
  // To the end of the file (yaml-cpp reads the rest as one string), single and
  // double quotes, and one that ends at the next quote and breaks the file later.
  box.Write("to-eof.yaml", EditedScenario("0.5, 90)\"\n", "0.5, 90)\n"));
  box.Write("single.yaml", EditedScenario("name: indoor-test2\n", "name: 'indoor-test2\n"));
  box.Write("next-quote.yaml", EditedScenario("name: indoor-test2\n", "name: \"indoor-test2\n"));
  ExpectRefused(box, "run to-eof.yaml --out r", {"to-eof.yaml:6: unterminated quoted string"});
  ExpectRefused(box, "run single.yaml --out r", {"single.yaml:5: unterminated quoted string"});
  ExpectRefused(box, "run next-quote.yaml --out r", {"next-quote.yaml:5: unterminated quoted string"});
  ExpectRefused(box, "plan to-eof.yaml --from 0.4,0.4,0.5,0 --to 3.8,3.5,0.5,90", {"to-eof.yaml:6: unterminated"});
}

TEST(HostileCli, OutputsNeverReplaceDataOrInputsAndLeaveNoParentsOnExit2) {
  Sandbox box("outputs");
  box.Write("cloud.xyz", "1 2 3\n1.1 2 3\n");
  fs::create_directories(box / "results");
  box.Write("results/keep.txt", "mine");
  box.Write("file.txt", "mine");
  ExpectRefused(box, "map build --cloud cloud.xyz --out results", {"results", "--force"});
  ExpectRefused(box, "map build --cloud cloud.xyz --out file.txt", {"file.txt", "--force"});
  ExpectRefused(box, "map build --cloud cloud.xyz --out cloud.xyz --force", {"cloud.xyz", "input"});
  ExpectRefused(box, "map build --cloud cloud.xyz --out . --force", {"working folder"});
  ExpectRefused(box, "map build --cloud cloud.xyz --out .. --force", {"working folder"});
  ExpectRefused(box, "run --perception bogus --out a/b/out", {"--perception"});
  ExpectRefused(box, "run --perception oracle --pose vo --out a/b/out", {"--pose"});
  ExpectRefused(box, "map build --cloud missing.xyz --out a/b/out", {"missing.xyz"});
  EXPECT_EQ(*asv::ReadFile(box / "results/keep.txt"), "mine");
  box.Write("bad.xyz", "1 2 zz\n");
  ExpectRefused(box, "map build --cloud bad.xyz --out deep/er/m", {"bad.xyz:1"});
}

TEST(HostileCli, ScenarioNamesBecomeOneFileNameUnderOut) {
  Sandbox box("names");
  box.Write("escape.yaml", EditedScenario("name: indoor-test2", "name: ../../escaped"));
  box.Write("abs.yaml", EditedScenario("name: indoor-test2", "name: /tmp/asv_hostile_absolute"));
  box.Write("long.yaml", EditedScenario("name: indoor-test2", "name: " + std::string(5000, 'n')));
  for (const char* f : {"escape.yaml", "abs.yaml", "long.yaml"}) {
    const CliResult r = RunAsv(std::string("run ") + f + " --perception oracle --max-time 0.5 --quiet --seed 3");
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << f << "\n" << r.output();
    ASSERT_TRUE(fs::is_directory(box / "out")) << f;
    for (const auto& e : fs::directory_iterator(box / "out")) {
      EXPECT_LE(e.path().filename().string().size(), 90u);
      EXPECT_TRUE(fs::exists(e.path() / "report.json")) << e.path();
    }
    fs::remove_all(box / "out");
  }
  EXPECT_FALSE(fs::exists(box / "../../escaped-3"));
  EXPECT_FALSE(fs::exists("/tmp/asv_hostile_absolute-3"));
}

// A binary PGM (OpenCV reads it) of w x h pixels, all `value`.
std::string Pgm(int w, int h, char value) {
  return "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n" + std::string(w * h, value);
}

TEST(HostileCli, StereoTruthWithoutKnownPixelsOrAMismatchedMaskNamesTheRightFile) {
  Sandbox box("stereo");
  box.Write("zero.pgm", Pgm(16, 8, 0));
  box.Write("gt.pgm", Pgm(16, 8, 20));
  box.Write("small_mask.pgm", Pgm(8, 8, static_cast<char>(255)));
  box.Write("empty_mask.pgm", Pgm(16, 8, 0));
  ExpectRefused(box, "eval stereo --disparity gt.pgm --gt zero.pgm --gt-scale 4", {"zero.pgm", "no pixel"});
  ExpectRefused(box, "eval stereo --disparity gt.pgm --gt gt.pgm --gt-scale 4 --mask small_mask.pgm",
                {"mask small_mask.pgm", "8 x 8", "gt.pgm is 16 x 8"});
  ExpectRefused(box, "eval stereo --disparity gt.pgm --gt gt.pgm --gt-scale 4 --mask empty_mask.pgm",
                {"gt.pgm", "inside the mask"});
  const CliResult ok = RunAsv("eval stereo --disparity gt.pgm --gt gt.pgm --gt-scale 4");
  EXPECT_EQ(ok.exit_code, 0) << ok.output();
}

TEST(HostileCli, DatasetsThatCannotBeReadAreBadInputNamingTheFile) {
  Sandbox box("datasets");
  const fs::path src = fs::path(ASV_SHARED_DATA_DIR) / "euroc" / "V1_01_first10" / "mav0";
  fs::create_directories(box / "seq");
  fs::copy(src, box / "seq" / "mav0", fs::copy_options::recursive);
  const fs::path csv = box / "seq/mav0/cam0/data.csv";
  auto text = asv::ReadFile(csv);
  ASSERT_TRUE(text.ok());
  std::string escaped = *text;
  escaped.replace(escaped.find("1403715273262142976.png"), 23, "../../../../etc/passwd");
  box.Write("seq/mav0/cam0/data.csv", escaped);
  ExpectRefused(box, "replay seq --out r", {"data.csv:2", "no folders"});
  box.Write("seq/mav0/cam0/data.csv", *text);
  // A resolution that would allocate 40 GB per image.
  auto yaml = asv::ReadFile(box / "seq/mav0/cam0/sensor.yaml");
  ASSERT_TRUE(yaml.ok());
  std::string big = *yaml;
  const std::size_t at = big.find("resolution:");
  ASSERT_NE(at, std::string::npos);
  big.replace(at, big.find('\n', at) - at, "resolution: [200000, 200000]");
  box.Write("seq/mav0/cam0/sensor.yaml", big);
  ExpectRefused(box, "replay seq --out r", {"sensor.yaml", "16384"});
  box.Write("seq/mav0/cam0/sensor.yaml", *yaml);
  // Every image truncated: no frame can be read. The refusal comes after the
  // staging folder was made: it goes, and so do the parents made for it.
  for (const auto& e : fs::directory_iterator(box / "seq/mav0/cam0/data")) fs::resize_file(e.path(), 100);
  ExpectRefused(box, "replay seq --out x/y/r", {"no frame could be read", ".png"});
  ExpectRefused(box, "replay seq --out seq --force", {"input"});
}

}  // namespace
