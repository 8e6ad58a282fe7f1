// The scenario's OpenAPI schemas, generated from api/scenario_fields.h (see the header).
// What is written here is the mapping of the table's kinds onto OpenAPI 3.0 keywords,
// the names of the schemas, and prose about the scenario as a whole; never a field.
#include "server/openapi_scenario.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "api/field_text.h"
#include "api/presets.h"
#include "api/scenario_fields.h"
#include "api/scenario_json.h"

namespace icedem::server {

namespace {

using api::FieldDef;
using api::FieldKind;
using api::is_type_field;
using api::scenario_types;
using api::TypeMask;
using api::types_text;
using nlohmann::json;

// The type's public name, as a std::string for the concatenations below.
std::string type_name(ScenarioType t) {
  return api::scenario_type_name(t);
}

// "line_tensions" -> "LineTensions".
std::string camel(std::string_view snake) {
  std::string out;
  bool upper = true;
  for (char c : snake) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

std::string_view last_segment(std::string_view pointer) {
  const std::size_t slash = pointer.rfind('/');
  return slash == std::string_view::npos ? pointer : pointer.substr(slash + 1);
}

std::string_view parent(std::string_view pointer) {
  const std::size_t slash = pointer.rfind('/');
  return slash == std::string_view::npos ? std::string_view() : pointer.substr(0, slash);
}

// A number as JSON, whole values as integers ("minimum": 0 rather than 0.0).
json number(double v) {
  if (std::floor(v) == v && std::fabs(v) < 9e15) return json(static_cast<std::int64_t>(v));
  return json(v);
}

std::vector<const FieldDef*> children(std::string_view object) {
  std::vector<const FieldDef*> out;
  for (const FieldDef& f : api::scenario_fields()) {
    if (object == f.object) out.push_back(&f);
  }
  return out;
}

// The entry that holds an object ("/mooring/lines/*" -> the lines), null for the
// scenario itself.
const FieldDef* object_entry(std::string_view object) {
  if (object.empty()) return nullptr;
  std::string entry(object);
  if (last_segment(entry) == "*") entry = std::string(parent(entry));
  const FieldDef* f = api::find_field(entry);
  if (f == nullptr) throw std::logic_error("no field table entry for " + entry);
  return f;
}

TypeMask object_types(std::string_view object) {
  const FieldDef* f = object_entry(object);
  return f == nullptr ? api::kAllTypes : f->types;
}

// A field is in a type's schema when it is that type's; a request also takes the
// fields a type tolerates (output.line_tensions: false in a towed job).
bool in_schema(const FieldDef& f, TypeMask types, bool request) {
  return (f.types & types) != 0 || (request && (f.tolerated & types) != 0);
}

// One schema per type when the types that use the object do not all take the same
// fields (the ice of a moored, a towed and an impact job); the scenario itself always.
bool per_type(std::string_view object) {
  if (object.empty()) return true;
  const TypeMask types = object_types(object);
  for (const FieldDef* f : children(object)) {
    if (((f->types | f->tolerated) & types) != types) return true;
  }
  return false;
}

// The name of an object's schema before the type prefix and the "Request" suffix:
// the object's key in CamelCase, an array's element as its parent and the key in the
// singular ("/mooring/lines/*" -> MooringLine), and the one name the document has
// always had that the key does not give.
std::string base_name(std::string_view object) {
  static const std::map<std::string_view, std::string_view> kNames = {
      {"/floater/drag", "StructureDrag"}};  // drag on the structure, as against water.drag
  if (object.empty()) return "Scenario";
  if (const auto it = kNames.find(object); it != kNames.end()) return std::string(it->second);
  if (last_segment(object) == "*") {
    const std::string_view array = parent(object);
    std::string element(last_segment(array));
    if (!element.empty() && element.back() == 's') element.pop_back();
    return camel(last_segment(parent(array))) + camel(element);
  }
  return camel(last_segment(object));
}

std::string schema_ref(const std::string& name) {
  return "#/components/schemas/" + name;
}

void add_bounds(json& schema, const api::Bounds& b) {
  if (b.has_lo()) {
    schema["minimum"] = number(b.lo);
    if (b.lo_open) schema["exclusiveMinimum"] = true;
  }
  if (b.has_hi()) {
    schema["maximum"] = number(b.hi);
    if (b.hi_open) schema["exclusiveMaximum"] = true;
  }
}

json bounded_number(const api::Bounds& b) {
  json s = {{"type", "number"}};
  add_bounds(s, b);
  return s;
}

// An [x, y] pair, each coordinate within b.
json pair(const api::Bounds& b) {
  return {{"type", "array"}, {"minItems", 2}, {"maxItems", 2}, {"items", bounded_number(b)}};
}

// A vertex of a list: the shared Point when unbounded.
json point(const api::Bounds& b) {
  if (!b.has_lo() && !b.has_hi()) return {{"$ref", schema_ref("Point")}};
  return pair(b);
}

// The presets a schema for `types` may name.
json preset_names(TypeMask types) {
  json names = json::array();
  for (const api::PresetInfo& p : api::preset_list()) {
    for (ScenarioType t : scenario_types()) {
      if ((types & api::type_bit(t)) != 0 && p.type == type_name(t)) names.push_back(p.name);
    }
  }
  return names;
}

// The value schema of a field, without description or default.
json value_schema(const FieldDef& f, ScenarioType type, TypeMask types, bool request) {
  const api::Bounds& b = f.bounds;
  switch (f.kind) {
    case FieldKind::kNumber:
      return bounded_number(b);
    case FieldKind::kOptionalNumber: {
      json s = bounded_number(b);
      s["nullable"] = true;
      return s;
    }
    case FieldKind::kInteger: {
      json s = {{"type", "integer"}};
      add_bounds(s, b);
      return s;
    }
    case FieldKind::kSeed:
      return {{"$ref", schema_ref("Seed")}};
    case FieldKind::kBool:
      return {{"type", "boolean"}};
    case FieldKind::kEnum: {
      if (is_type_field(f)) return {{"type", "string"}, {"enum", {type_name(type)}}};
      json names = json::array();
      for (const api::EnumValue& v : f.enum_values) names.push_back(v.name);
      return {{"type", "string"}, {"enum", names}};
    }
    case FieldKind::kString:
      // The table's one free-text field is the preset's name.
      return {{"type", "string"}, {"enum", preset_names(types)}};
    case FieldKind::kVec2:
      return pair(b);  // inline, to carry its own description and unit
    case FieldKind::kPoints:
      return {{"type", "array"},
              {"minItems", f.min_items},
              {"maxItems", f.max_items},
              {"items", point(b)}};
    case FieldKind::kPolygons:
      return {{"type", "array"},
              {"maxItems", api::limits::kMaxFloes},
              {"items",
               {{"type", "array"},
                {"minItems", f.min_items},
                {"maxItems", f.max_items},
                {"items", point(b)}}}};
    case FieldKind::kObject:
      return {{"$ref", schema_ref(scenario_schema_name(f.pointer(), type, request))}};
    case FieldKind::kObjectArray:
      return {{"type", "array"},
              {"minItems", f.min_items},
              {"maxItems", f.max_items},
              {"items",
               {{"$ref", schema_ref(scenario_schema_name(f.pointer() + "/*", type, request))}}}};
  }
  throw std::logic_error("a field kind without a schema");
}

// The defaults of a field for each of `types` it has one for (in type order).
std::vector<std::pair<ScenarioType, json>> defaults(const FieldDef& f, TypeMask types) {
  std::vector<std::pair<ScenarioType, json>> out;
  if (f.kind == FieldKind::kObject) return out;  // its fields have theirs
  for (ScenarioType t : scenario_types()) {
    if ((types & f.types & api::type_bit(t)) == 0) continue;
    if (auto d = api::field_default(f, t)) out.emplace_back(t, std::move(*d));
  }
  return out;
}

// The default for the schema: one value when every type of the schema that has the
// field defaults to it, else none (and default_text names them per type).
std::optional<json> common_default(const FieldDef& f, TypeMask types) {
  const auto all = defaults(f, types);
  std::size_t with_field = 0;
  for (ScenarioType t : scenario_types()) {
    if ((types & f.types & api::type_bit(t)) != 0) ++with_field;
  }
  if (all.empty() || all.size() != with_field) return std::nullopt;
  for (const auto& [t, v] : all) {
    if (v != all.front().second) return std::nullopt;
  }
  return all.front().second;
}

std::string default_text(const FieldDef& f, TypeMask types) {
  std::string out;
  for (const auto& [t, v] : defaults(f, types)) {
    out += (out.empty() ? " Default: " : "; ") + type_name(t) + " " + v.dump();
  }
  return out.empty() ? out : out + ".";
}

std::string description(const FieldDef& f, TypeMask types, bool request) {
  std::string d = f.description;
  // The range as the 422 message words it; not again when the table's sentence already
  // gives it ("..., [0, 1); 0 is open water").
  const std::string range = api::range_text(f.bounds);
  const std::size_t bracket = range.find_first_of("[(");
  const bool said = bracket != std::string::npos && d.find(range.substr(bracket)) != d.npos;
  if (!range.empty() && !said) {
    const bool per_coordinate = f.kind == FieldKind::kVec2 || f.kind == FieldKind::kPoints ||
                                f.kind == FieldKind::kPolygons;
    d += (per_coordinate ? " Each coordinate must be " : " Must be ") + range + ".";
  }
  if (f.kind == FieldKind::kOptionalNumber) d += " null is allowed.";
  if (const std::string rule = api::compare_text(f); !rule.empty()) {
    d += " It " + rule + ".";
  }
  if (f.alternative != nullptr) {
    d += std::string(" Alternative to `") + f.alternative +
         "`: a request giving one drops the preset's other.";
  }
  if ((f.types & types) != types) d += " Only in " + types_text(f.types & types) + " jobs.";
  if (request && (f.tolerated & types) != 0) {
    d += " Accepted in " + types_text(f.tolerated & types) + " jobs only as false";
    d += f.tolerated_note != nullptr ? std::string(" ") + f.tolerated_note + "." : ".";
  }
  if (request && !common_default(f, types)) d += default_text(f, types);
  return d;
}

json property(const FieldDef& f, ScenarioType type, TypeMask types, bool request) {
  json s = value_schema(f, type, types, request);
  if (s.contains("$ref")) return s;  // OpenAPI 3.0 ignores a reference's siblings
  s["description"] = description(f, types, request);
  // The unit, machine-readable (it is also the name's suffix and in the description).
  if (f.unit[0] != '\0') s["x-unit"] = f.unit;
  if (request && !is_type_field(f)) {  // the type has no default: it is required
    if (auto d = common_default(f, types)) s["default"] = *d;
  }
  return s;
}

// In the resolved document: a field its types always have (not one of two
// alternatives, not an array left out when empty).
bool always_resolved(const FieldDef& f, TypeMask types) {
  return (f.types & types) == types && f.alternative == nullptr && !f.omitted_when_empty;
}

std::string type_description(ScenarioType t, bool request) {
  std::string preset;
  for (const api::PresetInfo& p : api::preset_list()) {
    if (p.type == type_name(t) && preset.empty()) preset = p.name;
  }
  std::string d;
  switch (t) {
    case ScenarioType::kMoored:
      d = "A moored (or fixed, or driven) floater in drifting ice (docs/model.md §6.3";
      break;
    case ScenarioType::kTowed:
      d = "An iceberg towed through an ice basin on two legs (docs/model.md §6.2";
      break;
    case ScenarioType::kImpact:
      d = "Isolated floes driven against a wall, for the contact calibration against Timco "
          "(2011) (docs/model.md §6.1";
      break;
  }
  d += "; preset " + preset + ").";
  d += request ? " Every field but `type` may be left out: it then takes the preset's value."
               : " Resolved: every default filled in.";
  return d;
}

json object_schema(const std::string& object, ScenarioType type, bool request) {
  const bool split = per_type(object);
  const TypeMask types = split ? api::type_bit(type) : object_types(object);
  json s = {{"type", "object"}, {"additionalProperties", false}};
  json properties = json::object();
  json required = json::array();
  if (object.empty()) {
    s["description"] = type_description(type, request);
    required.push_back(api::scenario_type_field().name);
  } else if (const FieldDef* entry = object_entry(object); entry->description[0] != '\0') {
    s["description"] = entry->description;
  }
  for (const FieldDef* f : children(object)) {
    if (!in_schema(*f, types, request)) continue;
    properties[f->name] = property(*f, type, types, request);
    // A shared schema names one schema per object field, so those must be shared too.
    if (!split && f->kind == FieldKind::kObject && per_type(f->pointer())) {
      throw std::logic_error("shared schema " + object + " holds the per-type " + f->pointer());
    }
    if (is_type_field(*f)) continue;  // required above
    if (request ? f->required : always_resolved(*f, types)) required.push_back(f->name);
  }
  s["properties"] = std::move(properties);
  if (!required.empty()) s["required"] = std::move(required);
  return s;
}

// Every object the table has (the scenario, its objects, array elements), parents first.
std::vector<std::string> objects() {
  std::vector<std::string> out = {""};
  for (const FieldDef& f : api::scenario_fields()) {
    if (f.kind == FieldKind::kObject) out.push_back(f.pointer());
    if (f.kind == FieldKind::kObjectArray) out.push_back(f.pointer() + "/*");
  }
  return out;
}

// Where a resolved document differs from "every field there": the alternatives and
// the arrays left out when empty, as text.
std::string resolved_exceptions() {
  std::string alternatives, omitted;
  std::set<std::string> seen;
  for (const FieldDef& f : api::scenario_fields()) {
    const std::string at = std::string(f.object) + "/" + f.name;
    if (f.alternative != nullptr && !seen.count(std::string(f.object) + "/" + f.alternative)) {
      seen.insert(at);
      alternatives += std::string(alternatives.empty() ? "" : ", ") + "`" + at + "` or `" +
                      f.object + "/" + f.alternative + "`";
    }
    if (f.omitted_when_empty && f.alternative == nullptr) {
      omitted += std::string(omitted.empty() ? "" : ", ") + "`" + at + "`";
    }
  }
  std::string out;
  if (!alternatives.empty())
    out += " Of each pair of alternatives (" + alternatives + ") it holds one.";
  if (!omitted.empty()) out += " It leaves out " + omitted + " when empty.";
  return out;
}

json root_schema(bool request) {
  json mapping = json::object();
  json one_of = json::array();
  for (ScenarioType t : scenario_types()) {
    const std::string name = scenario_schema_name("", t, request);
    mapping[type_name(t)] = schema_ref(name);
    one_of.push_back({{"$ref", schema_ref(name)}});
  }
  std::string presets;
  for (ScenarioType t : scenario_types()) {
    for (const api::PresetInfo& p : api::preset_list()) {
      if (p.type != type_name(t)) continue;
      presets += (presets.empty() ? "" : ", ") + type_name(t) + ": " + p.name;
      break;
    }
  }
  const std::string description =
      request ? "A job request: every field is optional except `type`. The scenario resolves as "
                "its type's preset (" +
                    presets +
                    ") with the request merged over it (objects field by field; arrays and "
                    "numbers replaced), so the defaults are the preset's (GET "
                    "/v1/presets/{name} prints them). All errors are reported at once, each "
                    "with its JSON Pointer; unknown fields, and objects of another type (e.g. "
                    "`tow` in a moored job), are errors. All numbers must be finite. The "
                    "resolved scenario in a job (`Scenario`) is itself a valid request."
              : "A resolved scenario: the request merged over its preset, every default "
                "filled in, as a job's `scenario` and GET /v1/presets/{name} give it. Every "
                "field it always has is required." +
                    resolved_exceptions() + " It is itself a valid request (`ScenarioRequest`).";
  return {
      {"description", description},
      {"oneOf", one_of},
      {"discriminator", {{"propertyName", api::scenario_type_field().name}, {"mapping", mapping}}}};
}

json seed_schema() {
  const FieldDef* seed = nullptr;
  for (const FieldDef& f : api::scenario_fields()) {
    if (f.kind == FieldKind::kSeed) seed = &f;
  }
  json s = {{"type", "integer"}, {"format", "int64"}, {"minimum", 0}};
  if (seed == nullptr) return s;
  s["description"] = std::string(seed->description) +
                     " A non-negative integer up to 2^64 - 1 (int64 is the nearest format).";
  if (auto d = common_default(*seed, seed->types)) s["default"] = *d;
  return s;
}

}  // namespace

std::string scenario_schema_name(const std::string& object, ScenarioType type, bool request) {
  std::string name = base_name(object);
  if (per_type(object)) name = camel(type_name(type)) + name;
  return request ? name + "Request" : name;
}

json scenario_component_schemas() {
  json out = json::object();
  out["Scenario"] = root_schema(false);
  out["ScenarioRequest"] = root_schema(true);
  for (const std::string& object : objects()) {
    for (bool request : {false, true}) {
      for (ScenarioType t : scenario_types()) {
        if ((object_types(object) & api::type_bit(t)) == 0) continue;
        const std::string name = scenario_schema_name(object, t, request);
        if (out.contains(name)) continue;  // a shared schema, made for its first type
        out[name] = object_schema(object, t, request);
      }
    }
  }
  out["Seed"] = seed_schema();
  out["Point"] = {{"type", "array"},
                  {"minItems", 2},
                  {"maxItems", 2},
                  {"items", {{"type", "number"}}},
                  {"description", "A pair of finite numbers [x, y]."},
                  {"example", {0.0, 0.0}}};
  const std::string coordinates =
      api::range_text({-api::limits::kMaxCoordinateM, api::limits::kMaxCoordinateM});
  out["Polygon"] = {
      {"type", "array"},
      {"minItems", api::limits::kMinFloeVertices},
      {"maxItems", api::limits::kMaxFloaterVertices},
      {"items", {{"$ref", schema_ref("Point")}}},
      {"description",
       "A convex, counter-clockwise polygon outline as [x, y] vertices, m: " +
           std::to_string(api::limits::kMinFloeVertices) + ".." +
           std::to_string(api::limits::kMaxFloeVertices) + " vertices for a floe, " +
           std::to_string(api::limits::kMinFloaterVertices) + ".." +
           std::to_string(api::limits::kMaxFloaterVertices) + " for the floater, coordinates " +
           coordinates +
           ", no repeated vertex, not degenerate (docs/scenarios.md, Polygon rules)."}};
  return out;
}

}  // namespace icedem::server
