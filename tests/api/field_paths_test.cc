// api/field_paths.h: core's typed errors (FieldId, index, sub-index) come out at the
// request's JSON Pointers, every id at a field a resolved scenario has, and core's
// errors on explicit floes at the pointers POST reports for the same floes.
#include "api/field_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "api/problem.h"
#include "api/scenario_json.h"
#include "core/run.h"

namespace icedem::api {
namespace {

using nlohmann::json;

// Every FieldId, walked by value: field_id_name says "kUnknown" past the last one, so a
// new id is walked without a list here to keep in step.
std::vector<FieldId> all_field_ids() {
  std::vector<FieldId> ids;
  for (int i = 0; i < 1000; ++i) {
    const auto id = static_cast<FieldId>(i);
    if (std::string(field_id_name(id)) == "kUnknown") break;
    ids.push_back(id);
  }
  return ids;
}

// The ids of list elements (they take an index; the member, if any, follows it).
const std::set<FieldId> kListIds = {FieldId::kIceFloesM, FieldId::kMooringLineFairleadM,
                                    FieldId::kMooringLineAnchorM, FieldId::kMooringLineCurve,
                                    FieldId::kTowSpeedSchedule};

json resolved(const json& request) {
  const ParsedScenario p = parse_scenario(request);
  EXPECT_TRUE(p.ok()) << (p.errors.empty() ? "" : p.errors[0].path + " " + p.errors[0].message);
  return p.resolved;
}

// Resolved documents that between them hold every field core reports on: a catenary
// spread under a circular floater, explicit lines under a polygon floater with explicit
// floes, and a towed job.
std::vector<json> documents() {
  const json square = json::array({{-100, 0}, {-90, 0}, {-90, 10}, {-100, 10}});
  return {
      resolved({{"type", "moored"}}),
      resolved(
          {{"type", "moored"},
           {"ice", {{"floes_m", json::array({square})}}},
           {"floater", {{"polygon_m", json::array({{-30, -30}, {30, -30}, {30, 30}, {-30, 30}})}}},
           {"mooring",
            {{"lines", json::array({{{"fairlead_m", {30, 0}},
                                     {"anchor_m", {600, 0}},
                                     {"curve", json::array({{-1, 1e6}, {1, 2e6}})}}})}}}}),
      resolved({{"type", "towed"}}),
  };
}

TEST(FieldPaths, ListElementsTakeTheirIndexMemberAndSubIndex) {
  EXPECT_EQ(field_path({}), "");
  EXPECT_EQ(field_path(FieldId::kIceConcentration), "/ice/concentration");
  EXPECT_EQ(field_path(FieldId::kIceFloesM), "/ice/floes_m");
  EXPECT_EQ(field_path({FieldId::kIceFloesM, 3}), "/ice/floes_m/3");
  EXPECT_EQ(field_path({FieldId::kIceFloesM, 3, 1}), "/ice/floes_m/3/1");
  EXPECT_EQ(field_path({FieldId::kMooringLineCurve, 2}), "/mooring/lines/2/curve");
  EXPECT_EQ(field_path({FieldId::kMooringLineCurve, 2, 5}), "/mooring/lines/2/curve/5");
  EXPECT_EQ(field_path({FieldId::kMooringLineAnchorM, 1}), "/mooring/lines/1/anchor_m");
  EXPECT_EQ(field_path({FieldId::kTowSpeedSchedule, 4, 0}), "/tow/speed_schedule/4/0");
  EXPECT_EQ(field_path(FieldId::kMooringCatenaryPretensionN), "/mooring/catenary/pretension_n");
}

TEST(FieldPaths, StatusTextIsThePointerAndTheMessage) {
  EXPECT_EQ(status_text(Status::InvalidArgument("must be in [0, 1)")), "must be in [0, 1)");
  EXPECT_EQ(status_text(Status::InvalidArgument("bad", {FieldId::kIceFloesM, 7})),
            "/ice/floes_m/7: bad");
  const Problem p = from_status(Status::OutOfRange("left its curve", FieldId::kMooringCatenary));
  EXPECT_EQ(p.status, 422);
  EXPECT_EQ(p.detail, "/mooring/catenary: left its curve");
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(p.errors[0].path, "/mooring/catenary");
  EXPECT_EQ(p.errors[0].message, "left its curve");
  EXPECT_TRUE(from_status(Status::InvalidArgument("no field")).errors.empty());
}

// No id names a path that is no field: each is in one of the resolved documents (a list
// element's with index 0, and sub-index 0 where it takes one), and no two ids share one.
TEST(FieldPaths, EveryIdNamesAFieldOfAResolvedScenario) {
  const std::vector<json> docs = documents();
  const std::vector<FieldId> ids = all_field_ids();
  ASSERT_GT(ids.size(), 30u);  // the walk found the enum, not just kNone
  std::set<std::string> seen;
  for (const FieldId id : ids) {
    if (id == FieldId::kNone) continue;
    const bool list = kListIds.count(id) > 0;
    const bool points = id == FieldId::kIceFloesM || id == FieldId::kMooringLineCurve ||
                        id == FieldId::kTowSpeedSchedule;
    const FieldRef ref = !list ? FieldRef(id) : points ? FieldRef(id, 0, 0) : FieldRef(id, 0);
    const std::string path = field_path(ref);
    bool found = false;
    for (const json& d : docs) found = found || d.contains(json::json_pointer(path));
    EXPECT_TRUE(found) << field_id_name(id) << " -> " << path << " is in no resolved scenario";
    EXPECT_TRUE(seen.insert(path).second) << field_id_name(id) << " shares its path " << path;
  }
}

// POST-level parsing and the run agree on a bad floe's pointer: the request's error is
// at (or at a vertex below) /ice/floes_m/<k>, and core's error on the same floes,
// mapped here, is /ice/floes_m/<k>.
TEST(FieldPaths, ExplicitFloeErrorsAreAtTheFloeThroughPostAndTheRun) {
  const json ok = json::array({{-100, 0}, {-90, 0}, {-90, 10}, {-100, 10}});
  struct Case {
    const char* what;
    json bad;                  // the floe put at index 2
    std::string post_path;     // where parse_scenario_body reports it
    const char* post_message;  // words of that error
  };
  const std::vector<Case> cases = {
      {"clockwise", json::array({{-200, 20}, {-200, 30}, {-190, 30}, {-190, 20}}), "/ice/floes_m/2",
       "runs clockwise"},
      {"outside the domain", json::array({{-40, 0}, {-30, 0}, {-30, 10}, {-40, 10}}),
       "/ice/floes_m/2/0", "lies outside the ice domain"},
      {"overlapping floe 0", json::array({{-95, 5}, {-85, 5}, {-85, 15}, {-95, 15}}),
       "/ice/floes_m/2", "overlaps floe 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const json other = json::array({{-300, 0}, {-290, 0}, {-290, 10}, {-300, 10}});
    const json request = {{"type", "moored"},
                          {"duration_s", 0.2},
                          {"output", {{"frames", 0}}},
                          {"ice", {{"floes_m", json::array({ok, other, c.bad})}}}};
    const ParsedScenario posted = parse_scenario_body(request.dump());
    ASSERT_EQ(posted.errors.size(), 1u) << (posted.errors.empty() ? "" : posted.errors[0].path);
    EXPECT_EQ(posted.errors[0].path, c.post_path);
    EXPECT_NE(posted.errors[0].message.find(c.post_message), std::string::npos)
        << posted.errors[0].message;
    // The same floes handed to the run (as if the request had been let through).
    json valid = request;
    valid["ice"]["floes_m"][2] = json::array({{-400, 0}, {-390, 0}, {-390, 10}, {-400, 10}});
    ParsedScenario run_input = parse_scenario(valid);
    ASSERT_TRUE(run_input.ok());
    run_input.scenario.ice.floes_m[2].clear();
    for (const json& v : c.bad)
      run_input.scenario.ice.floes_m[2].push_back({v[0].get<double>(), v[1].get<double>()});
    const Result<RunResult> run = run_scenario(run_input.scenario, nullptr);
    ASSERT_FALSE(run.ok());
    EXPECT_EQ(run.status().field(), (FieldRef{FieldId::kIceFloesM, 2}));
    EXPECT_EQ(field_path(run.status().field()), "/ice/floes_m/2");
    EXPECT_EQ(from_status(run.status()).errors.at(0).path, "/ice/floes_m/2");
  }
}

// A catenary spread's line that leaves its curve is reported on the catenary: the
// scenario has no mooring.lines for "/mooring/lines/<i>/curve" to name.
TEST(FieldPaths, ACatenaryLineLeavingItsCurveNamesTheCatenary) {
  const json request = {
      {"type", "moored"},
      {"duration_s", 20},
      {"output", {{"frames", 0}}},
      {"ice", {{"concentration", 0}}},
      {"floater", {{"initial_offset_m", {5, 0}}}},
      {"mooring",
       {{"stiffness_scale", 100}, {"kx_n_m", 3e6}, {"ky_n_m", 3e6}, {"krot_nm_rad", 6e8}}}};
  const ParsedScenario p = parse_scenario(request);
  ASSERT_TRUE(p.ok());
  ASSERT_FALSE(p.resolved["mooring"].contains("lines"));
  const Result<RunResult> run = run_scenario(p.scenario, nullptr);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), StatusCode::kOutOfRange);
  const Problem problem = from_status(run.status());
  ASSERT_EQ(problem.errors.size(), 1u);
  EXPECT_EQ(problem.errors[0].path, "/mooring/catenary");
  EXPECT_NE(problem.errors[0].message.find("left its tension curve"), std::string::npos);
  EXPECT_TRUE(p.resolved.contains(json::json_pointer(problem.errors[0].path)));
  // Explicit lines keep their own pointer.
  json lines = request;
  lines["mooring"]["lines"] = json::array();
  for (const double angle : {0.0, 120.0, 240.0}) {
    const double a = angle * std::numbers::pi / 180.0;
    lines["mooring"]["lines"].push_back({{"fairlead_m", {35 * std::cos(a), 35 * std::sin(a)}},
                                         {"anchor_m", {600 * std::cos(a), 600 * std::sin(a)}},
                                         {"curve", json::array({{-0.1, 1e6}, {0.1, 2e6}})}});
  }
  const ParsedScenario q = parse_scenario(lines);
  ASSERT_TRUE(q.ok()) << (q.errors.empty() ? "" : q.errors[0].path + " " + q.errors[0].message);
  const Result<RunResult> explicit_run = run_scenario(q.scenario, nullptr);
  ASSERT_FALSE(explicit_run.ok());
  EXPECT_EQ(explicit_run.status().field(), (FieldRef{FieldId::kMooringLineCurve, 0}));
  EXPECT_EQ(from_status(explicit_run.status()).errors.at(0).path, "/mooring/lines/0/curve");
}

}  // namespace
}  // namespace icedem::api
