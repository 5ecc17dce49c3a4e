#include "asv/core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace asv {

void InitLogging(const std::string& level) {
  auto logger = spdlog::get("asv");
  if (!logger) logger = spdlog::stderr_color_mt("asv");
  logger->set_pattern("[%l] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

}  // namespace asv
