// Line-oriented text parsing shared by the dataset readers. Every error names the
// file and the 1-based line ("<file>:<line>: <problem>").
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "asv/core/status.h"

namespace asv::datasets::internal {

struct TextLine {
  int number = 0;         // 1-based line number in the file
  std::string_view text;  // without the line ending, trimmed
};

// Splits `content` into trimmed lines, dropping empty ones and, when
// `comment_char` is not '\0', lines whose first character is it.
std::vector<TextLine> SplitLines(std::string_view content, char comment_char);

// Splits on `sep` (',' for csv) or, when sep is ' ', on any run of blanks and tabs.
// Fields are trimmed.
std::vector<std::string_view> SplitFields(std::string_view line, char sep);

// The largest magnitude of a number in a dataset text file: far beyond any
// coordinate (m) or time stamp (s) a sequence holds, small enough that squares
// and sums of them stay finite in the metrics.
inline constexpr double kMaxTextNumber = 1e15;
// The largest text file the readers take (1 GiB), checked before reading.
inline constexpr std::uintmax_t kMaxTextFileBytes = 1ull << 30;

bool ParseDouble(std::string_view s, double* out);  // whole field, finite, |v| <= kMaxTextNumber
bool ParseInt64(std::string_view s, std::int64_t* out);

// "<file>:<line>: <message>" as an InvalidInput status.
Status LineError(const std::filesystem::path& file, int line, const std::string& message);

// Parses `fields` as doubles into out (size fields.size()); error names the column.
Status ParseDoubles(const std::filesystem::path& file, int line,
                    const std::vector<std::string_view>& fields, std::vector<double>* out);

// The shortest text that reads back as the same double (the writers' number format).
std::string Num(double v);

// The whole file; NotFound when it is not a regular file, InvalidInput when it
// is larger than kMaxTextFileBytes.
Result<std::string> ReadText(const std::filesystem::path& path);

}  // namespace asv::datasets::internal
