// The scenario field table (api/scenario_fields.h) walked: every preset is complete and
// valid, reading the writer's output gives the same scenario for random valid values of
// every field, every field is in the resolved document, and every range refuses the
// values just outside it at that field's path.
#include "api/scenario_fields.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "api/presets.h"
#include "api/scenario_json.h"

namespace icedem::api {
namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string dump_errors(const ParsedScenario& p) {
  std::string s;
  for (const auto& e : p.errors) s += e.path + ": " + e.message + "\n";
  return s;
}

bool has_error_at(const ParsedScenario& p, const std::string& path) {
  return std::any_of(p.errors.begin(), p.errors.end(),
                     [&](const FieldError& e) { return e.path == path; });
}

bool is_element_field(const FieldDef& f) {
  return std::string(f.object).find("/*") != std::string::npos;
}

ScenarioType type_named(const std::string& name) {
  for (const EnumValue& t : scenario_type_values()) {
    if (name == t.name) return static_cast<ScenarioType>(t.value);
  }
  ADD_FAILURE() << "no type " << name;
  return ScenarioType::kMoored;
}

// Whether the resolved document of a scenario of this type, with nothing explicit
// (no floes, no polygon, no lines), has the field.
bool in_default_document(const FieldDef& f, ScenarioType type) {
  if (!f.applies_to(type) || is_element_field(f) || f.omitted_when_empty) return false;
  // The object of an omitted alternative, and the fields inside it.
  for (std::string object = f.object; !object.empty();
       object = object.substr(0, object.rfind('/'))) {
    const FieldDef* parent = find_field(object);
    if (parent == nullptr || !parent->applies_to(type) || parent->omitted_when_empty) return false;
  }
  return true;
}

// A request of `type` with `value` at the pointer.
json request_with(ScenarioType type, const std::string& pointer, const json& value) {
  json r = {{scenario_type_field().name, scenario_type_name(type)}};
  r[json::json_pointer(pointer)] = value;
  return r;
}

// Scenario equality as the table sees it: every member bound to an entry.
void expect_same_members(const Scenario& a, const Scenario& b, const std::string& context) {
  for (const FieldDef& f : scenario_fields()) {
    if (f.access.get == nullptr || !f.applies_to(a.type)) continue;
    EXPECT_EQ(f.access.get(a), f.access.get(b)) << f.pointer() << " (" << context << ")";
  }
}

void expect_round_trip(const ParsedScenario& p, const std::string& context) {
  ASSERT_TRUE(p.ok()) << context << "\n" << dump_errors(p);
  const ParsedScenario again = parse_scenario(scenario_to_json(p.scenario));
  ASSERT_TRUE(again.ok()) << context << "\n" << dump_errors(again);
  expect_same_members(p.scenario, again.scenario, context);
  EXPECT_EQ(again.resolved, p.resolved) << context;
}

TEST(ScenarioFields, TableIsWellFormed) {
  std::set<std::string> pointers;
  for (const FieldDef& f : scenario_fields()) {
    const std::string at = f.pointer();
    EXPECT_TRUE(pointers.insert(at).second) << "twice: " << at;
    EXPECT_EQ(find_field(at), &f) << at;
    EXPECT_NE(std::string(f.description), "") << at;
    EXPECT_EQ(std::string(f.description).back(), '.') << at << ": one sentence";
    EXPECT_NE(f.types, 0u) << at;
    // Parents come first, and a field belongs to no type its object does not.
    if (std::string(f.object).empty()) continue;
    std::string parent = f.object;
    if (is_element_field(f)) parent = parent.substr(0, parent.size() - 2);
    const FieldDef* p = find_field(parent);
    ASSERT_NE(p, nullptr) << at;
    EXPECT_TRUE(pointers.count(parent)) << at << " before its object";
    EXPECT_EQ(f.types & ~p->types, 0u) << at;
    const bool bound = is_element_field(f) ? f.access.get_at != nullptr : f.access.get != nullptr;
    const bool container = f.kind == FieldKind::kObject;
    EXPECT_TRUE(bound != container) << at << ": a value is bound to a member, an object not";
    if (f.kind == FieldKind::kEnum) {
      EXPECT_GE(f.enum_values.size(), 2u) << at;
    }
    if (f.alternative != nullptr) {
      const FieldDef* alt = find_field(std::string(f.object) + "/" + f.alternative);
      ASSERT_NE(alt, nullptr) << at;
      ASSERT_NE(alt->alternative, nullptr) << at;
      EXPECT_EQ(std::string(alt->alternative), f.name) << at << ": alternatives name each other";
    }
    if (f.compare_to != nullptr) {
      EXPECT_NE(find_field(std::string(f.object) + "/" + f.compare_to), nullptr) << at;
    }
  }
}

// The ranges an impact is drawn from: an upper end below its lower end is refused at
// the upper end, worded with the lower end's name; equal ends are a valid range.
TEST(ScenarioFields, ImpactRangesRefuseAnUpperEndBelowTheLowerOne) {
  for (const std::string quantity : {"energy_gj", "size_m", "thickness_m", "speed_m_s"}) {
    const std::string lo = "min_" + quantity, hi = "max_" + quantity;
    json request = {{"type", "impact"}, {"impact", {{lo, 1.0}, {hi, 0.5}}}};
    const ParsedScenario below = parse_scenario(request);
    ASSERT_EQ(below.errors.size(), 1u) << hi << "\n" << dump_errors(below);
    EXPECT_EQ(below.errors[0].path, "/impact/" + hi);
    EXPECT_EQ(below.errors[0].message, "must be >= " + lo);
    request["impact"][hi] = 1.0;
    const ParsedScenario equal = parse_scenario(request);
    EXPECT_TRUE(equal.ok()) << hi << "\n" << dump_errors(equal);
  }
}

// scenario_types() lists the "type" entry's values, each once, in its order.
TEST(ScenarioFields, ScenarioTypesAreTheTypeEntrysValues) {
  EXPECT_EQ(scenario_types(),
            (std::vector<ScenarioType>{ScenarioType::kMoored, ScenarioType::kTowed,
                                       ScenarioType::kImpact}));
  ASSERT_EQ(scenario_type_values().size(), 3u);
  EXPECT_STREQ(scenario_type_values()[0].name, "moored");
  EXPECT_STREQ(scenario_type_values()[1].name, "towed");
  EXPECT_STREQ(scenario_type_values()[2].name, "impact");
}

// Each preset file is a complete scenario of its type: every field the type has is
// given (none left to the engine's in-class values), and it is valid.
TEST(ScenarioFields, EveryPresetIsCompleteAndValid) {
  ASSERT_FALSE(preset_list().empty());
  std::set<ScenarioType> referenced;
  for (const PresetInfo& info : preset_list()) {
    const json* doc = find_preset(info.name);
    ASSERT_NE(doc, nullptr) << info.name;
    const ScenarioType type = type_named(info.type);
    if (default_preset_for(info.type) == info.name) referenced.insert(type);
    for (const FieldDef& f : scenario_fields()) {
      if (!in_default_document(f, type) || &f == &scenario_preset_field()) continue;
      EXPECT_TRUE(doc->contains(json::json_pointer(f.pointer())))
          << "presets/" << info.name << ".json lacks " << f.pointer();
    }
    const ParsedScenario p = parse_scenario(*doc);
    ASSERT_TRUE(p.ok()) << info.name << "\n" << dump_errors(p);
    // The file itself, resolved over nothing but itself, is the preset.
    const ParsedScenario named = parse_scenario(
        {{scenario_type_field().name, info.type}, {scenario_preset_field().name, info.name}});
    ASSERT_TRUE(named.ok()) << dump_errors(named);
    expect_same_members(p.scenario, named.scenario, info.name);
    expect_round_trip(named, info.name);
  }
  EXPECT_EQ(referenced.size(), scenario_types().size()) << "a type without a reference preset";
}

TEST(ScenarioFields, EveryFieldIsInTheResolvedDocumentWithItsDefault) {
  for (const ScenarioType type : scenario_types()) {
    const ParsedScenario p =
        parse_scenario({{scenario_type_field().name, scenario_type_name(type)}});
    ASSERT_TRUE(p.ok()) << dump_errors(p);
    for (const FieldDef& f : scenario_fields()) {
      const json::json_pointer at(f.pointer());
      if (in_default_document(f, type)) {
        ASSERT_TRUE(p.resolved.contains(at)) << f.pointer() << " in " << scenario_type_name(type);
        const std::optional<json> d = field_default(f, type);
        ASSERT_TRUE(d.has_value()) << f.pointer();
        EXPECT_EQ(*d, p.resolved.at(at)) << f.pointer();
        if (f.access.get != nullptr) {
          EXPECT_EQ(f.access.get(p.scenario), *d) << f.pointer();
        }
      } else {
        EXPECT_FALSE(field_default(f, type).has_value()) << f.pointer();
        if (!is_element_field(f)) {
          EXPECT_FALSE(p.resolved.contains(at))
              << f.pointer() << " in " << scenario_type_name(type);
        }
      }
    }
  }
}

// A random value of a number field: within its bounds, log-spread when they are wide.
double random_number(const FieldDef& f, std::mt19937_64& rng) {
  const Bounds& b = f.bounds;
  double lo = b.has_lo() ? b.lo : -1e3;
  double hi = b.has_hi() ? b.hi : (lo > 0 ? lo * 1e3 : lo + 1e3);
  if (b.has_lo() && !b.has_hi() && lo == 0.0) hi = 1e4;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double v = lo + (hi - lo) * u(rng);
  if (b.lo_open && v <= lo) v = std::nextafter(lo, hi);
  if (b.hi_open && v >= hi) v = std::nextafter(hi, lo);
  return v;
}

// Valid random values for the fields of a type that the cross-field rules do not tie
// (a tied pair is drawn ordered: the compared field above its sibling).
json random_value(const FieldDef& f, const Scenario& base, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  switch (f.kind) {
    case FieldKind::kNumber:
    case FieldKind::kOptionalNumber:
      return random_number(f, rng);
    case FieldKind::kInteger: {
      std::uniform_int_distribution<int> d(static_cast<int>(f.bounds.lo),
                                           static_cast<int>(f.bounds.hi));
      return d(rng);
    }
    case FieldKind::kSeed:
      return static_cast<uint64_t>(rng());
    case FieldKind::kBool:
      return u(rng) < 0.5;
    case FieldKind::kEnum:
      return f
          .enum_values[static_cast<std::size_t>(u(rng) * 0.999 *
                                                static_cast<double>(f.enum_values.size()))]
          .name;
    case FieldKind::kVec2: {
      const double lo = f.bounds.has_lo() ? f.bounds.lo : -100.0;
      const double hi = f.bounds.has_hi() ? f.bounds.hi : 100.0;
      return json::array({lo + (hi - lo) * u(rng), lo + (hi - lo) * u(rng)});
    }
    case FieldKind::kPoints: {
      // An increasing schedule (times from 0), or a square polygon.
      if (f.polygon) {
        const double h = 1.0 + 20.0 * u(rng);
        return json::array({json::array({-h, -h}), json::array({h, -h}), json::array({h, h}),
                            json::array({-h, h})});
      }
      json pts = json::array();
      double x = 0.0;
      const std::size_t n = f.min_items + static_cast<std::size_t>(u(rng) * 4);
      for (std::size_t k = 0; k < n; ++k) {
        pts.push_back(json::array({x, 2.0 * u(rng)}));
        x += 1.0 + 100.0 * u(rng);
      }
      return pts;
    }
    default:
      break;
  }
  (void)base;
  return nullptr;
}

TEST(ScenarioFields, RandomValidValuesOfEveryFieldReadBackFromTheWriter) {
  std::mt19937_64 rng(20261220);
  int checked = 0;
  for (const ScenarioType type : scenario_types()) {
    const ParsedScenario base =
        parse_scenario({{scenario_type_field().name, scenario_type_name(type)}});
    ASSERT_TRUE(base.ok());
    for (const FieldDef& f : scenario_fields()) {
      if (!f.applies_to(type) || is_element_field(f) || f.kind == FieldKind::kObject ||
          f.kind == FieldKind::kObjectArray || f.kind == FieldKind::kPolygons ||
          f.kind == FieldKind::kString || &f == &scenario_type_field()) {
        continue;
      }
      for (int draw = 0; draw < 8; ++draw) {
        json value = random_value(f, base.scenario, rng);
        if (f.kind == FieldKind::kOptionalNumber && draw == 0) value = nullptr;
        json req = request_with(type, f.pointer(), value);
        // Keep the cross-field rules: a compared pair is set both, in order.
        for (const FieldDef& g : scenario_fields()) {
          if (g.compare_to == nullptr || !g.applies_to(type) || g.object != std::string(f.object))
            continue;
          const std::string other = std::string(g.object) + "/" + g.compare_to;
          if (&g == &f) {
            req[json::json_pointer(other)] = value.get<double>() * 0.5;
          } else if (other == f.pointer()) {
            req[json::json_pointer(g.pointer())] = value.get<double>() * 2.0;
          }
        }
        const ParsedScenario p = parse_scenario(req);
        const std::string context = req.dump();
        ASSERT_TRUE(p.ok()) << context << "\n" << dump_errors(p);
        EXPECT_EQ(f.access.get(p.scenario), value) << context;
        EXPECT_EQ(p.resolved.at(json::json_pointer(f.pointer())), value) << context;
        expect_round_trip(p, context);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(ScenarioFields, StructuredFieldsReadBackFromTheWriter) {
  const FieldDef& lines = *find_field("/mooring/lines");
  const FieldDef* floes_field = nullptr;
  for (const FieldDef& f : scenario_fields()) {
    if (f.kind == FieldKind::kPolygons) floes_field = &f;
  }
  ASSERT_NE(floes_field, nullptr);
  const FieldDef& floes = *floes_field;
  json line = json::object();
  for (const FieldDef& f : scenario_fields()) {
    if (std::string(f.object) != lines.pointer() + "/*") continue;
    if (f.kind == FieldKind::kVec2) line[f.name] = json::array({35.0, -2.5});
    if (f.kind == FieldKind::kPoints)
      line[f.name] = json::array({json::array({0.0, 0.0}), json::array({10.0, 1e6})});
    if (f.kind == FieldKind::kOptionalNumber) line[f.name] = 5e6;
  }
  const ParsedScenario with_lines = parse_scenario(
      request_with(ScenarioType::kMoored, lines.pointer(), json::array({line, line})));
  expect_round_trip(with_lines, "lines");
  EXPECT_EQ(with_lines.scenario.mooring.lines.size(), 2u);
  EXPECT_EQ(with_lines.resolved.at(json::json_pointer(lines.pointer())), json::array({line, line}));
  // The alternative (the catenary spread) is dropped.
  EXPECT_FALSE(with_lines.resolved.contains(
      json::json_pointer(std::string(lines.object) + "/" + lines.alternative)));

  // Two 20 m floes well inside the moored field (upstream of the floater, x < 0).
  const json square = [](double x0) {
    return json::array({json::array({x0, -20.0}), json::array({x0 + 20.0, -20.0}),
                        json::array({x0 + 20.0, 0.0}), json::array({x0, 0.0})});
  }(-200.0);
  json second = square;
  for (auto& p : second) p[0] = p[0].get<double>() - 100.0;
  const ParsedScenario with_floes = parse_scenario(
      request_with(ScenarioType::kMoored, floes.pointer(), json::array({square, second})));
  expect_round_trip(with_floes, "floes");
  EXPECT_EQ(with_floes.scenario.ice.floes_m.size(), 2u);
}

// A value just outside each bound is refused at the field's path (a coordinate at its
// index), and the bound itself, when closed, is taken.
TEST(ScenarioFields, RangesRefuseJustOutsideValuesAtTheFieldsPath) {
  int checked = 0;
  for (const ScenarioType type : scenario_types()) {
    for (const FieldDef& f : scenario_fields()) {
      if (!f.applies_to(type) || is_element_field(f)) continue;
      const bool scalar = f.kind == FieldKind::kNumber || f.kind == FieldKind::kOptionalNumber ||
                          f.kind == FieldKind::kInteger;
      const bool pairs = f.kind == FieldKind::kPoints || f.kind == FieldKind::kPolygons;
      if (!scalar && f.kind != FieldKind::kVec2 && !pairs) continue;
      const double step = f.kind == FieldKind::kInteger ? 1.0 : 0.0;
      struct Probe {
        double value;
        bool inside;
      };
      std::vector<Probe> probes;
      if (f.bounds.has_lo()) {
        const double out = f.bounds.lo_open ? f.bounds.lo
                           : step > 0       ? f.bounds.lo - step
                                            : std::nextafter(f.bounds.lo, -kInf);
        probes.push_back({out, false});
        if (!f.bounds.lo_open) probes.push_back({f.bounds.lo, true});
      }
      if (f.bounds.has_hi()) {
        const double out = f.bounds.hi_open ? f.bounds.hi
                           : step > 0       ? f.bounds.hi + step
                                            : std::nextafter(f.bounds.hi, kInf);
        probes.push_back({out, false});
        if (!f.bounds.hi_open) probes.push_back({f.bounds.hi, true});
      }
      for (const Probe& probe : probes) {
        for (const std::string& coord :
             f.kind == FieldKind::kVec2       ? std::vector<std::string>{"/0", "/1"}
             : f.kind == FieldKind::kPoints   ? std::vector<std::string>{"/0/1"}
             : f.kind == FieldKind::kPolygons ? std::vector<std::string>{"/0/0/1"}
                                              : std::vector<std::string>{""}) {
          json value = probe.value;
          if (f.kind == FieldKind::kVec2) {
            value = json::array({0.0, 0.0});
            value[coord == "/0" ? 0 : 1] = probe.value;
          } else if (pairs) {
            // A square (the polygon rules want a ring) with its first y at the probe.
            json ring = json::array({json::array({0.0, 0.0}), json::array({1.0, 0.0}),
                                     json::array({1.0, 1.0}), json::array({0.0, 1.0})});
            ring[0][1] = probe.value;
            value = f.kind == FieldKind::kPolygons ? json::array({ring}) : ring;
          }
          const ParsedScenario p = parse_scenario(request_with(type, f.pointer(), value));
          const std::string path = f.pointer() + coord;
          if (probe.inside) {
            // Only a cross-field rule may object to a bound value (basin_width_m at
            // its bound is below iceberg_diameter_m): never the field's own range.
            for (const FieldError& e : p.errors) {
              EXPECT_TRUE(e.path != path || f.compare_to != nullptr)
                  << path << " = " << probe.value << ": " << e.message;
            }
          } else {
            EXPECT_TRUE(has_error_at(p, path)) << path << " = " << probe.value << "\n"
                                               << dump_errors(p);
            // Worded as the table's range (an integer names its whole bounds).
            const std::string words =
                f.kind == FieldKind::kInteger
                    ? "must be an integer in [" + std::to_string(static_cast<int>(f.bounds.lo)) +
                          ", " + std::to_string(static_cast<int>(f.bounds.hi)) + "]"
                    : describe_bounds(f.bounds);
            EXPECT_TRUE(std::any_of(
                p.errors.begin(), p.errors.end(),
                [&](const FieldError& e) { return e.path == path && e.message == words; }))
                << path << ": expected \"" << words << "\"\n"
                << dump_errors(p);
          }
          ++checked;
        }
      }
      // And a value of the wrong type, at the same path.
      const ParsedScenario wrong = parse_scenario(request_with(type, f.pointer(), "x"));
      EXPECT_TRUE(has_error_at(wrong, f.pointer())) << f.pointer();
    }
  }
  EXPECT_GT(checked, 150);
}

TEST(ScenarioFields, BoundsAreWordedWithTheirEnds) {
  EXPECT_EQ(describe_bounds({0.0, 1.0, false, true}), "must be in [0, 1)");
  EXPECT_EQ(describe_bounds({-1.0, 0.0, true, false}), "must be in (-1, 0]");
  EXPECT_EQ(describe_bounds({0.0, kInf, true, false}), "must be > 0");
  EXPECT_EQ(describe_bounds({0.0, kInf, false, false}), "must be >= 0");
  EXPECT_EQ(describe_bounds({-kInf, 5.0, false, true}), "must be < 5");
  EXPECT_EQ(describe_bounds({}), "must be a finite number");
  EXPECT_EQ(describe_bounds({-1e7, 1e7}), "must be in [-1e+07, 1e+07]");
}

TEST(ScenarioFields, DefaultsOfANamedPresetAreItsOwnValues) {
  for (const PresetInfo& info : preset_list()) {
    const json* doc = find_preset(info.name);
    ASSERT_NE(doc, nullptr);
    for (const FieldDef& f : scenario_fields()) {
      const json::json_pointer at(f.pointer());
      if (f.access.get == nullptr || !doc->contains(at) || f.kind == FieldKind::kObject) continue;
      const std::optional<json> d = field_default_in_preset(f, info.name);
      ASSERT_TRUE(d.has_value()) << info.name << " " << f.pointer();
      // The file's number, as the resolved document writes it (3000 -> 3000.0).
      EXPECT_EQ(*d, doc->at(at)) << info.name << " " << f.pointer();
    }
  }
  EXPECT_FALSE(field_default_in_preset(scenario_fields().front(), "no_such_preset").has_value());
}

// A field a type does not have is an unknown field of that type's request.
TEST(ScenarioFields, FieldsOfOtherTypesAreRefused) {
  for (const ScenarioType type : scenario_types()) {
    for (const FieldDef& f : scenario_fields()) {
      if (f.applies_to(type) || is_element_field(f) || (f.tolerated & type_bit(type)) != 0)
        continue;
      // Inside an object the type has (a whole object of another type is refused by name).
      const FieldDef* parent = find_field(f.object);
      if (parent != nullptr && !parent->applies_to(type)) continue;
      const ParsedScenario p = parse_scenario(request_with(type, f.pointer(), 1));
      EXPECT_TRUE(has_error_at(p, f.pointer()))
          << f.pointer() << " in " << scenario_type_name(type) << "\n"
          << dump_errors(p);
    }
  }
}

TEST(ScenarioFields, EveryEnumValueIsReadAndWrittenByItsName) {
  for (const ScenarioType type : scenario_types()) {
    for (const FieldDef& f : scenario_fields()) {
      if (f.kind != FieldKind::kEnum || !f.applies_to(type) || &f == &scenario_type_field())
        continue;
      for (const EnumValue& v : f.enum_values) {
        const ParsedScenario p = parse_scenario(request_with(type, f.pointer(), v.name));
        ASSERT_TRUE(p.ok()) << f.pointer() << " = " << v.name << "\n" << dump_errors(p);
        EXPECT_EQ(p.resolved.at(json::json_pointer(f.pointer())), v.name);
      }
      const ParsedScenario bad = parse_scenario(request_with(type, f.pointer(), "no_such_value"));
      ASSERT_TRUE(has_error_at(bad, f.pointer()));
    }
  }
}

}  // namespace
}  // namespace icedem::api
