// Numbers on the command line, checked at one place for every command.
// HardenNumericOptions(root) walks every option of every subcommand once they
// are all registered (main.cc) and adds, by the option's value type:
// - floating point: the value is a finite number ("nan", "inf" and values that
//   overflow a double, like 1e400, are refused);
// - unsigned integers (seeds, counts): plain decimal digits that fit in 64 bits
//   ("-1" would wrap to 2^64 - 1 and 2^64 would saturate in CLI11's own parse).
// Signed integers are left to CLI11, which already refuses overflow. A refused
// value is a CLI11 validation error: "<flag>: <problem>", exit 2.
// Per-flag ranges (a positive rate, a bounded frame count) are CLI::Range checks
// added where the flag is declared.
#pragma once

#include <CLI/CLI.hpp>

namespace asv::app {

void HardenNumericOptions(CLI::App& app);

}  // namespace asv::app
