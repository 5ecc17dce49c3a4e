// `asv scenarios`: lists the embedded scenario catalogue with one-line descriptions.
#include <cstdio>

#include "asv/core/scenario_catalog.h"
#include "command.h"

namespace asv::app {

int ReportStatus(const std::string& command, const Status& status) {
  if (!status.ok()) std::fprintf(stderr, "asv %s: %s\n", command.c_str(), status.ToString().c_str());
  return status.ExitCode();
}

CLI::App* FindOrAddSubcommand(CLI::App& parent, const std::string& name, const std::string& help) {
  for (CLI::App* sub : parent.get_subcommands({})) {
    if (sub->get_name() == name) return sub;
  }
  CLI::App* sub = parent.add_subcommand(name, help);
  sub->require_subcommand(1);
  return sub;
}

void AddScenariosCommand(CLI::App& root, CommandTable& table) {
  CLI::App* sub = root.add_subcommand("scenarios", "List the embedded scenarios");
  table.Add(sub, [] {
    for (const auto& e : ScenarioCatalog()) {
      auto sc = ParseScenario(e.yaml, "scenario:" + e.name);
      if (!sc.ok()) return ReportStatus("scenarios", sc.status());
      std::printf("%-14s %s\n", e.name.c_str(), sc->description.c_str());
    }
    return 0;
  });
}

}  // namespace asv::app
