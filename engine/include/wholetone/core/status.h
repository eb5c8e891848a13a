// status.h - errors as values for every fallible function in the engine.
//
// Every public function that can fail returns a Status or a Result<T>. A
// Status carries a code and a one-line, human-readable message (it names the
// file, parameter or id at fault and the reason). Nothing in the engine throws
// across its public boundary, and nothing aborts on bad input; the CLI prints
// the message and exits 2, the wasm binding turns it into a JS Error.
#pragma once

#include <cstdio>
#include <string>
#include <utility>

namespace wt {

enum class StatusCode {
  Ok = 0,
  InvalidArgument,  // a parameter, id or value out of range or malformed
  NotFound,         // a file or path that does not exist
  IoError,          // unreadable file, directory given, write failure
  BadData,          // bytes that are not a decodable image / JSON / map
  TooLarge,         // an input above a configured resource limit
  Cancelled,        // work stopped by the caller
  Internal          // a broken invariant caught at a boundary
};

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok() { return Status(); }
  bool isOk() const { return code_ == StatusCode::Ok; }
  explicit operator bool() const { return isOk(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::Ok;
  std::string message_;
};

inline Status invalidArgument(std::string m) {
  return Status(StatusCode::InvalidArgument, std::move(m));
}
inline Status badData(std::string m) { return Status(StatusCode::BadData, std::move(m)); }

// A number as messages print it: %g with `significant` digits (10 by
// default: enough for every registry value, no noise digits).
inline std::string formatNumber(double v, int significant = 10) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}
inline Status tooLarge(std::string m) { return Status(StatusCode::TooLarge, std::move(m)); }

// Result<T>: a value or the Status that explains why there is none.
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}          // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) {}  // NOLINT
  bool isOk() const { return status_.isOk(); }
  explicit operator bool() const { return isOk(); }
  const Status& status() const { return status_; }
  T& value() { return value_; }
  const T& value() const { return value_; }
  T&& take() { return std::move(value_); }

 private:
  Status status_;
  T value_{};
};

// Propagate a failing Status from an expression to the caller.
#define WT_RETURN_IF_ERROR(expr)               \
  do {                                         \
    ::wt::Status wt_status_ = (expr);          \
    if (!wt_status_.isOk()) return wt_status_; \
  } while (0)

}  // namespace wt
