#include "api/scenario_json.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>

#include "api/field_errors.h"
#include "api/polygon_rules.h"
#include "api/presets.h"
#include "api/scenario_fields.h"
#include "api/utf8.h"

namespace icedem::api {

using nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A numeric interval with open or closed ends, and its description for messages.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const { return describe_bounds({lo, hi, lo_open, hi_open}); }
};
constexpr Range kAny{};
Range range_of(const Bounds& b) {
  return {b.lo, b.hi, b.lo_open, b.hi_open};
}

// The errors of one parse (api/field_errors.h).
using ErrorList = FieldErrorList;

// Reads the fields of one JSON object, recording every error with its path and
// remembering which keys it consumed, so that finish() can name the unknown ones.
class Reader {
 public:
  Reader(const json* obj, std::string path, ErrorList* errors)
      : obj_(obj), path_(std::move(path)), errors_(errors) {
    if (obj_ != nullptr && !obj_->is_object()) {
      error("", "must be an object");
      obj_ = nullptr;
    }
  }

  bool has(const char* key) const { return obj_ != nullptr && obj_->contains(key); }
  std::string path_of(const std::string& key) const { return path_ + "/" + key; }
  void error(const std::string& key, const std::string& message) {
    errors_->push_back({key.empty() ? path_ : path_of(key), message});
  }

  const json* get(const char* key) {
    seen_.insert(key);
    if (!has(key)) return nullptr;
    return &(*obj_)[key];
  }

  void number(const char* key, double* out, Range range) {
    const json* v = get(key);
    if (v == nullptr) return;
    if (!v->is_number()) return error(key, "must be a number");
    const double d = v->get<double>();
    if (!std::isfinite(d) || !range.contains(d)) return error(key, range.describe());
    *out = d;
  }
  void optional_number(const char* key, std::optional<double>* out, Range range) {
    const json* v = get(key);
    if (v == nullptr) return;
    if (v->is_null()) {
      out->reset();
      return;
    }
    double d = 0.0;
    number_value(key, *v, &d, range);
    if (v->is_number() && std::isfinite(v->get<double>()) && range.contains(d)) *out = d;
  }
  void integer(const char* key, int* out, int lo, int hi) {
    const json* v = get(key);
    if (v == nullptr) return;
    if (!v->is_number_integer() && !(v->is_number_float() && is_whole(v->get<double>()))) {
      return error(key, "must be an integer");
    }
    const double d = v->get<double>();
    if (d < lo || d > hi) {
      return error(
          key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    *out = static_cast<int>(d);
  }
  void seed(const char* key, uint64_t* out) {
    const json* v = get(key);
    if (v == nullptr) return;
    if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<int64_t>() >= 0)) {
      return error(key, "must be a non-negative integer");
    }
    *out = v->get<uint64_t>();
  }
  void boolean(const char* key, bool* out) {
    const json* v = get(key);
    if (v == nullptr) return;
    if (!v->is_boolean()) return error(key, "must be true or false");
    *out = v->get<bool>();
  }
  void string_choice(const char* key, std::string* out, const std::vector<std::string>& allowed) {
    const json* v = get(key);
    if (v == nullptr) return;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
    if (!v->is_string()) return error(key, "must be one of " + list);
    const std::string s = v->get<std::string>();
    for (const auto& a : allowed) {
      if (s == a) {
        *out = s;
        return;
      }
    }
    error(key, "must be one of " + list + " (got \"" + excerpt(s) + "\")");
  }
  void vec2(const char* key, Vec2* out, Range range = kAny) {
    const json* v = get(key);
    if (v == nullptr) return;
    read_vec2(*v, path_of(key), out, range);
  }
  void points(const char* key, std::vector<Vec2>* out, size_t min_count, size_t max_count,
              Range range = kAny) {
    const json* v = get(key);
    if (v == nullptr) return;
    read_points(*v, path_of(key), out, min_count, max_count, range);
  }
  Reader child(const char* key) {
    const json* v = get(key);
    return Reader(v, path_of(key), errors_);
  }
  const json* raw(const char* key) { return get(key); }

  // Names every field of the object that no getter asked for.
  void finish() {
    if (obj_ == nullptr) return;
    for (auto it = obj_->begin(); it != obj_->end(); ++it) {
      if (!seen_.count(it.key()))
        errors_->push_back({path_ + "/" + pointer_token(it.key()), "unknown field"});
    }
  }

  ErrorList* errors() { return errors_; }

  bool read_vec2(const json& v, const std::string& path, Vec2* out, Range range) {
    return read_vec2_at(v, path, nullptr, out, range);
  }
  // The same at path + "/" + *index when index is given: the path is only built for an
  // error (a large field has hundreds of thousands of vertices).
  bool read_vec2_at(const json& v, const std::string& path, const size_t* index, Vec2* out,
                    Range range) {
    const auto where = [&](const char* tail) {
      std::string p = path;
      if (index != nullptr) p += "/" + std::to_string(*index);
      return p + tail;
    };
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
      errors_->push_back({where(""), "must be an array of two numbers [x, y]"});
      return false;
    }
    const double x = v[0].get<double>(), y = v[1].get<double>();
    bool ok = true;
    if (!std::isfinite(x) || !range.contains(x)) {
      errors_->push_back({where("/0"), range.describe()});
      ok = false;
    }
    if (!std::isfinite(y) || !range.contains(y)) {
      errors_->push_back({where("/1"), range.describe()});
      ok = false;
    }
    if (ok) *out = {x, y};
    return ok;
  }
  // An array of min_count..max_count [x, y] pairs; a longer one is refused without
  // reading its elements.
  bool read_points(const json& v, const std::string& path, std::vector<Vec2>* out, size_t min_count,
                   size_t max_count, Range range) {
    if (!v.is_array() || v.size() < min_count) {
      errors_->push_back(
          {path, "must be an array of at least " + std::to_string(min_count) + " [x, y] pairs"});
      return false;
    }
    if (v.size() > max_count) {
      errors_->push_back({path, "has " + std::to_string(v.size()) + " points; at most " +
                                    std::to_string(max_count) + " are allowed"});
      return false;
    }
    std::vector<Vec2> pts(v.size());
    bool ok = true;
    for (size_t k = 0; k < v.size(); ++k) {
      ok &= read_vec2_at(v[k], path, &k, &pts[k], range);
    }
    if (ok) *out = std::move(pts);
    return ok;
  }

 private:
  static bool is_whole(double d) { return std::isfinite(d) && std::floor(d) == d; }
  void number_value(const char* key, const json& v, double* out, Range range) {
    if (!v.is_number()) return error(key, "must be a number or null");
    const double d = v.get<double>();
    if (!std::isfinite(d) || !range.contains(d)) return error(key, range.describe());
    *out = d;
  }

  const json* obj_;
  std::string path_;
  ErrorList* errors_;
  std::set<std::string> seen_;
};

// The table's entries grouped by the object that holds them, in table (reading) order.
const std::vector<const FieldDef*>& children_of(const std::string& object) {
  static const std::map<std::string, std::vector<const FieldDef*>> index = [] {
    std::map<std::string, std::vector<const FieldDef*>> m;
    for (const FieldDef& f : scenario_fields()) m[f.object].push_back(&f);
    return m;
  }();
  static const std::vector<const FieldDef*> none;
  const auto it = index.find(object);
  return it == index.end() ? none : it->second;
}

// The sibling entry a field names (its alternative or the field it is compared to).
const FieldDef& sibling(const FieldDef& f, const char* name) {
  return *find_field(std::string(f.object) + "/" + name);
}

std::string type_names(TypeMask types) {
  std::string out;
  for (const EnumValue& t : scenario_type_values()) {
    if ((types & type_bit(static_cast<ScenarioType>(t.value))) == 0) continue;
    out += (out.empty() ? "" : " or ") + std::string(t.name);
  }
  return out;
}

// A top-level object that belongs to one type only (floater, tow, ...): sent with
// another type it is refused with a hint rather than as an unknown field.
const FieldDef* type_only_object(const std::string& key) {
  for (const FieldDef* f : children_of("")) {
    if (f->kind != FieldKind::kObject || key != f->name) continue;
    const TypeMask t = f->types;
    return (t & (t - 1)) == 0 ? f : nullptr;
  }
  return nullptr;
}

// RFC 7386-style merge of `patch` over `base`, with the alternatives of the schema
// (entries naming an exclusive sibling) kept exclusive.
void merge_into(json& base, const json& patch, const std::string& path) {
  if (!patch.is_object() || !base.is_object()) {
    base = patch;
    return;
  }
  for (const FieldDef* f : children_of(path)) {
    if (f->alternative == nullptr) continue;
    const char* a = f->name;
    const char* b = f->alternative;
    if (patch.contains(a) && !patch.contains(b)) base.erase(b);
  }
  for (auto it = patch.begin(); it != patch.end(); ++it) {
    if (base.contains(it.key()) && base[it.key()].is_object() && it.value().is_object()) {
      merge_into(base[it.key()], it.value(), path + "/" + it.key());
    } else {
      base[it.key()] = it.value();
    }
  }
}

// A field's member: of the scenario, or of element *index of its array.
json member_json(const FieldDef& f, const Scenario& s, const std::size_t* index) {
  return index != nullptr ? f.access.get_at(s, *index) : f.access.get(s);
}
void set_member(const FieldDef& f, Scenario& s, const std::size_t* index, const json& v) {
  if (index != nullptr) {
    f.access.set_at(s, *index, v);
  } else {
    f.access.set(s, v);
  }
}

// ice.floes_m: the count and size limits first (a refused array is not read further),
// then each polygon's coordinates and shape. The layout (domain, overlaps) is checked
// once the whole scenario is known (check_floe_layout).
void read_floes(Reader& r, const FieldDef& f, const json& floes, IceSpec* ice) {
  const std::string path = r.path_of(f.name);
  if (!floes.is_array()) return r.error(f.name, "must be an array of polygons");
  if (floes.size() > limits::kMaxFloes) {
    return r.error(f.name, "has " + std::to_string(floes.size()) + " floes; at most " +
                               std::to_string(limits::kMaxFloes) + " are allowed");
  }
  std::size_t total = 0;
  for (const json& p : floes) total += p.is_array() ? p.size() : 0;
  if (total > limits::kMaxTotalFloeVertices) {
    return r.error(f.name, "has " + std::to_string(total) + " vertices in all; at most " +
                               std::to_string(limits::kMaxTotalFloeVertices) + " are allowed");
  }
  ice->floes_m.assign(floes.size(), {});
  const ErrorSink sink = [&r](FieldError e) { r.errors()->push_back(std::move(e)); };
  for (size_t k = 0; k < floes.size(); ++k) {
    const std::string at = path + "/" + std::to_string(k);
    if (r.read_points(floes[k], at, &ice->floes_m[k], f.min_items, f.max_items,
                      range_of(f.bounds))) {
      check_polygon_shape(ice->floes_m[k], at, sink);
    }
  }
}

// The order rules of an array of pairs (a curve's offsets, a schedule's times), over
// the member's value after reading.
void check_point_order(Reader& r, const FieldDef& f, const Scenario& s, const std::size_t* index) {
  if (f.x_increasing_message == nullptr && f.y_nondecreasing_message == nullptr) return;
  const json pts = member_json(f, s, index);
  for (size_t p = 1; p < pts.size(); ++p) {
    const std::string at = r.path_of(f.name) + "/" + std::to_string(p);
    if (f.x_increasing_message != nullptr &&
        !(pts[p][0].get<double>() > pts[p - 1][0].get<double>())) {
      r.errors()->push_back({at + "/0", f.x_increasing_message});
    }
    if (f.y_nondecreasing_message != nullptr &&
        pts[p][1].get<double>() < pts[p - 1][1].get<double>()) {
      r.errors()->push_back({at + "/1", f.y_nondecreasing_message});
    }
  }
}

void read_object(Reader r, const std::string& object, ScenarioType type, Scenario& s);
void read_lines(Reader& r, const FieldDef& f, const json& lines, ScenarioType type, Scenario& s);

// Reads one field's value into its member (a kept default on error). `index`: the
// element of the array whose field it is.
void read_value(Reader& r, const FieldDef& f, ScenarioType type, Scenario& s,
                const std::size_t* index) {
  const char* key = f.name;
  const Range range = range_of(f.bounds);
  switch (f.kind) {
    case FieldKind::kNumber: {
      double v = member_json(f, s, index).get<double>();
      r.number(key, &v, range);
      set_member(f, s, index, v);
      return;
    }
    case FieldKind::kOptionalNumber: {
      const json now = member_json(f, s, index);
      std::optional<double> v;
      if (!now.is_null()) v = now.get<double>();
      r.optional_number(key, &v, range);
      set_member(f, s, index, v ? json(*v) : json(nullptr));
      return;
    }
    case FieldKind::kInteger: {
      int v = member_json(f, s, index).get<int>();
      r.integer(key, &v, static_cast<int>(f.bounds.lo), static_cast<int>(f.bounds.hi));
      set_member(f, s, index, v);
      return;
    }
    case FieldKind::kSeed: {
      uint64_t v = member_json(f, s, index).get<uint64_t>();
      r.seed(key, &v);
      set_member(f, s, index, v);
      return;
    }
    case FieldKind::kBool: {
      bool v = member_json(f, s, index).get<bool>();
      r.boolean(key, &v);
      set_member(f, s, index, v);
      return;
    }
    case FieldKind::kEnum: {
      std::string v = member_json(f, s, index).get<std::string>();
      std::vector<std::string> allowed;
      for (const EnumValue& e : f.enum_values) allowed.emplace_back(e.name);
      r.string_choice(key, &v, allowed);
      set_member(f, s, index, v);
      return;
    }
    case FieldKind::kString: {
      // The preset name, checked before the merge (parse_scenario); read to mark it.
      std::string ignored;
      std::vector<std::string> allowed;
      for (const PresetInfo& p : preset_list()) allowed.push_back(p.name);
      r.string_choice(key, &ignored, allowed);
      return;
    }
    case FieldKind::kVec2: {
      const json now = member_json(f, s, index);
      Vec2 v{now[0].get<double>(), now[1].get<double>()};
      r.vec2(key, &v, range);
      set_member(f, s, index, json::array({v.x, v.y}));
      return;
    }
    case FieldKind::kPoints: {
      const json* v = r.raw(key);
      if (v == nullptr) return;
      std::vector<Vec2> pts;
      const std::string at = r.path_of(key);
      if (!r.read_points(*v, at, &pts, f.min_items, f.max_items, range)) return;
      if (f.polygon) {
        check_polygon_shape(pts, at, [&r](FieldError e) { r.errors()->push_back(std::move(e)); });
      }
      json::array_t a;
      a.reserve(pts.size());
      for (const Vec2& p : pts) a.emplace_back(json::array_t{json(p.x), json(p.y)});
      set_member(f, s, index, json(std::move(a)));
      return;
    }
    case FieldKind::kPolygons: {
      if (const json* v = r.raw(key)) read_floes(r, f, *v, &s.ice);
      return;
    }
    case FieldKind::kObject: {
      // An alternative to an array is read when sent, or when the array is empty.
      if (f.alternative != nullptr && !r.has(key) &&
          !member_json(sibling(f, f.alternative), s, index).empty()) {
        return;
      }
      read_object(r.child(key), f.pointer(), type, s);
      return;
    }
    case FieldKind::kObjectArray: {
      set_member(f, s, index, json::array());
      if (const json* v = r.raw(key)) read_lines(r, f, *v, type, s);
      return;
    }
  }
}

// The rules between the fields of one object, after all of them are read.
void check_object_rules(Reader& r, const std::string& object, ScenarioType type,
                        const Scenario& s) {
  for (const FieldDef* f : children_of(object)) {
    if (f->compare_to != nullptr && f->applies_to(type)) {
      const double v = f->access.get(s).get<double>();
      const double other = sibling(*f, f->compare_to).access.get(s).get<double>();
      if (f->compare_strict && v <= other) {
        r.error(f->name, std::string("must exceed ") + f->compare_to +
                             (f->compare_note != nullptr ? std::string(" ") + f->compare_note
                                                         : std::string()));
      } else if (!f->compare_strict && v < other) {
        r.error(f->name, std::string("must be >= ") + f->compare_to);
      }
    }
    if (!f->applies_to(type) && (f->tolerated & type_bit(type)) != 0 &&
        f->access.get(s).get<bool>()) {
      r.error(f->name, "applies only to " + type_names(f->types) + " jobs " + f->tolerated_note);
    }
  }
}

// Every field of one object the type has, in table order; then the object's rules;
// then the keys nobody asked for.
void read_object(Reader r, const std::string& object, ScenarioType type, Scenario& s) {
  for (const FieldDef* f : children_of(object)) {
    if (!f->applies_to(type) && (f->tolerated & type_bit(type)) == 0) continue;
    read_value(r, *f, type, s, nullptr);
    check_point_order(r, *f, s, nullptr);
  }
  check_object_rules(r, object, type, s);
  r.finish();
}

// mooring.lines: each element's fields, then the required ones and the curve rules
// (docs/model.md §5.1).
void read_lines(Reader& r, const FieldDef& f, const json& lines, ScenarioType type, Scenario& s) {
  if (!lines.is_array() || lines.empty()) {
    return r.error(f.name, "must be a non-empty array of lines");
  }
  if (lines.size() > f.max_items) {
    return r.error(f.name, "has " + std::to_string(lines.size()) + " lines; at most " +
                               std::to_string(f.max_items) + " are allowed");
  }
  const std::string element = f.pointer() + "/*";
  s.mooring.lines.assign(lines.size(), {});
  for (size_t k = 0; k < lines.size(); ++k) {
    Reader lr(&lines[k], r.path_of(f.name) + "/" + std::to_string(k), r.errors());
    for (const FieldDef* c : children_of(element)) read_value(lr, *c, type, s, &k);
    for (const FieldDef* c : children_of(element)) {
      if (c->required && !lr.has(c->name)) lr.error(c->name, "is required");
    }
    for (const FieldDef* c : children_of(element)) check_point_order(lr, *c, s, &k);
    lr.finish();
  }
}

}  // namespace

const char* scenario_type_name(ScenarioType type) {
  for (const EnumValue& t : scenario_type_values()) {
    if (t.value == static_cast<int>(type)) return t.name;
  }
  return scenario_type_values().front().name;
}

Problem invalid_scenario_problem(const std::vector<FieldError>& errors) {
  const std::string count =
      errors.size() > limits::kMaxReportedErrors
          ? "more than " + std::to_string(limits::kMaxReportedErrors) + " fields are"
      : errors.size() == 1 ? "1 field is"
                           : std::to_string(errors.size()) + " fields are";
  Problem p{422, "invalid-scenario", "Invalid scenario",
            count +
                " invalid: " + (errors.empty() ? "" : errors[0].path + " " + errors[0].message) +
                (errors.size() > 1 ? ", ..." : ""),
            errors};
  return p;
}

ParsedScenario parse_scenario(const json& request) {
  ParsedScenario out;
  ErrorList errors(&out.errors);
  if (!request.is_object()) {
    errors.push_back({"", "the scenario must be a JSON object"});
    return out;
  }
  // Type and preset decide the base document.
  const FieldDef& type_field = scenario_type_field();
  const FieldDef& preset_field = scenario_preset_field();
  const std::string type_path = type_field.pointer();
  const char* type_key = type_field.name;
  std::string choices;
  for (const EnumValue& t : type_field.enum_values) {
    choices += (choices.empty() ? "\"" : ", \"") + std::string(t.name) + "\"";
  }
  if (!request.contains(type_key)) {
    errors.push_back({type_path, "is required (one of " + choices + ")"});
    return out;
  }
  if (!request[type_key].is_string() ||
      default_preset_for(request[type_key].get<std::string>()).empty()) {
    errors.push_back({type_path, "must be one of " + choices});
    return out;
  }
  const std::string type = request[type_key].get<std::string>();
  std::string preset = default_preset_for(type);
  if (request.contains(preset_field.name)) {
    const json& p = request[preset_field.name];
    const json* doc = p.is_string() ? find_preset(p.get<std::string>()) : nullptr;
    if (doc == nullptr) {
      std::string names;
      for (const auto& info : preset_list()) names += (names.empty() ? "" : ", ") + info.name;
      errors.push_back({preset_field.pointer(), "must name a preset (" + names + ")"});
      return out;
    }
    if ((*doc)[type_key] != type) {
      errors.push_back(
          {preset_field.pointer(), "preset \"" + p.get<std::string>() + "\" is for type " +
                                       (*doc)[type_key].get<std::string>() + ", not " + type});
      return out;
    }
    preset = p.get<std::string>();
  }
  Scenario& s = out.scenario;
  type_field.access.set(s, type);
  s.preset = preset;
  // Objects of another type's case are errors with a hint, not silently ignored.
  for (auto it = request.begin(); it != request.end(); ++it) {
    const FieldDef* owner = type_only_object(it.key());
    if (owner != nullptr && !owner->applies_to(s.type)) {
      errors.push_back({"/" + it.key(), "applies only to " + type_names(owner->types) + " jobs"});
    }
  }
  json merged = *find_preset(preset);
  merge_into(merged, request, "");
  for (const FieldDef* f : children_of("")) {
    if (type_only_object(f->name) == f && !f->applies_to(s.type)) merged.erase(f->name);
  }

  read_object(Reader(&merged, "", &errors), "", s.type, s);
  // The floes' place in the domain needs every other field valid (the domain follows
  // from the floater, the layout and the field or basin size).
  if (errors.empty()) {
    check_floe_layout(s, [&errors](FieldError e) { errors.push_back(std::move(e)); });
  }
  errors.close();
  // An unknown top-level object of another type was reported above with its hint.
  if (!errors.empty()) return out;
  s.water.field_concentration = s.ice.concentration;
  out.resolved = scenario_to_json(s);
  return out;
}

namespace {

// The first fault of a request body that makes it unacceptable as JSON, found before
// (and besides) the JSON parser: what nlohmann accepts silently (an integer literal
// beyond 64 bits becomes an inexact double), answers only with an exception text
// (a number overflowing a double), or could take the stack with it (deep nesting).
struct BodyFault {
  bool found = false;
  std::size_t offset = 0;
  std::string message;
};

bool is_number_char(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

// A number token outside strings: an integer literal must fit in 64 bits, a decimal
// must not overflow a double. Returns the fault message, or "" when fine.
std::string number_fault(std::string_view token) {
  const bool integer = token.find_first_of(".eE") == std::string_view::npos;
  if (integer) {
    const bool negative = !token.empty() && token[0] == '-';
    const std::string_view digits = token.substr(negative ? 1 : 0);
    // Largest magnitudes: 2^64 - 1 and 2^63 (JSON has no leading zeros).
    const std::string_view limit = negative ? "9223372036854775808" : "18446744073709551615";
    const bool too_big =
        digits.size() > limit.size() || (digits.size() == limit.size() && digits > limit);
    if (!too_big) return "";
    return "the integer at byte offset {} (" + std::to_string(digits.size()) +
           " digits) does not fit in 64 bits; write large values as decimals with an "
           "exponent (e.g. 2.5e22)";
  }
  // Only a long mantissa or a large exponent can overflow: parse just those.
  const std::size_t e = token.find_first_of("eE");
  const bool big_exponent = e != std::string_view::npos && token.size() - e > 3;
  if (!big_exponent && token.size() < 300) return "";
  const std::string copy(token);
  const double v = std::strtod(copy.c_str(), nullptr);
  if (std::isfinite(v)) return "";
  return "the number at byte offset {} overflows a double (its magnitude is above 1.8e308)";
}

BodyFault scan_body(std::string_view text) {
  BodyFault f;
  const auto fail = [&](std::size_t offset, std::string message) {
    f.found = true;
    f.offset = offset;
    const std::size_t at = message.find("{}");
    if (at != std::string::npos) message.replace(at, 2, std::to_string(offset));
    f.message = std::move(message);
    return f;
  };
  // UTF-8 first, over every byte (keys, strings and what lies between them).
  for (std::size_t k = 0; k < text.size();) {
    const std::size_t len = utf8_sequence(text, k);
    if (len == 0) return fail(k, "the body is not valid UTF-8 (byte offset {})");
    k += len;
  }
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (c == '\\') {
        ++k;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limits::kMaxJsonDepth) {
        return fail(k, "arrays and objects are nested deeper than " +
                           std::to_string(limits::kMaxJsonDepth) + " levels (byte offset {})");
      }
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t end = k;
      while (end < text.size() && is_number_char(text[end])) ++end;
      const std::string message = number_fault(text.substr(k, end - k));
      if (!message.empty()) return fail(k, message);
      k = end - 1;
    }
  }
  return f;
}

// Records where nlohmann's parser stopped; builds nothing.
struct SyntaxProbe {
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;
  std::size_t position = 0;
  bool null() { return true; }
  bool boolean(bool) { return true; }
  bool number_integer(number_integer_t) { return true; }
  bool number_unsigned(number_unsigned_t) { return true; }
  bool number_float(number_float_t, const string_t&) { return true; }
  bool string(string_t&) { return true; }
  bool binary(binary_t&) { return true; }
  bool start_object(std::size_t) { return true; }
  bool key(string_t&) { return true; }
  bool end_object() { return true; }
  bool start_array(std::size_t) { return true; }
  bool end_array() { return true; }
  bool parse_error(std::size_t at, const std::string&, const nlohmann::detail::exception&) {
    position = at;
    return false;
  }
};

JsonBody syntax_failure(std::size_t offset, const std::string& message) {
  JsonBody out;
  out.syntax_error = true;
  out.syntax_error_offset = offset;
  out.message = "malformed JSON: ";
  out.message += message;
  return out;
}

}  // namespace

JsonBody read_json_body(std::string_view body, std::string_view what) {
  const BodyFault fault = scan_body(body);
  if (fault.found) return syntax_failure(fault.offset, fault.message);
  JsonBody out;
  out.document = json::parse(body.begin(), body.end(), nullptr, false);
  if (!out.document.is_discarded()) return out;
  // Parse again for the position only; the library's words stay out of the answer.
  SyntaxProbe probe;
  json::sax_parse(body.begin(), body.end(), &probe);
  // nlohmann counts the bytes read, the offending one included (and the end of the
  // input as one more when it ran into it).
  if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    std::string message = "the body is empty; send a ";
    message += what;
    message += " object";
    return syntax_failure(0, message);
  }
  if (probe.position > body.size()) {
    return syntax_failure(body.size(),
                          "the body ends before its JSON value is complete (byte offset " +
                              std::to_string(body.size()) + ")");
  }
  const std::size_t offset = probe.position > 0 ? probe.position - 1 : 0;
  const std::size_t from = offset > 8 ? offset - 8 : 0;
  return syntax_failure(offset, "unexpected input at byte offset " + std::to_string(offset) +
                                    " (near \"" + excerpt(body.substr(from, 16)) + "\")");
}

ParsedScenario parse_scenario_body(std::string_view body) {
  JsonBody bytes = read_json_body(body, "scenario");
  if (bytes.syntax_error) {
    ParsedScenario out;
    out.syntax_error = true;
    out.syntax_error_offset = bytes.syntax_error_offset;
    out.errors.push_back({"", std::move(bytes.message)});
    return out;
  }
  ParsedScenario out = parse_scenario(bytes.document);
  out.request = std::move(bytes.document);
  return out;
}

ParsedScenario parse_scenario_text(const std::string& text) {
  return parse_scenario_body(text);
}

Problem scenario_problem(const ParsedScenario& parsed) {
  if (parsed.syntax_error) {
    return malformed_json(parsed.errors.empty() ? "malformed JSON" : parsed.errors[0].message);
  }
  return invalid_scenario_problem(parsed.errors);
}

json scenario_to_json(const Scenario& s) {
  json j = json::object();
  for (const FieldDef& f : scenario_fields()) {
    if (!f.applies_to(s.type) || f.access.get_at != nullptr) continue;
    const json::json_pointer parent(f.object);
    // Inside an object left out (the alternative not chosen).
    if (!parent.empty() && !j.contains(parent)) continue;
    // An alternative to an array that is given (floater.polygon_m, mooring.lines).
    if (f.alternative != nullptr) {
      const FieldDef& alt = sibling(f, f.alternative);
      if (alt.omitted_when_empty && !alt.access.get(s).empty()) continue;
    }
    if (f.kind == FieldKind::kObject) {
      j[parent][f.name] = json::object();
      continue;
    }
    json v = f.access.get(s);
    if (f.omitted_when_empty && v.empty()) continue;
    j[parent][f.name] = std::move(v);
  }
  return j;
}

}  // namespace icedem::api
