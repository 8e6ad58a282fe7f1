#include "core/status.h"

#include <cstdio>

namespace icedem {

std::string message_number(double v, int significant_digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", significant_digits, v);
  return buf;
}

std::string Status::ToString() const {
  return field_.empty() ? message_ : to_string(field_) + ": " + message_;
}

}  // namespace icedem
