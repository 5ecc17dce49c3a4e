// ASV_CHECK: aborts with file, line and message when an invariant is broken.
// Use only for programming errors; bad input is reported with Status.
#pragma once

#include <string_view>

namespace asv::internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* expr, std::string_view msg);
}  // namespace asv::internal

#define ASV_CHECK(cond, msg)                                           \
  do {                                                                 \
    if (!(cond)) ::asv::internal::CheckFailed(__FILE__, __LINE__, #cond, (msg)); \
  } while (0)
