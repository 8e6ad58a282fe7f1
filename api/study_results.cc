#include "api/study_results.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "api/plot_svg.h"
#include "core/extremes.h"

namespace icedem::api {

namespace {

using json = nlohmann::json;

json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json interval(const Interval& i) {
  return json::array({number_or_null(i.lo), number_or_null(i.hi)});
}

}  // namespace

json maxima_stats_json(const std::vector<double>& x, double exposure_over_run) {
  json s = {{"count", x.size()},
            {"mean", nullptr},
            {"std", nullptr},
            {"min", nullptr},
            {"max", nullptr},
            {"gumbel_location", nullptr},
            {"gumbel_scale", nullptr},
            {"gumbel_location_se", nullptr},
            {"gumbel_scale_se", nullptr},
            {"gumbel_location_ci", nullptr},
            {"gumbel_scale_ci", nullptr},
            {"expected_max", nullptr},
            {"return_level", nullptr},
            {"return_level_ci", nullptr},
            {"anderson_darling", nullptr},
            {"anderson_darling_5pct", nullptr}};
  if (x.empty()) return s;
  double sum = 0.0;
  for (double v : x) sum += v;
  const double n = static_cast<double>(x.size());
  const double mean = sum / n;
  s["mean"] = mean;
  s["min"] = *std::min_element(x.begin(), x.end());
  s["max"] = *std::max_element(x.begin(), x.end());
  if (x.size() >= 2) {
    double ss = 0.0;
    for (double v : x) ss += (v - mean) * (v - mean);
    s["std"] = std::sqrt(ss / (n - 1.0));  // the sample's (n - 1): seeds estimate a spread
  }
  Result<GumbelFit> fit = fit_gumbel(x);
  if (!fit.ok()) return s;
  s["gumbel_location"] = fit->location;
  s["gumbel_scale"] = fit->scale;
  s["gumbel_location_se"] = fit->location_se;
  s["gumbel_scale_se"] = fit->scale_se;
  s["anderson_darling"] = gumbel_anderson_darling(x, *fit);
  s["anderson_darling_5pct"] = gumbel_anderson_darling_critical_5pct(x.size());
  if (exposure_over_run > 0.0) s["expected_max"] = gumbel_expected_max(*fit, exposure_over_run);
  if (exposure_over_run > 1.0) {
    s["return_level"] = gumbel_return_level(*fit, exposure_over_run);
    Result<GumbelIntervals> ci =
        gumbel_profile_intervals(x, *fit, exposure_over_run, kStudyConfidence);
    if (ci.ok()) {
      s["gumbel_location_ci"] = interval(ci->location);
      s["gumbel_scale_ci"] = interval(ci->scale);
      s["return_level_ci"] = interval(ci->return_level);
    }
  }
  return s;
}

namespace {

// A CSV field: numbers as JSON writes them, strings and arrays quoted when needed.
std::string csv_field(const json& v) {
  if (v.is_null()) return "";
  std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

const char* const kStatColumns[] = {"count",
                                    "mean",
                                    "std",
                                    "min",
                                    "max",
                                    "gumbel_location",
                                    "gumbel_scale",
                                    "gumbel_location_se",
                                    "gumbel_scale_se",
                                    "expected_max",
                                    "return_level",
                                    "anderson_darling"};

}  // namespace

json block_extremes_json(const std::vector<double>& t_s, const std::vector<double>& values,
                         double block_s, double exposure_s) {
  const std::vector<double> maxima = block_maxima(t_s, values, block_s);
  const double over = exposure_s / block_s;
  return {{"block_s", block_s},
          {"blocks", maxima.size()},
          {"maxima", maxima},
          {"exposure_s", exposure_s},
          {"exposure_over_block", over},
          {"stats", maxima_stats_json(maxima, over)}};
}

const std::vector<StudyChannel>& study_channels() {
  static const std::vector<StudyChannel> kChannels = {
      {"ice_load_n", "ice_load", "max_n"},
      {"mooring_load_n", "mooring_load", "max_n"},
      {"offset_m", "offset", "max_m"},
      {"tow_load_n", "tow_load", "max_n"},
  };
  return kChannels;
}

json study_results_json(const json& study, const std::vector<StudyJobOutcome>& jobs) {
  const json& points = study.at("points");
  const std::vector<std::uint64_t> seeds = study.at("seeds").get<std::vector<std::uint64_t>>();
  const double exposure_s = study.at("exposure_s").get<double>();
  // The channels some job of the study reports (a towed study has no mooring load).
  std::vector<const StudyChannel*> channels;
  for (const StudyChannel& c : study_channels()) {
    for (const StudyJobOutcome& j : jobs) {
      if (j.summary && j.summary->contains(c.section)) {
        channels.push_back(&c);
        break;
      }
    }
  }
  json rows = json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    json row = {{"point", points[i]}, {"jobs", json::array()}};
    std::map<std::string, std::vector<json>> maxima;
    for (const StudyChannel* c : channels) maxima[c->name] = std::vector<json>(seeds.size());
    std::map<std::string, int> status;
    double duration_s = 0.0;
    for (const StudyJobOutcome& j : jobs) {
      if (j.point != i) continue;
      row["jobs"].push_back(std::to_string(j.job_id));
      ++status[j.status];
      duration_s = std::max(duration_s, j.duration_s);
      const auto k = std::find(seeds.begin(), seeds.end(), j.seed) - seeds.begin();
      if (!j.summary || static_cast<std::size_t>(k) >= seeds.size()) continue;
      for (const StudyChannel* c : channels) {
        const json* section = j.summary->contains(c->section) ? &(*j.summary)[c->section] : nullptr;
        if (section && section->contains(c->key) && (*section)[c->key].is_number()) {
          maxima[c->name][static_cast<std::size_t>(k)] = (*section)[c->key];
        }
      }
    }
    const double over_run = duration_s > 0.0 ? exposure_s / duration_s : 0.0;
    row["status"] = status;
    row["exposure_over_run"] = over_run > 0.0 ? json(over_run) : json(nullptr);
    json m = json::object(), st = json::object();
    for (const StudyChannel* c : channels) {
      std::vector<double> x;
      for (const json& v : maxima[c->name]) {
        if (v.is_number()) x.push_back(v.get<double>());
      }
      m[c->name] = maxima[c->name];
      st[c->name] = maxima_stats_json(x, over_run);
    }
    row["maxima"] = m;
    row["stats"] = st;
    rows.push_back(row);
  }
  json names = json::array();
  for (const StudyChannel* c : channels) names.push_back(c->name);
  return {{"fields", study.at("fields")},   {"seeds", seeds},    {"exposure_s", exposure_s},
          {"confidence", kStudyConfidence}, {"channels", names}, {"rows", rows}};
}

std::string study_results_csv(const json& results) {
  std::ostringstream out;
  const json& fields = results.at("fields");
  const json& channels = results.at("channels");
  const json& seeds = results.at("seeds");
  std::vector<std::string> head;
  for (const json& f : fields) head.push_back(f.get<std::string>());
  head.push_back("jobs");
  head.push_back("exposure_over_run");
  for (const json& c : channels) {
    const std::string n = c.get<std::string>();
    for (const char* s : kStatColumns) head.push_back(n + "." + s);
    for (const char* s : {"gumbel_location_ci", "gumbel_scale_ci", "return_level_ci"}) {
      head.push_back(n + "." + s + "_lo");
      head.push_back(n + "." + s + "_hi");
    }
    for (const json& seed : seeds) head.push_back(n + ".seed_" + seed.dump());
  }
  for (std::size_t k = 0; k < head.size(); ++k) out << (k ? "," : "") << csv_field(head[k]);
  out << "\n";
  for (const json& row : results.at("rows")) {
    std::vector<std::string> cells;
    for (const json& f : fields) {
      const std::string key = f.get<std::string>();
      cells.push_back(row["point"].contains(key) ? csv_field(row["point"][key]) : "");
    }
    std::string ids;
    for (const json& id : row["jobs"]) {
      if (!ids.empty()) ids += ' ';
      ids += id.get<std::string>();
    }
    cells.push_back(ids);
    cells.push_back(csv_field(row["exposure_over_run"]));
    for (const json& c : channels) {
      const json& st = row["stats"][c.get<std::string>()];
      for (const char* s : kStatColumns) cells.push_back(csv_field(st[s]));
      for (const char* s : {"gumbel_location_ci", "gumbel_scale_ci", "return_level_ci"}) {
        cells.push_back(st[s].is_array() ? csv_field(st[s][0]) : "");
        cells.push_back(st[s].is_array() ? csv_field(st[s][1]) : "");
      }
      for (const json& v : row["maxima"][c.get<std::string>()]) cells.push_back(csv_field(v));
    }
    for (std::size_t k = 0; k < cells.size(); ++k) out << (k ? "," : "") << cells[k];
    out << "\n";
  }
  return out.str();
}

namespace {

// An axis title from a field pointer or channel name: the last token's words, with
// the unit its suffix names ("/ice/thickness_m" -> "ice thickness (m)").
std::string title_with_unit(const std::string& name, double* scale) {
  std::string words = name;
  if (!words.empty() && words[0] == '/') words.erase(0, 1);
  std::replace(words.begin(), words.end(), '/', ' ');
  std::replace(words.begin(), words.end(), '_', ' ');
  static const std::pair<const char*, const char*> kUnits[] = {
      {" m s", "m/s"}, {" kg m3", "kg/m^3"}, {" pa", "Pa"}, {" n m", "N/m"},
      {" deg", "deg"}, {" n", "MN"},         {" m", "m"},   {" s", "s"}};
  *scale = 1.0;
  for (const auto& [suffix, unit] : kUnits) {
    const std::string sfx = suffix;
    if (words.size() > sfx.size() &&
        words.compare(words.size() - sfx.size(), sfx.size(), sfx) == 0) {
      words.erase(words.size() - sfx.size());
      if (std::string(unit) == "MN") *scale = 1e-6;  // loads read in MN
      return words + " (" + unit + ")";
    }
  }
  return words;
}

}  // namespace

Result<std::string> study_plot_svg(const json& study, const json& results, const std::string& x,
                                   const std::string& y) {
  const json& fields = study.at("fields");
  if (std::find(fields.begin(), fields.end(), json(x)) == fields.end()) {
    std::string names;
    for (const json& f : fields) names += (names.empty() ? "" : ", ") + f.get<std::string>();
    return Status::InvalidArgument("x must be one of the study's fields (" +
                                   (names.empty() ? std::string("none: it has one point") : names) +
                                   ")");
  }
  const json& channels = results.at("channels");
  if (std::find(channels.begin(), channels.end(), json(y)) == channels.end()) {
    std::string names;
    for (const json& c : channels) names += (names.empty() ? "" : ", ") + c.get<std::string>();
    return Status::InvalidArgument("y must be one of the study's channels (" + names + ")");
  }
  double x_scale = 1.0, y_scale = 1.0;
  Plot plot;
  plot.x.label = title_with_unit(x, &x_scale);
  plot.y.label = title_with_unit(y, &y_scale);
  x_scale = 1.0;  // fields are plotted in their own unit
  // The first component of a vector value (a drift [u, v]) is its along-drift part.
  PlotSeries mean{"mean over seeds", {}, {}, SeriesStyle::kLine, ""};
  PlotSeries lo{"min", {}, {}, SeriesStyle::kDashedLine, ""};
  PlotSeries hi{"max", {}, {}, SeriesStyle::kDashedLine, ""};
  std::vector<std::pair<double, const json*>> order;
  for (const json& row : results.at("rows")) {
    if (!row["point"].contains(x)) continue;
    const json& v = row["point"][x];
    const json& scalar = v.is_array() && !v.empty() ? v[0] : v;
    if (!scalar.is_number()) continue;
    order.push_back({scalar.get<double>(), &row});
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [xv, row] : order) {
    const json& st = (*row)["stats"][y];
    if (!st["mean"].is_number()) continue;
    for (PlotSeries* s : {&mean, &lo, &hi}) s->x.push_back(xv * x_scale);
    mean.y.push_back(st["mean"].get<double>() * y_scale);
    lo.y.push_back(st["min"].get<double>() * y_scale);
    hi.y.push_back(st["max"].get<double>() * y_scale);
  }
  plot.title = (study.value("name", std::string()).empty() ? std::string("study")
                                                           : study["name"].get<std::string>()) +
               ": maximum " + plot.y.label + " over " + std::to_string(study.at("seeds").size()) +
               (study.at("seeds").size() == 1 ? " seed" : " seeds");
  plot.series = {mean, lo, hi};
  return plot_to_svg(plot);
}

}  // namespace icedem::api
