// How a command of the `asv` binary plugs into main: each cmd_<name>.cc defines
// one Add<Name>Command that creates its CLI11 subcommand and returns the function
// that runs it after parsing. The runner returns the process exit code
// (0 ok, 1 failed, 2 bad input: ARCHITECTURE.md, "Exit codes").
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "asv/core/status.h"

namespace asv::app {

using CommandRunner = std::function<int()>;

struct CommandTable {
  std::vector<std::pair<CLI::App*, CommandRunner>> entries;
  void Add(CLI::App* sub, CommandRunner run) { entries.emplace_back(sub, std::move(run)); }
};

// Prints the status to stderr ("asv <command>: <message>") and returns its exit code.
int ReportStatus(const std::string& command, const Status& status);

// Registers every command (generated from the cmd_*.cc file names).
void AddAllCommands(CLI::App& root, CommandTable& table);

// Returns the subcommand `name` of `parent`, creating it when absent; for
// command groups shared by several files (`asv eval ...`, `asv bench ...`).
CLI::App* FindOrAddSubcommand(CLI::App& parent, const std::string& name, const std::string& help);

}  // namespace asv::app
