// A study's results table (api/study_results.h) from hand-made job outcomes.
#include "api/study_results.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "api/study_json.h"
#include "core/extremes.h"

namespace icedem::api {
namespace {

using json = nlohmann::json;

json summary(double ice_n, double mooring_n, double offset_m) {
  return {{"ice_load", {{"max_n", ice_n}, {"mean_n", 1.0}}},
          {"mooring_load", {{"max_n", mooring_n}}},
          {"offset", {{"max_m", offset_m}}}};
}

struct Fixture {
  ParsedStudy study;
  std::vector<StudyJobOutcome> jobs;
};

// Two points (c = 0.2, 0.5) x four seeds of 600 s runs, exposure 3 h; one job of the
// second point failed.
Fixture fixture() {
  Fixture f;
  f.study = parse_study({{"base", {{"type", "moored"}, {"duration_s", 600}}},
                         {"axes", {{{"path", "/ice/concentration"}, {"values", {0.2, 0.5}}}}},
                         {"seeds", 4},
                         {"name", "c sweep"}});
  EXPECT_TRUE(f.study.ok());
  const double ice[2][4] = {{1.0e5, 1.4e5, 1.2e5, 1.9e5}, {3.0e5, 3.5e5, 0.0, 2.6e5}};
  int64_t id = 10;
  for (const StudyJobSpec& j : f.study.jobs) {
    StudyJobOutcome o;
    o.job_id = id++;
    o.point = j.point;
    o.seed = j.seed;
    o.duration_s = 600.0;
    const bool failed = j.point == 1 && j.seed == 3;
    o.status = failed ? "failed" : "successful";
    if (!failed) {
      const double v = ice[j.point][j.seed - 1];
      o.summary = summary(v, 2.0 * v, 1e-6 * v);
    }
    f.jobs.push_back(o);
  }
  return f;
}

TEST(StudyResults, EachPointHasItsMaximaAndTheirStatistics) {
  const Fixture f = fixture();
  const json r = study_results_json(f.study.resolved, f.jobs);
  EXPECT_EQ(r["channels"], json({"ice_load_n", "mooring_load_n", "offset_m"}));
  ASSERT_EQ(r["rows"].size(), 2u);
  const json& row0 = r["rows"][0];
  EXPECT_EQ(row0["point"], json({{"/ice/concentration", 0.2}}));
  EXPECT_EQ(row0["jobs"], json({"10", "11", "12", "13"}));
  EXPECT_EQ(row0["maxima"]["ice_load_n"], json({1.0e5, 1.4e5, 1.2e5, 1.9e5}));
  EXPECT_DOUBLE_EQ(row0["exposure_over_run"].get<double>(), 10800.0 / 600.0);
  const json& s = row0["stats"]["ice_load_n"];
  // Hand: mean 1.375e5; deviations -3.75, 0.25, -1.75, 5.25 (1e4): sum of squares
  // 14.06 + 0.0625 + 3.06 + 27.56 = 44.75e8, / 3 -> std 3.862e4.
  EXPECT_DOUBLE_EQ(s["mean"].get<double>(), 1.375e5);
  EXPECT_NEAR(s["std"].get<double>(), std::sqrt(44.75e8 / 3.0), 1e-6);
  EXPECT_EQ(s["min"], 1.0e5);
  EXPECT_EQ(s["max"], 1.9e5);
  EXPECT_EQ(s["count"], 4);
  Result<GumbelFit> fit = fit_gumbel({1.0e5, 1.4e5, 1.2e5, 1.9e5});
  ASSERT_TRUE(fit.ok());
  EXPECT_DOUBLE_EQ(s["gumbel_location"].get<double>(), fit->location);
  EXPECT_DOUBLE_EQ(s["gumbel_scale"].get<double>(), fit->scale);
  EXPECT_DOUBLE_EQ(s["expected_max"].get<double>(), gumbel_expected_max(*fit, 18.0));
  EXPECT_DOUBLE_EQ(s["return_level"].get<double>(), gumbel_return_level(*fit, 18.0));
  ASSERT_TRUE(s["return_level_ci"].is_array());
  EXPECT_LT(s["return_level_ci"][0].get<double>(), s["return_level"].get<double>());
  EXPECT_GT(s["return_level_ci"][1].get<double>(), s["return_level"].get<double>());
  EXPECT_TRUE(s["anderson_darling"].is_number());
  // Mooring and offset maxima come from their own summary sections.
  EXPECT_DOUBLE_EQ(row0["stats"]["mooring_load_n"]["mean"].get<double>(), 2.75e5);
  EXPECT_DOUBLE_EQ(row0["stats"]["offset_m"]["max"].get<double>(), 0.19);

  // The failed job leaves a hole, and the statistics are over the three others.
  const json& row1 = r["rows"][1];
  EXPECT_TRUE(row1["maxima"]["ice_load_n"][2].is_null());
  EXPECT_EQ(row1["stats"]["ice_load_n"]["count"], 3);
  EXPECT_DOUBLE_EQ(row1["stats"]["ice_load_n"]["mean"].get<double>(),
                   (3.0e5 + 3.5e5 + 2.6e5) / 3.0);
  EXPECT_EQ(row1["status"], json({{"failed", 1}, {"successful", 3}}));
}

TEST(StudyResults, OneSeedHasNoSpreadAndNoFit) {
  ParsedStudy st = parse_study({{"base", {{"type", "moored"}, {"duration_s", 600}}}});
  ASSERT_TRUE(st.ok());
  StudyJobOutcome o{5, 0, st.seeds[0], "successful", summary(1e5, 1e5, 0.1), 600.0};
  const json r = study_results_json(st.resolved, {o});
  const json& s = r["rows"][0]["stats"]["ice_load_n"];
  EXPECT_EQ(s["mean"], 1e5);
  EXPECT_TRUE(s["std"].is_null());
  EXPECT_TRUE(s["gumbel_scale"].is_null());
  EXPECT_TRUE(s["return_level"].is_null());
}

TEST(StudyResults, CsvHasOneRowPerPointWithFlattenedColumns) {
  const Fixture f = fixture();
  const std::string csv = study_results_csv(study_results_json(f.study.resolved, f.jobs));
  std::istringstream in(csv);
  std::string head, row0, row1, extra;
  std::getline(in, head);
  std::getline(in, row0);
  std::getline(in, row1);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(
      head.rfind("/ice/concentration,jobs,exposure_over_run,ice_load_n.count,ice_load_n.mean,", 0),
      0u)
      << head;
  EXPECT_NE(head.find("ice_load_n.return_level_ci_lo,ice_load_n.return_level_ci_hi"),
            std::string::npos);
  EXPECT_NE(head.find("offset_m.seed_4"), std::string::npos);
  EXPECT_EQ(row0.rfind("0.2,10 11 12 13,18.0,4,137500.0,", 0), 0u) << row0;
  // Same number of cells in every line.
  const auto cells = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(cells(row0), cells(head));
  EXPECT_EQ(cells(row1), cells(head));
  // The failed seed's maximum is an empty cell.
  EXPECT_NE(row1.find("260000.0"), std::string::npos);
}

TEST(StudyResults, PlotsAChannelAgainstAFieldWithUnits) {
  const Fixture f = fixture();
  const json r = study_results_json(f.study.resolved, f.jobs);
  Result<std::string> svg = study_plot_svg(f.study.resolved, r, "/ice/concentration", "ice_load_n");
  ASSERT_TRUE(svg.ok()) << svg.status().message();
  EXPECT_NE(svg->find("<svg"), std::string::npos);
  EXPECT_NE(svg->find("ice concentration"), std::string::npos);
  EXPECT_NE(svg->find("ice load (MN)"), std::string::npos);
  EXPECT_NE(svg->find("mean over seeds"), std::string::npos);
  EXPECT_NE(svg->find("c sweep"), std::string::npos);
  EXPECT_EQ(study_plot_svg(f.study.resolved, r, "/ice/thickness_m", "ice_load_n").status().code(),
            StatusCode::kInvalidArgument);
  Result<std::string> bad_y = study_plot_svg(f.study.resolved, r, "/ice/concentration", "load");
  EXPECT_EQ(bad_y.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad_y.status().message().find("ice_load_n"), std::string::npos);
}

}  // namespace
}  // namespace icedem::api
