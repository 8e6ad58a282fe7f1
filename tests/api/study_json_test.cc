// The study request (api/study_json.h): expansion of axes, points and seeds into jobs,
// and every error reported where the user wrote the offending value.
#include "api/study_json.h"

#include <gtest/gtest.h>

#include <string>

namespace icedem::api {
namespace {

using json = nlohmann::json;

bool has_error(const ParsedStudy& p, const std::string& path, const std::string& part) {
  for (const FieldError& e : p.errors) {
    if (e.path == path && e.message.find(part) != std::string::npos) return true;
  }
  return false;
}

std::string dump(const ParsedStudy& p) {
  std::string s;
  for (const FieldError& e : p.errors) s += e.path + ": " + e.message + "\n";
  return s;
}

json base() {
  return {{"type", "moored"}, {"duration_s", 100}};
}

TEST(StudyJson, AGridRunsEveryCombinationWithTheFirstAxisSlowest) {
  const ParsedStudy p = parse_study({{"base", base()},
                                     {"axes",
                                      {{{"path", "/ice/concentration"}, {"values", {0.2, 0.5}}},
                                       {{"path", "/ice/thickness_m"}, {"values", {1, 2, 4}}}}},
                                     {"seeds", 2}});
  ASSERT_TRUE(p.ok()) << dump(p);
  ASSERT_EQ(p.points.size(), 6u);
  EXPECT_EQ(p.seeds, (std::vector<std::uint64_t>{1, 2}));
  ASSERT_EQ(p.jobs.size(), 12u);
  EXPECT_EQ(p.fields, (std::vector<std::string>{"/ice/concentration", "/ice/thickness_m"}));
  const double c[] = {0.2, 0.2, 0.2, 0.5, 0.5, 0.5};
  const double h[] = {1, 2, 4, 1, 2, 4};
  for (std::size_t k = 0; k < p.jobs.size(); ++k) {
    const StudyJobSpec& job = p.jobs[k];
    EXPECT_EQ(job.point, k / 2);
    EXPECT_EQ(job.seed, k % 2 + 1);
    EXPECT_EQ(job.resolved["seed"], k % 2 + 1);
    EXPECT_EQ(job.resolved["ice"]["concentration"], c[k / 2]);
    EXPECT_EQ(job.resolved["ice"]["thickness_m"], h[k / 2]);
    // Everything else is the base's, resolved through its preset.
    EXPECT_EQ(job.resolved["duration_s"], 100.0);
    EXPECT_EQ(job.resolved["preset"], "kulluk");
  }
  EXPECT_EQ(p.points[4]["/ice/thickness_m"], 2);
  EXPECT_EQ(p.resolved["combine"], "grid");
  EXPECT_EQ(p.resolved["exposure_s"], study_limits::kDefaultExposureS);
}

TEST(StudyJson, ZippedAxesAndExplicitPointsAndTheBaseSeed) {
  ParsedStudy zip = parse_study({{"base", base()},
                                 {"combine", "zip"},
                                 {"axes",
                                  {{{"path", "/ice/concentration"}, {"values", {0.2, 0.5, 0.9}}},
                                   {{"path", "/ice/thickness_m"}, {"values", {1, 2, 4}}}}},
                                 {"seeds", {7, 9}}});
  ASSERT_TRUE(zip.ok()) << dump(zip);
  ASSERT_EQ(zip.points.size(), 3u);
  EXPECT_EQ(zip.points[2], (json{{"/ice/concentration", 0.9}, {"/ice/thickness_m", 4}}));
  EXPECT_EQ(zip.jobs[5].seed, 9u);

  json b = base();
  b["seed"] = 42;
  ParsedStudy pts = parse_study({{"base", b},
                                 {"points",
                                  {{{"/ice/concentration", 0.3}},
                                   {{"/ice/mean_floe_size_m", 30}, {"/mooring/mode", "fixed"}}}},
                                 {"exposure_s", 3600},
                                 {"name", "one at a time"},
                                 {"tags", {"a", "b"}}});
  ASSERT_TRUE(pts.ok()) << dump(pts);
  ASSERT_EQ(pts.jobs.size(), 2u);  // no seeds: the base's own, once
  EXPECT_EQ(pts.jobs[0].seed, 42u);
  EXPECT_EQ(pts.jobs[1].resolved["mooring"]["mode"], "fixed");
  EXPECT_EQ(pts.jobs[0].resolved["ice"]["concentration"], 0.3);
  EXPECT_EQ(pts.jobs[1].resolved["ice"]["concentration"], 0.5);  // the preset's
  EXPECT_EQ(pts.fields.size(), 3u);
  EXPECT_EQ(pts.exposure_s, 3600.0);
  EXPECT_EQ(pts.name, "one at a time");
  EXPECT_EQ(pts.tags, (std::vector<std::string>{"a", "b"}));

  // Neither axes nor points: one point, the base (a seed ensemble).
  ParsedStudy ensemble = parse_study({{"base", base()}, {"seeds", 5}});
  ASSERT_TRUE(ensemble.ok()) << dump(ensemble);
  EXPECT_EQ(ensemble.points.size(), 1u);
  EXPECT_EQ(ensemble.jobs.size(), 5u);
}

TEST(StudyJson, ErrorsSitWhereTheValueWasWritten) {
  ParsedStudy p = parse_study({{"base", {{"type", "moored"}, {"ice", {{"thickness_m", -1}}}}},
                               {"axes",
                                {{{"path", "/ice/concentration"}, {"values", {0.2, 1.5, "x"}}},
                                 {{"path", "/ice/colour"}, {"values", {1}}}}}});
  EXPECT_FALSE(p.ok());
  EXPECT_TRUE(has_error(p, "/axes/0/values/1", "must be in [0, 1)")) << dump(p);
  EXPECT_TRUE(has_error(p, "/axes/0/values/2", "number")) << dump(p);
  EXPECT_TRUE(has_error(p, "/axes/1/path", "names no field")) << dump(p);
  EXPECT_TRUE(has_error(p, "/base/ice/thickness_m", "")) << dump(p);
  EXPECT_TRUE(p.jobs.empty());

  ParsedStudy q =
      parse_study({{"base", base()},
                   {"points", {{{"/ice/concentration", 0.2}}, {{"/ice/concentration", -3}}}}});
  EXPECT_TRUE(has_error(q, "/points/1/~1ice~1concentration", "must be in [0, 1)")) << dump(q);
  // The request's own shape is checked first (the scenarios only once it is sound).
  ParsedStudy r = parse_study({{"base", base()}, {"points", {{{"seed", 1}}}}});
  EXPECT_TRUE(has_error(r, "/points/0/seed", "the key must be a JSON Pointer")) << dump(r);

  // A wrong value of a vector field is reported at its element.
  ParsedStudy v = parse_study(
      {{"base", base()}, {"axes", {{{"path", "/water/current_m_s"}, {"values", {{0.5, "x"}}}}}}});
  EXPECT_FALSE(v.ok());
  EXPECT_EQ(v.errors.at(0).path.rfind("/axes/0/values/0", 0), 0u) << dump(v);
}

TEST(StudyJson, TheRequestItselfIsChecked) {
  const auto fails = [](const json& request, const std::string& path, const std::string& part) {
    const ParsedStudy p = parse_study(request);
    EXPECT_TRUE(has_error(p, path, part)) << request.dump() << "\n" << dump(p);
  };
  fails(json::array(), "", "JSON object");
  fails({{"axes", json::array()}}, "/base", "is required");
  fails({{"base", 3}}, "/base", "JSON object");
  fails({{"base", base()}, {"colour", 1}}, "/colour", "unknown field");
  fails({{"base", base()}, {"axes", json::array()}}, "/axes", "1 to 8");
  fails({{"base", base()}, {"axes", {{{"path", "ice"}, {"values", {1}}}}}}, "/axes/0/path",
        "JSON Pointer");
  fails({{"base", base()}, {"axes", {{{"path", "/seed"}, {"values", {1}}}}}}, "/axes/0/path",
        "seeds");
  fails({{"base", base()}, {"axes", {{{"path", "/type"}, {"values", {"towed"}}}}}}, "/axes/0/path",
        "cannot be varied");
  fails({{"base", base()}, {"axes", {{{"path", "/ice/concentration"}, {"values", json::array()}}}}},
        "/axes/0/values", "non-empty");
  fails({{"base", base()},
         {"axes",
          {{{"path", "/ice/concentration"}, {"values", {0.1}}},
           {{"path", "/ice/concentration"}, {"values", {0.2}}}}}},
        "/axes/1/path", "repeats");
  fails({{"base", base()},
         {"combine", "zip"},
         {"axes",
          {{{"path", "/ice/concentration"}, {"values", {0.1, 0.2}}},
           {{"path", "/ice/thickness_m"}, {"values", {1}}}}}},
        "/axes/1/values", "as many values");
  fails({{"base", base()}, {"combine", "cross"}, {"axes", {{{"path", "/seed"}, {"values", {1}}}}}},
        "/combine", "grid");
  fails({{"base", base()}, {"points", {{{"/ice/concentration", 0.1}}}}, {"axes", json::array()}},
        "/points", "not both");
  fails({{"base", base()}, {"seeds", 0}}, "/seeds", "at least 1");
  fails({{"base", base()}, {"seeds", 1001}}, "/seeds", "at most 1000");
  fails({{"base", base()}, {"seeds", {1, 2, 1}}}, "/seeds/2", "repeats");
  fails({{"base", base()}, {"seeds", {1, -2}}}, "/seeds/1", "non-negative");
  fails({{"base", base()}, {"seeds", 2.5}}, "/seeds", "count");
  fails({{"base", base()}, {"exposure_s", 0}}, "/exposure_s", "(0, 1e10]");
  fails({{"base", base()}, {"name", 5}}, "/name", "string");
  fails({{"base", base()}, {"tags", {"a", "a"}}}, "/tags/1", "repeats");
  fails({{"base", base()}, {"tags", {""}}}, "/tags/0", "non-empty");
  // Control characters: U+0000 (which PostgreSQL cannot store in text), a newline, DEL.
  fails({{"base", base()}, {"name", std::string("a\0b", 3)}}, "/name", "control characters");
  fails({{"base", base()}, {"name", "two\nlines"}}, "/name", "control characters");
  fails({{"base", base()}, {"tags", {"ok", "x\x7f"}}}, "/tags/1", "control characters");
  fails({{"preset", "nope"}}, "/preset", "table3");
  // Bounds before expansion: 11 x 11 x 11 points, or points x seeds over the limit.
  json big = json::array();
  for (int k = 0; k < 11; ++k) big.push_back(0.05 * k);
  fails({{"base", base()},
         {"axes",
          {{{"path", "/ice/concentration"}, {"values", big}},
           {{"path", "/ice/thickness_m"}, {"values", big}},
           {{"path", "/duration_s"}, {"values", big}}}}},
        "/axes", "more than the 1000 jobs");
  fails({{"base", base()},
         {"axes", {{{"path", "/ice/concentration"}, {"values", big}}}},
         {"seeds", 100}},
        "/seeds", "11 points x 100 seeds make 1100 jobs");
}

TEST(StudyJson, PresetsExpandToValidStudies) {
  ParsedStudy t3 = parse_study({{"preset", "table3"}, {"seeds", 1}});
  ASSERT_TRUE(t3.ok()) << dump(t3);
  EXPECT_EQ(t3.points.size(), 18u);
  EXPECT_EQ(t3.jobs.size(), 18u);
  EXPECT_EQ(t3.fields.size(), 6u);
  EXPECT_EQ(t3.jobs[0].resolved["ice"]["concentration"], 0.2);
  EXPECT_EQ(t3.jobs[7].resolved["ice"]["concentration"], 0.9);
  EXPECT_EQ(t3.jobs[14].resolved["mooring"]["mode"], "fixed");
  EXPECT_EQ(t3.jobs[15].resolved["mooring"]["stiffness_scale"], 0.05);
  EXPECT_EQ(t3.jobs[0].resolved["duration_s"], 3000.0);
  EXPECT_EQ(t3.resolved["preset"], "table3");
  // The body's base merges over the preset's.
  ParsedStudy shorter =
      parse_study({{"preset", "table3"}, {"base", {{"duration_s", 60}}}, {"seeds", 2}});
  ASSERT_TRUE(shorter.ok()) << dump(shorter);
  EXPECT_EQ(shorter.jobs.size(), 36u);
  EXPECT_EQ(shorter.jobs[35].resolved["duration_s"], 60.0);
  EXPECT_EQ(shorter.jobs[35].resolved["preset"], "kulluk");

  ParsedStudy ensemble = parse_study({{"preset", "kulluk_seeds"}, {"seeds", 10}});
  ASSERT_TRUE(ensemble.ok()) << dump(ensemble);
  EXPECT_EQ(ensemble.jobs.size(), 10u);
  EXPECT_EQ(ensemble.jobs[9].resolved["ice"]["concentration"], 0.5);
  for (const auto& info : study_preset_list()) {
    EXPECT_TRUE(parse_study({{"preset", info.name}}).ok()) << info.name;
  }
}

TEST(StudyJson, BodiesAreCheckedAsBytesFirst) {
  EXPECT_TRUE(parse_study_body("{").syntax_error);
  EXPECT_TRUE(parse_study_body("\xff").syntax_error);
  const ParsedStudy ok = parse_study_body(R"({"base": {"type": "moored"}, "seeds": 2})");
  EXPECT_TRUE(ok.ok()) << dump(ok);
  EXPECT_EQ(study_problem(parse_study_body("{")).status, 400);
  // An empty body is told what to send: a study, not a scenario.
  const Problem empty = study_problem(parse_study_body(" \n"));
  EXPECT_EQ(empty.slug, "malformed-json");
  EXPECT_EQ(empty.detail, "malformed JSON: the body is empty; send a study object");
  const Problem p = study_problem(parse_study(json{{"seeds", 0}}));
  EXPECT_EQ(p.status, 422);
  EXPECT_EQ(p.slug, "invalid-study");
}

}  // namespace
}  // namespace icedem::api
