// Validation, resolution and the resolved document of scenarios (api/scenario_json.h).
#include "api/scenario_json.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "api/presets.h"

namespace icedem::api {
namespace {

using nlohmann::json;

bool has_error(const ParsedScenario& p, const std::string& path, const std::string& words = "") {
  return std::any_of(p.errors.begin(), p.errors.end(), [&](const FieldError& e) {
    return e.path == path && e.message.find(words) != std::string::npos;
  });
}

std::string dump_errors(const ParsedScenario& p) {
  std::string s;
  for (const auto& e : p.errors) s += e.path + ": " + e.message + "\n";
  return s;
}

TEST(ScenarioJson, TypeAloneResolvesToTheReferenceCase) {
  const ParsedScenario p = parse_scenario({{"type", "moored"}});
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.preset, "kulluk");
  EXPECT_EQ(p.scenario.floater.diameter_m, 70.0);
  EXPECT_EQ(p.scenario.floater.mass_kg, 2.8e7);
  EXPECT_EQ(p.scenario.mooring.catenary.count, 12);
  EXPECT_EQ(p.scenario.water.current_m_s.x, 0.5);
  EXPECT_EQ(p.scenario.contact.elastic_modulus_pa, 1e6);
  EXPECT_EQ(*p.scenario.mooring.kx_n_m, 3.13e6);
  // The resolved document is complete: every default filled in.
  for (const char* key : {"seed", "duration_s", "output", "ice", "water", "contact", "floater",
                          "mooring", "numerics", "layout"}) {
    EXPECT_TRUE(p.resolved.contains(key)) << key;
  }
  EXPECT_EQ(p.resolved["ice"]["field_length_m"], 1560.0);
  EXPECT_FALSE(p.resolved.contains("tow"));
}

TEST(ScenarioJson, RequestOverridesPresetOverridesType) {
  const ParsedScenario p = parse_scenario(
      {{"type", "towed"}, {"preset", "hsva"}, {"ice", {{"concentration", 0.4}}},
       {"tow", {{"line_length_m", 300}}}});
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.ice.concentration, 0.4);        // request
  EXPECT_EQ(p.scenario.ice.thickness_m, 1.16);         // preset hsva
  EXPECT_EQ(p.scenario.tow.line_length_m, 300.0);      // request, inside a preset object
  EXPECT_EQ(p.scenario.tow.line_stiffness_n_m, 4.78e6);  // preset, beside it
  EXPECT_EQ(p.scenario.water.current_m_s.x, 0.0);      // HSVA: no current
}

TEST(ScenarioJson, EveryInvalidFieldIsReportedWithItsPath) {
  const ParsedScenario p = parse_scenario(json::parse(R"({
    "type": "moored",
    "duration_s": -5,
    "ice": {"concentration": 1.5, "thicknes_m": 1.0, "tessellations": 0},
    "water": {"current_m_s": [0.5]},
    "floater": {"mass_kg": "heavy"},
    "mooring": {"mode": "anchored", "lines": [{"fairlead_m": [1, 0], "anchor_m": [500, 0],
                 "curve": [[0, 1e6], [-1, 2e6]]}]},
    "tow": {}
  })"));
  ASSERT_FALSE(p.ok());
  EXPECT_TRUE(has_error(p, "/duration_s", "must be in (0")) << dump_errors(p);
  EXPECT_TRUE(has_error(p, "/ice/concentration", "must be in [0, 1)")) << dump_errors(p);
  EXPECT_TRUE(has_error(p, "/ice/thicknes_m", "unknown field")) << dump_errors(p);
  EXPECT_TRUE(has_error(p, "/ice/tessellations", "integer")) << dump_errors(p);
  EXPECT_TRUE(has_error(p, "/water/current_m_s", "two numbers")) << dump_errors(p);
  EXPECT_TRUE(has_error(p, "/floater/mass_kg", "must be a number")) << dump_errors(p);
  EXPECT_TRUE(has_error(p, "/mooring/mode", "\"moored\", \"fixed\"")) << dump_errors(p);
  EXPECT_TRUE(has_error(p, "/mooring/lines/0/curve/1/0", "strictly increasing")) << dump_errors(p);
  EXPECT_TRUE(has_error(p, "/tow", "applies only to towed")) << dump_errors(p);
  EXPECT_GE(p.errors.size(), 9u);
  const Problem problem = invalid_scenario_problem(p.errors);
  EXPECT_EQ(problem.status, 422);
  EXPECT_EQ(problem.to_json()["errors"].size(), p.errors.size());
}

TEST(ScenarioJson, TypeAndPresetAreChecked) {
  EXPECT_TRUE(has_error(parse_scenario(json::object()), "/type", "required"));
  EXPECT_TRUE(has_error(parse_scenario({{"type", "floating"}}), "/type", "one of"));
  EXPECT_TRUE(has_error(parse_scenario({{"type", "moored"}, {"preset", "hsva"}}), "/preset",
                        "is for type towed"));
  EXPECT_TRUE(has_error(parse_scenario({{"type", "moored"}, {"preset", "nope"}}), "/preset"));
  EXPECT_TRUE(has_error(parse_scenario(json::array()), "", "JSON object"));
  const ParsedScenario bad = parse_scenario_text("{\"type\": \"moored\",");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.errors[0].message.find("malformed JSON"), std::string::npos);
}

TEST(ScenarioJson, ChoosingAnAlternativeDropsThePresetsOther) {
  const ParsedScenario p = parse_scenario(json::parse(R"({
    "type": "moored",
    "floater": {"polygon_m": [[-30, -30], [30, -30], [30, 30], [-30, 30]]},
    "mooring": {"lines": [{"fairlead_m": [30, 0], "anchor_m": [600, 0],
                           "curve": [[-10, 1e5], [0, 1e6], [10, 3e6]]}]}
  })"));
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.floater.polygon_m.size(), 4u);
  EXPECT_FALSE(p.resolved["floater"].contains("diameter_m"));
  EXPECT_EQ(p.scenario.mooring.lines.size(), 1u);
  EXPECT_FALSE(p.resolved["mooring"].contains("catenary"));
}

TEST(ScenarioJson, ResolvedDocumentRoundTrips) {
  for (const auto& preset : preset_list()) {
    const ParsedScenario first = parse_scenario({{"type", preset.type}, {"seed", 7}});
    ASSERT_TRUE(first.ok()) << preset.name << dump_errors(first);
    const ParsedScenario again = parse_scenario(first.resolved);
    ASSERT_TRUE(again.ok()) << preset.name << dump_errors(again);
    EXPECT_EQ(again.resolved, first.resolved) << preset.name;
    EXPECT_EQ(again.scenario.seed, 7u);
  }
}

TEST(ScenarioJson, ImpactJobsTakeOnlyTheirFields) {
  const ParsedScenario p = parse_scenario({{"type", "impact"}, {"impact", {{"count", 12}}}});
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.impact.count, 12);
  EXPECT_EQ(p.scenario.contact.elastic_modulus_pa, 1e6);
  const ParsedScenario bad =
      parse_scenario({{"type", "impact"}, {"impact", {{"min_speed_m_s", 2}, {"max_speed_m_s", 1}}},
                      {"duration_s", 10}});
  EXPECT_TRUE(has_error(bad, "/impact/max_speed_m_s", ">= min_speed_m_s")) << dump_errors(bad);
  EXPECT_TRUE(has_error(bad, "/duration_s", "unknown field")) << dump_errors(bad);
}

}  // namespace
}  // namespace icedem::api
