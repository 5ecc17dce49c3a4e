// Progress on standard error (app/src/progress_line.h): the line's content,
// plain lines at every tenth of the work when not on a terminal, nothing when quiet.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "progress_line.h"

namespace {

using asv::app::FormatProgress;
using asv::app::ProgressLine;
using asv::app::ProgressStyle;

std::string Captured(ProgressStyle style, int total) {
  std::FILE* f = std::tmpfile();
  {
    ProgressLine p(f, style, "asv replay", total);
    for (int i = 0; i < total; ++i) p.Update(i);
    p.Finish(total);
  }
  std::rewind(f);
  std::string s;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

TEST(ProgressLine, SaysFramesDoneOfTotalFramesPerSecondAndTimeLeft) {
  // 120 frames in 8 s: 15 fps; 4380 left take 292 s.
  EXPECT_EQ(FormatProgress("asv replay", 120, 4500, 8.0),
            "asv replay: 120 / 4500 frames (2.7 %), 15.0 fps, 4 min 52 s left");
  EXPECT_EQ(FormatProgress("asv replay", 0, 10, 0.0), "asv replay: 0 / 10 frames (0.0 %)");
  EXPECT_EQ(FormatProgress("x", 1, 36001, 1.0), "x: 1 / 36001 frames (0.0 %), 1.0 fps, 10 h 0 min left");
}

TEST(ProgressLine, WritesAPlainLineEveryTenthWhenNotATerminalAndNothingWhenQuiet) {
  const std::string lines = Captured(ProgressStyle::kLines, 100);
  int count = 0;
  for (char c : lines) count += c == '\n';
  EXPECT_EQ(count, 10);  // at 10, 20, ..., 90 and the final 100
  EXPECT_EQ(lines.find('\r'), std::string::npos);
  EXPECT_NE(lines.find("asv replay: 10 / 100 frames"), std::string::npos);
  EXPECT_NE(lines.find("asv replay: 100 / 100 frames (100.0 %)"), std::string::npos);
  EXPECT_EQ(Captured(ProgressStyle::kQuiet, 100), "");
  // A terminal: one line rewritten in place, ended by the final newline.
  const std::string term = Captured(ProgressStyle::kTerminal, 5);
  EXPECT_EQ(term.front(), '\r');
  EXPECT_EQ(term.back(), '\n');
  EXPECT_EQ(term.find('\n'), term.size() - 1);
}

}  // namespace
