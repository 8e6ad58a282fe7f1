#include "api/scenario_docs.h"

#include <nlohmann/json.hpp>
#include <vector>

#include "api/field_text.h"
#include "api/presets.h"
#include "api/scenario_fields.h"
#include "api/scenario_json.h"

namespace icedem::api {

namespace {

using nlohmann::json;

// "/mooring/lines/*" -> "mooring.lines[]", "" -> "top level".
std::string row_label(const std::string& object) {
  if (object.empty()) return "top level";
  std::string out;
  for (std::size_t from = 1; from <= object.size();) {
    const std::size_t to = std::min(object.find('/', from), object.size());
    const std::string key = object.substr(from, to - from);
    if (key == "*") {
      out += "[]";
    } else {
      out += (out.empty() ? "" : ".") + key;
    }
    from = to + 1;
  }
  return "`" + out + "`";
}

// A default as the table shows it: numbers as number_text gives them, strings bare.
std::string value_text(const json& v) {
  if (v.is_number()) return number_text(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < v.size(); ++k) out += (k ? ", " : "") + value_text(v[k]);
    return out + "]";
  }
  return v.dump();
}

// The range without its leading "in " (the table's parentheses say as much).
std::string bare_range(const Bounds& b) {
  std::string text = range_text(b);
  if (text.rfind("in ", 0) == 0) text.erase(0, 3);
  return text;
}

std::string coordinates_text(const Bounds& b) {
  const std::string range = range_text(b);
  return range.empty() ? "" : ", each coordinate " + range;
}

std::string valid_text(const FieldDef& f, TypeMask row_types) {
  std::string names;
  switch (f.kind) {
    case FieldKind::kNumber:
      return bare_range(f.bounds);
    case FieldKind::kOptionalNumber: {
      const std::string range = bare_range(f.bounds);
      return range.empty() ? "or null" : range + " or null";
    }
    case FieldKind::kInteger:
      return "integer " + bare_range(f.bounds);
    case FieldKind::kSeed:
      return "integer >= 0";
    case FieldKind::kBool:
      return "boolean";
    case FieldKind::kEnum:
      for (const EnumValue& v : f.enum_values) {
        names += (names.empty() ? "`" : ", `") + std::string(v.name) + "`";
      }
      return names;
    case FieldKind::kString:  // the preset: one for each type
      for (const PresetInfo& p : preset_list()) {
        for (ScenarioType t : scenario_types()) {
          if ((row_types & type_bit(t)) != 0 && p.type == scenario_type_name(t)) {
            names += (names.empty() ? "`" : ", `") + p.name + "`";
          }
        }
      }
      return names + " (of the job's type)";
    case FieldKind::kVec2:
      return "[x, y]" + coordinates_text(f.bounds);
    case FieldKind::kPoints:
      return std::to_string(f.min_items) + ".." + std::to_string(f.max_items) + " [x, y] pairs" +
             coordinates_text(f.bounds);
    case FieldKind::kPolygons:
      return "up to " + std::to_string(limits::kMaxFloes) + " polygons of " +
             std::to_string(f.min_items) + ".." + std::to_string(f.max_items) + " [x, y] vertices" +
             coordinates_text(f.bounds);
    case FieldKind::kObject:
      return "object: " + row_label(f.pointer());
    case FieldKind::kObjectArray:
      return std::to_string(f.min_items) + ".." + std::to_string(f.max_items) +
             " objects: " + row_label(f.pointer() + "/*");
  }
  return "";
}

// The defaults of a field over the row's types: one value when they agree, else one
// per type ("moored 3000, towed 4000"); "" when it has none.
std::string default_text(const FieldDef& f, TypeMask row_types) {
  if (f.kind == FieldKind::kObject || is_type_field(f)) return "";
  std::vector<std::pair<ScenarioType, json>> values;
  std::size_t with_field = 0;
  for (ScenarioType t : scenario_types()) {
    if ((row_types & f.types & type_bit(t)) == 0) continue;
    ++with_field;
    if (auto d = field_default(f, t)) values.emplace_back(t, std::move(*d));
  }
  if (values.empty()) return "";
  bool same = values.size() == with_field;
  for (const auto& [t, v] : values) same = same && v == values.front().second;
  if (same) return value_text(values.front().second);
  std::string out;
  for (const auto& [t, v] : values) {
    out += (out.empty() ? "" : ", ") + std::string(scenario_type_name(t)) + " " + value_text(v);
  }
  return out;
}

std::string field_text(const FieldDef& f, TypeMask row_types) {
  std::vector<std::string> parts;
  if (f.unit[0] != '\0') parts.emplace_back(f.unit);
  if (std::string valid = valid_text(f, row_types); !valid.empty()) parts.push_back(valid);
  if (std::string rule = compare_text(f); !rule.empty()) parts.push_back(rule);
  if (f.required || is_type_field(f)) parts.emplace_back("required");
  if (f.alternative != nullptr) parts.push_back(std::string("or `") + f.alternative + "`");
  if ((f.types & row_types) != row_types) parts.push_back(types_text(f.types) + " only");
  if (f.tolerated != 0) parts.push_back(types_text(f.tolerated) + ": false only");
  // Appended piece by piece: GCC 12 at -O2 warns falsely of an overlap (-Wrestrict)
  // for a string literal + std::string chain.
  std::string out = "`";
  out += f.name;
  out += "` (";
  for (std::size_t k = 0; k < parts.size(); ++k) out += (k ? ", " : "") + parts[k];
  if (std::string d = default_text(f, row_types); !d.empty()) {
    out += (parts.empty() ? "" : "; ") + d;
  }
  return out + ")";
}

}  // namespace

std::string scenario_fields_markdown() {
  std::vector<std::string> objects = {""};
  for (const FieldDef& f : scenario_fields()) {
    if (f.kind == FieldKind::kObject) objects.push_back(f.pointer());
    if (f.kind == FieldKind::kObjectArray) objects.push_back(f.pointer() + "/*");
  }
  std::string out =
      "| object | fields (unit, valid values, rules; default, per type where they differ) | "
      "types |\n|---|---|---|\n";
  for (const std::string& object : objects) {
    TypeMask row_types = kAllTypes;
    if (!object.empty()) {
      std::string entry = object;
      if (entry.size() > 2 && entry.compare(entry.size() - 2, 2, "/*") == 0)
        entry.resize(entry.size() - 2);
      row_types = find_field(entry)->types;
    }
    std::string fields;
    for (const FieldDef& f : scenario_fields()) {
      // An object has a row of its own, which names its types.
      if (object != f.object || f.kind == FieldKind::kObject) continue;
      fields += (fields.empty() ? "" : ", ") + field_text(f, row_types);
    }
    const std::string types = row_types == kAllTypes ? "all" : types_text(row_types);
    out += "| " + row_label(object) + " | " + fields + " | " + types + " |\n";
  }
  return out;
}

std::optional<std::string> with_scenario_table(const std::string& document,
                                               const std::string& table) {
  const std::string begin = std::string(kScenarioTableBegin) + "\n";
  const std::string end = std::string("\n") + kScenarioTableEnd;
  const std::size_t from = document.find(begin);
  if (from == std::string::npos) return std::nullopt;
  const std::size_t body = from + begin.size();
  const std::size_t to = document.find(end, body > 0 ? body - 1 : body);
  if (to == std::string::npos) return std::nullopt;
  // Blank lines around the table, so that Markdown reads it apart from the comments.
  return document.substr(0, body) + "\n" + table + "\n" + document.substr(to + 1);
}

}  // namespace icedem::api
