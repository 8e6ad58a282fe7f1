#include "api/scenario_fields.h"

#include <map>
#include <sstream>
#include <type_traits>

#include "api/presets.h"
#include "api/scenario_json.h"

namespace icedem::api {

using nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The bounds the table uses most.
constexpr Bounds kPositive{0.0, kInf, true, false};
constexpr Bounds kNonNegative{0.0, kInf, false, false};
constexpr Bounds kCoordinate{-limits::kMaxCoordinateM, limits::kMaxCoordinateM};
constexpr Bounds closed(double lo, double hi) {
  return {lo, hi, false, false};
}

// One value of an enum of the scenario and its public name.
template <class E>
struct Named {
  const char* name;
  E value;
};

// Every enum <-> string map of the scenario, declared once (the order is the order
// messages list the choices in).
template <class E>
std::vector<Named<E>> names() {
  if constexpr (std::is_same_v<E, ScenarioType>) {
    return {{"moored", E::kMoored}, {"towed", E::kTowed}, {"impact", E::kImpact}};
  } else if constexpr (std::is_same_v<E, Sheltering>) {
    return {{"reconstructed", E::kReconstructed}, {"none", E::kNone}};
  } else if constexpr (std::is_same_v<E, LengthScale>) {
    return {{"half_space", E::kHalfSpace}, {"centroid", E::kCentroid}};
  } else if constexpr (std::is_same_v<E, NormalDamping>) {
    return {{"area_rate", E::kAreaRate}, {"normal_velocity", E::kNormalVelocity}};
  } else if constexpr (std::is_same_v<E, MooringMode>) {
    return {{"moored", E::kMoored}, {"fixed", E::kFixed}, {"driven", E::kDriven}};
  } else if constexpr (std::is_same_v<E, CurveRangePolicy>) {
    return {{"error", E::kError}, {"extrapolate", E::kExtrapolate}};
  } else if constexpr (std::is_same_v<E, ImpactOrientation>) {
    return {{"random", E::kRandom}, {"edge", E::kEdge}, {"mixed", E::kMixed}};
  } else {
    static_assert(std::is_same_v<E, ImpactDrive>, "an enum of the scenario without names");
    return {{"free", E::kFree}, {"current", E::kCurrent}};
  }
}

// The names as the field table holds them (enum values as ints), made once per enum.
template <class E>
const std::vector<EnumValue>& enum_values() {
  static const std::vector<EnumValue> values = [] {
    std::vector<EnumValue> out;
    for (const Named<E>& n : names<E>()) out.push_back({n.name, static_cast<int>(n.value)});
    return out;
  }();
  return values;
}

template <class E>
const char* enum_name(E e) {
  for (const EnumValue& v : enum_values<E>()) {
    if (v.value == static_cast<int>(e)) return v.name;
  }
  return enum_values<E>().front().name;
}
template <class E>
E enum_of(const std::string& name) {
  for (const EnumValue& v : enum_values<E>()) {
    if (name == v.name) return static_cast<E>(v.value);
  }
  return static_cast<E>(enum_values<E>().front().value);
}

json points_json(const std::vector<Vec2>& pts) {
  json::array_t a;
  a.reserve(pts.size());
  for (const Vec2& p : pts) a.emplace_back(json::array_t{json(p.x), json(p.y)});
  return json(std::move(a));
}
std::vector<Vec2> points_of(const json& v) {
  std::vector<Vec2> out;
  out.reserve(v.size());
  for (const json& p : v) out.push_back({p[0].get<double>(), p[1].get<double>()});
  return out;
}

// The JSON form of each member type the table binds, and back (the value is one the
// validator accepted).
template <class T>
json to_json_value(const T& v) {
  if constexpr (std::is_enum_v<T>) {
    return enum_name(v);
  } else if constexpr (std::is_same_v<T, std::optional<double>>) {
    return v ? json(*v) : json(nullptr);
  } else if constexpr (std::is_same_v<T, Vec2>) {
    return json::array({v.x, v.y});
  } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
    return points_json(v);
  } else if constexpr (std::is_same_v<T, std::vector<std::vector<Vec2>>>) {
    json::array_t a;
    a.reserve(v.size());
    for (const auto& p : v) a.push_back(points_json(p));
    return json(std::move(a));
  } else {
    return json(v);
  }
}
template <class T>
void from_json_value(const json& j, T* out) {
  if constexpr (std::is_enum_v<T>) {
    *out = enum_of<T>(j.get<std::string>());
  } else if constexpr (std::is_same_v<T, std::optional<double>>) {
    if (j.is_null()) {
      out->reset();
    } else {
      *out = j.get<double>();
    }
  } else if constexpr (std::is_same_v<T, Vec2>) {
    *out = {j[0].get<double>(), j[1].get<double>()};
  } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
    *out = points_of(j);
  } else if constexpr (std::is_same_v<T, std::vector<std::vector<Vec2>>>) {
    out->clear();
    for (const json& p : j) out->push_back(points_of(p));
  } else if constexpr (std::is_same_v<T, int>) {
    *out = static_cast<int>(j.get<double>());
  } else {
    *out = j.get<T>();
  }
}

// The member a chain of pointers to members names, e.g. <&Scenario::ice,
// &IceSpec::concentration> for scenario.ice.concentration.
template <auto... Ms>
auto& member(Scenario& s) {
  return (s.*....*Ms);
}
template <auto... Ms>
const auto& member(const Scenario& s) {
  return (s.*....*Ms);
}
template <auto... Ms>
FieldAccess access() {
  return {[](const Scenario& s) { return to_json_value(member<Ms...>(s)); },
          [](Scenario& s, const json& v) { from_json_value(v, &member<Ms...>(s)); }};
}
template <class T>
constexpr FieldKind kind_for() {
  if constexpr (std::is_enum_v<T>) return FieldKind::kEnum;
  if constexpr (std::is_same_v<T, double>) return FieldKind::kNumber;
  if constexpr (std::is_same_v<T, std::optional<double>>) return FieldKind::kOptionalNumber;
  if constexpr (std::is_same_v<T, int>) return FieldKind::kInteger;
  if constexpr (std::is_same_v<T, uint64_t>) return FieldKind::kSeed;
  if constexpr (std::is_same_v<T, bool>) return FieldKind::kBool;
  if constexpr (std::is_same_v<T, std::string>) return FieldKind::kString;
  if constexpr (std::is_same_v<T, Vec2>) return FieldKind::kVec2;
  if constexpr (std::is_same_v<T, std::vector<Vec2>>) return FieldKind::kPoints;
  if constexpr (std::is_same_v<T, std::vector<std::vector<Vec2>>>) return FieldKind::kPolygons;
  return FieldKind::kObject;
}
template <class T>
std::vector<EnumValue> enum_values_for() {
  if constexpr (std::is_enum_v<T>) {
    return enum_values<T>();
  } else {
    return {};
  }
}
template <auto... Ms>
using MemberType = std::remove_cvref_t<decltype(member<Ms...>(std::declval<Scenario&>()))>;

// The fields of one mooring line (element k of mooring.lines).
template <auto M>
FieldAccess line_access() {
  FieldAccess a;
  a.get_at = [](const Scenario& s, std::size_t k) { return to_json_value(s.mooring.lines[k].*M); };
  a.set_at = [](Scenario& s, std::size_t k, const json& v) {
    from_json_value(v, &(s.mooring.lines[k].*M));
  };
  return a;
}

// The mooring lines: written with the names of the lines' entries.
json lines_json(const Scenario& s);
void lines_from_json(Scenario& s, const json& v);

class TableBuilder {
 public:
  // A field bound to the Scenario member Ms...; its kind follows from the member's type.
  template <auto... Ms>
  FieldDef& field(const char* object, const char* name, TypeMask types, const char* unit,
                  const char* description, Bounds bounds = {}) {
    FieldDef f{.object = object,
               .name = name,
               .kind = kind_for<MemberType<Ms...>>(),
               .types = types,
               .unit = unit,
               .description = description,
               .bounds = bounds,
               .enum_values = enum_values_for<MemberType<Ms...>>(),
               .access = access<Ms...>()};
    fields_.push_back(std::move(f));
    return fields_.back();
  }
  // A field of each mooring line, bound to MooringLineSpec's member M.
  template <auto M>
  FieldDef& line(const char* name, const char* unit, const char* description, Bounds bounds = {}) {
    using T = std::remove_cvref_t<decltype(std::declval<MooringLineSpec&>().*M)>;
    FieldDef& f =
        plain("/mooring/lines/*", name, kind_for<T>(), kMooredBit, unit, description, bounds);
    f.access = line_access<M>();
    return f;
  }
  // A field without a member of its own: objects, and the fields of array elements.
  FieldDef& plain(const char* object, const char* name, FieldKind kind, TypeMask types,
                  const char* unit, const char* description, Bounds bounds = {}) {
    fields_.push_back(FieldDef{.object = object,
                               .name = name,
                               .kind = kind,
                               .types = types,
                               .unit = unit,
                               .description = description,
                               .bounds = bounds});
    return fields_.back();
  }
  std::vector<FieldDef> take() { return std::move(fields_); }

 private:
  std::vector<FieldDef> fields_;
};

// The fields of one object of the scenario: the object is bound to the Scenario members
// Os... (&S::ice, or &S::floater, &FloaterSpec::drag) and written at the JSON Pointer
// `path`, both said once here rather than again in each field; a field then names only
// its member of the object's struct.
template <auto... Os>
class ObjectFields {
 public:
  ObjectFields(TableBuilder& b, const char* path) : b_(b), path_(path) {}

  template <auto M>
  FieldDef& field(const char* name, TypeMask types, const char* unit, const char* description,
                  Bounds bounds = {}) const {
    return b_.field<Os..., M>(path_, name, types, unit, description, bounds);
  }
  // Polygon outlines in metres (a kPoints outline, or a kPolygons list of them): every
  // coordinate within kCoordinate, min_vertices..max_vertices an outline, and absent
  // from the resolved document when there are none.
  template <auto M>
  FieldDef& outline(const char* name, TypeMask types, const char* description,
                    std::size_t min_vertices, std::size_t max_vertices) const {
    FieldDef& f = field<M>(name, types, "m", description, kCoordinate);
    f.min_items = min_vertices;
    f.max_items = max_vertices;
    f.omitted_when_empty = true;
    return f;
  }
  // One end of a range: its name and its description.
  struct End {
    const char* name;
    const char* description;
  };
  // A range given as two sibling fields bound to the members Lo and Hi, with the same
  // types, unit and bounds: the upper end must be at least the lower one (the order
  // rule is FieldDef::compare_to on the upper end).
  template <auto Lo, auto Hi>
  void range(TypeMask types, const char* unit, Bounds bounds, End lo, End hi) const {
    field<Lo>(lo.name, types, unit, lo.description, bounds);
    field<Hi>(hi.name, types, unit, hi.description, bounds).compare_to = lo.name;
  }

 private:
  TableBuilder& b_;
  const char* path_;
};

// Makes the bool `f` accepted, as false only, in the jobs of `types` too (see
// FieldDef::tolerated); `note` ends the refusal of true.
void tolerate(FieldDef& f, TypeMask types, const char* note) {
  f.tolerated = types;
  f.tolerated_note = note;
}

// Types of the fields of a floe field (no ice field in an impact run).
constexpr TypeMask kDrift = kMooredBit | kTowedBit;
constexpr TypeMask kM = kMooredBit, kT = kTowedBit, kI = kImpactBit, kAll = kAllTypes;
using S = Scenario;

std::vector<FieldDef> build_table() {
  TableBuilder b;
  // Top level.
  {
    FieldDef& t = b.plain("", "type", FieldKind::kEnum, kAll, "",
                          "The kind of job: a moored floater in drifting ice, a towed iceberg "
                          "in an ice basin, or isolated floe impacts against a wall.");
    t.enum_values = enum_values<ScenarioType>();
    t.access = {[](const Scenario& s) { return json(enum_name(s.type)); },
                [](Scenario& s, const json& v) { s.type = enum_of<ScenarioType>(v); }};
  }
  b.field<&S::preset>("", "preset", kAll, "",
                      "The preset the request is resolved over (default: the type's "
                      "reference preset); the request's own fields override it.");
  b.field<&S::seed>("", "seed", kAll, "",
                    "Seed of every random draw of the job (ice field, impacts); the same "
                    "seed gives the same results.");
  b.field<&S::duration_s>("", "duration_s", kDrift, "s", "Simulated time of the run, s.",
                          {0.0, 1e6, true, false});
  b.plain("", "output", FieldKind::kObject, kDrift, "", "What the run records.");
  const ObjectFields<&S::output> output(b, "/output");
  output.field<&OutputSpec::interval_s>(
      "interval_s", kDrift, "s",
      "Sampling interval of the time series, s (interpolated between steps).",
      {limits::kMinOutputIntervalS, 1e6});
  output.field<&OutputSpec::frames>(
      "frames", kDrift, "", "Number of SVG snapshots spread over the run.", closed(0, 1000));
  tolerate(output.field<&OutputSpec::line_tensions>(
               "line_tensions", kM, "",
               "Adds the series channels line_K_tension_n, the fairlead tension of every "
               "mooring line, N."),
           kT, "(a towed job's legs are in tow_force_n)");

  b.plain("", "ice", FieldKind::kObject, kAll, "", "The ice: the floe field and its material.");
  const ObjectFields<&S::ice> ice(b, "/ice");
  ice.field<&IceSpec::concentration>(
      "concentration", kDrift, "",
      "Target area fraction of the generated ice field, [0, 1); 0 is open water.",
      {0.0, 1.0, false, true});
  ice.field<&IceSpec::thickness_m>("thickness_m", kDrift, "m", "Thickness of every floe, m.",
                                   kPositive);
  ice.field<&IceSpec::mean_floe_size_m>(
      "mean_floe_size_m", kDrift, "m", "Requested mean caliper diameter of the generated floes, m.",
      kPositive);
  ice.field<&IceSpec::field_length_m>("field_length_m", kM, "m",
                                      "Length of the ice field along the drift (x), m.", kPositive);
  ice.field<&IceSpec::field_width_m>("field_width_m", kM, "m",
                                     "Width of the ice field across the drift (y), m.", kPositive);
  ice.field<&IceSpec::density_kg_m3>("density_kg_m3", kAll, "kg/m^3", "Density of the ice, kg/m^3.",
                                     closed(100.0, 1025.0));
  ice.field<&IceSpec::tessellations>(
      "tessellations", kAll, "",
      "Voronoi tessellations of the generated field (1 plain, 2 one relaxation).", closed(1, 100));
  ice.outline<&IceSpec::floes_m>(
      "floes_m", kDrift,
      "Explicit floes replacing the generated field: convex counter-clockwise polygons "
      "of [x, y] vertices in the world frame, m.",
      limits::kMinFloeVertices, limits::kMaxFloeVertices);

  b.plain("", "water", FieldKind::kObject, kDrift, "", "The water and its drag on the floes.");
  const ObjectFields<&S::water> water(b, "/water");
  water.field<&WaterParams::current_m_s>(
      "current_m_s", kDrift, "m/s", "Current (drift) velocity [x, y], m/s.", closed(-20.0, 20.0));
  water.field<&WaterParams::density_kg_m3>("density_kg_m3", kDrift, "kg/m^3",
                                           "Density of the water, kg/m^3.", closed(500.0, 2000.0));
  water.field<&WaterParams::form_drag>("form_drag", kDrift, "",
                                       "Form drag coefficient C_f of the floes.", kNonNegative);
  water.field<&WaterParams::skin_drag>("skin_drag", kDrift, "",
                                       "Skin drag coefficient C_s of the floes.", kNonNegative);
  water.field<&WaterParams::rotational_drag>(
      "rotational_drag", kDrift, "", "Rotational drag coefficient C_r of the floes.", kNonNegative);
  b.field<&S::added_mass>("/water", "added_mass", kDrift, "",
                          "Added mass coefficient C_m of the floes.", closed(0.0, 10.0));
  water.field<&WaterParams::sheltering>(
      "sheltering", kDrift, "",
      "Sheltering of the floes' form drag by their neighbours: reconstructed S(c), or none.");
  water.field<&WaterParams::drag>("drag", kDrift, "", "false switches every water force off.");

  b.plain("", "contact", FieldKind::kObject, kAll, "", "The contact model.");
  const ObjectFields<&S::contact> contact(b, "/contact");
  contact.field<&ContactParams::elastic_modulus_pa>(
      "elastic_modulus_pa", kAll, "Pa",
      "Elastic modulus E of the contact law (a calibrated stiffness), Pa.", kPositive);
  contact.field<&ContactParams::stiffness_ratio>(
      "stiffness_ratio", kAll, "", "Ratio eta of the tangential to the normal contact stiffness.",
      kPositive);
  contact.field<&ContactParams::restitution>(
      "restitution", kAll, "", "Coefficient of restitution e, which sets the normal damping ratio.",
      {0.0, 1.0, true, false});
  contact.field<&ContactParams::friction_ice_ice>(
      "friction_ice_ice", kAll, "", "Friction coefficient between floes.", kNonNegative);
  contact.field<&ContactParams::friction_ice_structure>(
      "friction_ice_structure", kAll, "", "Friction coefficient between a floe and the structure.",
      kNonNegative);
  contact.field<&ContactParams::friction_ice_wall>(
      "friction_ice_wall", kAll, "", "Friction coefficient between a floe and a wall.",
      kNonNegative);
  contact.field<&ContactParams::pressure_cp_pa>(
      "pressure_cp_pa", kAll, "Pa", "Coefficient C_P of the pressure-area cap p = C_P A^D_P, Pa.",
      kPositive);
  contact.field<&ContactParams::pressure_dp>("pressure_dp", kAll, "",
                                             "Exponent D_P of the pressure-area cap, (-1, 0].",
                                             {-1.0, 0.0, true, false});
  contact.field<&ContactParams::pressure_cap>("pressure_cap", kAll, "",
                                              "Applies the pressure-area cap to contact forces.");
  contact.field<&ContactParams::wall_length_scale>(
      "wall_length_scale", kAll, "",
      "How the contact length scale reads a wall: as a half-space or from the centroid.");
  contact.field<&ContactParams::structure_length_scale>(
      "structure_length_scale", kAll, "",
      "How the contact length scale reads the structure: as a half-space or from the "
      "centroid.");
  contact.field<&ContactParams::damping>(
      "damping", kAll, "",
      "Normal damping law: on the overlap area's rate, or on the normal velocity.");

  b.plain("", "numerics", FieldKind::kObject, kAll, "", "The time step and the threads.");
  const ObjectFields<&S::numerics> numerics(b, "/numerics");
  numerics.field<&NumericsSpec::time_step_s>(
      "time_step_s", kAll, "s", "Fixed time step, s; null takes the automatic step.", kPositive);
  numerics.field<&NumericsSpec::time_step_factor>(
      "time_step_factor", kAll, "", "Factor of the automatic (stable) time step, (0, 1].",
      {0.0, 1.0, true, false});
  numerics.field<&NumericsSpec::force_time_step>(
      "force_time_step", kAll, "", "Accepts a time_step_s above the stability bound.");
  // false is accepted in an impact job too, so that one Numerics schema serves every
  // type (clients know it by that name).
  tolerate(numerics.field<&NumericsSpec::spatial_order>(
               "spatial_order", kDrift, "",
               "Numbers the floes in spatial order for memory locality: faster in large "
               "fields, the same physics, results that differ at the rounding level."),
           kI, "(an impact job has no generated field to order)");
  numerics.field<&NumericsSpec::threads>(
      "threads", kAll, "",
      "Threads the run may use, at least 1. Changes no result (not part of a result's "
      "identity); the service gives a job at most its --threads-per-job, and less while "
      "other jobs share the cores. With more than one, the floes are laid out in spatial "
      "order in memory (their results still those of their own numbering, bit for bit), "
      "and a step with fewer than 2,000 candidate pairs (about 1,700 floes at half "
      "cover) runs on one thread all the same (two were slower there).",
      closed(1, limits::kMaxThreads));

  b.plain("", "floater", FieldKind::kObject, kM, "", "The moored floater.");
  const ObjectFields<&S::floater> floater(b, "/floater");
  floater
      .field<&FloaterSpec::diameter_m>(
          "diameter_m", kM, "m",
          "Waterline diameter of the circular floater (a regular polygon of equal area), m.",
          kPositive)
      .alternative = "polygon_m";
  {
    FieldDef& f = floater.outline<&FloaterSpec::polygon_m>(
        "polygon_m", kM,
        "Floater outline instead of the circle: a convex counter-clockwise polygon of "
        "[x, y] vertices in the body frame, m.",
        limits::kMinFloaterVertices, limits::kMaxFloaterVertices);
    f.alternative = "diameter_m";
    f.polygon = true;
  }
  floater.field<&FloaterSpec::vertices>("vertices", kM, "",
                                        "Vertices of the polygon that draws the circular floater.",
                                        closed(8, 128));
  floater.field<&FloaterSpec::mass_kg>("mass_kg", kM, "kg", "Mass of the floater, kg.", kPositive);
  floater.field<&FloaterSpec::yaw_inertia_kg_m2>("yaw_inertia_kg_m2", kM, "kg m^2",
                                                 "Yaw moment of inertia of the floater, kg m^2.",
                                                 kPositive);
  floater.field<&FloaterSpec::initial_offset_m>(
      "initial_offset_m", kM, "m", "Start offset [x, y] from the mooring's equilibrium, m.",
      closed(-1000.0, 1000.0));
  floater.field<&FloaterSpec::drive_velocity_m_s>(
      "drive_velocity_m_s", kM, "m/s",
      "Prescribed velocity [x, y] in mooring mode \"driven\", m/s.", closed(-20.0, 20.0));
  b.plain("/floater", "drag", FieldKind::kObject, kM, "", "Water drag on the floater.");
  const ObjectFields<&S::floater, &FloaterSpec::drag> drag(b, "/floater/drag");
  drag.field<&StructureDrag::enabled>("enabled", kM, "", "Applies water drag to the floater.");
  drag.field<&StructureDrag::form_drag>("form_drag", kM, "",
                                        "Form drag coefficient C_f of the floater.", kNonNegative);
  drag.field<&StructureDrag::draft_m>("draft_m", kM, "m", "Submerged depth the drag acts on, m.",
                                      kNonNegative);
  drag.field<&StructureDrag::width_m>("width_m", kM, "m", "Width facing the flow, m.",
                                      kNonNegative);

  b.plain("", "mooring", FieldKind::kObject, kM, "", "The floater's mooring.");
  const ObjectFields<&S::mooring> mooring(b, "/mooring");
  mooring.field<&MooringSpec::mode>(
      "mode", kM, "",
      "moored: free on its lines; fixed: held still; driven: moved at "
      "floater.drive_velocity_m_s.");
  mooring.field<&MooringSpec::stiffness_scale>("stiffness_scale", kM, "",
                                               "Factor on every line's stiffness.", kPositive);
  mooring.field<&MooringSpec::damping_ratio>(
      "damping_ratio", kM, "", "Damping ratio of the mooring, [0, 1).", {0.0, 1.0, false, true});
  mooring.field<&MooringSpec::kx_n_m>(
      "kx_n_m", kM, "N/m",
      "Surge stiffness the mooring damping is computed from, N/m; null derives it.", kPositive);
  mooring.field<&MooringSpec::ky_n_m>(
      "ky_n_m", kM, "N/m",
      "Sway stiffness the mooring damping is computed from, N/m; null derives it.", kPositive);
  mooring.field<&MooringSpec::krot_nm_rad>(
      "krot_nm_rad", kM, "N m/rad",
      "Yaw stiffness the mooring damping is computed from, N m/rad; null derives it.", kPositive);
  mooring.field<&MooringSpec::out_of_range>(
      "out_of_range", kM, "",
      "A line offset beyond its curve: fail the run (error) or extrapolate the last segment.");
  {
    FieldDef& f = b.plain("/mooring", "lines", FieldKind::kObjectArray, kM, "",
                          "Explicit mooring lines instead of the catenary spread, each with "
                          "its tension-offset curve.");
    f.min_items = 1;
    f.max_items = limits::kMaxMooringLines;
    f.alternative = "catenary";
    f.omitted_when_empty = true;
    f.access = {lines_json, lines_from_json};
  }
  b.line<&MooringLineSpec::fairlead_m>(
       "fairlead_m", "m",
       "Fairlead [x, y] in the body frame, relative to the floater's centroid, m.")
      .required = true;
  b.line<&MooringLineSpec::anchor_m>(
       "anchor_m", "m",
       "Anchor [x, y] in the world frame (the floater's reference centroid at 0, 0), m.")
      .required = true;
  {
    FieldDef& f = b.line<&MooringLineSpec::curve>(
        "curve", "m, N",
        "Tension-offset curve: [offset_m, tension_n] pairs, offsets "
        "strictly increasing, tensions non-decreasing.");
    f.min_items = 2;
    f.max_items = limits::kMaxCurvePoints;
    f.required = true;
    f.x_increasing_message = "offsets must be strictly increasing";
    f.y_nondecreasing_message = "tensions must not decrease with offset";
  }
  b.line<&MooringLineSpec::mbl_n>(
      "mbl_n", "N",
      "Minimum breaking load of the line, N; absent or null: no safety factor is reported.",
      kPositive);
  b.plain("/mooring", "catenary", FieldKind::kObject, kM, "",
          "A spread of identical catenary lines at equal headings.")
      .alternative = "lines";
  const ObjectFields<&S::mooring, &MooringSpec::catenary> catenary(b, "/mooring/catenary");
  catenary.field<&CatenarySpec::count>("count", kM, "", "Number of lines.", closed(3, 64));
  catenary.field<&CatenarySpec::water_depth_m>("water_depth_m", kM, "m",
                                               "Fairlead height above the seabed, m.", kPositive);
  {
    FieldDef& f = catenary.field<&CatenarySpec::length_m>(
        "length_m", kM, "m", "Unstretched length of each line, m.", kPositive);
    f.compare_to = "water_depth_m";
    f.compare_strict = true;
    f.compare_note = "(the line must reach the seabed)";
  }
  catenary.field<&CatenarySpec::ea_n>("ea_n", kM, "N", "Axial rigidity EA of each line, N.",
                                      kPositive);
  catenary.field<&CatenarySpec::wet_weight_n_m>("wet_weight_n_m", kM, "N/m",
                                                "Weight in water per length, N/m.", kPositive);
  catenary.field<&CatenarySpec::pretension_n>(
      "pretension_n", kM, "N", "Horizontal tension of each line at zero offset, N.", kPositive);
  catenary.field<&CatenarySpec::first_heading_deg>("first_heading_deg", kM, "deg",
                                                   "Heading of the first line, degrees from +x.",
                                                   closed(-360.0, 360.0));
  catenary.field<&CatenarySpec::seabed_friction>(
      "seabed_friction", kM, "", "Seabed friction coefficient C_B of the grounded line.",
      kNonNegative);
  catenary.field<&CatenarySpec::mbl_n>(
      "mbl_n", kM, "N",
      "Minimum breaking load of each line, N; null: no safety factor is reported.", kPositive);

  b.plain("", "layout", FieldKind::kObject, kM, "", "Where the ice starts and leaves.");
  const ObjectFields<&S::layout> layout(b, "/layout");
  layout.field<&LayoutSpec::upstream_gap_m>(
      "upstream_gap_m", kM, "m",
      "Gap between the ice field's downstream edge and the floater's upstream side, m.",
      kNonNegative);
  layout.field<&LayoutSpec::outflow_distance_m>("outflow_distance_m", kM, "m",
                                                "Floes this far past the floater leave the run, m.",
                                                kPositive);

  b.plain("", "tow", FieldKind::kObject, kT, "", "The towed iceberg and its basin.");
  const ObjectFields<&S::tow> tow(b, "/tow");
  {
    FieldDef& f = tow.field<&TowSpec::speed_schedule>(
        "speed_schedule", kT, "s, m/s",
        "Carriage speed: piecewise linear [time_s, speed_m_s] pairs, times strictly "
        "increasing, held after the last.",
        closed(-1e7, 1e7));
    f.min_items = 1;
    f.max_items = limits::kMaxSpeedSchedulePoints;
    f.x_increasing_message = "times must be strictly increasing";
  }
  tow.field<&TowSpec::line_stiffness_n_m>("line_stiffness_n_m", kT, "N/m",
                                          "Axial stiffness of each tow leg, N/m.", kPositive);
  tow.field<&TowSpec::line_length_m>("line_length_m", kT, "m",
                                     "Unstretched length of each tow leg, m.", kPositive);
  tow.field<&TowSpec::leg_angle_deg>("leg_angle_deg", kT, "deg",
                                     "Angle of each leg from the lateral (y) axis, degrees.",
                                     {0.0, 90.0, true, false});
  tow.field<&TowSpec::iceberg_diameter_m>("iceberg_diameter_m", kT, "m",
                                          "Waterline diameter of the iceberg, m.", kPositive);
  tow.field<&TowSpec::iceberg_thickness_m>(
      "iceberg_thickness_m", kT, "m", "Draft of the iceberg for drag and contact, m.", kPositive);
  tow.field<&TowSpec::iceberg_density_kg_m3>("iceberg_density_kg_m3", kT, "kg/m^3",
                                             "Density of the iceberg, kg/m^3.", kPositive);
  tow.field<&TowSpec::form_drag>("form_drag", kT, "", "Form drag coefficient C_f of the iceberg.",
                                 kNonNegative);
  {
    FieldDef& f = tow.field<&TowSpec::basin_width_m>(
        "basin_width_m", kT, "m", "Width of the basin between its walls, m.", kPositive);
    f.compare_to = "iceberg_diameter_m";
    f.compare_strict = true;
  }
  tow.field<&TowSpec::basin_length_m>("basin_length_m", kT, "m", "Length of the basin, m.",
                                      kPositive);

  b.plain("", "impact", FieldKind::kObject, kI, "", "The isolated floe impacts.");
  const ObjectFields<&S::impact> impact(b, "/impact");
  impact.field<&ImpactSpec::count>("count", kI, "", "Number of impacts.", closed(1, 100000));
  impact.field<&ImpactSpec::orientation>(
      "orientation", kI, "",
      "How a floe meets the wall: at a random heading, longest edge flat against it, or "
      "either with equal odds.");
  // The ranges an impact is drawn from.
  impact.range<&ImpactSpec::min_energy_gj, &ImpactSpec::max_energy_gj>(
      kI, "GJ", kPositive,
      {"min_energy_gj", "Lower end of the kinetic energy range (drawn log-uniformly), GJ."},
      {"max_energy_gj", "Upper end of the kinetic energy range, GJ."});
  impact.range<&ImpactSpec::min_size_m, &ImpactSpec::max_size_m>(
      kI, "m", kPositive, {"min_size_m", "Smallest floe mean caliper diameter, m."},
      {"max_size_m", "Largest floe mean caliper diameter, m."});
  impact.range<&ImpactSpec::min_thickness_m, &ImpactSpec::max_thickness_m>(
      kI, "m", kPositive,
      {"min_thickness_m", "Lower end of the floe thickness range (drawn log-uniformly), m."},
      {"max_thickness_m", "Upper end of the floe thickness range, m."});
  impact.range<&ImpactSpec::min_speed_m_s, &ImpactSpec::max_speed_m_s>(
      kI, "m/s", kPositive,
      {"min_speed_m_s", "Lower end of the impact speed range (drawn log-uniformly), m/s."},
      {"max_speed_m_s", "Upper end of the impact speed range, m/s."});
  impact.field<&ImpactSpec::start_gap_fraction>(
      "start_gap_fraction", kI, "",
      "Start gap between floe and wall as a fraction of the floe's size, [0, 0.1].",
      closed(0.0, 0.1));
  impact.field<&ImpactSpec::drive>(
      "drive", kI, "",
      "How a floe is driven: in free flight without water, or held at its speed by a "
      "current of that speed that keeps pushing through the contact.");
  return b.take();
}

// The fields of a mooring line, in table order.
const std::vector<const FieldDef*>& line_fields() {
  static const std::vector<const FieldDef*> fields = [] {
    std::vector<const FieldDef*> out;
    for (const FieldDef& f : scenario_fields()) {
      if (f.access.get_at != nullptr) out.push_back(&f);
    }
    return out;
  }();
  return fields;
}

json lines_json(const Scenario& s) {
  json lines = json::array();
  for (std::size_t k = 0; k < s.mooring.lines.size(); ++k) {
    json line = json::object();
    for (const FieldDef* f : line_fields()) line[f->name] = f->access.get_at(s, k);
    lines.push_back(std::move(line));
  }
  return lines;
}

void lines_from_json(Scenario& s, const json& v) {
  s.mooring.lines.assign(v.size(), {});
  for (std::size_t k = 0; k < v.size(); ++k) {
    for (const FieldDef* f : line_fields()) {
      if (v[k].contains(f->name)) f->access.set_at(s, k, v[k][f->name]);
    }
  }
}

}  // namespace

const std::vector<FieldDef>& scenario_fields() {
  static const std::vector<FieldDef> table = build_table();
  return table;
}

const FieldDef* find_field(const std::string& pointer) {
  static const std::map<std::string, const FieldDef*> index = [] {
    std::map<std::string, const FieldDef*> m;
    for (const FieldDef& f : scenario_fields()) m.emplace(f.pointer(), &f);
    return m;
  }();
  const auto it = index.find(pointer);
  return it == index.end() ? nullptr : it->second;
}

const std::vector<EnumValue>& scenario_type_values() {
  return enum_values<ScenarioType>();
}

const std::vector<ScenarioType>& scenario_types() {
  static const std::vector<ScenarioType> types = [] {
    std::vector<ScenarioType> out;
    for (const Named<ScenarioType>& t : names<ScenarioType>()) out.push_back(t.value);
    return out;
  }();
  return types;
}

std::optional<json> field_default_in_preset(const FieldDef& field, const std::string& preset) {
  const std::string pointer = field.pointer();
  if (pointer.find("/*") != std::string::npos) return std::nullopt;
  const json* doc = find_preset(preset);
  if (doc == nullptr) return std::nullopt;
  const char* type_key = scenario_type_field().name;
  const ParsedScenario p =
      parse_scenario({{type_key, (*doc)[type_key]}, {scenario_preset_field().name, preset}});
  if (!p.ok() || !field.applies_to(p.scenario.type)) return std::nullopt;
  const json::json_pointer at(pointer);
  if (!p.resolved.contains(at)) return std::nullopt;
  return p.resolved.at(at);
}

std::string describe_bounds(const Bounds& b) {
  const auto fmt = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  if (!b.has_lo() && !b.has_hi()) return "must be a finite number";
  if (!b.has_hi()) return std::string("must be ") + (b.lo_open ? "> " : ">= ") + fmt(b.lo);
  if (!b.has_lo()) return std::string("must be ") + (b.hi_open ? "< " : "<= ") + fmt(b.hi);
  return "must be in " + std::string(b.lo_open ? "(" : "[") + fmt(b.lo) + ", " + fmt(b.hi) +
         (b.hi_open ? ")" : "]");
}

const FieldDef& scenario_type_field() {
  return *find_field("/type");
}

const FieldDef& scenario_preset_field() {
  return *find_field("/preset");
}

std::optional<json> field_default(const FieldDef& field, ScenarioType type) {
  if (!field.applies_to(type)) return std::nullopt;
  const std::string pointer = field.pointer();
  if (pointer.find("/*") != std::string::npos) return std::nullopt;
  // The resolved document of each type's reference preset, made once.
  static const std::map<ScenarioType, json> resolved = [] {
    std::map<ScenarioType, json> m;
    for (const EnumValue& t : scenario_type_values()) {
      m[static_cast<ScenarioType>(t.value)] = parse_scenario({{"type", t.name}}).resolved;
    }
    return m;
  }();
  const json& doc = resolved.at(type);
  const json::json_pointer at(pointer);
  if (!doc.contains(at)) return std::nullopt;
  return doc.at(at);
}

}  // namespace icedem::api
