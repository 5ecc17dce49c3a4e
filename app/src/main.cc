// The `asv` program (ARCHITECTURE.md, "Command-line contract").
#include <cstdio>

#include "asv/core/interrupt.h"
#include "asv/core/log.h"
#include "cli_checks.h"
#include "command.h"

int main(int argc, char** argv) {
  asv::InstallInterruptHandling();  // first: before any thread starts
  asv::InitLogging();
  CLI::App root{"ASV Inspect: autonomy for aerial service vehicles that inspect plants"};
  root.require_subcommand(1);
  asv::app::CommandTable table;
  asv::app::AddAllCommands(root, table);
  asv::app::HardenNumericOptions(root);
  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    root.exit(e);
    return 2;  // bad command line
  }
  for (auto& [sub, run] : table.entries) {
    if (sub->parsed()) return run();
  }
  return 2;
}
