// The polygon rules of explicit floes and the floater outline (api/polygon_rules.h,
// docs/scenarios.md "Polygon rules"): each rule hit and missed, under its pointer.
#include "api/polygon_rules.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "api/field_paths.h"
#include "api/scenario_json.h"
#include "core/layout.h"
#include "core/run.h"
#include "support/scenario_errors.h"

namespace icedem::api {
namespace {

using nlohmann::json;

using test::dump_errors;
using test::has_error;

json square(double x, double y, double side) {
  return json::array({{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}});
}

json ngon(double cx, double cy, double r, int n) {
  json poly = json::array();
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * std::numbers::pi * k / n;
    poly.push_back({cx + r * std::cos(t), cy + r * std::sin(t)});
  }
  return poly;
}

// A short moored job (the kulluk field: x in about [-1605, -45] m, y in [-590, 590] m)
// with the given explicit floes.
json moored(json floes) {
  return {{"type", "moored"},
          {"duration_s", 0.2},
          {"output", {{"frames", 0}}},
          {"ice", {{"floes_m", std::move(floes)}}}};
}

ParsedScenario parse_floes(json floes) {
  return parse_scenario(moored(std::move(floes)));
}

TEST(PolygonRules, AValidFloeIsAccepted) {
  const ParsedScenario p = parse_floes({square(-100, 0, 10)});
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.ice.floes_m.size(), 1u);
}

TEST(PolygonRules, ClockwiseFloesAreRefusedSayingSo) {
  const ParsedScenario p =
      parse_floes({square(-100, 0, 10), json::array({{-100, 20}, {-100, 30}, {-90, 20}})});
  EXPECT_TRUE(has_error(p, "/ice/floes_m/1", "runs clockwise")) << dump_errors(p);
  EXPECT_EQ(p.errors.size(), 1u) << dump_errors(p);
}

TEST(PolygonRules, NonConvexFloesNameTheVertex) {
  // An arrowhead: vertex 3 turns clockwise.
  const ParsedScenario p =
      parse_floes({json::array({{-100, 0}, {-80, 0}, {-80, 20}, {-90, 5}, {-100, 20}})});
  EXPECT_TRUE(has_error(p, "/ice/floes_m/0/3", "not convex")) << dump_errors(p);
  // A pentagram turns left everywhere but winds twice.
  json star = json::array();
  for (int k = 0; k < 5; ++k) {
    const double t = 2.0 * std::numbers::pi * (2 * k) / 5;
    star.push_back({-100 + 10 * std::cos(t), 10 * std::sin(t)});
  }
  const ParsedScenario s = parse_floes({star});
  EXPECT_TRUE(has_error(s, "/ice/floes_m/0", "self-intersecting")) << dump_errors(s);
}

TEST(PolygonRules, RepeatedVerticesAreRefused) {
  json closed = square(-100, 0, 10);
  closed.push_back({-100, 0});  // a closed ring
  const ParsedScenario ring = parse_floes({closed});
  EXPECT_TRUE(has_error(ring, "/ice/floes_m/0/4", "repeats vertex 0")) << dump_errors(ring);
  const ParsedScenario twice =
      parse_floes({json::array({{-100, 0}, {-90, 0}, {-90, 0}, {-90, 10}})});
  EXPECT_TRUE(has_error(twice, "/ice/floes_m/0/2", "repeats vertex 1")) << dump_errors(twice);
  // Nearly repeated: closer than 1e-6 of the 10 m extent.
  const ParsedScenario near =
      parse_floes({json::array({{-100, 0}, {-90, 0}, {-90, 5e-6}, {-90, 10}})});
  EXPECT_TRUE(has_error(near, "/ice/floes_m/0/2", "repeats vertex 1")) << dump_errors(near);
  // 2e-5 of the extent apart is fine (and the outline is convex: collinear is allowed).
  const ParsedScenario apart =
      parse_floes({json::array({{-100, 0}, {-90, 0}, {-90, 2e-4}, {-90, 10}})});
  EXPECT_TRUE(apart.ok()) << dump_errors(apart);
}

TEST(PolygonRules, DegenerateFloesAreRefused) {
  const ParsedScenario line = parse_floes({json::array({{-100, 0}, {-90, 0}, {-80, 0}})});
  EXPECT_TRUE(has_error(line, "/ice/floes_m/0", "degenerate")) << dump_errors(line);
  // A 100 x 0.09 m sliver: area 9 m^2 below 1e-3 of 100^2 m^2; 100 x 0.11 m passes.
  const ParsedScenario thin =
      parse_floes({json::array({{-200, 0}, {-100, 0}, {-100, 0.09}, {-200, 0.09}})});
  EXPECT_TRUE(has_error(thin, "/ice/floes_m/0", "below 0.001")) << dump_errors(thin);
  const ParsedScenario ok =
      parse_floes({json::array({{-200, 0}, {-100, 0}, {-100, 0.11}, {-200, 0.11}})});
  EXPECT_TRUE(ok.ok()) << dump_errors(ok);
}

TEST(PolygonRules, VertexCountsAreLimited) {
  EXPECT_TRUE(parse_floes({ngon(-100, 0, 10, 64)}).ok());
  const ParsedScenario many = parse_floes({ngon(-100, 0, 10, 65)});
  EXPECT_TRUE(has_error(many, "/ice/floes_m/0", "at most 64")) << dump_errors(many);
  const ParsedScenario huge = parse_floes({ngon(-100, 0, 10, 100000)});
  EXPECT_TRUE(has_error(huge, "/ice/floes_m/0", "has 100000 points; at most 64"))
      << dump_errors(huge);
  EXPECT_EQ(huge.errors.size(), 1u);
  const ParsedScenario two = parse_floes({json::array({{-100, 0}, {-90, 0}})});
  EXPECT_TRUE(has_error(two, "/ice/floes_m/0", "at least 3")) << dump_errors(two);
}

TEST(PolygonRules, CoordinatesMustBeFiniteAndBounded) {
  json f = square(-100, 0, 10);
  f[2][1] = 2e7;
  const ParsedScenario far = parse_floes({f});
  EXPECT_TRUE(has_error(far, "/ice/floes_m/0/2/1", "[-1e+07, 1e+07]")) << dump_errors(far);
  json g = square(-100, 0, 10);
  g[1][0] = std::nan("");
  const ParsedScenario nan = parse_floes({g});
  EXPECT_TRUE(has_error(nan, "/ice/floes_m/0/1/0")) << dump_errors(nan);
  json h = square(-100, 0, 10);
  h[3] = {1, "a"};
  EXPECT_TRUE(has_error(parse_floes({h}), "/ice/floes_m/0/3", "two numbers"));
}

TEST(PolygonRules, FloesMustLieInTheDomainTheRunUses) {
  const ParsedScenario base = parse_floes({square(-100, 0, 10)});
  ASSERT_TRUE(base.ok());
  const Result<Aabb> d = explicit_floe_domain(base.scenario);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  const Aabb box = *d;
  // Floes in the four corners, touching the boundary: accepted.
  const json corners = {
      json::array({{box.lo.x, box.lo.y}, {box.lo.x + 10, box.lo.y}, {box.lo.x, box.lo.y + 10}}),
      json::array({{box.hi.x - 10, box.lo.y}, {box.hi.x, box.lo.y}, {box.hi.x, box.lo.y + 10}}),
      json::array({{box.hi.x, box.hi.y - 10}, {box.hi.x, box.hi.y}, {box.hi.x - 10, box.hi.y}}),
      json::array({{box.lo.x, box.hi.y - 10}, {box.lo.x + 10, box.hi.y}, {box.lo.x, box.hi.y}})};
  const ParsedScenario in = parse_floes(corners);
  ASSERT_TRUE(in.ok()) << dump_errors(in);
  // The run takes them as they are (the api's domain is the run's).
  const Result<RunResult> run = run_scenario(in.scenario, nullptr);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_EQ(run->summary.ice_field->floes, 4);
  // A millimetre past the downstream edge (towards the floater): refused, naming the
  // vertex and the bounds.
  json out = corners;
  out[2][1][0] = box.hi.x + 1e-3;
  const ParsedScenario p = parse_floes(out);
  EXPECT_TRUE(has_error(p, "/ice/floes_m/2/1", "outside the ice domain [-1605.03, -45.028"))
      << dump_errors(p);
  EXPECT_EQ(p.errors.size(), 1u) << dump_errors(p);
  // The run would refuse it too, under the same floe's pointer.
  Scenario s = in.scenario;
  s.ice.floes_m[2][1].x = box.hi.x + 1e-3;
  const Result<RunResult> bad = run_scenario(s, nullptr);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(field_path(bad.status().field()), "/ice/floes_m/2");
}

TEST(PolygonRules, TowedFloesLieInTheBasinAheadOfTheIceberg) {
  // hsva: iceberg D = 76 m, so the ice starts at x = 38 + 10 + 38 + 5 = 91 m; the walls
  // are at y = +-200 m and the basin ends at 3120 m.
  const json ok = {{"type", "towed"},
                   {"duration_s", 0.2},
                   {"output", {{"frames", 0}}},
                   {"ice", {{"floes_m", {square(91, -200, 10), square(3110, 190, 10)}}}}};
  const ParsedScenario p = parse_scenario(ok);
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  const Result<RunResult> run = run_scenario(p.scenario, nullptr);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  json near_berg = ok;
  near_berg["ice"]["floes_m"][0] = square(90, 0, 10);
  EXPECT_TRUE(has_error(parse_scenario(near_berg), "/ice/floes_m/0/0", "basin ahead"));
  json in_wall = ok;
  in_wall["ice"]["floes_m"][1] = square(3000, 195, 10);
  EXPECT_TRUE(has_error(parse_scenario(in_wall), "/ice/floes_m/1/2", "[-200, 200] m"));
}

TEST(PolygonRules, FloesOverlappingTheFloaterAreRemovedByTheRunAsDocumented) {
  // initial_offset_m moves the floater 200 m upstream, over the floe: accepted, and the
  // run removes the floe at t = 0 (docs/model.md §3.6) and counts it.
  json job = moored({square(-240, -10, 20), square(-600, 0, 10)});
  job["floater"] = {{"initial_offset_m", {-200, 0}}};
  job["mooring"] = {{"mode", "fixed"}};
  const ParsedScenario p = parse_scenario(job);
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.floater.initial_offset_m.x, -200.0);
  const Result<RunResult> run = run_scenario(p.scenario, nullptr);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_EQ(run->summary.ice_field->removed_floes, 1);
  EXPECT_EQ(run->summary.ice_field->floes, 1);
}

TEST(PolygonRules, OverlappingFloesAreReportedOnTheLaterOne) {
  const ParsedScenario p = parse_floes(
      {square(-100, 0, 10), square(-200, 0, 10), square(-95, 5, 10), square(-300, 0, 10)});
  EXPECT_TRUE(has_error(p, "/ice/floes_m/2", "overlaps floe 0 (common area 25 m^2"))
      << dump_errors(p);
  EXPECT_EQ(p.errors.size(), 1u) << dump_errors(p);
  // Containment is overlap; sharing an edge or a corner is not.
  const ParsedScenario inside = parse_floes({square(-100, 0, 10), square(-98, 2, 2)});
  EXPECT_TRUE(has_error(inside, "/ice/floes_m/1", "overlaps floe 0")) << dump_errors(inside);
  const ParsedScenario touching =
      parse_floes({square(-100, 0, 10), square(-90, 0, 10), square(-80, 10, 10)});
  EXPECT_TRUE(touching.ok()) << dump_errors(touching);
}

// 100,000 rectangles sharing their edges, filling most of the kulluk field.
json grid_floes(int cols, int rows) {
  json floes = json::array();
  const double x0 = -1600.0, y0 = -580.0, w = 3.8, h = 4.6;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double xa = x0 + w * c, xb = x0 + w * (c + 1);
      const double ya = y0 + h * r, yb = y0 + h * (r + 1);
      floes.push_back(json::array({{xa, ya}, {xb, ya}, {xb, yb}, {xa, yb}}));
    }
  }
  return floes;
}

TEST(PolygonRules, AHundredThousandFloeGridIsCheckedAndOneOverlapFound) {
  json floes = grid_floes(400, 250);
  ASSERT_EQ(floes.size(), limits::kMaxFloes);
  const ParsedScenario p = parse_floes(floes);
  ASSERT_TRUE(p.ok()) << dump_errors(p);
  EXPECT_EQ(p.scenario.ice.floes_m.size(), 100000u);
  // Floe 54321 moved 1 m along x overlaps its right-hand neighbour 54322 by 1 x 4.6 m.
  for (auto& v : floes[54321]) v[0] = v[0].get<double>() + 1.0;
  const ParsedScenario bad = parse_floes(floes);
  ASSERT_EQ(bad.errors.size(), 1u) << dump_errors(bad);
  EXPECT_EQ(bad.errors[0].path, "/ice/floes_m/54322");
  EXPECT_NE(bad.errors[0].message.find("overlaps floe 54321"), std::string::npos);
}

TEST(PolygonRules, FloeCountIsLimited) {
  // One floe more than the limit is refused on the array, before any geometry (the
  // floes themselves are empty: they are not read).
  json floes = json::array();
  for (size_t k = 0; k <= limits::kMaxFloes; ++k) floes.push_back(json::array());
  const ParsedScenario over = parse_floes(floes);
  ASSERT_EQ(over.errors.size(), 1u) << dump_errors(over);
  EXPECT_TRUE(has_error(over, "/ice/floes_m", "has 100001 floes; at most 100000"));
  floes.erase(floes.begin());
  const ParsedScenario at = parse_floes(floes);
  EXPECT_FALSE(has_error(at, "/ice/floes_m")) << dump_errors(at).substr(0, 500);
  EXPECT_TRUE(has_error(at, "/ice/floes_m/0", "at least 3"));
}

TEST(PolygonRules, TotalVerticesAreLimited) {
  // 7,812 64-gons and a 32-gon are 500,000 vertices: the limit; 32 more are refused.
  json floes = json::array();
  for (int k = 0; k < 7812; ++k) {
    floes.push_back(ngon(-1590.0 + 12.0 * (k % 125), -560.0 + 9.0 * (k / 125), 4.0, 64));
  }
  floes.push_back(ngon(-100, 0, 4.0, 32));
  const ParsedScenario at = parse_floes(floes);
  EXPECT_TRUE(at.ok()) << dump_errors(at).substr(0, 2000);
  floes.back() = ngon(-100, 0, 4.0, 64);
  const ParsedScenario over = parse_floes(floes);
  ASSERT_EQ(over.errors.size(), 1u) << dump_errors(over).substr(0, 2000);
  EXPECT_TRUE(has_error(over, "/ice/floes_m", "500032 vertices in all; at most 500000"))
      << dump_errors(over).substr(0, 2000);
}

TEST(PolygonRules, FieldsTooUnequalToCheckAreRefused) {
  // 501 squares of 20 m set the grid's cell; 499 tiny ones packed in one cell make
  // 124,251 candidate pairs, above 64 per floe (64,000).
  json floes = json::array();
  for (int k = 0; k < 501; ++k) {
    floes.push_back(square(-1600.0 + 25.0 * (k % 40), -580.0 + 25.0 * (k / 40), 20.0));
  }
  for (int k = 0; k < 499; ++k) {
    floes.push_back(square(-300.0 + 0.5 * (k % 30), 300.0 + 0.5 * (k / 30), 0.1));
  }
  const ParsedScenario p = parse_floes(floes);
  EXPECT_TRUE(has_error(p, "/ice/floes_m", "too unequal in size")) << dump_errors(p);
  // Without the crowd, the same big floes pass.
  floes.erase(floes.begin() + 501, floes.end());
  EXPECT_TRUE(parse_floes(floes).ok());
}

TEST(PolygonRules, TheFloaterPolygonFollowsTheShapeRules) {
  auto floater = [](json poly) {
    return parse_scenario({{"type", "moored"}, {"floater", {{"polygon_m", std::move(poly)}}}});
  };
  EXPECT_TRUE(floater(ngon(0, 0, 35, 128)).ok());
  EXPECT_TRUE(has_error(floater(ngon(0, 0, 35, 129)), "/floater/polygon_m", "at most 128"));
  json cw = ngon(0, 0, 35, 8);
  std::reverse(cw.begin(), cw.end());
  EXPECT_TRUE(has_error(floater(cw), "/floater/polygon_m", "runs clockwise"));
  json dent = ngon(0, 0, 35, 8);
  dent[5] = {0.0, 0.0};
  EXPECT_TRUE(has_error(floater(dent), "/floater/polygon_m/5", "not convex"));
  EXPECT_TRUE(has_error(floater(json::array({{0, 0}, {70, 0}, {70, 0.01}, {0, 0.01}})),
                        "/floater/polygon_m", "degenerate"));
  json far = ngon(0, 0, 35, 8);
  far[1][0] = -1e8;
  EXPECT_TRUE(has_error(floater(far), "/floater/polygon_m/1/0", "1e+07"));
}

TEST(PolygonRules, ErrorsOfManyBadFloesAreCapped) {
  json floes = json::array();
  for (int k = 0; k < 10000; ++k) {
    floes.push_back(json::array({{-100, 0}, {-100, 10}, {-90, 0}}));  // clockwise
  }
  const ParsedScenario p = parse_floes(floes);
  ASSERT_EQ(p.errors.size(), limits::kMaxReportedErrors + 1);
  EXPECT_EQ(p.errors[0].path, "/ice/floes_m/0");
  EXPECT_EQ(p.errors[99].path, "/ice/floes_m/99");
  EXPECT_EQ(p.errors[100].path, "");
  EXPECT_NE(p.errors[100].message.find("and 9900 more errors"), std::string::npos);
  const Problem problem = scenario_problem(p);
  EXPECT_EQ(problem.status, 422);
  EXPECT_NE(problem.detail.find("more than 100 fields are invalid"), std::string::npos);
  EXPECT_LT(problem.body().size(), 20000u);
}

}  // namespace
}  // namespace icedem::api
