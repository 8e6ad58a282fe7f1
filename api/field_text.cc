#include "api/field_text.h"

#include <algorithm>
#include <charconv>

namespace icedem::api {

std::string number_text(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  const std::string text(buffer, end);
  const std::size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::string exponent = text.substr(e + 1);
  const bool negative = exponent[0] == '-';
  if (exponent[0] == '+' || negative) exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return text.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}

std::string range_text(const Bounds& b) {
  if (!b.has_lo() && !b.has_hi()) return "";
  std::string text = describe_bounds(b);
  const std::string prefix = "must be ";
  if (text.rfind(prefix, 0) == 0) text.erase(0, prefix.size());
  return text;
}

std::string compare_text(const FieldDef& f) {
  if (f.compare_to == nullptr) return "";
  std::string out =
      std::string(f.compare_strict ? "must exceed `" : "must be >= `") + f.compare_to + "`";
  if (f.compare_note != nullptr) out += std::string(" ") + f.compare_note;
  return out;
}

bool is_type_field(const FieldDef& f) {
  return &f == &scenario_type_field();
}

std::string types_text(TypeMask types) {
  std::string out;
  for (const EnumValue& v : scenario_type_values()) {
    if ((types & type_bit(static_cast<ScenarioType>(v.value))) == 0) continue;
    if (!out.empty()) out += ", ";
    out += v.name;
  }
  return out;
}

}  // namespace icedem::api
