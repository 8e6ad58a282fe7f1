// Status and Result<T>: how errors cross module boundaries in icedem.
//
// Nothing in core/ throws across its public interface. A function that can fail
// returns a Status (or a Result<T> holding either a value or a Status). The
// message names what was wrong in words a user can act on; `field` optionally
// names the offending scenario input as a FieldRef (core/field_id.h: a field id
// and, in a list, the element's index), which api/ maps to the request's JSON
// Pointer (api/field_paths.h) without parsing text. core/ never spells a path.
//
// Thread safety: plain values, safe to copy between threads.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "core/field_id.h"

namespace icedem {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // the input breaks a documented rule
  kOutOfRange,          // a value left a tabulated or physical range while running
  kFailedPrecondition,  // the call is not valid in the object's current state
  kNotFound,
  kCancelled,
  kInternal,     // a bug: an invariant of ours did not hold
  kUnavailable,  // an environment failure (disk, database busy) worth retrying
};

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message, FieldRef field = {})
      : code_(code), message_(std::move(message)), field_(field) {}

  static Status Ok() { return {}; }
  static Status InvalidArgument(std::string msg, FieldRef field = {}) {
    return {StatusCode::kInvalidArgument, std::move(msg), field};
  }
  static Status OutOfRange(std::string msg, FieldRef field = {}) {
    return {StatusCode::kOutOfRange, std::move(msg), field};
  }
  static Status FailedPrecondition(std::string msg) {
    return {StatusCode::kFailedPrecondition, std::move(msg)};
  }
  static Status NotFound(std::string msg) { return {StatusCode::kNotFound, std::move(msg)}; }
  static Status Cancelled(std::string msg) { return {StatusCode::kCancelled, std::move(msg)}; }
  static Status Internal(std::string msg) { return {StatusCode::kInternal, std::move(msg)}; }
  static Status Unavailable(std::string msg) { return {StatusCode::kUnavailable, std::move(msg)}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // The scenario field the error is about; empty() when none.
  const FieldRef& field() const { return field_; }

  // "kIceFloesM[3]: message", or just the message when there is no field: for logs and
  // test diagnostics. Answers to users say the field's JSON Pointer instead
  // (api::status_text, api/field_paths.h).
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  FieldRef field_;
};

// A number as a Status message quotes it: printf's %.Ng with `significant_digits`
// digits (shortest form, no trailing zeros).
std::string message_number(double v, int significant_digits);

// Either a T or a non-OK Status. REQUIRES: value() only when ok().
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}          // NOLINT(google-explicit-constructor)
  Result(Status status) : status_(std::move(status)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace icedem
