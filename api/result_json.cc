#include "api/result_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <optional>
#include <sstream>

#include "api/series_text.h"

// A summary member that may be unknown (LineSummary::safety_factor without an MBL) is
// written null; nlohmann 3.11 has no std::optional support of its own.
namespace nlohmann {
template <typename T>
struct adl_serializer<std::optional<T>> {
  static void to_json(json& j, const std::optional<T>& v) { j = v ? json(*v) : json(nullptr); }
  static void from_json(const json& j, std::optional<T>& v) {
    v = j.is_null() ? std::nullopt : std::optional<T>(j.get<T>());
  }
};
}  // namespace nlohmann

// The summary's objects whose JSON keys are their member names (docs/api.md, "Stable
// names"); in the summary's types' own namespace, where nlohmann finds them.
namespace icedem {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(OffsetSummary, max_m, max_x_m, min_x_m, max_y_m, min_y_m,
                                   max_abs_yaw_rad)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LineSummary, heading_deg, max_tension_n, max_anchor_horizontal_n,
                                   max_anchor_vertical_n, safety_factor)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MooringSummary, kx_n_m, ky_n_m, krot_nm_rad, natural_period_s,
                                   damping_kx_n_m, damping_ky_n_m, damping_krot_nm_rad, lines)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FloeSizeBin, lo_m, hi_m, count)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(IceFieldSummary, floes, generators, concentration,
                                   mean_floe_size_m, min_floe_size_m, max_floe_size_m,
                                   removed_floes, size_histogram)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ImpactRecord, kinetic_energy_gj, peak_force_mn, impact_speed_m_s,
                                   rebound_speed_m_s, size_m, thickness_m)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ImpactSummary, coefficient, exponent, impacts)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NumericsSummary, time_step_s, steps, floe_steps,
                                   invalid_contacts, capped_contacts, max_pressure_pa,
                                   outflow_floes)
}  // namespace icedem

namespace icedem::api {

using nlohmann::json;

namespace {
// LoadStatistics is the core's generic statistics: the unit is the summary's.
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
  if (s.offset) j["offset"] = *s.offset;
  if (s.mooring) {
    j["mooring"] = *s.mooring;
    // A mooring summary without per-line results has no "lines" key (a run always has
    // results: every mooring has a line; a summary built by hand may not).
    if (s.mooring->lines.empty()) j["mooring"].erase("lines");
  }
  if (s.ice_field) j["ice_field"] = *s.ice_field;
  if (s.impact) j["impact"] = *s.impact;
  const NumericsSummary& n = s.numerics;
  j["numerics"] = n;
  j["numerics"]["wall_time_s"] = wall_time_s;
  j["numerics"]["floe_steps_per_s"] = wall_time_s > 0.0 ? n.floe_steps / wall_time_s : 0.0;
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
      return Status::InvalidArgument("names an unknown channel \"" + name +
                                     "\" (this job's channels: " + known + ")");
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
