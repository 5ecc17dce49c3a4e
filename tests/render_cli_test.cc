// `asv render` through the binary (issue 2, "Tests"): bad input exits 2 with a
// message naming the file and the problem and leaves no output folder; two runs
// with one seed write identical files; a TUM trajectory is rendered as given.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace asv {
namespace {

namespace fs = std::filesystem;

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("asv_render_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `asv render ARGS`; returns the exit code, stderr in *err.
  int Run(const std::string& args, std::string* err = nullptr) {
    const fs::path err_file = dir_ / "stderr.txt";
    const std::string cmd = std::string(ASV_BINARY) + " render " + args + " > /dev/null 2> " + err_file.string();
    const int rc = std::system(cmd.c_str());
    std::ifstream in(err_file);
    std::stringstream ss;
    ss << in.rdbuf();
    if (err) *err = ss.str();
    fs::remove(err_file);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  // True when nothing named `out` or beginning with its name (a staging folder)
  // is left in its parent.
  static bool NothingLeft(const fs::path& out) {
    if (!fs::exists(out.parent_path())) return true;
    for (const auto& e : fs::directory_iterator(out.parent_path())) {
      if (e.path().filename().string().rfind(out.filename().string(), 0) == 0) return false;
      if (e.path().filename().string().find(out.filename().string()) != std::string::npos) return false;
    }
    return true;
  }

  static std::map<std::string, std::string> ReadTree(const fs::path& root) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      if (!e.is_regular_file()) continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      files[fs::relative(e.path(), root).string()] = ss.str();
    }
    return files;
  }

  fs::path dir_;
};

const char* kScenario = R"(name: tiny
bounds: {min: [0, 0, 0], max: [4, 4, 3]}
objects:
  - {name: floor, type: plane, center: [2, 2, 0], size: [6, 6], normal: [0, 0, 1]}
  - {name: wall, type: plane, center: [6, 2, 1.5], size: [6, 3], normal: [-1, 0, 0],
     material: {kind: brick}}
  - {name: post, type: cylinder, center: [2, 2, 1], radius: 0.2, length: 2, axis: z%EXTRA%}
mission: {task: none, start: [0.5, 0.5, 1.0, 0]}
)";

std::string TinyScenario(const std::string& extra) {
  std::string s = kScenario;
  s.replace(s.find("%EXTRA%"), 7, extra);
  return s;
}

TEST_F(RenderCli, UnknownScenarioKeyExits2NamingFileAndKey) {
  const fs::path yaml = Write("bad_key.yaml", TinyScenario(", colour: red"));
  const fs::path out = dir_ / "out_bad_key";
  std::string err;
  EXPECT_EQ(Run(yaml.string() + " --out " + out.string() + " --frames 2", &err), 2);
  EXPECT_NE(err.find(yaml.string()), std::string::npos) << err;
  EXPECT_NE(err.find("unknown key"), std::string::npos) << err;
  EXPECT_NE(err.find("colour"), std::string::npos) << err;
  EXPECT_TRUE(NothingLeft(out));
}

TEST_F(RenderCli, WrongTypeExits2NamingFileAndKey) {
  std::string text = TinyScenario("");
  text.replace(text.find("radius: 0.2"), 11, "radius: wide");
  const fs::path yaml = Write("bad_type.yaml", text);
  const fs::path out = dir_ / "out_bad_type";
  std::string err;
  EXPECT_EQ(Run(yaml.string() + " --out " + out.string() + " --frames 2", &err), 2);
  EXPECT_NE(err.find(yaml.string()), std::string::npos) << err;
  EXPECT_NE(err.find("radius"), std::string::npos) << err;
  EXPECT_TRUE(NothingLeft(out));
}

TEST_F(RenderCli, MissingScenarioFileExits2NamingIt) {
  const fs::path yaml = dir_ / "no_such_scenario.yaml";
  const fs::path out = dir_ / "out_missing";
  std::string err;
  EXPECT_EQ(Run(yaml.string() + " --out " + out.string() + " --frames 2", &err), 2);
  EXPECT_NE(err.find(yaml.string()), std::string::npos) << err;
  EXPECT_TRUE(NothingLeft(out));
}

TEST_F(RenderCli, MissingTrajectoryFileExits2NamingIt) {
  const fs::path traj = dir_ / "no_such_trajectory.tum";
  const fs::path out = dir_ / "out_traj_missing";
  std::string err;
  EXPECT_EQ(Run("indoor-test2 --out " + out.string() + " --trajectory " + traj.string(), &err), 2);
  EXPECT_NE(err.find(traj.string()), std::string::npos) << err;
  EXPECT_TRUE(NothingLeft(out));
}

TEST_F(RenderCli, UnwritableOutputExits2NamingIt) {
  // The parent of --out is a regular file, so no folder can be made there
  // (a permission check would not stop root).
  const fs::path blocker = Write("blocker", "not a folder");
  const fs::path out = blocker / "seq";
  std::string err;
  EXPECT_EQ(Run("indoor-test2 --out " + out.string() + " --frames 2", &err), 2);
  EXPECT_NE(err.find(out.string()), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_regular_file(blocker));
}

TEST_F(RenderCli, ZeroFramesExits2) {
  const fs::path out = dir_ / "out_zero";
  std::string err;
  EXPECT_EQ(Run("indoor-test2 --out " + out.string() + " --frames 0", &err), 2);
  EXPECT_NE(err.find("--frames"), std::string::npos) << err;
  EXPECT_TRUE(NothingLeft(out));
}

TEST_F(RenderCli, SameSeedGivesIdenticalFilesAndEurocLayout) {
  const fs::path a = dir_ / "run_a", b = dir_ / "run_b";
  ASSERT_EQ(Run("indoor-test2 --out " + a.string() + " --frames 3 --seed 5 --noise 1.5"), 0);
  ASSERT_EQ(Run("indoor-test2 --out " + b.string() + " --frames 3 --seed 5 --noise 1.5"), 0);
  const auto fa = ReadTree(a), fb = ReadTree(b);
  // 3 frames x (cam0, cam1, depth0) images + csv and yaml files.
  int pngs = 0;
  for (const auto& [name, content] : fa) pngs += name.size() > 4 && name.substr(name.size() - 4) == ".png";
  EXPECT_EQ(pngs, 9);
  for (const char* f : {"mav0/cam0/data.csv", "mav0/cam1/data.csv", "mav0/cam0/sensor.yaml",
                        "mav0/depth0/data.csv", "mav0/state_groundtruth_estimate0/data.csv"}) {
    EXPECT_TRUE(fa.count(f)) << f;
  }
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, content] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(content == fb.at(name)) << name << " differs between two runs with one seed";
  }
  // Another seed changes the textures, so the images.
  const fs::path c = dir_ / "run_c";
  ASSERT_EQ(Run("indoor-test2 --out " + c.string() + " --frames 3 --seed 6 --noise 1.5"), 0);
  const auto fc = ReadTree(c);
  int differing = 0;
  for (const auto& [name, content] : fa) differing += fc.count(name) && fc.at(name) != content;
  EXPECT_GE(differing, 6);  // at least every cam0 and cam1 image
}

TEST_F(RenderCli, RendersTheGivenTumTrajectory) {
  const fs::path traj = Write("flight.tum",
                              "# t x y z qx qy qz qw\n"
                              "10.0 1.0 1.0 1.0 0 0 0 1\n"
                              "10.5 1.1 1.0 1.0 0 0 0.0998334 0.9950042\n");
  const fs::path out = dir_ / "traj_out";
  ASSERT_EQ(Run("indoor-test2 --out " + out.string() + " --trajectory " + traj.string()), 0);
  std::ifstream csv(out / "mav0" / "state_groundtruth_estimate0" / "data.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) rows += !line.empty() && line[0] != '#';
  EXPECT_EQ(rows, 2);
  EXPECT_TRUE(fs::exists(out / "mav0" / "cam0" / "data" / "10000000000.png"));
  EXPECT_TRUE(fs::exists(out / "mav0" / "cam1" / "data" / "10500000000.png"));
}

}  // namespace
}  // namespace asv
