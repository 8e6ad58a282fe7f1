// Serialisation of results under the stable names of docs/api.md (api/result_json.h).
#include "api/result_json.h"

#include <gtest/gtest.h>

#include <sstream>

namespace icedem::api {
namespace {

Series sample_series() {
  Series s;
  s.channels = {"t_s", "ice_global_n", "offset_x_m"};
  s.columns = {{0.0, 0.5, 1.0, 1.5, 2.0},
               {0.0, 10.0, 20.0, 30.0, 40.0},
               {0.1, 0.2, 0.30000000000000004, 0.4, 0.5}};
  return s;
}

TEST(ResultJson, SummaryHasTheContractNames) {
  Summary s;
  s.ice_load = LoadStatistics{5, 1, 2, 0.5, 4, 4.9};
  s.mooring_load = LoadStatistics{6, 1, 2, 0.5, 4, 4.9};
  s.offset = OffsetSummary{1, 1, -0.5, 0.2, -0.2, 0.01};
  s.mooring = MooringSummary{3e6, 3e6, 6e8, 18.9, 3.1e6, 3.1e6, 6.3e8, {}};
  s.numerics.floe_steps = 1000;
  s.numerics.steps = 10;
  const auto j = summary_to_json(s, ScenarioType::kMoored, 2.0);
  for (const char* k : {"max_n", "mean_n", "std_n", "p50_n", "p90_n", "p99_n"}) {
    EXPECT_TRUE(j["ice_load"].contains(k)) << k;
    EXPECT_TRUE(j["mooring_load"].contains(k)) << k;
  }
  for (const char* k : {"max_m", "max_x_m", "min_x_m", "max_y_m", "min_y_m", "max_abs_yaw_rad"}) {
    EXPECT_TRUE(j["offset"].contains(k)) << k;
  }
  for (const char* k : {"kx_n_m", "ky_n_m", "krot_nm_rad", "natural_period_s"}) {
    EXPECT_TRUE(j["mooring"].contains(k)) << k;
  }
  EXPECT_FALSE(j["mooring"].contains("lines"));  // no per-line results: no key
  EXPECT_EQ(j["numerics"]["floe_steps_per_s"], 500.0);
  EXPECT_EQ(j["numerics"]["wall_time_s"], 2.0);
  EXPECT_FALSE(j.contains("impact"));  // objects that do not apply are absent
  EXPECT_FALSE(j.contains("tow_load"));
}

TEST(ResultJson, MooringLinesCarryTheirMaximaAndASafetyFactorOrNull) {
  Summary s;
  MooringSummary m;
  m.lines.push_back({15.0, 3.1e6, 3.1e6, 0.0, 4.0});
  m.lines.push_back({45.0, 2.0e6, 1.9e6, 1.0e5, std::nullopt});
  s.mooring = m;
  const auto j = summary_to_json(s, ScenarioType::kMoored, 1.0);
  ASSERT_TRUE(j["mooring"]["lines"].is_array());
  ASSERT_EQ(j["mooring"]["lines"].size(), 2u);
  const auto& a = j["mooring"]["lines"][0];
  EXPECT_EQ(a["heading_deg"], 15.0);
  EXPECT_EQ(a["max_tension_n"], 3.1e6);
  EXPECT_EQ(a["max_anchor_horizontal_n"], 3.1e6);
  EXPECT_EQ(a["max_anchor_vertical_n"], 0.0);
  EXPECT_EQ(a["safety_factor"], 4.0);
  const auto& b = j["mooring"]["lines"][1];
  EXPECT_EQ(b["max_anchor_vertical_n"], 1.0e5);
  ASSERT_TRUE(b.contains("safety_factor"));
  EXPECT_TRUE(b["safety_factor"].is_null());
  EXPECT_EQ(channel_unit("line_12_tension_n"), "N");
}

TEST(ResultJson, CsvHasAHeaderAndRoundTripsNumbers) {
  const Series s = sample_series();
  const auto ch = select_channels(s, {});
  const auto rows = select_rows(s, {});
  ASSERT_TRUE(ch.ok() && rows.ok());
  const std::string csv = series_to_csv(s, *ch, *rows);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,ice_global_n,offset_x_m");
  int n = 0;
  double last = 0.0;
  while (std::getline(in, line)) {
    ++n;
    last = std::stod(line.substr(line.rfind(',') + 1));
  }
  EXPECT_EQ(n, 5);
  EXPECT_EQ(last, 0.5);
  EXPECT_NE(csv.find("0.30000000000000004"), std::string::npos);  // 17 digits: exact
}

TEST(ResultJson, QuerySelectsChannelsWindowAndDecimation) {
  const Series s = sample_series();
  SeriesQuery q;
  q.channels = {"offset_x_m"};
  q.from_s = 0.5;
  q.to_s = 2.0;
  q.every = 2;
  const auto ch = select_channels(s, q);
  const auto rows = select_rows(s, q);
  ASSERT_TRUE(ch.ok() && rows.ok());
  const auto j = series_to_json(s, *ch, *rows);
  EXPECT_EQ(j["channels"], nlohmann::json::array({"offset_x_m"}));
  EXPECT_EQ(j["units"]["offset_x_m"], "m");
  EXPECT_EQ(j["samples"], 2);  // t = 0.5 and 1.5
  EXPECT_EQ(j["data"]["offset_x_m"][1], 0.4);
  q.channels = {"nope"};
  const auto bad = select_channels(s, q);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("unknown channel"), std::string::npos);
  q.channels = {};
  q.every = 0;
  EXPECT_FALSE(select_rows(s, q).ok());
  // The query parameter at fault is named for the 400 answer's errors.
  std::string parameter;
  const auto every = select_rows(s, q, &parameter);
  ASSERT_FALSE(every.ok());
  EXPECT_EQ(parameter, "every");
  EXPECT_EQ(every.status().message(), "must be an integer >= 1");
  q.every = 1;
  q.from_s = 2.0;
  q.to_s = 1.0;
  const auto window = select_rows(s, q, &parameter);
  ASSERT_FALSE(window.ok());
  EXPECT_EQ(parameter, "from_s");
  EXPECT_EQ(window.status().message(), "must be <= to_s");
}

TEST(ResultJson, UnitsComeFromTheNameSuffix) {
  EXPECT_EQ(channel_unit("ice_fx_n"), "N");
  EXPECT_EQ(channel_unit("ice_mz_nm"), "N m");
  EXPECT_EQ(channel_unit("t_s"), "s");
  EXPECT_EQ(channel_unit("yaw_rad"), "rad");
  EXPECT_EQ(channel_unit("kinetic_energy_gj"), "GJ");
  EXPECT_EQ(channel_unit("impact"), "1");
}

TEST(ResultJson, FrameSvgDrawsIceStructureLinesScaleAndTime) {
  Frame f;
  f.t_s = 12.5;
  f.floes = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{20, 0}, {30, 0}, {25, 8}}};
  f.structures = {{{40, 0}, {50, 0}, {50, 10}, {40, 10}}};
  f.lines = {{{45, 5}, {200, 5}}};
  const std::string svg = frame_to_svg(f);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 5, true);
  size_t polygons = 0;
  for (size_t p = svg.find("<polygon"); p != std::string::npos; p = svg.find("<polygon", p + 1)) {
    ++polygons;
  }
  EXPECT_EQ(polygons, 3u);
  EXPECT_NE(svg.find("<line"), std::string::npos);
  EXPECT_NE(svg.find("t = 12.5 s"), std::string::npos);
  EXPECT_NE(svg.find(" m</text>"), std::string::npos);  // the scale bar's label
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

}  // namespace
}  // namespace icedem::api
