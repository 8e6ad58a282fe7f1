#include "api/scenario_json.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

#include "api/polygon_rules.h"
#include "api/presets.h"
#include "api/utf8.h"

namespace icedem::api {

using nlohmann::json;

namespace {

const char* orientation_name(ImpactOrientation o) {
  switch (o) {
    case ImpactOrientation::kEdge:
      return "edge";
    case ImpactOrientation::kMixed:
      return "mixed";
    case ImpactOrientation::kRandom:
      break;
  }
  return "random";
}

const char* drive_name(ImpactDrive d) {
  return d == ImpactDrive::kCurrent ? "current" : "free";
}

const char* length_scale_name(LengthScale l) {
  return l == LengthScale::kHalfSpace ? "half_space" : "centroid";
}

const char* damping_name(NormalDamping d) {
  return d == NormalDamping::kNormalVelocity ? "normal_velocity" : "area_rate";
}

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A numeric interval with open or closed ends, and its description for messages.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const {
    if (lo == -kInf && hi == kInf) return "must be a finite number";
    if (hi == kInf) return std::string("must be ") + (lo_open ? "> " : ">= ") + fmt(lo);
    if (lo == -kInf) return std::string("must be ") + (hi_open ? "< " : "<= ") + fmt(hi);
    return "must be in " + std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
           (hi_open ? ")" : "]");
  }
};
constexpr Range kPositive{0.0, kInf, true, false};
constexpr Range kNonNegative{0.0, kInf, false, false};
constexpr Range kAny{};
constexpr Range kCoordinate{-limits::kMaxCoordinateM, limits::kMaxCoordinateM};

// The errors of one parse, capped at kMaxReportedErrors (a body of 1e5 bad floes must
// not make a 20 MB answer): the rest are only counted, and close() adds one entry
// saying how many were left out.
class ErrorList {
 public:
  explicit ErrorList(std::vector<FieldError>* list) : list_(list) {}
  void push_back(FieldError e) {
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
  std::size_t dropped_ = 0;
};

// A client's object key as a JSON Pointer reference token (RFC 6901: "~" -> "~0",
// "/" -> "~1"), shortened through excerpt() when it is long or not printable ASCII,
// so that an error path never reflects a large or binary key.
std::string pointer_token(const std::string& key) {
  constexpr std::size_t kMaxKeyBytes = 64;
  bool plain = key.size() <= kMaxKeyBytes;
  for (const char ch : key) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) plain = false;
  }
  if (!plain) return excerpt(key, kMaxKeyBytes);
  std::string out;
  out.reserve(key.size());
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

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

// RFC 7386-style merge of `patch` over `base`, with the alternatives of the schema
// kept exclusive.
void merge_into(json& base, const json& patch, const std::string& path) {
  if (!patch.is_object() || !base.is_object()) {
    base = patch;
    return;
  }
  static const std::vector<std::tuple<std::string, std::string, std::string>> kAlternatives = {
      {"/floater", "diameter_m", "polygon_m"}, {"/mooring", "lines", "catenary"}};
  for (const auto& [where, a, b] : kAlternatives) {
    if (path != where) continue;
    if (patch.contains(a) && !patch.contains(b)) base.erase(b);
    if (patch.contains(b) && !patch.contains(a)) base.erase(a);
  }
  for (auto it = patch.begin(); it != patch.end(); ++it) {
    if (base.contains(it.key()) && base[it.key()].is_object() && it.value().is_object()) {
      merge_into(base[it.key()], it.value(), path + "/" + it.key());
    } else {
      base[it.key()] = it.value();
    }
  }
}

// ice.floes_m: the count and size limits first (a refused array is not read further),
// then each polygon's coordinates and shape. The layout (domain, overlaps) is checked
// once the whole scenario is known (check_floe_layout).
void read_floes(Reader& r, const json& floes, IceSpec* ice) {
  const std::string path = r.path_of("floes_m");
  if (!floes.is_array()) return r.error("floes_m", "must be an array of polygons");
  if (floes.size() > limits::kMaxFloes) {
    return r.error("floes_m", "has " + std::to_string(floes.size()) + " floes; at most " +
                                  std::to_string(limits::kMaxFloes) + " are allowed");
  }
  std::size_t total = 0;
  for (const json& f : floes) total += f.is_array() ? f.size() : 0;
  if (total > limits::kMaxTotalFloeVertices) {
    return r.error("floes_m", "has " + std::to_string(total) + " vertices in all; at most " +
                                  std::to_string(limits::kMaxTotalFloeVertices) + " are allowed");
  }
  ice->floes_m.assign(floes.size(), {});
  const ErrorSink sink = [&r](FieldError e) { r.errors()->push_back(std::move(e)); };
  for (size_t k = 0; k < floes.size(); ++k) {
    const std::string at = path + "/" + std::to_string(k);
    if (r.read_points(floes[k], at, &ice->floes_m[k], limits::kMinFloeVertices,
                      limits::kMaxFloeVertices, kCoordinate)) {
      check_polygon_shape(ice->floes_m[k], at, sink);
    }
  }
}

void read_ice(Reader r, ScenarioType type, IceSpec* ice) {
  if (type != ScenarioType::kImpact) {
    r.number("concentration", &ice->concentration, {0.0, 1.0, false, true});
    r.number("thickness_m", &ice->thickness_m, kPositive);
    r.number("mean_floe_size_m", &ice->mean_floe_size_m, kPositive);
  }
  if (type == ScenarioType::kMoored) {
    r.number("field_length_m", &ice->field_length_m, kPositive);
    r.number("field_width_m", &ice->field_width_m, kPositive);
  }
  r.number("density_kg_m3", &ice->density_kg_m3, {100.0, 1025.0, false, false});
  r.integer("tessellations", &ice->tessellations, 1, 100);
  if (type != ScenarioType::kImpact) {
    if (const json* floes = r.raw("floes_m")) {
      read_floes(r, *floes, ice);
    }
  }
  r.finish();
}

void read_water(Reader r, Scenario* s) {
  WaterParams& w = s->water;
  r.vec2("current_m_s", &w.current_m_s, {-20.0, 20.0});
  r.number("density_kg_m3", &w.density_kg_m3, {500.0, 2000.0});
  r.number("form_drag", &w.form_drag, kNonNegative);
  r.number("skin_drag", &w.skin_drag, kNonNegative);
  r.number("rotational_drag", &w.rotational_drag, kNonNegative);
  r.number("added_mass", &s->added_mass, {0.0, 10.0});
  std::string shelter = w.sheltering == Sheltering::kNone ? "none" : "reconstructed";
  r.string_choice("sheltering", &shelter, {"reconstructed", "none"});
  w.sheltering = shelter == "none" ? Sheltering::kNone : Sheltering::kReconstructed;
  r.boolean("drag", &w.drag);
  r.finish();
}

void read_contact(Reader r, ContactParams* c) {
  r.number("elastic_modulus_pa", &c->elastic_modulus_pa, kPositive);
  r.number("stiffness_ratio", &c->stiffness_ratio, kPositive);
  r.number("restitution", &c->restitution, {0.0, 1.0, true, false});
  r.number("friction_ice_ice", &c->friction_ice_ice, kNonNegative);
  r.number("friction_ice_structure", &c->friction_ice_structure, kNonNegative);
  r.number("friction_ice_wall", &c->friction_ice_wall, kNonNegative);
  r.number("pressure_cp_pa", &c->pressure_cp_pa, kPositive);
  r.number("pressure_dp", &c->pressure_dp, {-1.0, 0.0, true, false});
  r.boolean("pressure_cap", &c->pressure_cap);
  const auto length_scale = [&r](const char* key, LengthScale* out) {
    std::string name = length_scale_name(*out);
    r.string_choice(key, &name, {"half_space", "centroid"});
    *out = name == "half_space" ? LengthScale::kHalfSpace : LengthScale::kCentroid;
  };
  length_scale("wall_length_scale", &c->wall_length_scale);
  length_scale("structure_length_scale", &c->structure_length_scale);
  std::string damping = damping_name(c->damping);
  r.string_choice("damping", &damping, {"area_rate", "normal_velocity"});
  c->damping =
      damping == "normal_velocity" ? NormalDamping::kNormalVelocity : NormalDamping::kAreaRate;
  r.finish();
}

void read_structure_drag(Reader r, StructureDrag* d) {
  r.boolean("enabled", &d->enabled);
  r.number("form_drag", &d->form_drag, kNonNegative);
  r.number("draft_m", &d->draft_m, kNonNegative);
  r.number("width_m", &d->width_m, kNonNegative);
  r.finish();
}

void read_floater(Reader r, FloaterSpec* f) {
  r.number("diameter_m", &f->diameter_m, kPositive);
  if (r.has("polygon_m")) {
    const json* poly = r.raw("polygon_m");
    const std::string at = r.path_of("polygon_m");
    if (r.read_points(*poly, at, &f->polygon_m, limits::kMinFloaterVertices,
                      limits::kMaxFloaterVertices, kCoordinate)) {
      check_polygon_shape(f->polygon_m, at,
                          [&r](FieldError e) { r.errors()->push_back(std::move(e)); });
    }
  } else {
    f->polygon_m.clear();
    (void)r.raw("polygon_m");
  }
  r.integer("vertices", &f->vertices, 8, 128);
  r.number("mass_kg", &f->mass_kg, kPositive);
  r.number("yaw_inertia_kg_m2", &f->yaw_inertia_kg_m2, kPositive);
  r.vec2("initial_offset_m", &f->initial_offset_m, {-1000.0, 1000.0});
  r.vec2("drive_velocity_m_s", &f->drive_velocity_m_s, {-20.0, 20.0});
  read_structure_drag(r.child("drag"), &f->drag);
  r.finish();
}

void read_mooring(Reader r, MooringSpec* m) {
  std::string mode = m->mode == MooringMode::kFixed    ? "fixed"
                     : m->mode == MooringMode::kDriven ? "driven"
                                                       : "moored";
  r.string_choice("mode", &mode, {"moored", "fixed", "driven"});
  m->mode = mode == "fixed"    ? MooringMode::kFixed
            : mode == "driven" ? MooringMode::kDriven
                               : MooringMode::kMoored;
  r.number("stiffness_scale", &m->stiffness_scale, kPositive);
  r.number("damping_ratio", &m->damping_ratio, {0.0, 1.0, false, true});
  r.optional_number("kx_n_m", &m->kx_n_m, kPositive);
  r.optional_number("ky_n_m", &m->ky_n_m, kPositive);
  r.optional_number("krot_nm_rad", &m->krot_nm_rad, kPositive);
  std::string policy = m->out_of_range == CurveRangePolicy::kExtrapolate ? "extrapolate" : "error";
  r.string_choice("out_of_range", &policy, {"error", "extrapolate"});
  m->out_of_range =
      policy == "extrapolate" ? CurveRangePolicy::kExtrapolate : CurveRangePolicy::kError;
  m->lines.clear();
  if (const json* lines = r.raw("lines")) {
    if (!lines->is_array() || lines->empty()) {
      r.error("lines", "must be a non-empty array of lines");
    } else if (lines->size() > limits::kMaxMooringLines) {
      r.error("lines", "has " + std::to_string(lines->size()) + " lines; at most " +
                           std::to_string(limits::kMaxMooringLines) + " are allowed");
    } else {
      for (size_t k = 0; k < lines->size(); ++k) {
        Reader lr(&(*lines)[k], r.path_of("lines") + "/" + std::to_string(k), r.errors());
        MooringLineSpec line;
        lr.vec2("fairlead_m", &line.fairlead_m);
        lr.vec2("anchor_m", &line.anchor_m);
        lr.points("curve", &line.curve, 2, limits::kMaxCurvePoints);
        lr.optional_number("mbl_n", &line.mbl_n, kPositive);
        if (!lr.has("fairlead_m")) lr.error("fairlead_m", "is required");
        if (!lr.has("anchor_m")) lr.error("anchor_m", "is required");
        if (!lr.has("curve")) lr.error("curve", "is required");
        // Curve rule of docs/model.md §5.1: strictly increasing offsets, non-decreasing tension.
        for (size_t p = 1; p < line.curve.size(); ++p) {
          const std::string at = lr.path_of("curve") + "/" + std::to_string(p);
          if (!(line.curve[p].x > line.curve[p - 1].x)) {
            r.errors()->push_back({at + "/0", "offsets must be strictly increasing"});
          }
          if (line.curve[p].y < line.curve[p - 1].y) {
            r.errors()->push_back({at + "/1", "tensions must not decrease with offset"});
          }
        }
        lr.finish();
        m->lines.push_back(std::move(line));
      }
    }
  }
  if (r.has("catenary") || m->lines.empty()) {
    Reader c = r.child("catenary");
    CatenarySpec& cat = m->catenary;
    c.integer("count", &cat.count, 3, 64);
    c.number("water_depth_m", &cat.water_depth_m, kPositive);
    c.number("length_m", &cat.length_m, kPositive);
    c.number("ea_n", &cat.ea_n, kPositive);
    c.number("wet_weight_n_m", &cat.wet_weight_n_m, kPositive);
    c.number("pretension_n", &cat.pretension_n, kPositive);
    c.number("first_heading_deg", &cat.first_heading_deg, {-360.0, 360.0});
    c.number("seabed_friction", &cat.seabed_friction, kNonNegative);
    c.optional_number("mbl_n", &cat.mbl_n, kPositive);
    if (cat.length_m <= cat.water_depth_m) {
      c.error("length_m", "must exceed water_depth_m (the line must reach the seabed)");
    }
    c.finish();
  }
  r.finish();
}

void read_tow(Reader r, TowSpec* t) {
  if (r.has("speed_schedule")) {
    r.points("speed_schedule", &t->speed_schedule, 1, limits::kMaxSpeedSchedulePoints, {-1e7, 1e7});
    for (size_t k = 1; k < t->speed_schedule.size(); ++k) {
      if (!(t->speed_schedule[k].x > t->speed_schedule[k - 1].x)) {
        r.errors()->push_back({r.path_of("speed_schedule") + "/" + std::to_string(k) + "/0",
                               "times must be strictly increasing"});
      }
    }
  }
  r.number("line_stiffness_n_m", &t->line_stiffness_n_m, kPositive);
  r.number("line_length_m", &t->line_length_m, kPositive);
  r.number("leg_angle_deg", &t->leg_angle_deg, {0.0, 90.0, true, false});
  r.number("iceberg_diameter_m", &t->iceberg_diameter_m, kPositive);
  r.number("iceberg_thickness_m", &t->iceberg_thickness_m, kPositive);
  r.number("iceberg_density_kg_m3", &t->iceberg_density_kg_m3, kPositive);
  r.number("form_drag", &t->form_drag, kNonNegative);
  r.number("basin_width_m", &t->basin_width_m, kPositive);
  r.number("basin_length_m", &t->basin_length_m, kPositive);
  if (t->basin_width_m <= t->iceberg_diameter_m) {
    r.error("basin_width_m", "must exceed iceberg_diameter_m");
  }
  r.finish();
}

void read_impact(Reader r, ImpactSpec* im) {
  r.integer("count", &im->count, 1, 100000);
  std::string orientation = orientation_name(im->orientation);
  r.string_choice("orientation", &orientation, {"random", "edge", "mixed"});
  im->orientation = orientation == "edge"    ? ImpactOrientation::kEdge
                    : orientation == "mixed" ? ImpactOrientation::kMixed
                                             : ImpactOrientation::kRandom;
  r.number("min_energy_gj", &im->min_energy_gj, kPositive);
  r.number("max_energy_gj", &im->max_energy_gj, kPositive);
  r.number("min_size_m", &im->min_size_m, kPositive);
  r.number("max_size_m", &im->max_size_m, kPositive);
  r.number("min_thickness_m", &im->min_thickness_m, kPositive);
  r.number("max_thickness_m", &im->max_thickness_m, kPositive);
  r.number("min_speed_m_s", &im->min_speed_m_s, kPositive);
  r.number("max_speed_m_s", &im->max_speed_m_s, kPositive);
  r.number("start_gap_fraction", &im->start_gap_fraction, {0.0, 0.1});
  std::string drive = drive_name(im->drive);
  r.string_choice("drive", &drive, {"free", "current"});
  im->drive = drive == "current" ? ImpactDrive::kCurrent : ImpactDrive::kFree;
  if (im->max_energy_gj < im->min_energy_gj) r.error("max_energy_gj", "must be >= min_energy_gj");
  if (im->max_size_m < im->min_size_m) r.error("max_size_m", "must be >= min_size_m");
  if (im->max_thickness_m < im->min_thickness_m) {
    r.error("max_thickness_m", "must be >= min_thickness_m");
  }
  if (im->max_speed_m_s < im->min_speed_m_s) r.error("max_speed_m_s", "must be >= min_speed_m_s");
  r.finish();
}

const char* type_only_object(const std::string& key) {
  if (key == "floater" || key == "mooring" || key == "layout") return "moored";
  if (key == "tow") return "towed";
  if (key == "impact") return "impact";
  return nullptr;
}

}  // namespace

const char* scenario_type_name(ScenarioType type) {
  switch (type) {
    case ScenarioType::kMoored:
      return "moored";
    case ScenarioType::kTowed:
      return "towed";
    case ScenarioType::kImpact:
      return "impact";
  }
  return "moored";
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
  std::string type;
  if (!request.contains("type")) {
    errors.push_back({"/type", "is required (one of \"moored\", \"towed\", \"impact\")"});
    return out;
  }
  if (!request["type"].is_string() ||
      default_preset_for(request["type"].get<std::string>()).empty()) {
    errors.push_back({"/type", "must be one of \"moored\", \"towed\", \"impact\""});
    return out;
  }
  type = request["type"].get<std::string>();
  std::string preset = default_preset_for(type);
  if (request.contains("preset")) {
    const json& p = request["preset"];
    const json* doc = p.is_string() ? find_preset(p.get<std::string>()) : nullptr;
    if (doc == nullptr) {
      std::string names;
      for (const auto& info : preset_list()) names += (names.empty() ? "" : ", ") + info.name;
      errors.push_back({"/preset", "must name a preset (" + names + ")"});
      return out;
    }
    if ((*doc)["type"] != type) {
      errors.push_back({"/preset", "preset \"" + p.get<std::string>() + "\" is for type " +
                                       (*doc)["type"].get<std::string>() + ", not " + type});
      return out;
    }
    preset = p.get<std::string>();
  }
  // Objects of another type's case are errors with a hint, not silently ignored.
  for (auto it = request.begin(); it != request.end(); ++it) {
    const char* owner = type_only_object(it.key());
    if (owner != nullptr && type != owner) {
      errors.push_back({"/" + it.key(), std::string("applies only to ") + owner + " jobs"});
    }
  }
  json merged = *find_preset(preset);
  merge_into(merged, request, "");
  for (const char* key : {"floater", "mooring", "layout", "tow", "impact"}) {
    const char* owner = type_only_object(key);
    if (owner != nullptr && type != owner) merged.erase(key);
  }

  Scenario& s = out.scenario;
  s.type = type == "towed"    ? ScenarioType::kTowed
           : type == "impact" ? ScenarioType::kImpact
                              : ScenarioType::kMoored;
  s.preset = preset;
  Reader top(&merged, "", &errors);
  std::string ignored;
  top.string_choice("type", &ignored, {"moored", "towed", "impact"});
  top.string_choice("preset", &ignored, {"kulluk", "hsva", "timco"});
  top.seed("seed", &s.seed);
  if (s.type != ScenarioType::kImpact) {
    top.number("duration_s", &s.duration_s, {0.0, 1e6, true, false});
    Reader o = top.child("output");
    o.number("interval_s", &s.output.interval_s, {limits::kMinOutputIntervalS, 1e6});
    o.integer("frames", &s.output.frames, 0, 1000);
    o.boolean("line_tensions", &s.output.line_tensions);
    if (s.type == ScenarioType::kTowed && s.output.line_tensions) {
      o.error("line_tensions",
              "applies only to moored jobs (a towed job's legs are in tow_force_n)");
    }
    o.finish();
  }
  read_ice(top.child("ice"), s.type, &s.ice);
  if (s.type != ScenarioType::kImpact) read_water(top.child("water"), &s);
  read_contact(top.child("contact"), &s.contact);
  {
    Reader n = top.child("numerics");
    n.optional_number("time_step_s", &s.numerics.time_step_s, kPositive);
    n.number("time_step_factor", &s.numerics.time_step_factor, {0.0, 1.0, true, false});
    n.boolean("force_time_step", &s.numerics.force_time_step);
    n.finish();
  }
  switch (s.type) {
    case ScenarioType::kMoored: {
      read_floater(top.child("floater"), &s.floater);
      read_mooring(top.child("mooring"), &s.mooring);
      Reader l = top.child("layout");
      l.number("upstream_gap_m", &s.layout.upstream_gap_m, kNonNegative);
      l.number("outflow_distance_m", &s.layout.outflow_distance_m, kPositive);
      l.finish();
      break;
    }
    case ScenarioType::kTowed:
      read_tow(top.child("tow"), &s.tow);
      break;
    case ScenarioType::kImpact:
      read_impact(top.child("impact"), &s.impact);
      break;
  }
  top.finish();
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

ParsedScenario syntax_failure(std::size_t offset, std::string message) {
  ParsedScenario out;
  out.syntax_error = true;
  out.syntax_error_offset = offset;
  out.errors.push_back({"", "malformed JSON: " + std::move(message)});
  return out;
}

}  // namespace

ParsedScenario parse_scenario_body(std::string_view body) {
  const BodyFault fault = scan_body(body);
  if (fault.found) return syntax_failure(fault.offset, fault.message);
  json request = json::parse(body.begin(), body.end(), nullptr, false);
  if (request.is_discarded()) {
    // Parse again for the position only; the library's words stay out of the answer.
    SyntaxProbe probe;
    json::sax_parse(body.begin(), body.end(), &probe);
    // nlohmann counts the bytes read, the offending one included (and the end of the
    // input as one more when it ran into it).
    if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) {
      return syntax_failure(0, "the body is empty; send a scenario object");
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
  ParsedScenario out = parse_scenario(request);
  out.request = std::move(request);
  return out;
}

ParsedScenario parse_scenario_text(const std::string& text) {
  return parse_scenario_body(text);
}

Problem scenario_problem(const ParsedScenario& parsed) {
  if (parsed.syntax_error) {
    Problem p = bad_request(parsed.errors.empty() ? "malformed JSON" : parsed.errors[0].message);
    p.slug = "malformed-json";
    p.title = "Malformed JSON";
    return p;
  }
  return invalid_scenario_problem(parsed.errors);
}

namespace {
json points_json(const std::vector<Vec2>& pts) {
  json::array_t a;
  a.reserve(pts.size());
  for (const Vec2& p : pts) a.emplace_back(json::array_t{json(p.x), json(p.y)});
  return json(std::move(a));
}
}  // namespace

json scenario_to_json(const Scenario& s) {
  json j;
  j["type"] = scenario_type_name(s.type);
  j["preset"] = s.preset;
  j["seed"] = s.seed;
  const ContactParams& c = s.contact;
  j["contact"] = {{"elastic_modulus_pa", c.elastic_modulus_pa},
                  {"stiffness_ratio", c.stiffness_ratio},
                  {"restitution", c.restitution},
                  {"friction_ice_ice", c.friction_ice_ice},
                  {"friction_ice_structure", c.friction_ice_structure},
                  {"friction_ice_wall", c.friction_ice_wall},
                  {"pressure_cp_pa", c.pressure_cp_pa},
                  {"pressure_dp", c.pressure_dp},
                  {"pressure_cap", c.pressure_cap},
                  {"wall_length_scale", length_scale_name(c.wall_length_scale)},
                  {"structure_length_scale", length_scale_name(c.structure_length_scale)},
                  {"damping", damping_name(c.damping)}};
  j["numerics"] = {
      {"time_step_s", s.numerics.time_step_s ? json(*s.numerics.time_step_s) : json(nullptr)},
      {"time_step_factor", s.numerics.time_step_factor},
      {"force_time_step", s.numerics.force_time_step}};
  json ice = {{"density_kg_m3", s.ice.density_kg_m3}, {"tessellations", s.ice.tessellations}};
  if (s.type != ScenarioType::kImpact) {
    j["duration_s"] = s.duration_s;
    j["output"] = {{"interval_s", s.output.interval_s}, {"frames", s.output.frames}};
    if (s.type == ScenarioType::kMoored) j["output"]["line_tensions"] = s.output.line_tensions;
    ice["concentration"] = s.ice.concentration;
    ice["thickness_m"] = s.ice.thickness_m;
    ice["mean_floe_size_m"] = s.ice.mean_floe_size_m;
    if (!s.ice.floes_m.empty()) {
      json::array_t floes;
      floes.reserve(s.ice.floes_m.size());
      for (const auto& f : s.ice.floes_m) floes.push_back(points_json(f));
      ice["floes_m"] = json(std::move(floes));
    }
    const WaterParams& w = s.water;
    j["water"] = {{"current_m_s", {w.current_m_s.x, w.current_m_s.y}},
                  {"density_kg_m3", w.density_kg_m3},
                  {"form_drag", w.form_drag},
                  {"skin_drag", w.skin_drag},
                  {"rotational_drag", w.rotational_drag},
                  {"added_mass", s.added_mass},
                  {"sheltering", w.sheltering == Sheltering::kNone ? "none" : "reconstructed"},
                  {"drag", w.drag}};
  }
  if (s.type == ScenarioType::kMoored) {
    ice["field_length_m"] = s.ice.field_length_m;
    ice["field_width_m"] = s.ice.field_width_m;
    const FloaterSpec& f = s.floater;
    json fl = {{"vertices", f.vertices},
               {"mass_kg", f.mass_kg},
               {"yaw_inertia_kg_m2", f.yaw_inertia_kg_m2},
               {"initial_offset_m", {f.initial_offset_m.x, f.initial_offset_m.y}},
               {"drive_velocity_m_s", {f.drive_velocity_m_s.x, f.drive_velocity_m_s.y}},
               {"drag",
                {{"enabled", f.drag.enabled},
                 {"form_drag", f.drag.form_drag},
                 {"draft_m", f.drag.draft_m},
                 {"width_m", f.drag.width_m}}}};
    if (f.polygon_m.empty()) {
      fl["diameter_m"] = f.diameter_m;
    } else {
      fl["polygon_m"] = points_json(f.polygon_m);
    }
    j["floater"] = fl;
    const MooringSpec& m = s.mooring;
    auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
    json mo = {{"mode", m.mode == MooringMode::kFixed    ? "fixed"
                        : m.mode == MooringMode::kDriven ? "driven"
                                                         : "moored"},
               {"stiffness_scale", m.stiffness_scale},
               {"damping_ratio", m.damping_ratio},
               {"kx_n_m", opt(m.kx_n_m)},
               {"ky_n_m", opt(m.ky_n_m)},
               {"krot_nm_rad", opt(m.krot_nm_rad)},
               {"out_of_range",
                m.out_of_range == CurveRangePolicy::kExtrapolate ? "extrapolate" : "error"}};
    if (m.lines.empty()) {
      const CatenarySpec& cat = m.catenary;
      mo["catenary"] = {{"count", cat.count},
                        {"water_depth_m", cat.water_depth_m},
                        {"length_m", cat.length_m},
                        {"ea_n", cat.ea_n},
                        {"wet_weight_n_m", cat.wet_weight_n_m},
                        {"pretension_n", cat.pretension_n},
                        {"first_heading_deg", cat.first_heading_deg},
                        {"seabed_friction", cat.seabed_friction},
                        {"mbl_n", opt(cat.mbl_n)}};
    } else {
      json lines = json::array();
      for (const auto& l : m.lines) {
        lines.push_back({{"fairlead_m", {l.fairlead_m.x, l.fairlead_m.y}},
                         {"anchor_m", {l.anchor_m.x, l.anchor_m.y}},
                         {"curve", points_json(l.curve)},
                         {"mbl_n", opt(l.mbl_n)}});
      }
      mo["lines"] = lines;
    }
    j["mooring"] = mo;
    j["layout"] = {{"upstream_gap_m", s.layout.upstream_gap_m},
                   {"outflow_distance_m", s.layout.outflow_distance_m}};
  }
  if (s.type == ScenarioType::kTowed) {
    const TowSpec& t = s.tow;
    j["tow"] = {{"speed_schedule", points_json(t.speed_schedule)},
                {"line_stiffness_n_m", t.line_stiffness_n_m},
                {"line_length_m", t.line_length_m},
                {"leg_angle_deg", t.leg_angle_deg},
                {"iceberg_diameter_m", t.iceberg_diameter_m},
                {"iceberg_thickness_m", t.iceberg_thickness_m},
                {"iceberg_density_kg_m3", t.iceberg_density_kg_m3},
                {"form_drag", t.form_drag},
                {"basin_width_m", t.basin_width_m},
                {"basin_length_m", t.basin_length_m}};
  }
  if (s.type == ScenarioType::kImpact) {
    const ImpactSpec& im = s.impact;
    j["impact"] = {{"count", im.count},
                   {"orientation", orientation_name(im.orientation)},
                   {"min_energy_gj", im.min_energy_gj},
                   {"max_energy_gj", im.max_energy_gj},
                   {"min_size_m", im.min_size_m},
                   {"max_size_m", im.max_size_m},
                   {"min_thickness_m", im.min_thickness_m},
                   {"max_thickness_m", im.max_thickness_m},
                   {"min_speed_m_s", im.min_speed_m_s},
                   {"max_speed_m_s", im.max_speed_m_s},
                   {"start_gap_fraction", im.start_gap_fraction},
                   {"drive", drive_name(im.drive)}};
  }
  j["ice"] = std::move(ice);
  return j;
}

}  // namespace icedem::api
