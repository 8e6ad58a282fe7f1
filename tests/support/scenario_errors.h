// Reading the field errors of a parsed scenario in the api suites: whether one names a
// path (and says given words), and all of them as text for a failure message.
#pragma once

#include <algorithm>
#include <string>

#include "api/scenario_json.h"

namespace icedem::api::test {

inline bool has_error(const ParsedScenario& p, const std::string& path,
                      const std::string& words = "") {
  return std::any_of(p.errors.begin(), p.errors.end(), [&](const FieldError& e) {
    return e.path == path && e.message.find(words) != std::string::npos;
  });
}

inline std::string dump_errors(const ParsedScenario& p) {
  std::string s;
  for (const auto& e : p.errors) s += e.path + ": " + e.message + "\n";
  return s;
}

}  // namespace icedem::api::test
