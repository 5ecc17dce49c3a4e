#include "text_util.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include <fmt/format.h>

#include "asv/core/io.h"

namespace asv::datasets::internal {

namespace {
std::string_view Trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}
}  // namespace

std::vector<TextLine> SplitLines(std::string_view content, char comment_char) {
  std::vector<TextLine> lines;
  int number = 0;
  std::size_t pos = 0;
  while (pos <= content.size()) {
    const std::size_t end = content.find('\n', pos);
    const std::size_t stop = end == std::string_view::npos ? content.size() : end;
    ++number;
    const std::string_view line = Trim(content.substr(pos, stop - pos));
    if (!line.empty() && !(comment_char != '\0' && line.front() == comment_char)) {
      lines.push_back({number, line});
    }
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return lines;
}

std::vector<std::string_view> SplitFields(std::string_view line, char sep) {
  std::vector<std::string_view> fields;
  if (sep == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) break;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      fields.push_back(line.substr(i, j - i));
      i = j;
    }
    return fields;
  }
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = line.find(sep, pos);
    fields.push_back(Trim(line.substr(pos, end == std::string_view::npos ? end : end - pos)));
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return fields;
}

bool ParseDouble(std::string_view s, double* out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(*out) && std::abs(*out) <= kMaxTextNumber;
}

bool ParseInt64(std::string_view s, std::int64_t* out) {
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

Status LineError(const std::filesystem::path& file, int line, const std::string& message) {
  return Status::InvalidInput(fmt::format("{}:{}: {}", file.string(), line, message));
}

Status ParseDoubles(const std::filesystem::path& file, int line,
                    const std::vector<std::string_view>& fields, std::vector<double>* out) {
  out->resize(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!ParseDouble(fields[i], &(*out)[i])) {
      return LineError(file, line,
                       fmt::format("column {}: '{}' is not a finite number of magnitude at most 1e15", i + 1,
                                   fields[i].substr(0, 40)));
    }
  }
  return Status::Ok();
}

std::string Num(double v) { return fmt::format("{}", v); }

Result<std::string> ReadText(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::NotFound(fmt::format("{}: file not found", path.string()));
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxTextFileBytes) {
    return Status::InvalidInput(fmt::format("{}: {} bytes; text files of at most {} bytes are read", path.string(),
                                            bytes, kMaxTextFileBytes));
  }
  return ReadFile(path);
}

}  // namespace asv::datasets::internal
