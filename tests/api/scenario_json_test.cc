// Validation, resolution and the resolved document of scenarios (api/scenario_json.h).
#include "api/scenario_json.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "api/presets.h"
#include "support/scenario_errors.h"

namespace icedem::api {
namespace {

using nlohmann::json;

using test::dump_errors;
using test::has_error;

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
  const ParsedScenario p = parse_scenario({{"type", "towed"},
                                           {"preset", "hsva"},
                                           {"ice", {{"concentration", 0.4}}},
                                           {"tow", {{"line_length_m", 300}}}});
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.ice.concentration, 0.4);          // request
  EXPECT_EQ(p.scenario.ice.thickness_m, 1.16);           // preset hsva
  EXPECT_EQ(p.scenario.tow.line_length_m, 300.0);        // request, inside a preset object
  EXPECT_EQ(p.scenario.tow.line_stiffness_n_m, 4.78e6);  // preset, beside it
  EXPECT_EQ(p.scenario.water.current_m_s.x, 0.0);        // HSVA: no current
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

// Intervals far below any time step (they used to spin the sampler) are
// refused at the field; the floor itself is taken (a row every 1e-6 s, which the
// service's series limit then weighs).
TEST(ScenarioJson, SamplingIntervalHasAFloor) {
  for (const double bad : {1e-20, 1e-12, 5e-324, 9.99e-7}) {
    const ParsedScenario p =
        parse_scenario({{"type", "moored"}, {"output", {{"interval_s", bad}}}});
    ASSERT_EQ(p.errors.size(), 1u) << bad;
    EXPECT_EQ(p.errors[0].path, "/output/interval_s");
    EXPECT_EQ(p.errors[0].message, "must be in [1e-06, 1e+06]");
  }
  const ParsedScenario floor = parse_scenario(
      {{"type", "moored"}, {"output", {{"interval_s", limits::kMinOutputIntervalS}}}});
  EXPECT_TRUE(floor.ok());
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

TEST(ScenarioJson, LineTensionsAndBreakingLoadsAreReadAndChecked) {
  // Defaults: no line channels, no breaking loads; the resolved document says so.
  const ParsedScenario d = parse_scenario({{"type", "moored"}});
  ASSERT_TRUE(d.ok()) << dump_errors(d);
  EXPECT_FALSE(d.scenario.output.line_tensions);
  EXPECT_FALSE(d.scenario.mooring.catenary.mbl_n.has_value());
  EXPECT_EQ(d.resolved["output"]["line_tensions"], false);
  EXPECT_TRUE(d.resolved["mooring"]["catenary"]["mbl_n"].is_null());

  const ParsedScenario on = parse_scenario(json::parse(R"({"type": "moored",
      "output": {"line_tensions": true}, "mooring": {"catenary": {"mbl_n": 1.2e7}}})"));
  ASSERT_TRUE(on.ok()) << dump_errors(on);
  EXPECT_TRUE(on.scenario.output.line_tensions);
  EXPECT_EQ(*on.scenario.mooring.catenary.mbl_n, 1.2e7);
  const ParsedScenario again = parse_scenario(on.resolved);
  ASSERT_TRUE(again.ok()) << dump_errors(again);
  EXPECT_EQ(again.resolved, on.resolved);

  const ParsedScenario lines = parse_scenario(json::parse(R"({"type": "moored", "mooring":
      {"lines": [{"fairlead_m": [35, 0], "anchor_m": [500, 0], "curve": [[-5, 0], [5, 1e6]],
                  "mbl_n": 3e6},
                 {"fairlead_m": [-35, 0], "anchor_m": [-500, 0], "curve": [[-5, 0], [5, 1e6]]}]}})"));
  ASSERT_TRUE(lines.ok()) << dump_errors(lines);
  EXPECT_EQ(*lines.scenario.mooring.lines[0].mbl_n, 3e6);
  EXPECT_FALSE(lines.scenario.mooring.lines[1].mbl_n.has_value());
  EXPECT_EQ(lines.resolved["mooring"]["lines"][0]["mbl_n"], 3e6);
  EXPECT_TRUE(lines.resolved["mooring"]["lines"][1]["mbl_n"].is_null());

  // A breaking load is a positive number (or null); each error names its field.
  const ParsedScenario bad = parse_scenario(json::parse(R"({"type": "moored",
      "output": {"line_tensions": "yes"},
      "mooring": {"catenary": {"mbl_n": 0},
                  "lines": [{"fairlead_m": [35, 0], "anchor_m": [500, 0],
                             "curve": [[-5, 0], [5, 1e6]], "mbl_n": -3e6},
                            {"fairlead_m": [-35, 0], "anchor_m": [-500, 0],
                             "curve": [[-5, 0], [5, 1e6]], "mbl_n": "strong"}]}})"));
  EXPECT_TRUE(has_error(bad, "/output/line_tensions", "true or false")) << dump_errors(bad);
  EXPECT_TRUE(has_error(bad, "/mooring/catenary/mbl_n", "> 0")) << dump_errors(bad);
  EXPECT_TRUE(has_error(bad, "/mooring/lines/0/mbl_n", "> 0")) << dump_errors(bad);
  EXPECT_TRUE(has_error(bad, "/mooring/lines/1/mbl_n", "number")) << dump_errors(bad);

  // Towed jobs have no mooring lines.
  const ParsedScenario towed =
      parse_scenario(json::parse(R"({"type": "towed", "output": {"line_tensions": true}})"));
  EXPECT_TRUE(has_error(towed, "/output/line_tensions", "moored")) << dump_errors(towed);
  EXPECT_TRUE(
      parse_scenario(json::parse(R"({"type": "towed", "output": {"line_tensions": false}})")).ok());
}

TEST(ScenarioJson, ImpactJobsTakeOnlyTheirFields) {
  const ParsedScenario p = parse_scenario({{"type", "impact"}, {"impact", {{"count", 12}}}});
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.impact.count, 12);
  EXPECT_EQ(p.scenario.contact.elastic_modulus_pa, 1e6);
  const ParsedScenario bad =
      parse_scenario({{"type", "impact"},
                      {"impact", {{"min_speed_m_s", 2}, {"max_speed_m_s", 1}}},
                      {"duration_s", 10}});
  EXPECT_TRUE(has_error(bad, "/impact/max_speed_m_s", ">= min_speed_m_s")) << dump_errors(bad);
  EXPECT_TRUE(has_error(bad, "/duration_s", "unknown field")) << dump_errors(bad);
  for (const char* o : {"edge", "random", "mixed"}) {
    const ParsedScenario q = parse_scenario({{"type", "impact"}, {"impact", {{"orientation", o}}}});
    ASSERT_TRUE(q.ok()) << dump_errors(q);
    EXPECT_EQ(scenario_to_json(q.scenario)["impact"]["orientation"], o);
  }
  EXPECT_TRUE(
      has_error(parse_scenario({{"type", "impact"}, {"impact", {{"orientation", "corner"}}}}),
                "/impact/orientation", "one of"));
  EXPECT_TRUE(
      has_error(parse_scenario({{"type", "impact"}, {"impact", {{"start_gap_fraction", 0.5}}}}),
                "/impact/start_gap_fraction", "must be in [0, 0.1]"));
  EXPECT_EQ(p.scenario.impact.drive, ImpactDrive::kFree);
  for (const char* drive : {"free", "current"}) {
    const ParsedScenario q = parse_scenario({{"type", "impact"}, {"impact", {{"drive", drive}}}});
    ASSERT_TRUE(q.ok()) << dump_errors(q);
    EXPECT_EQ(scenario_to_json(q.scenario)["impact"]["drive"], drive);
  }
  EXPECT_EQ(parse_scenario({{"type", "impact"}, {"impact", {{"drive", "current"}}}})
                .scenario.impact.drive,
            ImpactDrive::kCurrent);
  EXPECT_TRUE(has_error(parse_scenario({{"type", "impact"}, {"impact", {{"drive", "held"}}}}),
                        "/impact/drive", "one of"));
}

// The readings of the contact law (docs/model.md §2): defaults as always run, each
// alternative read into the core, written back, and anything else refused by name.
TEST(ScenarioJson, ContactReadingsAreReadWrittenAndChecked) {
  const ParsedScenario d = parse_scenario({{"type", "moored"}});
  ASSERT_TRUE(d.ok()) << dump_errors(d);
  EXPECT_EQ(d.scenario.contact.wall_length_scale, LengthScale::kHalfSpace);
  EXPECT_EQ(d.scenario.contact.structure_length_scale, LengthScale::kCentroid);
  EXPECT_EQ(d.scenario.contact.damping, NormalDamping::kAreaRate);
  EXPECT_EQ(d.resolved["contact"]["wall_length_scale"], "half_space");
  EXPECT_EQ(d.resolved["contact"]["structure_length_scale"], "centroid");
  EXPECT_EQ(d.resolved["contact"]["damping"], "area_rate");

  const ParsedScenario p = parse_scenario({{"type", "impact"},
                                           {"contact",
                                            {{"wall_length_scale", "centroid"},
                                             {"structure_length_scale", "half_space"},
                                             {"damping", "normal_velocity"}}}});
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.contact.wall_length_scale, LengthScale::kCentroid);
  EXPECT_EQ(p.scenario.contact.structure_length_scale, LengthScale::kHalfSpace);
  EXPECT_EQ(p.scenario.contact.damping, NormalDamping::kNormalVelocity);
  const ParsedScenario again = parse_scenario(p.resolved);
  ASSERT_TRUE(again.ok()) << dump_errors(again);
  EXPECT_EQ(again.resolved, p.resolved);

  const ParsedScenario bad = parse_scenario({{"type", "moored"},
                                             {"contact",
                                              {{"wall_length_scale", "infinite"},
                                               {"structure_length_scale", 4},
                                               {"damping", "velocity"}}}});
  EXPECT_TRUE(has_error(bad, "/contact/wall_length_scale", "\"half_space\", \"centroid\""))
      << dump_errors(bad);
  EXPECT_TRUE(has_error(bad, "/contact/structure_length_scale", "one of")) << dump_errors(bad);
  EXPECT_TRUE(has_error(bad, "/contact/damping", "\"area_rate\", \"normal_velocity\""))
      << dump_errors(bad);
}

// --- Request bodies (parse_scenario_body): bytes that are not JSON we accept are a
// syntax error (400 malformed-json) in our words, with the byte offset.

bool is_syntax_error(const ParsedScenario& p, size_t offset, const std::string& words) {
  if (!p.syntax_error || p.errors.size() != 1 || p.errors[0].path != "") return false;
  const std::string& m = p.errors[0].message;
  return p.syntax_error_offset == offset && m.find(words) != std::string::npos &&
         m.find("json.exception") == std::string::npos && m.find("malformed JSON") == 0;
}

TEST(ScenarioBody, AValidBodyParsesLikeParseScenario) {
  const std::string body = R"({"type": "moored", "seed": 18446744073709551615})";
  const ParsedScenario p = parse_scenario_body(body);
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_FALSE(p.syntax_error);
  EXPECT_EQ(p.scenario.seed, 18446744073709551615ull);
  EXPECT_EQ(p.request["type"], "moored");
  EXPECT_EQ(p.resolved, parse_scenario(json::parse(body)).resolved);
  // A field error is not a syntax error.
  const ParsedScenario bad = parse_scenario_body(R"({"type": "moored", "duration_s": -1})");
  EXPECT_FALSE(bad.syntax_error);
  EXPECT_TRUE(has_error(bad, "/duration_s"));
  EXPECT_EQ(scenario_problem(bad).status, 422);
  EXPECT_EQ(scenario_problem(bad).slug, "invalid-scenario");
}

TEST(ScenarioBody, NumbersThatOverflowADoubleAreSyntaxErrors) {
  // 33 is the offset of the number in each body.
  for (const char* n : {"1e309", "-1e309", "1.5E+400", "-0.7e99999"}) {
    const std::string body = std::string(R"({"type": "moored", "duration_s": )") + n + "}";
    const ParsedScenario p = parse_scenario_body(body);
    EXPECT_TRUE(is_syntax_error(p, 33, "overflows a double")) << n << ": " << dump_errors(p);
    const Problem problem = scenario_problem(p);
    EXPECT_EQ(problem.status, 400);
    EXPECT_EQ(problem.slug, "malformed-json");
    EXPECT_NE(problem.detail.find("byte offset 33"), std::string::npos) << problem.detail;
  }
  // Large but finite, and underflowing, numbers are numbers (here out of range).
  EXPECT_FALSE(parse_scenario_body(R"({"type": "moored", "duration_s": 1e308})").syntax_error);
  EXPECT_TRUE(parse_scenario_body(R"({"type": "moored", "duration_s": 1e-400})").errors.size() ==
              1);
}

TEST(ScenarioBody, IntegersBeyondSixtyFourBitsAreSyntaxErrors) {
  const std::string digits(400, '7');
  const ParsedScenario p = parse_scenario_body(R"({"type": "moored", "seed": )" + digits + "}");
  EXPECT_TRUE(is_syntax_error(p, 27, "400 digits) does not fit in 64 bits")) << dump_errors(p);
  // The detail never echoes the 400 digits.
  EXPECT_EQ(scenario_problem(p).body().find("7777777777"), std::string::npos);
  EXPECT_TRUE(is_syntax_error(
      parse_scenario_body(R"({"type": "moored", "seed": 18446744073709551616})"), 27, "64 bits"));
  EXPECT_TRUE(is_syntax_error(
      parse_scenario_body(R"({"type": "moored", "duration_s": -9223372036854775809})"), 33,
      "64 bits"));
  // At the limits they are numbers (a negative duration is a field error).
  const ParsedScenario low =
      parse_scenario_body(R"({"type": "moored", "duration_s": -9223372036854775808})");
  EXPECT_FALSE(low.syntax_error);
  EXPECT_TRUE(has_error(low, "/duration_s"));
}

TEST(ScenarioBody, InvalidUtf8IsASyntaxErrorWhereverItIs) {
  // In a string value, in a key, and between tokens.
  EXPECT_TRUE(
      is_syntax_error(parse_scenario_body("{\"type\": \"moo\xff\"}"), 13, "not valid UTF-8"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body("{\"ty\xc3pe\": \"moored\"}"), 4, "UTF-8"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body("{\"type\": \"moored\" \xfe}"), 18, "UTF-8"));
  // Overlong forms, UTF-16 surrogates and code points past U+10FFFF are not UTF-8.
  EXPECT_TRUE(is_syntax_error(parse_scenario_body("{\"a\xc0\xaf\": 1}"), 3, "UTF-8"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body("{\"a\xed\xa0\x80\": 1}"), 3, "UTF-8"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body("{\"a\xf4\x90\x80\x80\": 1}"), 3, "UTF-8"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body("{\"a\xe2\x82"), 3, "UTF-8"));
  // Valid multi-byte text is fine (here an unknown field, quoted through excerpt()).
  const ParsedScenario p =
      parse_scenario_body("{\"type\": \"moored\", \"gr\xc3\xb6\xc3\x9f\x65\": 1}");
  EXPECT_FALSE(p.syntax_error);
  EXPECT_TRUE(has_error(p, "/gr\\xc3\\xb6\\xc3\\x9fe", "unknown field")) << dump_errors(p);
}

TEST(ScenarioBody, SyntaxErrorsGiveTheOffsetInOurWords) {
  EXPECT_TRUE(is_syntax_error(parse_scenario_body(R"({"type" "moored"})"), 15,
                              "unexpected input at byte offset 15 (near"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body(R"({"type": "moored",)"), 18, "ends before"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body("  \n"), 0, "send a scenario object"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body(R"({"type": "moored"} x)"), 19, "unexpected"));
  EXPECT_TRUE(is_syntax_error(parse_scenario_body("{\"type\": \"a\x01\"}"), 11, "unexpected"));
  // parse_scenario_text is the same parser.
  const ParsedScenario t = parse_scenario_text("{\"type\": \"moored\",");
  EXPECT_TRUE(t.syntax_error);
}

TEST(ScenarioBody, NestingIsLimited) {
  const std::string deep = std::string(65, '[') + std::string(65, ']');
  EXPECT_TRUE(is_syntax_error(parse_scenario_body(deep), 64, "deeper than 64"));
  const std::string bomb = std::string(1000000, '[');
  EXPECT_TRUE(is_syntax_error(parse_scenario_body(bomb), 64, "deeper than 64"));
  const std::string ok = std::string(64, '[') + std::string(64, ']');
  const ParsedScenario p = parse_scenario_body(ok);
  EXPECT_FALSE(p.syntax_error);
  EXPECT_TRUE(has_error(p, "", "JSON object"));
  // Brackets inside strings do not count.
  const ParsedScenario s = parse_scenario_body("{\"type\": \"" + std::string(100, '[') + "\"}");
  EXPECT_FALSE(s.syntax_error);
}

TEST(ScenarioJson, UnknownKeysAreEscapedAndShortenedInPaths) {
  const ParsedScenario p = parse_scenario({{"type", "moored"}, {"a/b~c", 1}});
  EXPECT_TRUE(has_error(p, "/a~1b~0c", "unknown field")) << dump_errors(p);
  // A 7 MB key comes back as a short excerpt, once, in path and nowhere else.
  const std::string key(7 << 20, 'k');
  const ParsedScenario big = parse_scenario({{"type", "moored"}, {"ice", {{key, 1}}}});
  ASSERT_EQ(big.errors.size(), 1u);
  EXPECT_LT(big.errors[0].path.size(), 100u);
  EXPECT_EQ(big.errors[0].path.rfind("/ice/kkkk", 0), 0u) << big.errors[0].path;
  EXPECT_NE(big.errors[0].path.find("7340032 bytes"), std::string::npos);
  EXPECT_EQ(big.errors[0].message, "unknown field");
  EXPECT_LT(invalid_scenario_problem(big.errors).body().size(), 500u);
  // Binary keys too.
  const ParsedScenario bin = parse_scenario({{"type", "moored"}, {std::string("x\x01y"), 1}});
  EXPECT_TRUE(has_error(bin, "/x\\x01y", "unknown field")) << dump_errors(bin);
}

TEST(ScenarioJson, ChoicesQuoteTheValueThroughExcerpt) {
  const std::string mode(1 << 20, 'm');
  const ParsedScenario p = parse_scenario({{"type", "moored"}, {"mooring", {{"mode", mode}}}});
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(p.errors[0].path, "/mooring/mode");
  EXPECT_LT(p.errors[0].message.size(), 200u);
  EXPECT_NE(p.errors[0].message.find("(1048576 bytes)"), std::string::npos) << p.errors[0].message;
  const ParsedScenario q =
      parse_scenario({{"type", "moored"}, {"water", {{"sheltering", "a\"b\\"}}}});
  EXPECT_TRUE(has_error(q, "/water/sheltering", "(got \"a\\x22b\\x5c\")")) << dump_errors(q);
}

json line(double x) {
  return {
      {"fairlead_m", {30, 0}}, {"anchor_m", {x, 0}}, {"curve", {{-10, 1e5}, {0, 1e6}, {10, 3e6}}}};
}

TEST(ScenarioJson, OtherArraysAreBounded) {
  auto with_lines = [](size_t n) {
    json lines = json::array();
    for (size_t k = 0; k < n; ++k) lines.push_back(line(600.0 + static_cast<double>(k)));
    return parse_scenario({{"type", "moored"}, {"mooring", {{"lines", lines}}}});
  };
  EXPECT_TRUE(with_lines(limits::kMaxMooringLines).ok());
  EXPECT_TRUE(has_error(with_lines(limits::kMaxMooringLines + 1), "/mooring/lines", "at most 64"));

  auto with_curve = [](size_t n) {
    json curve = json::array();
    for (size_t k = 0; k < n; ++k)
      curve.push_back({static_cast<double>(k), 1e5 * (1.0 + static_cast<double>(k))});
    json l = line(600);
    l["curve"] = curve;
    return parse_scenario({{"type", "moored"}, {"mooring", {{"lines", {l}}}}});
  };
  EXPECT_TRUE(with_curve(limits::kMaxCurvePoints).ok());
  EXPECT_TRUE(has_error(with_curve(limits::kMaxCurvePoints + 1), "/mooring/lines/0/curve",
                        "has 1001 points; at most 1000"));

  auto with_schedule = [](size_t n) {
    json sched = json::array();
    for (size_t k = 0; k < n; ++k) sched.push_back({static_cast<double>(k), 0.5});
    return parse_scenario({{"type", "towed"}, {"tow", {{"speed_schedule", sched}}}});
  };
  EXPECT_TRUE(with_schedule(limits::kMaxSpeedSchedulePoints).ok());
  EXPECT_TRUE(has_error(with_schedule(limits::kMaxSpeedSchedulePoints + 1), "/tow/speed_schedule",
                        "at most 1000"));
}

}  // namespace
}  // namespace icedem::api
