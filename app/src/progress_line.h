// Progress of a long command on standard error: frames done / total, frames
// per second and the time left. On a terminal one line is rewritten in place
// (carriage return, at most every 0.2 s, and at the end); elsewhere (a file,
// a pipe, a CI log) a plain line is written at every tenth of the work and at
// the end; kQuiet writes nothing. Wall-clock figures (steady clock).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace asv::app {

enum class ProgressStyle { kTerminal, kLines, kQuiet };

// kTerminal when `stream` is a terminal, else kLines; kQuiet when quiet.
ProgressStyle ProgressStyleFor(std::FILE* stream, bool quiet);

// "label: 120 / 4500 frames (2.7 %), 14.8 fps, 4 min 56 s left"; without a
// rate yet (done == 0 or elapsed_s <= 0) the fps and time left are left out.
std::string FormatProgress(const std::string& label, int done, int total, double elapsed_s);

class ProgressLine {
 public:
  // Precondition: total >= 0. `stream` is not owned and must outlive this.
  ProgressLine(std::FILE* stream, ProgressStyle style, std::string label, int total);
  // done frames of total are finished (non-decreasing calls).
  void Update(int done);
  // The final line (terminal: ends the rewritten line with a newline).
  void Finish(int done);

 private:
  using Clock = std::chrono::steady_clock;
  void Write(int done, bool final_line);
  std::FILE* stream_;
  ProgressStyle style_;
  std::string label_;
  int total_;
  Clock::time_point start_, last_write_;
  int next_line_at_ = 0;  // kLines: the next frame count that gets a line
};

}  // namespace asv::app
