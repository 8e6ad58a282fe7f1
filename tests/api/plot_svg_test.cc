// The report plotting helper (api/plot_svg.h).
#include "api/plot_svg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

namespace icedem::api {
namespace {

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

void expect_valid_document(const std::string& svg) {
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  EXPECT_EQ(count(svg, "<g"), count(svg, "</g>"));
  EXPECT_EQ(count(svg, "<text"), count(svg, "</text>"));
}

TEST(PlotSvg, LogTicksArePowersOfTen) {
  for (auto [lo, hi] : {std::pair{1e-12, 1.0}, {3e-7, 400.0}, {0.5, 2.0}, {2.0, 3.0}}) {
    const auto ticks = nice_ticks(lo, hi, AxisScale::kLog);
    ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
    EXPECT_LE(ticks.front(), lo * (1 + 1e-12));
    EXPECT_GE(ticks.back(), hi * (1 - 1e-12));
    for (double t : ticks) {
      const double d = std::log10(t);
      EXPECT_NEAR(d, std::round(d), 1e-9) << t;
    }
    EXPECT_LE(ticks.size(), 12u);
  }
}

TEST(PlotSvg, LinearTicksAreNiceAndCoverTheRange) {
  const auto ticks = nice_ticks(0.13, 9.7, AxisScale::kLinear, 6);
  ASSERT_GE(ticks.size(), 3u);
  EXPECT_LE(ticks.front(), 0.13);
  EXPECT_GE(ticks.back(), 9.7);
  const double step = ticks[1] - ticks[0];
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  EXPECT_TRUE(std::fabs(mantissa - 1) < 1e-9 || std::fabs(mantissa - 2) < 1e-9 ||
              std::fabs(mantissa - 5) < 1e-9)
      << step;
  for (size_t k = 1; k < ticks.size(); ++k) EXPECT_NEAR(ticks[k] - ticks[k - 1], step, 1e-9);
}

TEST(PlotSvg, PointsMapInsideThePlotArea) {
  Plot p;
  p.title = "impacts";
  p.x = {"kinetic energy (GJ)", AxisScale::kLog, {}, {}};
  p.y = {"peak force (MN)", AxisScale::kLog, {}, {}};
  PlotSeries pts{"DEM", {}, {}, SeriesStyle::kPoints, ""};
  for (int k = 0; k <= 12; ++k) {
    pts.x.push_back(std::pow(10.0, -k));
    pts.y.push_back(60.0 * std::pow(10.0, -0.532 * k));
  }
  p.series.push_back(pts);
  const PlotGeometry g = plot_geometry(p);
  EXPECT_LT(g.left, g.right);
  EXPECT_LT(g.top, g.bottom);
  for (size_t k = 0; k < pts.x.size(); ++k) {
    EXPECT_GE(g.px_x(pts.x[k]), g.left - 1e-9);
    EXPECT_LE(g.px_x(pts.x[k]), g.right + 1e-9);
    EXPECT_GE(g.px_y(pts.y[k]), g.top - 1e-9);
    EXPECT_LE(g.px_y(pts.y[k]), g.bottom + 1e-9);
  }
  // Larger values are further right and higher up.
  EXPECT_GT(g.px_x(1.0), g.px_x(1e-6));
  EXPECT_LT(g.px_y(60.0), g.px_y(1e-3));

  const std::string svg = plot_to_svg(p);
  expect_valid_document(svg);
  EXPECT_EQ(count(svg, "<circle cx="), 13 + 1);  // the points and the legend marker
  const std::regex circle("<circle cx=\"([-0-9.]+)\" cy=\"([-0-9.]+)\" r=\"2.5\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), circle); it != std::sregex_iterator();
       ++it) {
    const double cx = std::stod((*it)[1]), cy = std::stod((*it)[2]);
    EXPECT_GE(cx, g.left - 0.1);
    EXPECT_LE(cx, g.right + 0.1);
    EXPECT_GE(cy, g.top - 0.1);
    EXPECT_LE(cy, g.bottom + 0.1);
  }
  EXPECT_NE(svg.find("kinetic energy (GJ)"), std::string::npos);
  EXPECT_NE(svg.find("peak force (MN)"), std::string::npos);
  EXPECT_NE(svg.find(">impacts</text>"), std::string::npos);
}

TEST(PlotSvg, LegendNamesEverySeries) {
  Plot p;
  p.x.label = "time (s)";
  p.y.label = "force (MN)";
  p.series.push_back({"ice load", {0, 1, 2}, {0, 2, 1}, SeriesStyle::kLine, ""});
  p.series.push_back({"mooring load", {0, 1, 2}, {1, 1, 3}, SeriesStyle::kDashedLine, ""});
  p.series.push_back({"A & B <c>", {0, 1}, {0, 1}, SeriesStyle::kPoints, "#000000"});
  const std::string svg = plot_to_svg(p);
  expect_valid_document(svg);
  EXPECT_NE(svg.find(">ice load</text>"), std::string::npos);
  EXPECT_NE(svg.find(">mooring load</text>"), std::string::npos);
  EXPECT_NE(svg.find(">A &amp; B &lt;c&gt;</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"legend-entry\""), 3);
  EXPECT_EQ(count(svg, "<polyline"), 2);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
}

TEST(PlotSvg, EmptyAndDegenerateInputGiveAValidDocument) {
  Plot empty;
  expect_valid_document(plot_to_svg(empty));

  Plot one;
  one.series.push_back({"one point", {5.0}, {5.0}, SeriesStyle::kPoints, ""});
  const PlotGeometry g1 = plot_geometry(one);
  EXPECT_LT(g1.x_min, 5.0);
  EXPECT_GT(g1.x_max, 5.0);
  expect_valid_document(plot_to_svg(one));

  Plot flat;
  flat.series.push_back({"zero", {0, 1, 2}, {0, 0, 0}, SeriesStyle::kLine, ""});
  const PlotGeometry g2 = plot_geometry(flat);
  EXPECT_LT(g2.y_min, g2.y_max);
  expect_valid_document(plot_to_svg(flat));

  Plot bad_log;
  bad_log.x.scale = AxisScale::kLog;
  bad_log.y.scale = AxisScale::kLog;
  bad_log.series.push_back(
      {"bad", {0.0, -1.0, NAN, INFINITY, 10.0}, {1.0, 1.0, 1.0, 1.0, 0.0}, SeriesStyle::kLine, ""});
  const std::string svg = plot_to_svg(bad_log);
  expect_valid_document(svg);
  EXPECT_EQ(count(svg, "<polyline"), 0);  // nothing plottable
}

TEST(PlotSvg, LogTickLabelsUseSuperscripts) {
  EXPECT_EQ(tick_label(1.0, AxisScale::kLog, 0), "1");
  EXPECT_EQ(tick_label(100.0, AxisScale::kLog, 0), "100");
  EXPECT_NE(tick_label(1e-12, AxisScale::kLog, 0).find(">-12</tspan>"), std::string::npos);
  EXPECT_EQ(tick_label(0.5, AxisScale::kLinear, 0.1), "0.5");
  EXPECT_EQ(tick_label(1500, AxisScale::kLinear, 500), "1500");
}

}  // namespace
}  // namespace icedem::api
