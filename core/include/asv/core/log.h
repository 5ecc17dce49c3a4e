// Logging: spdlog to stderr, so stdout stays free for JSON and CSV output.
#pragma once

#include <spdlog/spdlog.h>

namespace asv {

// Sets up the stderr logger at the given level ("info", "warn", "debug", ...).
void InitLogging(const std::string& level = "info");

}  // namespace asv
