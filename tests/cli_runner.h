// Runs the built `asv` program (ASV_BINARY) for the command-line tests: the exit
// code, standard output and standard error, kept apart. One runner for every
// test that drives the binary.
#pragma once

#include <stdlib.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace asv::testing {

struct CliResult {
  int exit_code = -1;  // -1 when the program did not exit normally
  std::string out, err;
  std::string output() const { return out + err; }
};

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `args` is appended to the program path as shell words (quote as in a shell).
inline CliResult RunAsv(const std::string& args) {
  namespace fs = std::filesystem;
  std::string tmpl = (fs::temp_directory_path() / "asv_cli_XXXXXX").string();
  CliResult r;
  if (mkdtemp(tmpl.data()) == nullptr) return r;
  const fs::path dir(tmpl), out = dir / "stdout", err = dir / "stderr";
  const std::string cmd = std::string(ASV_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::error_code ec;
  fs::remove_all(dir, ec);
  return r;
}

}  // namespace asv::testing
