#include "cli_checks.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace asv::app {

namespace {

std::string CheckFinite(std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin) return {};  // not a number at all: CLI11's conversion reports it
  if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
  return {};
}

std::string CheckUnsigned(std::string& text) {
  std::uint64_t v = 0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
    return "'" + text + "' is not a non-negative decimal integer";
  }
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end) return "'" + text + "' does not fit in 64 bits (at most 18446744073709551615)";
  return {};
}

}  // namespace

void HardenNumericOptions(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    // "FLOAT", or "FLOAT:<description of each validator>" once it has some.
    const std::string full = opt->get_type_name();
    const std::string type = full.substr(0, full.find(':'));
    if (type == "FLOAT") {
      opt->check(CLI::Validator(CheckFinite, "", "FINITE"));
    } else if (type == "UINT") {
      opt->check(CLI::Validator(CheckUnsigned, "", "DECIMAL"));
    }
  }
  for (CLI::App* sub : app.get_subcommands({})) HardenNumericOptions(*sub);
}

}  // namespace asv::app
