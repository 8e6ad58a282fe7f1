// FieldErrorList: the errors of one request as they are found, capped at
// limits::kMaxReportedErrors (a body of 1e5 bad floes must not make a 20 MB answer):
// the rest are only counted, and close() adds one entry saying how many were left out.
// With `unique`, an error already listed (same path and message) is not listed again
// (a study reports each job's errors, and its jobs share most of them).
// Thread safety: one user.
#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "api/problem.h"
#include "api/scenario_json.h"

namespace icedem::api {

// A client's object key as a JSON Pointer reference token (RFC 6901: "~" -> "~0",
// "/" -> "~1"), shortened through excerpt() when it is long or not printable ASCII,
// so that an error path never reflects a large or binary key.
std::string pointer_token(const std::string& key);

class FieldErrorList {
 public:
  explicit FieldErrorList(std::vector<FieldError>* list, bool unique = false)
      : list_(list), unique_(unique) {}
  void push_back(FieldError e) {
    if (unique_ && !seen_.insert({e.path, e.message}).second) return;
    if (list_->size() < limits::kMaxReportedErrors) {
      list_->push_back(std::move(e));
    } else {
      ++dropped_;
    }
  }
  bool empty() const { return list_->empty(); }
  void close() {
    if (dropped_ == 0) return;
    list_->push_back({"", "and " + std::to_string(dropped_) + " more error" +
                              (dropped_ == 1 ? "" : "s") + " (only the first " +
                              std::to_string(limits::kMaxReportedErrors) + " are listed)"});
    dropped_ = 0;
  }

 private:
  std::vector<FieldError>* list_;
  bool unique_;
  std::set<std::pair<std::string, std::string>> seen_;
  std::size_t dropped_ = 0;
};

}  // namespace icedem::api
