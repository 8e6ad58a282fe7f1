// The scenario's field table: every field of a scenario document, declared once.
//
// How to walk it: scenario_fields() lists the entries in reading order (the order the
// validator reports errors in), parents before their children. An entry is one key
// of one JSON object: `object` is the JSON Pointer of the object that holds it ("" for
// the top level, "/mooring/catenary"; "/mooring/lines/*" for every element of the
// lines array) and pointer() is object + "/" + name. `name` is the public JSON name;
// its unit is its suffix and also in `unit` ("m", "Pa", "" for a dimensionless number).
// `kind` says what the value is: a number (bounds: lo/hi, each end open or closed; a
// number of kind kOptionalNumber may also be null), an integer (bounds with integer
// ends), a bool, an enum (its strings in `enum_values`, in the order messages list
// them), a string, a [x, y] pair (kVec2; bounds apply to each coordinate), an array of
// [x, y] pairs (kPoints; min_items..max_items, bounds per coordinate), an array of
// polygons (kPolygons), an object (kObject: its fields are the entries whose `object`
// is this entry's pointer()) or an array of objects (kObjectArray: its elements' fields
// are the entries under pointer() + "/*"). `types` says which scenario types the field
// belongs to (it is in their resolved documents and accepted in their requests); a
// field named in `alternative` is its exclusive sibling (sending one drops the other).
// field_default(entry, type) gives the value a request of that type gets when it omits
// the field (from the type's reference preset, presets/*.json), or nothing when the
// field is absent by default (an `omitted_when_empty` array, the fields of array
// elements); field_default_in_preset the same for a named preset. `description` is one
// sentence with the unit. Rules a JSON Schema cannot say are data too: `required`
// (array elements' fields), `compare_to` (greater than a sibling), `tolerated` (a bool
// another type may send as false), the order rules of kPoints and `polygon` (the shape
// rules of api/polygon_rules.h). describe_bounds() words a range as the 422 message
// does. Walk it, do not copy it: the reader, the writer and the merge of a request over
// its preset (api/scenario_json.cc) do the same.
//
// Thread safety: immutable data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"

namespace icedem::api {

enum class FieldKind {
  kNumber,          // finite double within bounds
  kOptionalNumber,  // a kNumber, or null (absent value: derived or not reported)
  kInteger,         // integral value within bounds (a whole double such as 3.0 is taken)
  kSeed,            // non-negative 64-bit integer
  kBool,
  kEnum,         // one of enum_values
  kString,       // free text (the preset name: one of the presets, see api/presets.h)
  kVec2,         // [x, y], each within bounds
  kPoints,       // array of min_items..max_items [x, y] pairs, each coordinate within bounds
  kPolygons,     // array of polygons, each a kPoints ring (ice.floes_m; limits in limits::)
  kObject,       // nested object (fields: entries with object == pointer())
  kObjectArray,  // array of min_items..max_items objects (fields: object == pointer() + "/*")
};

// Scenario types as a bit set.
using TypeMask = unsigned;
inline constexpr TypeMask type_bit(ScenarioType t) {
  return 1u << static_cast<unsigned>(t);
}
inline constexpr TypeMask kMooredBit = type_bit(ScenarioType::kMoored);
inline constexpr TypeMask kTowedBit = type_bit(ScenarioType::kTowed);
inline constexpr TypeMask kImpactBit = type_bit(ScenarioType::kImpact);
inline constexpr TypeMask kAllTypes = kMooredBit | kTowedBit | kImpactBit;

// A numeric interval; an infinite end is no bound. Integers use whole-valued ends.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  bool has_lo() const { return lo != -std::numeric_limits<double>::infinity(); }
  bool has_hi() const { return hi != std::numeric_limits<double>::infinity(); }
};

// One enum value: its public string and the value of the core enum (as an int).
struct EnumValue {
  const char* name;
  int value;
};

// How a field reads and writes its Scenario member (null for objects). get: the member
// as JSON (an enum as its string); set: stores a value the validator accepted.
struct FieldAccess {
  nlohmann::json (*get)(const Scenario&) = nullptr;
  void (*set)(Scenario&, const nlohmann::json&) = nullptr;
  // The fields of array elements (object ending in "/*"): the member of element k.
  nlohmann::json (*get_at)(const Scenario&, std::size_t k) = nullptr;
  void (*set_at)(Scenario&, std::size_t k, const nlohmann::json&) = nullptr;
};

struct FieldDef {
  const char* object;  // JSON Pointer of the enclosing object ("" top level)
  const char* name;    // public JSON name (unit suffix included)
  FieldKind kind;
  TypeMask types;  // scenario types it belongs to
  const char* unit;
  const char* description;
  Bounds bounds = {};         // kNumber, kOptionalNumber, kInteger, kVec2, kPoints
  std::size_t min_items = 0;  // kPoints, kObjectArray; kPolygons: vertices per polygon
  std::size_t max_items = 0;  // idem (kPolygons: the polygon count is limits::kMaxFloes)
  std::vector<EnumValue> enum_values = {};  // kEnum
  FieldAccess access = {};                  // get/set, or get_at/set_at for array elements' fields
  const char* alternative = nullptr;        // exclusive sibling key
  bool omitted_when_empty = false;          // an array absent from the resolved document when empty
  bool required = false;                    // array elements' fields: must be given
  // Cross-field rule on this field, checked after its object's fields: it must be
  // greater than (strict) or at least the sibling `compare_to`, else the message
  // "must exceed <compare_to>[ note]" / "must be >= <compare_to>".
  const char* compare_to = nullptr;
  bool compare_strict = false;
  const char* compare_note = nullptr;
  // Types that accept the field in a request without it being theirs, only as false
  // (a bool): true is refused with "applies only to <types> jobs <tolerated_note>".
  TypeMask tolerated = 0;
  const char* tolerated_note = nullptr;
  // kPoints: the array is a polygon (the shape rules of api/polygon_rules.h apply).
  bool polygon = false;
  // kPoints: the first coordinates must strictly increase / the second must not
  // decrease; each fault is reported at the pair's coordinate with this message.
  const char* x_increasing_message = nullptr;
  const char* y_nondecreasing_message = nullptr;

  std::string pointer() const { return std::string(object) + "/" + name; }
  bool applies_to(ScenarioType t) const { return (types & type_bit(t)) != 0; }
};

// Every field, in reading order (parents before children).
const std::vector<FieldDef>& scenario_fields();

// The entry at a JSON Pointer (array elements as "*"), or nullptr.
const FieldDef* find_field(const std::string& pointer);

// The default of a field for a type: its value in the resolved document of the type's
// reference preset; nothing when the field is not that type's or absent by default
// (ice.floes_m, floater.polygon_m, mooring.lines and the lines' fields).
std::optional<nlohmann::json> field_default(const FieldDef& field, ScenarioType type);

// The same for a named preset (nothing for an unknown preset or a field its type lacks).
std::optional<nlohmann::json> field_default_in_preset(const FieldDef& field,
                                                      const std::string& preset);

// A range as the validator words it: "must be in [0, 1)", "must be > 0", "must be a
// finite number" (the message of a value outside it).
std::string describe_bounds(const Bounds& bounds);

// The scenario types and their public names (the enum values of the "type" entry).
const std::vector<EnumValue>& scenario_type_values();
// The same types as ScenarioType, in the same order.
const std::vector<ScenarioType>& scenario_types();

// The two entries that choose the base document: the type and the preset name.
const FieldDef& scenario_type_field();
const FieldDef& scenario_preset_field();

}  // namespace icedem::api
