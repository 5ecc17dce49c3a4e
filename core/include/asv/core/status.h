// Status and Result<T>: expected failures travel as values (ARCHITECTURE.md,
// "Errors"). Broken invariants use ASV_CHECK instead (check.h).
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "asv/core/check.h"

namespace asv {

enum class StatusCode {
  kOk = 0,
  kInvalidInput,  // a file, flag or value supplied by the user is wrong (exit 2)
  kNotFound,      // a file or named item does not exist (exit 2)
  kIoError,       // reading or writing failed (exit 2)
  kFailed,        // the computation ran but did not reach its goal (exit 1)
};

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }
  static Status InvalidInput(std::string m) { return {StatusCode::kInvalidInput, std::move(m)}; }
  static Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
  static Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
  static Status Failed(std::string m) { return {StatusCode::kFailed, std::move(m)}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // The process exit code of the command-line contract: 0 ok, 1 failed, 2 bad input.
  int ExitCode() const;
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// A value or the Status that explains its absence.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Status status) : status_(std::move(status)) {  // NOLINT
    ASV_CHECK(!status_.ok(), "a Result built from a Status must carry an error");
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  const T& value() const& {
    ASV_CHECK(ok(), "value() of a failed Result: " + status_.message());
    return *value_;
  }
  T& value() & {
    ASV_CHECK(ok(), "value() of a failed Result: " + status_.message());
    return *value_;
  }
  T&& value() && {
    ASV_CHECK(ok(), "value() of a failed Result: " + status_.message());
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace asv

// Returns the status of `expr` from the enclosing function when it is not ok.
#define ASV_RETURN_IF_ERROR(expr)            \
  do {                                       \
    ::asv::Status asv_status_ = (expr);      \
    if (!asv_status_.ok()) return asv_status_; \
  } while (0)
