// ResolveScenario: a catalogue name first, then a YAML path.
#include <filesystem>

#include <fmt/format.h>

#include "asv/core/scenario_catalog.h"

namespace asv {

Result<Scenario> ResolveScenario(const std::string& name_or_path) {
  for (const auto& e : ScenarioCatalog()) {
    if (e.name == name_or_path) return ParseScenario(e.yaml, "scenario:" + e.name);
  }
  std::error_code ec;
  if (std::filesystem::exists(name_or_path, ec)) return LoadScenarioFile(name_or_path);
  std::string names;
  for (const auto& e : ScenarioCatalog()) names += (names.empty() ? "" : ", ") + e.name;
  return Status::NotFound(fmt::format("'{}' is neither a scenario of the catalogue ({}) nor a file",
                                      name_or_path, names));
}

}  // namespace asv
