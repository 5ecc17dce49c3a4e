// The one place the `asv` program turns JSON into text (report.json,
// events.jsonl, metrics.json, stats.json and every JSON on stdout). Strings in
// the documents come from users' files and paths and may hold bytes that are not
// UTF-8 (a scenario name, a file name); those are written as U+FFFD instead of
// aborting (nlohmann::json's default dump throws type_error.316).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace asv::app {

// `indent` < 0: one line; otherwise pretty-printed with that many spaces.
std::string JsonText(const nlohmann::json& j, int indent = -1);

}  // namespace asv::app
