#include "api/field_text.h"

#include <algorithm>
#include <charconv>
#include <string_view>
#include <vector>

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

std::string interval_text(const Bounds& b, bool integer) {
  // Integer ends in digits (1..100000), others as number_text gives them ((0, 1e6]).
  const auto text = [integer](double v) {
    return integer ? std::to_string(static_cast<long long>(v)) : number_text(v);
  };
  const std::string lo = b.has_lo() ? text(b.lo) : "";
  const std::string hi = b.has_hi() ? text(b.hi) : "";
  if (b.has_lo() && b.has_hi()) {
    if (integer && !b.lo_open && !b.hi_open) return lo + ".." + hi;
    return std::string("in ") + (b.lo_open ? "(" : "[") + lo + ", " + hi + (b.hi_open ? ")" : "]");
  }
  if (b.has_lo()) return (b.lo_open ? "> " : ">= ") + lo;
  if (b.has_hi()) return (b.hi_open ? "< " : "<= ") + hi;
  return "";
}

std::string compare_text(const FieldDef& f) {
  if (f.compare_to == nullptr) return "";
  std::string out =
      std::string(f.compare_strict ? "must exceed `" : "must be >= `") + f.compare_to + "`";
  if (f.compare_note != nullptr) out += std::string(" ") + f.compare_note;
  return out;
}

bool is_type_field(const FieldDef& f) {
  if (f.object[0] != '\0' || f.kind != FieldKind::kEnum) return false;
  const std::vector<EnumValue>& types = scenario_type_values();
  if (f.enum_values.size() != types.size()) return false;
  for (std::size_t k = 0; k < types.size(); ++k) {
    if (std::string_view(f.enum_values[k].name) != types[k].name) return false;
  }
  return true;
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
