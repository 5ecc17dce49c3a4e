// A run's events.jsonl as parsed objects (test helper): one JSON object per
// line, in file order; an unreadable file gives none.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace asv::app::test_events {

inline std::vector<nlohmann::json> ReadEvents(const std::filesystem::path& p) {
  std::vector<nlohmann::json> out;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

// The events of one type, in file order.
inline std::vector<nlohmann::json> EventsOfType(const std::vector<nlohmann::json>& events, const std::string& type) {
  std::vector<nlohmann::json> out;
  for (const auto& e : events) {
    if (e.value("type", "") == type) out.push_back(e);
  }
  return out;
}

}  // namespace asv::app::test_events
