// Progress on standard error (see progress_line.h).
#include "progress_line.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace asv::app {
namespace {

std::string FormatDuration(double s) {
  const long total = std::lround(std::max(0.0, s));
  if (total >= 3600) return fmt::format("{} h {} min", total / 3600, (total % 3600) / 60);
  if (total >= 60) return fmt::format("{} min {} s", total / 60, total % 60);
  return fmt::format("{} s", total);
}

}  // namespace

ProgressStyle ProgressStyleFor(std::FILE* stream, bool quiet) {
  if (quiet) return ProgressStyle::kQuiet;
  return ::isatty(::fileno(stream)) ? ProgressStyle::kTerminal : ProgressStyle::kLines;
}

std::string FormatProgress(const std::string& label, int done, int total, double elapsed_s) {
  const double pct = total > 0 ? 100.0 * done / total : 100.0;
  std::string s = fmt::format("{}: {} / {} frames ({:.1f} %)", label, done, total, pct);
  if (done > 0 && elapsed_s > 0.0) {
    const double fps = done / elapsed_s;
    s += fmt::format(", {:.1f} fps, {} left", fps, FormatDuration((total - done) / fps));
  }
  return s;
}

ProgressLine::ProgressLine(std::FILE* stream, ProgressStyle style, std::string label, int total)
    : stream_(stream), style_(style), label_(std::move(label)), total_(std::max(0, total)),
      start_(Clock::now()), last_write_(start_) {
  next_line_at_ = std::max(1, total_ / 10);
}

void ProgressLine::Update(int done) {
  if (style_ == ProgressStyle::kQuiet) return;
  if (style_ == ProgressStyle::kTerminal) {
    if (Clock::now() - last_write_ < std::chrono::milliseconds(200)) return;
    Write(done, false);
    return;
  }
  if (done < next_line_at_ || done >= total_) return;  // the last line comes from Finish
  Write(done, false);
  while (next_line_at_ <= done) next_line_at_ += std::max(1, total_ / 10);
}

void ProgressLine::Finish(int done) {
  if (style_ == ProgressStyle::kQuiet) return;
  Write(done, true);
}

void ProgressLine::Write(int done, bool final_line) {
  last_write_ = Clock::now();
  const double elapsed_s = std::chrono::duration<double>(last_write_ - start_).count();
  const std::string text = FormatProgress(label_, done, total_, elapsed_s);
  if (style_ == ProgressStyle::kTerminal) {
    // \x1b[K clears what a longer previous line left behind.
    std::fprintf(stream_, "\r%s\x1b[K%s", text.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(stream_, "%s\n", text.c_str());
  }
  std::fflush(stream_);
}

}  // namespace asv::app
