// The embedded scenario catalogue (scenarios/*.yaml compiled into the binary).
#pragma once

#include <string>
#include <vector>

#include "asv/core/scenario.h"

namespace asv {

struct CatalogEntry {
  std::string name;
  std::string yaml;
};

// Entries in name order. Defined in the generated asv_scenarios library.
const std::vector<CatalogEntry>& ScenarioCatalog();

// A catalogue name, or else a path to a YAML file. NotFound names both readings.
Result<Scenario> ResolveScenario(const std::string& name_or_path);

}  // namespace asv
