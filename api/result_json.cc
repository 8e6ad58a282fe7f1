#include "api/result_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "api/series_text.h"

namespace icedem::api {

using nlohmann::json;

namespace {
json stats_json(const LoadStatistics& s) {
  return {{"max_n", s.max}, {"mean_n", s.mean}, {"std_n", s.std},
          {"p50_n", s.p50}, {"p90_n", s.p90},   {"p99_n", s.p99}};
}
}  // namespace

json summary_to_json(const Summary& s, ScenarioType type, double wall_time_s) {
  json j = json::object();
  if (s.ice_load) j["ice_load"] = stats_json(*s.ice_load);
  if (s.mooring_load) j["mooring_load"] = stats_json(*s.mooring_load);
  if (s.tow_load) j["tow_load"] = stats_json(*s.tow_load);
  if (s.offset) {
    const OffsetSummary& o = *s.offset;
    j["offset"] = {{"max_m", o.max_m},     {"max_x_m", o.max_x_m},
                   {"min_x_m", o.min_x_m}, {"max_y_m", o.max_y_m},
                   {"min_y_m", o.min_y_m}, {"max_abs_yaw_rad", o.max_abs_yaw_rad}};
  }
  if (s.mooring) {
    const MooringSummary& m = *s.mooring;
    j["mooring"] = {{"kx_n_m", m.kx_n_m},
                    {"ky_n_m", m.ky_n_m},
                    {"krot_nm_rad", m.krot_nm_rad},
                    {"natural_period_s", m.natural_period_s},
                    {"damping_kx_n_m", m.damping_kx_n_m},
                    {"damping_ky_n_m", m.damping_ky_n_m},
                    {"damping_krot_nm_rad", m.damping_krot_nm_rad}};
    if (!m.lines.empty()) {
      json lines = json::array();
      for (const LineSummary& l : m.lines) {
        lines.push_back(
            {{"heading_deg", l.heading_deg},
             {"max_tension_n", l.max_tension_n},
             {"max_anchor_horizontal_n", l.max_anchor_horizontal_n},
             {"max_anchor_vertical_n", l.max_anchor_vertical_n},
             {"safety_factor", l.safety_factor ? json(*l.safety_factor) : json(nullptr)}});
      }
      j["mooring"]["lines"] = std::move(lines);
    }
  }
  if (s.ice_field) {
    const IceFieldSummary& f = *s.ice_field;
    json hist = json::array();
    for (const auto& bin : f.histogram) {
      hist.push_back({{"lo_m", bin.lo_m}, {"hi_m", bin.hi_m}, {"count", bin.count}});
    }
    j["ice_field"] = {{"floes", f.floes},
                      {"generators", f.generators},
                      {"concentration", f.concentration},
                      {"mean_floe_size_m", f.mean_floe_size_m},
                      {"min_floe_size_m", f.min_floe_size_m},
                      {"max_floe_size_m", f.max_floe_size_m},
                      {"removed_floes", f.removed_floes},
                      {"size_histogram", hist}};
  }
  if (s.impact) {
    json impacts = json::array();
    for (const auto& r : s.impact->impacts) {
      impacts.push_back({{"kinetic_energy_gj", r.kinetic_energy_gj},
                         {"peak_force_mn", r.peak_force_mn},
                         {"impact_speed_m_s", r.impact_speed_m_s},
                         {"rebound_speed_m_s", r.rebound_speed_m_s},
                         {"size_m", r.size_m},
                         {"thickness_m", r.thickness_m}});
    }
    j["impact"] = {{"coefficient", s.impact->coefficient},
                   {"exponent", s.impact->exponent},
                   {"impacts", impacts}};
  }
  const NumericsSummary& n = s.numerics;
  j["numerics"] = {{"time_step_s", n.time_step_s},
                   {"steps", n.steps},
                   {"wall_time_s", wall_time_s},
                   {"floe_steps_per_s", wall_time_s > 0.0 ? n.floe_steps / wall_time_s : 0.0},
                   {"floe_steps", n.floe_steps},
                   {"invalid_contacts", n.invalid_contacts},
                   {"capped_contacts", n.capped_contacts},
                   {"max_pressure_pa", n.max_pressure_pa},
                   {"outflow_floes", n.outflow_floes}};
  (void)type;
  return j;
}

Result<std::vector<int>> select_channels(const Series& series, const SeriesQuery& query) {
  std::vector<int> out;
  if (query.channels.empty()) {
    for (size_t c = 0; c < series.channels.size(); ++c) out.push_back(static_cast<int>(c));
    return out;
  }
  for (const auto& name : query.channels) {
    const int c = series.index_of(name);
    if (c < 0) {
      std::string known;
      for (const auto& ch : series.channels) known += (known.empty() ? "" : ", ") + ch;
      return Status::InvalidArgument("unknown channel \"" + name + "\" (channels: " + known + ")");
    }
    out.push_back(c);
  }
  return out;
}

Result<std::vector<size_t>> select_rows(const Series& series, const SeriesQuery& query,
                                        std::string* parameter) {
  // Query parameters are no scenario field: a Status cannot name them, the caller is told.
  const auto refuse = [parameter](const char* name, const char* rule) {
    if (parameter != nullptr) *parameter = name;
    return Status::InvalidArgument(rule);
  };
  if (query.every < 1) return refuse("every", "must be an integer >= 1");
  if (query.from_s > query.to_s) return refuse("from_s", "must be <= to_s");
  std::vector<size_t> rows;
  const int t = series.index_of("t_s");
  const size_t n = series.samples();
  size_t kept = 0;
  for (size_t k = 0; k < n; ++k) {
    if (t >= 0) {
      const double time = series.columns[static_cast<size_t>(t)][k];
      if (time < query.from_s || time > query.to_s) continue;
    }
    if (kept++ % static_cast<size_t>(query.every) == 0) rows.push_back(k);
  }
  return rows;
}

std::string format_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string series_to_csv(const Series& series, const std::vector<int>& channels,
                          const std::vector<size_t>& rows) {
  std::string out;
  SeriesText(series, channels, rows, SeriesFormat::kCsv).append_rest(&out);
  return out;
}

std::string channel_unit(const std::string& name) {
  static const std::vector<std::pair<std::string, std::string>> kSuffixes = {
      {"_nm_rad", "N m/rad"}, {"_n_m", "N/m"}, {"_m_s", "m/s"}, {"_nm", "N m"}, {"_mn", "MN"},
      {"_gj", "GJ"},          {"_rad", "rad"}, {"_n", "N"},     {"_m", "m"},    {"_s", "s"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return unit;
    }
  }
  return "1";
}

json series_to_json(const Series& series, const std::vector<int>& channels,
                    const std::vector<size_t>& rows) {
  json names = json::array(), units = json::object(), data = json::object();
  for (int c : channels) {
    const std::string& name = series.channels[static_cast<size_t>(c)];
    names.push_back(name);
    units[name] = channel_unit(name);
    json col = json::array();
    for (size_t k : rows) col.push_back(series.columns[static_cast<size_t>(c)][k]);
    data[name] = std::move(col);
  }
  return {{"channels", names}, {"units", units}, {"samples", rows.size()}, {"data", data}};
}

std::string frame_to_svg(const Frame& frame) {
  // View: the box around the floes and structures (lines may reach far beyond: they
  // are drawn but do not set the view), with a 5% margin.
  double lox = HUGE_VAL, loy = HUGE_VAL, hix = -HUGE_VAL, hiy = -HUGE_VAL;
  auto extend = [&](const std::vector<Vec2>& poly) {
    for (const Vec2& v : poly) {
      lox = std::min(lox, v.x), loy = std::min(loy, v.y);
      hix = std::max(hix, v.x), hiy = std::max(hiy, v.y);
    }
  };
  for (const auto& f : frame.floes) extend(f);
  for (const auto& s : frame.structures) {
    // Walls can be kilometres long: let them extend the view only along floes' range.
    extend(s);
  }
  if (!std::isfinite(lox)) lox = loy = -100.0, hix = hiy = 100.0;
  const double w = hix - lox, h = hiy - loy;
  lox -= 0.05 * w, hix += 0.05 * w, loy -= 0.05 * h, hiy += 0.05 * h;
  const double width_px = 1000.0;
  const double scale = width_px / (hix - lox);
  const double height_px = std::max(100.0, (hiy - loy) * scale);
  auto X = [&](double x) { return (x - lox) * scale; };
  auto Y = [&](double y) { return (hiy - y) * scale; };  // y up
  std::ostringstream out;
  out.precision(6);
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_px << "\" height=\""
      << height_px << "\" viewBox=\"0 0 " << width_px << " " << height_px << "\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"#1f4e79\"/>\n";
  auto polygon = [&](const std::vector<Vec2>& poly, const char* fill, const char* stroke) {
    out << "<polygon points=\"";
    for (const Vec2& v : poly) out << X(v.x) << "," << Y(v.y) << " ";
    out << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"0.5\"/>\n";
  };
  for (const auto& f : frame.floes) polygon(f, "#f4f8fb", "#9fb8cc");
  for (const auto& l : frame.lines) {
    out << "<line x1=\"" << X(l.first.x) << "\" y1=\"" << Y(l.first.y) << "\" x2=\""
        << X(l.second.x) << "\" y2=\"" << Y(l.second.y)
        << "\" stroke=\"#ffb000\" stroke-width=\"1.5\"/>\n";
  }
  for (const auto& s : frame.structures) polygon(s, "#c0392b", "#7b241c");
  // Scale bar: a round length near a fifth of the view.
  const double target = (hix - lox) / 5.0;
  const double pow10 = std::pow(10.0, std::floor(std::log10(target)));
  double bar = pow10;
  for (double m : {2.0, 5.0, 10.0}) {
    if (m * pow10 <= target) bar = m * pow10;
  }
  const double bx = 20.0, by = height_px - 20.0;
  out << "<rect x=\"" << bx << "\" y=\"" << by - 6 << "\" width=\"" << bar * scale
      << "\" height=\"6\" fill=\"#ffffff\"/>\n";
  out << "<text x=\"" << bx << "\" y=\"" << by - 10
      << "\" fill=\"#ffffff\" font-family=\"sans-serif\" font-size=\"14\">" << bar << " m</text>\n";
  out << "<text x=\"" << width_px - 20
      << "\" y=\"24\" text-anchor=\"end\" fill=\"#ffffff\" "
         "font-family=\"sans-serif\" font-size=\"16\">t = "
      << std::fixed << std::setprecision(1) << frame.t_s << " s</text>\n";
  out << "</svg>\n";
  return out.str();
}

}  // namespace icedem::api
