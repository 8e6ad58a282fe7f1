// The scenario in the OpenAPI document against the field table (api/scenario_fields.h):
// every field of every type is in the request schema (ScenarioRequest) and the resolved
// one (Scenario) with its kind, range, enum values, unit and default; nothing else is;
// the document holds together as OpenAPI 3.0 (references resolve, only 3.0 keywords,
// defaults inside their own ranges); the presets fit Scenario and a partial request
// fits ScenarioRequest but not Scenario. The walk follows the document's own $refs, so
// it checks what a client reads, not how the generator names things.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "api/presets.h"
#include "api/scenario_fields.h"
#include "api/scenario_json.h"
#include "server/api_routes.h"

namespace icedem::server {
namespace {

using api::FieldDef;
using api::FieldKind;
using nlohmann::json;

const json& document() {
  static const json doc = json::parse(openapi_document());
  return doc;
}

// The schema a "#/components/schemas/X" reference names (the schema itself otherwise).
const json& resolve(const json& schema) {
  if (!schema.contains("$ref")) return schema;
  const std::string r = schema["$ref"];
  const std::string prefix = "#/components/schemas/";
  EXPECT_EQ(r.rfind(prefix, 0), 0u) << r;
  const json& schemas = document()["components"]["schemas"];
  const std::string name = r.substr(prefix.size());
  if (!schemas.contains(name)) {
    ADD_FAILURE() << "dangling reference " << r;
    static const json empty = json::object();
    return empty;
  }
  return resolve(schemas[name]);
}

std::vector<ScenarioType> types() {
  std::vector<ScenarioType> out;
  for (const api::EnumValue& v : api::scenario_type_values()) {
    out.push_back(static_cast<ScenarioType>(v.value));
  }
  return out;
}

std::string type_name(ScenarioType t) {
  return api::scenario_type_name(t);
}

// The type's branch of Scenario or ScenarioRequest, by the discriminator's mapping.
const json& type_schema(ScenarioType t, bool request) {
  const json& root = document()["components"]["schemas"][request ? "ScenarioRequest" : "Scenario"];
  return resolve({{"$ref", root["discriminator"]["mapping"][type_name(t)]}});
}

// The schema of the object at `object` ("/mooring/lines/*") in the type's branch, or
// null when the path is not there.
const json* object_schema(const std::string& object, ScenarioType t, bool request) {
  const json* at = &type_schema(t, request);
  std::size_t from = 1;
  while (from <= object.size() && !object.empty()) {
    const std::size_t to = std::min(object.find('/', from), object.size());
    const std::string key = object.substr(from, to - from);
    if (key == "*") {
      if (!at->contains("items")) return nullptr;
      at = &resolve((*at)["items"]);
    } else {
      if (!(*at)["properties"].contains(key)) return nullptr;
      at = &resolve((*at)["properties"][key]);
    }
    from = to + 1;
  }
  return at;
}

bool belongs(const FieldDef& f, ScenarioType t) {
  return (f.types & api::type_bit(t)) != 0;
}
bool accepted(const FieldDef& f, ScenarioType t) {
  return belongs(f, t) || (f.tolerated & api::type_bit(t)) != 0;
}

std::string json_type(FieldKind k) {
  switch (k) {
    case FieldKind::kNumber:
    case FieldKind::kOptionalNumber:
      return "number";
    case FieldKind::kInteger:
    case FieldKind::kSeed:
      return "integer";
    case FieldKind::kBool:
      return "boolean";
    case FieldKind::kEnum:
    case FieldKind::kString:
      return "string";
    case FieldKind::kVec2:
    case FieldKind::kPoints:
    case FieldKind::kPolygons:
    case FieldKind::kObjectArray:
      return "array";
    case FieldKind::kObject:
      return "object";
  }
  return "?";
}

// One end of the schema's range: `keyword` with the end's value and `exclusive` with its
// openness where the end is finite, neither where it is infinite.
void expect_range_end(const json& s, bool finite, double end, bool open, const char* keyword,
                      const char* exclusive) {
  if (!finite) {
    EXPECT_FALSE(s.contains(keyword) || s.contains(exclusive)) << s.dump();
    return;
  }
  ASSERT_TRUE(s.contains(keyword)) << s.dump();
  EXPECT_EQ(s[keyword].get<double>(), end);
  EXPECT_EQ(s.value(exclusive, false), open);
}

// The schema's range is exactly the table's bounds (no keyword for an infinite end).
void expect_bounds(const json& s, const api::Bounds& b, const std::string& where) {
  SCOPED_TRACE(where);
  expect_range_end(s, b.has_lo(), b.lo, b.lo_open, "minimum", "exclusiveMinimum");
  expect_range_end(s, b.has_hi(), b.hi, b.hi_open, "maximum", "exclusiveMaximum");
}

// A property of the document against its table entry, for one type.
void expect_field(const FieldDef& f, ScenarioType t, bool request) {
  const std::string where =
      (request ? "ScenarioRequest " : "Scenario ") + type_name(t) + " " + f.pointer();
  SCOPED_TRACE(where);
  const json* object = object_schema(f.object, t, request);
  ASSERT_NE(object, nullptr) << "no object " << f.object;
  EXPECT_EQ((*object)["type"], "object");
  EXPECT_EQ((*object)["additionalProperties"], false) << "unknown fields are errors";
  // The types whose documents share this object's schema (Output serves moored and towed
  // jobs): a field is listed when one of them has it, required when all always do.
  std::vector<ScenarioType> sharing;
  for (ScenarioType other : types()) {
    if (object_schema(f.object, other, request) == object) sharing.push_back(other);
  }
  const auto any = [&](auto pred) { return std::any_of(sharing.begin(), sharing.end(), pred); };
  const auto all = [&](auto pred) { return std::all_of(sharing.begin(), sharing.end(), pred); };
  const bool listed = (*object)["properties"].contains(f.name);
  ASSERT_EQ(listed, any([&](ScenarioType u) { return request ? accepted(f, u) : belongs(f, u); }));
  const json& raw = (*object)["properties"][f.name];
  const json& s = resolve(raw);
  EXPECT_EQ(s["type"], json_type(f.kind)) << s.dump();

  // Required: in a request only the type and the fields an array element must give; in
  // the resolved document every field it always holds.
  const json required = object->value("required", json::array());
  const bool is_required = std::find(required.begin(), required.end(), f.name) != required.end();
  const bool is_type = std::string(f.object).empty() && f.kind == FieldKind::kEnum &&
                       f.enum_values.size() == api::scenario_type_values().size();
  if (request) {
    EXPECT_EQ(is_required, f.required || is_type);
  } else {
    EXPECT_EQ(is_required, is_type || (f.alternative == nullptr && !f.omitted_when_empty &&
                                       all([&](ScenarioType u) { return belongs(f, u); })));
  }

  // Range, per element for pairs and point lists.
  switch (f.kind) {
    case FieldKind::kNumber:
    case FieldKind::kInteger:
      expect_bounds(s, f.bounds, "value");
      break;
    case FieldKind::kOptionalNumber:
      expect_bounds(s, f.bounds, "value");
      EXPECT_EQ(s.value("nullable", false), true);
      break;
    case FieldKind::kSeed:
      EXPECT_EQ(s["minimum"], 0);
      break;
    case FieldKind::kVec2:
      EXPECT_EQ(s["minItems"], 2);
      EXPECT_EQ(s["maxItems"], 2);
      expect_bounds(resolve(s["items"]), f.bounds, "coordinate");
      break;
    case FieldKind::kPoints: {
      EXPECT_EQ(s["minItems"], f.min_items);
      EXPECT_EQ(s["maxItems"], f.max_items);
      const json& pair = resolve(s["items"]);
      EXPECT_EQ(pair["minItems"], 2);
      EXPECT_EQ(pair["maxItems"], 2);
      expect_bounds(resolve(pair["items"]), f.bounds, "coordinate");
      break;
    }
    case FieldKind::kPolygons: {
      EXPECT_EQ(s["maxItems"], api::limits::kMaxFloes);
      const json& polygon = resolve(s["items"]);
      EXPECT_EQ(polygon["minItems"], f.min_items);
      EXPECT_EQ(polygon["maxItems"], f.max_items);
      expect_bounds(resolve(resolve(polygon["items"])["items"]), f.bounds, "coordinate");
      break;
    }
    case FieldKind::kObjectArray:
      EXPECT_EQ(s["minItems"], f.min_items);
      EXPECT_EQ(s["maxItems"], f.max_items);
      EXPECT_EQ(resolve(s["items"])["type"], "object");
      break;
    default:
      break;
  }

  // Enum values: the table's, in its order (the type: this branch's own).
  if (f.kind == FieldKind::kEnum) {
    json names = json::array();
    if (is_type) {
      names.push_back(type_name(t));
    } else {
      for (const api::EnumValue& v : f.enum_values) names.push_back(v.name);
    }
    EXPECT_EQ(s["enum"], names);
  }
  if (f.kind == FieldKind::kString) {  // the preset: one of this type's presets
    ASSERT_TRUE(s.contains("enum"));
    for (const auto& name : s["enum"]) {
      const json* preset = api::find_preset(name.get<std::string>());
      ASSERT_NE(preset, nullptr) << name;
      EXPECT_EQ(api::default_preset_for(type_name(t)) == name ||
                    api::parse_scenario(*preset).resolved.value("type", "") == type_name(t),
                true)
          << name;
    }
  }

  // Description (the table's sentence) and unit; for references, on the named schema.
  if (f.kind != FieldKind::kObject) {
    const std::string description = s.value("description", "");
    EXPECT_NE(description.find(f.description), std::string::npos) << description;
    if (f.kind != FieldKind::kSeed && std::string(f.unit) != "") {
      EXPECT_EQ(s.value("x-unit", ""), f.unit);
    }
  }

  // Default: in a request, the table's value for this type, as `default` or, where the
  // types sharing the schema differ, named per type in the description.
  const auto d = api::field_default(f, t);
  if (!request || f.kind == FieldKind::kObject || is_type) {
    if (!request) {
      EXPECT_FALSE(raw.contains("default")) << "resolved fields are all given";
    }
    return;
  }
  if (!d) {
    // A shared schema may give the default of the types that have one (a towed job only
    // tolerates output.line_tensions, as false); none where no type sharing it has one.
    const bool another_has_one =
        any([&](ScenarioType u) { return belongs(f, u) && api::field_default(f, u); });
    EXPECT_TRUE(!s.contains("default") || (another_has_one && !belongs(f, t)))
        << "a default where the table has none: " << s.dump();
    return;
  }
  if (s.contains("default")) {
    EXPECT_EQ(s["default"], *d);
  } else {
    const std::string description = s.value("description", "");
    EXPECT_NE(description.find(type_name(t) + " " + d->dump()), std::string::npos)
        << "no default " << d->dump() << " for " << type_name(t) << " in: " << description;
  }
}

TEST(OpenApiScenario, EveryFieldOfEveryTypeIsInTheRequestAndResolvedSchemas) {
  std::size_t checked = 0;
  for (const FieldDef& f : api::scenario_fields()) {
    for (ScenarioType t : types()) {
      if (!accepted(f, t)) continue;
      expect_field(f, t, true);
      expect_field(f, t, false);
      ++checked;
    }
  }
  EXPECT_GE(checked, api::scenario_fields().size());
}

// Every property under the scenario schemas is a field of the table (the other way).
void expect_only_table_fields(const json& schema, const std::string& at, ScenarioType t,
                              std::set<std::string>& seen) {
  const json& s = resolve(schema);
  if (s.value("type", "") == "array" && s.contains("items")) {
    const json& items = resolve(s["items"]);
    if (items.value("type", "") == "object") expect_only_table_fields(items, at + "/*", t, seen);
    return;
  }
  if (!s.contains("properties")) return;
  for (const auto& [key, sub] : s["properties"].items()) {
    const std::string pointer = at + "/" + key;
    const FieldDef* f = api::find_field(pointer);
    EXPECT_NE(f, nullptr) << pointer << " is in the OpenAPI document but not in the field table";
    if (f != nullptr) {
      EXPECT_TRUE(accepted(*f, t)) << pointer << " in " << type_name(t);
    }
    seen.insert(pointer);
    expect_only_table_fields(sub, pointer, t, seen);
  }
}

TEST(OpenApiScenario, NoPropertyThatIsNotInTheFieldTable) {
  for (bool request : {true, false}) {
    for (ScenarioType t : types()) {
      std::set<std::string> seen;
      expect_only_table_fields(type_schema(t, request), "", t, seen);
      EXPECT_GE(seen.size(), 20u) << type_name(t);
    }
  }
}

// A small JSON Schema (OpenAPI 3.0 dialect) validator: what the scenario schemas use.
void validate(const json& schema_in, const json& v, const std::string& at,
              std::vector<std::string>& errors) {
  const json& schema = resolve(schema_in);
  if (schema.contains("oneOf")) {
    const std::string key = schema["discriminator"]["propertyName"];
    if (!v.is_object() || !v.contains(key) ||
        !schema["discriminator"]["mapping"].contains(v[key])) {
      errors.push_back(at + ": no alternative for its " + key);
      return;
    }
    validate({{"$ref", schema["discriminator"]["mapping"][v[key].get<std::string>()]}}, v, at,
             errors);
    return;
  }
  for (const json& sub : schema.value("allOf", json::array())) validate(sub, v, at, errors);
  if (v.is_null()) {
    if (!schema.value("nullable", false) && !schema.contains("allOf")) {
      errors.push_back(at + ": null");
    }
    return;
  }
  const std::string type = schema.value("type", "");
  const bool ok = type.empty() || (type == "object" && v.is_object()) ||
                  (type == "array" && v.is_array()) || (type == "string" && v.is_string()) ||
                  (type == "boolean" && v.is_boolean()) ||
                  (type == "integer" && v.is_number() && !v.is_boolean() &&
                   std::floor(v.get<double>()) == v.get<double>()) ||
                  (type == "number" && v.is_number() && !v.is_boolean());
  if (!ok) {
    errors.push_back(at + ": not " + type + ": " + v.dump());
    return;
  }
  if (schema.contains("enum") &&
      std::find(schema["enum"].begin(), schema["enum"].end(), v) == schema["enum"].end()) {
    errors.push_back(at + ": " + v.dump() + " not in " + schema["enum"].dump());
  }
  if (v.is_number()) {
    const double x = v.get<double>();
    if (schema.contains("minimum")) {
      const double lo = schema["minimum"];
      if (x < lo || (schema.value("exclusiveMinimum", false) && x == lo)) {
        errors.push_back(at + ": " + v.dump() + " below the minimum");
      }
    }
    if (schema.contains("maximum")) {
      const double hi = schema["maximum"];
      if (x > hi || (schema.value("exclusiveMaximum", false) && x == hi)) {
        errors.push_back(at + ": " + v.dump() + " above the maximum");
      }
    }
  }
  if (v.is_array()) {
    if (v.size() < schema.value("minItems", 0u)) errors.push_back(at + ": too few items");
    if (schema.contains("maxItems") && v.size() > schema["maxItems"].get<std::size_t>()) {
      errors.push_back(at + ": too many items");
    }
    if (schema.contains("items")) {
      for (std::size_t k = 0; k < v.size(); ++k) {
        validate(schema["items"], v[k], at + "/" + std::to_string(k), errors);
      }
    }
  }
  if (v.is_object()) {
    for (const auto& name : schema.value("required", json::array())) {
      if (!v.contains(name)) errors.push_back(at + "/" + name.get<std::string>() + ": missing");
    }
    const json properties = schema.value("properties", json::object());
    for (const auto& [key, sub] : v.items()) {
      if (properties.contains(key)) {
        validate(properties[key], sub, at + "/" + key, errors);
      } else if (schema.value("additionalProperties", true) == false) {
        errors.push_back(at + "/" + key + ": not in the schema");
      }
    }
  }
}

std::vector<std::string> errors_of(const std::string& schema, const json& v) {
  std::vector<std::string> errors;
  validate({{"$ref", "#/components/schemas/" + schema}}, v, "", errors);
  return errors;
}

TEST(OpenApiScenario, PresetsFitBothSchemasAndAPartialRequestOnlyTheRequestOne) {
  for (const api::PresetInfo& p : api::preset_list()) {
    const api::ParsedScenario parsed = api::parse_scenario(*api::find_preset(p.name));
    ASSERT_TRUE(parsed.ok()) << p.name;
    EXPECT_EQ(errors_of("Scenario", parsed.resolved), std::vector<std::string>{}) << p.name;
    EXPECT_EQ(errors_of("ScenarioRequest", parsed.resolved), std::vector<std::string>{}) << p.name;
  }
  const json partial = {{"type", "moored"}, {"duration_s", 600}, {"ice", {{"concentration", 0.6}}}};
  ASSERT_TRUE(api::parse_scenario(partial).ok());
  EXPECT_EQ(errors_of("ScenarioRequest", partial), std::vector<std::string>{});
  // The resolved schema demands what the request left out: the two are distinct.
  const auto missing = errors_of("Scenario", partial);
  EXPECT_NE(std::find(missing.begin(), missing.end(), "/ice/thickness_m: missing"), missing.end())
      << ::testing::PrintToString(missing);
  // What the service refuses, the request schema refuses too.
  EXPECT_FALSE(errors_of("ScenarioRequest", {{"type", "moored"}, {"tow", json::object()}}).empty());
  EXPECT_FALSE(errors_of("ScenarioRequest", {{"type", "moored"}, {"ice", {{"concentration", 1.0}}}})
                   .empty());
  EXPECT_FALSE(
      errors_of("ScenarioRequest", {{"type", "impact"}, {"impact", {{"orientation", "flat"}}}})
          .empty());
}

// Every default of a request schema lies inside its own schema.
void expect_defaults_valid(const json& node, const std::string& at) {
  if (node.is_object()) {
    if (node.contains("default") && !node.contains("$ref")) {
      json bare = node;
      bare.erase("default");
      std::vector<std::string> errors;
      validate(bare, node["default"], at, errors);
      EXPECT_EQ(errors, std::vector<std::string>{}) << at;
    }
    for (const auto& [key, sub] : node.items()) expect_defaults_valid(sub, at + "/" + key);
  } else if (node.is_array()) {
    for (std::size_t k = 0; k < node.size(); ++k) {
      expect_defaults_valid(node[k], at + "/" + std::to_string(k));
    }
  }
}

// The Schema Object keywords of OpenAPI 3.0.3 (JSON Schema's subset and OpenAPI's own).
const std::set<std::string>& schema_keywords() {
  static const std::set<std::string> k = {"title",         "multipleOf",
                                          "maximum",       "exclusiveMaximum",
                                          "minimum",       "exclusiveMinimum",
                                          "maxLength",     "minLength",
                                          "pattern",       "maxItems",
                                          "minItems",      "uniqueItems",
                                          "maxProperties", "minProperties",
                                          "required",      "enum",
                                          "type",          "allOf",
                                          "oneOf",         "anyOf",
                                          "not",           "items",
                                          "properties",    "additionalProperties",
                                          "description",   "format",
                                          "default",       "nullable",
                                          "discriminator", "readOnly",
                                          "writeOnly",     "xml",
                                          "externalDocs",  "example",
                                          "deprecated",    "$ref"};
  return k;
}

// Every schema under components.schemas uses OpenAPI 3.0 keywords the 3.0 way.
void expect_schema_keywords(const json& s, const std::string& at) {
  ASSERT_TRUE(s.is_object()) << at;
  for (const auto& [key, sub] : s.items()) {
    EXPECT_TRUE(schema_keywords().count(key) || key.rfind("x-", 0) == 0) << at << ": " << key;
  }
  if (s.contains("$ref")) {
    EXPECT_EQ(s.size(), 1u) << at << ": siblings of $ref are ignored";
  }
  for (const char* flag : {"exclusiveMinimum", "exclusiveMaximum", "nullable"}) {
    if (s.contains(flag)) {
      EXPECT_TRUE(s[flag].is_boolean()) << at << ": " << flag;
    }
  }
  if (s.contains("exclusiveMinimum")) {
    EXPECT_TRUE(s.contains("minimum")) << at;
  }
  if (s.contains("exclusiveMaximum")) {
    EXPECT_TRUE(s.contains("maximum")) << at;
  }
  if (s.contains("type")) {
    static const std::set<std::string> kTypes = {"object", "array",   "string",
                                                 "number", "integer", "boolean"};
    EXPECT_TRUE(s["type"].is_string() && kTypes.count(s["type"])) << at << ": " << s["type"];
  }
  if (s.value("type", "") == "array") {
    EXPECT_TRUE(s.contains("items")) << at;
  }
  if (s.contains("required")) {
    for (const auto& name : s["required"]) {
      EXPECT_TRUE(s.value("properties", json::object()).contains(name)) << at << ": " << name;
    }
  }
  if (s.contains("properties")) {
    for (const auto& [key, sub] : s["properties"].items()) {
      expect_schema_keywords(sub, at + "/properties/" + key);
    }
  }
  if (s.contains("items")) expect_schema_keywords(s["items"], at + "/items");
  if (s.contains("additionalProperties")) {  // a boolean, or the schema of the values
    const json& extra = s["additionalProperties"];
    EXPECT_TRUE(extra.is_boolean() || extra.is_object()) << at;
    if (extra.is_object()) expect_schema_keywords(extra, at + "/additionalProperties");
  }
  for (const char* list : {"allOf", "oneOf", "anyOf"}) {
    for (const auto& sub : s.value(list, json::array()))
      expect_schema_keywords(sub, at + "/" + list);
  }
  if (s.contains("discriminator")) {
    EXPECT_TRUE(s.contains("oneOf")) << at;
    for (const auto& [value, target] : s["discriminator"]["mapping"].items()) {
      resolve({{"$ref", target}});
    }
  }
}

// Every "$ref" anywhere in the document points at something that is there.
void expect_refs_resolve(const json& node, const std::string& at) {
  if (node.is_object()) {
    if (node.contains("$ref")) {
      const std::string r = node["$ref"];
      ASSERT_EQ(r.rfind("#/", 0), 0u) << at;
      const json::json_pointer pointer(r.substr(1));
      EXPECT_TRUE(document().contains(pointer)) << at << ": dangling " << r;
    }
    for (const auto& [key, sub] : node.items()) expect_refs_resolve(sub, at + "/" + key);
  } else if (node.is_array()) {
    for (std::size_t k = 0; k < node.size(); ++k) {
      expect_refs_resolve(node[k], at + "/" + std::to_string(k));
    }
  }
}

TEST(OpenApiScenario, TheDocumentIsWellFormedOpenApi30) {
  const json& doc = document();
  EXPECT_EQ(doc["openapi"], "3.0.3");
  EXPECT_TRUE(doc["info"].contains("title") && doc["info"].contains("version"));
  expect_refs_resolve(doc, "");
  for (const auto& [name, schema] : doc["components"]["schemas"].items()) {
    expect_schema_keywords(schema, "#/components/schemas/" + name);
  }
  expect_defaults_valid(doc["components"]["schemas"], "#/components/schemas");
  // Requests are typed by the request schema, answers by the resolved one.
  EXPECT_EQ(doc["paths"]["/v1/jobs"]["post"]["requestBody"]["content"]["application/json"]["schema"]
               ["$ref"],
            "#/components/schemas/ScenarioRequest");
  // oneOf, not allOf: openapi-typescript reads an allOf of a discriminated schema as
  // inheritance and types it Omit<Scenario, "type">, losing the narrowing by type.
  EXPECT_EQ(doc["components"]["schemas"]["Job"]["properties"]["scenario"]["oneOf"][0]["$ref"],
            "#/components/schemas/Scenario");
  EXPECT_EQ(doc["paths"]["/v1/presets/{name}"]["get"]["responses"]["200"]["content"]
               ["application/json"]["schema"]["$ref"],
            "#/components/schemas/Scenario");
  json names = json::array();
  for (const api::PresetInfo& p : api::preset_list()) names.push_back(p.name);
  EXPECT_EQ(doc["paths"]["/v1/presets/{name}"]["parameters"][0]["schema"]["enum"], names);
  // The problem types include the 405 the service answers for a method a path does not serve.
  EXPECT_NE(doc["components"]["schemas"]["Problem"]["description"].get<std::string>().find(
                "method-not-allowed 405"),
            std::string::npos);
}

// The document's hand-written examples name fields too: they must be what the service
// takes and says.
TEST(OpenApiScenario, TheExamplesAreWhatTheServiceTakesAndSays) {
  const json& post = document()["paths"]["/v1/jobs"]["post"];
  const json& examples = post["requestBody"]["content"]["application/json"]["examples"];
  ASSERT_FALSE(examples.empty());
  for (const auto& [name, example] : examples.items()) {
    const api::ParsedScenario parsed = api::parse_scenario(example["value"]);
    EXPECT_TRUE(parsed.ok()) << name << ": " << parsed.errors.size() << " errors, the first at "
                             << (parsed.errors.empty() ? "" : parsed.errors[0].path);
    EXPECT_EQ(errors_of("ScenarioRequest", example["value"]), std::vector<std::string>{}) << name;
  }
  const json& invalid = post["responses"]["422"]["content"]["application/problem+json"]["examples"]
                            ["invalid-scenario"]["value"]["errors"];
  ASSERT_FALSE(invalid.empty());
  for (const json& e : invalid) {
    // The example's value breaks the rule it names; the service must word it so.
    const json::json_pointer at(e["path"].get<std::string>());
    json request = {{"type", "moored"}};
    const FieldDef* f = api::find_field(at.to_string());
    if (f == nullptr) {  // an unknown field
      request[at] = 1;
    } else {
      request[at] = f->bounds.has_hi() ? f->bounds.hi + 1 : f->bounds.lo - 1;
    }
    const api::ParsedScenario parsed = api::parse_scenario(request);
    ASSERT_EQ(parsed.errors.size(), 1u) << request.dump();
    EXPECT_EQ(parsed.errors[0].path, e["path"]);
    EXPECT_EQ(parsed.errors[0].message, e["message"]);
  }
}

// The names the document has always had are still there (clients use them).
TEST(OpenApiScenario, KeepsTheSchemaNamesClientsUse) {
  const json& schemas = document()["components"]["schemas"];
  for (const char* name :
       {"Scenario",  "MooredScenario", "TowedScenario",   "ImpactScenario",
        "Seed",      "Point",          "Polygon",         "Output",
        "MooredIce", "TowedIce",       "ImpactIce",       "Water",
        "Contact",   "Numerics",       "Floater",         "StructureDrag",
        "Mooring",   "MooringLine",    "Catenary",        "Layout",
        "Tow",       "Impact",         "ScenarioRequest", "MooredScenarioRequest"}) {
    EXPECT_TRUE(schemas.contains(name)) << name;
  }
}

}  // namespace
}  // namespace icedem::server
