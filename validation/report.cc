#include "validation/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>

#include "api/plot_svg.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "core/run.h"
#include "validation/references.h"

namespace icedem::validation {

namespace {

using nlohmann::json;

// ---- formatting ----------------------------------------------------------------

// "3.13e6": %.3g without the exponent's sign and leading zeros, as the paper writes it.
std::string sci(double v) {
  std::string s = fmt(v);
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exp = s.substr(e + 1);
  const bool negative = !exp.empty() && exp[0] == '-';
  if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) exp.erase(0, 1);
  while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
  return s.substr(0, e + 1) + (negative ? "-" : "") + exp;
}

// A fraction as a whole percentage: 0.25 -> "25%".
std::string pct(double fraction) {
  return fmt(fraction * 100) + "%";
}

// "a, b and c" (last = " and ") or "a, b, c" (last = ", ").
std::string join(const std::vector<std::string>& items, const std::string& sep,
                 const std::string& last) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? last : sep;
    out += items[i];
  }
  return out;
}

// The moduli of the impact references in MPa: {"1", "10", "100"}.
std::vector<std::string> moduli_mpa() {
  std::vector<std::string> out;
  for (const ImpactReference& r : references().impact.moduli)
    out.push_back(fmt(r.elastic_modulus_pa / 1e6));
  return out;
}

// "[1.8, 2.6]": the growth band.
std::string growth_band_text() {
  const References& R = references();
  return "[" + fixed(R.impact.growth_band.lo, 1) + ", " + fixed(R.impact.growth_band.hi, 1) + "]";
}

// "h 1 m, drift 0.5 m/s, 50 m floes": the case study's ice.
std::string case_study_ice() {
  const References& R = references();
  return "h " + fmt(R.case_study.thickness_m) + " m, drift " + fmt(R.case_study.current_m_s) +
         " m/s, " + fmt(R.case_study.mean_floe_size_m) + " m floes";
}

// "a 400 x 400 m field, 400 s": the --quick case study.
std::string quick_field() {
  const References& R = references();
  return "a " + fmt(R.case_study.quick_field_m) + " x " + fmt(R.case_study.quick_field_m) +
         " m field, " + fmt(R.case_study.quick_duration_s) + " s";
}

// "20%": a concentration as the peaks' names write it.
std::string cover(double concentration) {
  return fixed(concentration * 100, 0) + "%";
}

// A whole number of the table as a JSON integer (a duration or a length as a request
// writes it: 400, not 400.0).
json whole(double v) {
  return json(static_cast<int64_t>(v));
}

std::string pass(bool ok) {
  return ok ? "**pass**" : "**FAIL**";
}

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

const std::vector<double>* channel(const RunResult& r, const std::string& name) {
  const int c = r.series.index_of(name);
  return c < 0 ? nullptr : &r.series.columns[static_cast<size_t>(c)];
}

std::vector<double> scaled(const std::vector<double>& v, double factor) {
  std::vector<double> out(v.size());
  for (size_t k = 0; k < v.size(); ++k) out[k] = v[k] * factor;
  return out;
}

// Every k-th sample, so that a long series stays a small SVG (the plot is 600 px wide).
std::vector<double> thin(const std::vector<double>& v, size_t max_points = 3000) {
  if (v.size() <= max_points) return v;
  const size_t every = (v.size() + max_points - 1) / max_points;
  std::vector<double> out;
  for (size_t k = 0; k < v.size(); k += every) out.push_back(v[k]);
  return out;
}

// ---- the report ----------------------------------------------------------------

struct Report {
  std::ostringstream md;
  json doc;
  std::vector<Check> checks;
  std::vector<Target> targets;
  std::vector<std::pair<std::string, std::string>> files;  // name, content

  void add_check(const std::string& name, double value, const std::string& target, bool passed) {
    checks.push_back({name, value, target, passed});
  }
  void add_target(Target t) { targets.push_back(std::move(t)); }
  void add_svg(const std::string& name, const std::string& svg) { files.emplace_back(name, svg); }
  void add_plot(const std::string& name, const api::Plot& plot) {
    add_svg(name, api::plot_to_svg(plot));
  }
};

std::string failure_line(const JobOutcome& o) {
  std::string e = o.error;
  std::replace(e.begin(), e.end(), '\n', ' ');
  return "The run failed: `" + e + "`\n\n";
}

// The impact calibration at the moduli of references().impact.moduli: `impacts[i]` is the
// `timco` run at references().impact.moduli[i].elastic_modulus_pa.
void impact_section(Report& rep, const std::vector<const JobOutcome*>& impacts) {
  const References& R = references();
  const std::vector<ImpactReference>& refs = R.impact.moduli;
  const std::string exponent = fmt(R.impact.exponent);
  std::ostringstream& md = rep.md;
  md << "## 1. Impact calibration (docs/model.md §6.1)\n\n";
  const size_t n = refs.size();
  std::vector<double> a(n, kNaN);
  std::vector<const ImpactSummary*> fits(n, nullptr);
  for (size_t i = 0; i < n; ++i) {
    const JobOutcome& o = *impacts[i];
    if (o.ok() && o.run().summary.impact) {
      fits[i] = &*o.run().summary.impact;
      a[i] = fits[i]->coefficient;
    }
  }
  double emin = std::numeric_limits<double>::infinity(), emax = 0.0;
  for (const ImpactSummary* im : fits) {
    if (im == nullptr) continue;
    for (const ImpactRecord& r : im->impacts) {
      emin = std::min(emin, r.kinetic_energy_gj);
      emax = std::max(emax, r.kinetic_energy_gj);
    }
  }
  if (!(emax > 0.0)) emin = 1e-12, emax = 1.0;
  const ImpactSummary* any = nullptr;
  for (const ImpactSummary* im : fits) any = any != nullptr ? any : im;
  md << "The `timco` preset at E = " << join(moduli_mpa(), ", ", " and ")
     << " MPa (`contact.elastic_modulus_pa`): "
     << (any != nullptr ? std::to_string(any->impacts.size()) : std::string("n/a"))
     << " single floes per modulus driven into a rigid wall, kinetic energy " << fmt(emin, 2)
     << " to " << fmt(emax, 2) << " GJ (log-uniform), longest edge to the wall. Fit of F = a "
     << "E_k^" << exponent
     << " (MN, GJ), least squares in log space, exponent held, as the paper's Fig. 6 "
        "does at the same three moduli. Targets: each a within "
     << pct(R.impact.tolerance) << " of the paper's, and the growth of a per decade of E in "
     << growth_band_text() << " (the paper's is ";
  {
    std::vector<double> paper_a;
    for (const ImpactReference& ref : refs) paper_a.push_back(ref.paper_coefficient);
    std::vector<std::string> growths;
    for (double g : growth_ratios(paper_a)) growths.push_back("x" + fixed(g, 2));
    md << join(growths, ", ", " and ");
  }
  md << ").\n\n"
     << "| E (MPa) | impacts | fitted a | paper a | target | factor (paper / ours) | result "
        "|\n|---|---|---|---|---|---|---|\n";
  json moduli = json::array();
  for (size_t i = 0; i < n; ++i) {
    const ImpactReference& ref = refs[i];
    const std::string mpa = fmt(ref.elastic_modulus_pa / 1e6);
    Target t{"impact: a at " + mpa + " MPa within " + pct(R.impact.tolerance) + " of " +
                 fixed(ref.paper_coefficient, 1),
             a[i],
             (1.0 - R.impact.tolerance) * ref.paper_coefficient,
             (1.0 + R.impact.tolerance) * ref.paper_coefficient,
             "",
             "[" + fixed((1.0 - R.impact.tolerance) * ref.paper_coefficient, 1) + ", " +
                 fixed((1.0 + R.impact.tolerance) * ref.paper_coefficient, 1) + "]"};
    md << "| " << mpa << " | " << (fits[i] != nullptr ? fits[i]->impacts.size() : 0) << " | "
       << fixed(a[i], 1) << " | " << fixed(ref.paper_coefficient, 1) << " | " << t.band_text
       << " | " << fixed(t.factor(), 3) << " | " << target_verdict(t) << " |\n";
    json imp = json::array();
    if (fits[i] != nullptr) {
      for (const ImpactRecord& r : fits[i]->impacts) {
        imp.push_back({{"kinetic_energy_gj", r.kinetic_energy_gj},
                       {"peak_force_mn", r.peak_force_mn},
                       {"size_m", r.size_m},
                       {"thickness_m", r.thickness_m},
                       {"impact_speed_m_s", r.impact_speed_m_s}});
      }
    }
    moduli.push_back({{"elastic_modulus_pa", ref.elastic_modulus_pa},
                      {"count", fits[i] != nullptr ? fits[i]->impacts.size() : 0},
                      {"coefficient", number(a[i])},
                      {"exponent", number(fits[i] != nullptr ? fits[i]->exponent : kNaN)},
                      {"paper", ref.paper_coefficient},
                      {"band", {t.lo, t.hi}},
                      {"factor", number(t.factor())},
                      {"met", t.met()},
                      {"error", impacts[i]->error},
                      {"impacts", imp}});
    rep.add_target(std::move(t));
  }
  md << "\n| decade of E | growth of a | paper | target | factor (band centre / ours) | result "
        "|\n|---|---|---|---|---|---|\n";
  json growth = json::array();
  for (size_t i = 0; i + 1 < n; ++i) {
    const ImpactReference &lo = refs[i], &hi = refs[i + 1];
    const std::string span =
        fmt(lo.elastic_modulus_pa / 1e6) + " -> " + fmt(hi.elastic_modulus_pa / 1e6) + " MPa";
    const double g = a[i + 1] / a[i];
    const double paper = hi.paper_coefficient / lo.paper_coefficient;
    Target t{"impact: growth of a per decade of E in " + growth_band_text() + ", " + span,
             g,
             R.impact.growth_band.lo,
             R.impact.growth_band.hi,
             "",
             growth_band_text()};
    md << "| " << span << " | x" << fixed(g, 2) << " | x" << fixed(paper, 2) << " | " << t.band_text
       << " | " << fixed(t.factor(), 3) << " | " << target_verdict(t) << " |\n";
    growth.push_back({{"from_elastic_modulus_pa", lo.elastic_modulus_pa},
                      {"to_elastic_modulus_pa", hi.elastic_modulus_pa},
                      {"growth", number(g)},
                      {"paper_growth", paper},
                      {"band", R.impact.growth_band},
                      {"factor", number(t.factor())},
                      {"met", t.met()}});
    rep.add_target(std::move(t));
  }
  // A stiffer contact cannot lower the peak force of the same impacts: a trend that holds
  // whatever the level, so a check (it also fails when a run failed).
  bool rises = n >= 2;
  for (size_t i = 0; i + 1 < n; ++i) rises = rises && a[i + 1] > a[i];
  rep.add_check("impact: a grows with E (" + join(moduli_mpa(), " < ", " < ") + " MPa)",
                a.back() / a.front(), "increasing", rises);
  md << "\nCheck: a grows with E: " << pass(rises) << ".\n\n";
  for (size_t i = 0; i < n; ++i) {
    if (!impacts[i]->ok()) {
      md << "E = " << fmt(refs[i].elastic_modulus_pa / 1e6)
         << " MPa: " << failure_line(*impacts[i]);
    }
  }
  md << "![Peak force against kinetic energy](impact.svg)\n\n";

  api::Plot p;
  p.title = "Isolated floe impacts at E = " + join(moduli_mpa(), ", ", ", ") + " MPa";
  p.x = {"kinetic energy (GJ)", api::AxisScale::kLog, {}, {}};
  p.y = {"peak force (MN)", api::AxisScale::kLog, {}, {}};
  const std::array<const char*, 3> colors{"#1f77b4", "#ff7f0e", "#2ca02c"};
  std::vector<double> ex;
  for (int k = 0; k <= 60; ++k) ex.push_back(emin * std::pow(emax / emin, k / 60.0));
  auto line = [&](double coefficient) {
    std::vector<double> f;
    for (double x : ex) f.push_back(coefficient * std::pow(x, R.impact.exponent));
    return f;
  };
  for (size_t i = 0; i < n; ++i) {
    const std::string mpa = fmt(refs[i].elastic_modulus_pa / 1e6);
    std::vector<double> e, f;
    if (fits[i] != nullptr) {
      for (const ImpactRecord& r : fits[i]->impacts) {
        e.push_back(r.kinetic_energy_gj);
        f.push_back(r.peak_force_mn);
      }
    }
    p.series.push_back({"DEM " + mpa + " MPa (a = " + fixed(a[i], 1) + ")", e, f,
                        api::SeriesStyle::kPoints, colors[i % colors.size()]});
    p.series.push_back({"paper " + fixed(refs[i].paper_coefficient, 1) + " E^" + exponent, ex,
                        line(refs[i].paper_coefficient), api::SeriesStyle::kDashedLine,
                        colors[i % colors.size()]});
  }
  p.series.push_back({"Timco mean " + fmt(R.impact.timco_mean_coefficient) + " E^" + exponent, ex,
                      line(R.impact.timco_mean_coefficient), api::SeriesStyle::kLine, "#7f7f7f"});
  rep.add_plot("impact.svg", p);
  md << "**Where we differ from the paper and why.** The paper reports its coefficients without "
        "saying how its floes met the wall. We drive every floe edge-on (its longest edge flat "
        "against the wall, `impact.orientation` \"edge\"), the stiffest and most loaded case "
        "the calibration is meant to bound; at random headings a corner meets the wall, the "
        "contact area grows with the square of the indentation and the floe turns away "
        "(docs/scenarios.md, impact protocol). Edge-on the force is linear in the overlap, and "
        "a linear spring gives a peak force growing as sqrt(E) for the same impact, x3.16 per "
        "decade of E: a growth above the paper's x2.2 means a level met at one modulus is "
        "missed at the others. The sizes, "
        "thicknesses and speeds that make up each energy are our draw (log-uniform), not the "
        "paper's unpublished set, and where the model's own exponent differs from the held "
     << exponent
     << " the fitted a depends on where the energies lie. The 2-D contact sees the floe's "
        "thickness only through the contact area h x overlap length.\n\n";
  rep.doc["impact"] = {{"exponent", number(any != nullptr ? any->exponent : kNaN)},
                       {"timco_mean_coefficient", R.impact.timco_mean_coefficient},
                       {"timco_upper_coefficient", R.impact.timco_upper_coefficient},
                       {"tolerance", R.impact.tolerance},
                       {"moduli", moduli},
                       {"growth", growth},
                       {"coefficients_rise", rises}};
}

void towed_section(Report& rep, const std::vector<const JobOutcome*>& cases,
                   const std::vector<double>& conc, const std::vector<double>& sizes, bool quick) {
  const References& R = references();
  std::ostringstream& md = rep.md;
  md << "## 2. Towed iceberg in the HSVA basin (docs/model.md §6.2)\n\n";
  const Scenario* s0 = cases.front()->ok() ? &cases.front()->scenario : nullptr;
  if (s0 != nullptr) {
    md << "The `hsva` preset: iceberg D " << fmt(s0->tow.iceberg_diameter_m) << " m, draft "
       << fmt(s0->tow.iceberg_thickness_m) << " m, legs " << fmt(s0->tow.line_length_m) << " m at "
       << fmt(s0->tow.leg_angle_deg) << " deg, basin " << fmt(s0->tow.basin_width_m) << " x "
       << fmt(s0->tow.basin_length_m, 4) << " m, ice " << fmt(s0->ice.thickness_m) << " m, "
       << fmt(s0->duration_s, 4) << " s"
       << (quick ? " (`--quick`: a " + fmt(R.towed.quick_basin_length_m) + " m basin and " +
                       fmt(R.towed.quick_duration_s) + " s)"
                 : "")
       << ". Statistics over every step of "
       << "the run, the carriage ramp-up included.\n\n";
  }
  md << "| concentration | mean floe size (m) | psi | towing force max (MN) | towing force mean "
        "(MN) "
        "| ice load max (MN) | ice load mean (MN) | achieved concentration |\n"
        "|---|---|---|---|---|---|---|---|\n";
  json arr = json::array();
  std::vector<double> means;
  api::Plot p;
  p.title = "Towing force";
  p.x = {"time (s)", api::AxisScale::kLinear, 0.0, {}};
  p.y = {"towing force (MN)", api::AxisScale::kLinear, {}, {}};
  for (size_t i = 0; i < cases.size(); ++i) {
    const JobOutcome& o = *cases[i];
    const double width = o.ok() ? o.scenario.tow.basin_width_m : 400.0;
    const double d = o.ok() ? o.scenario.tow.iceberg_diameter_m : 76.0;
    const double psi = (width - d) / sizes[i];
    if (!o.ok() || !o.run().summary.tow_load || !o.run().summary.ice_load) {
      md << "| " << fixed(conc[i], 2) << " | " << sizes[i] << " | " << fixed(psi, 2)
         << " | run failed | | | | |\n";
      arr.push_back({{"concentration", conc[i]}, {"error", o.error}});
      means.push_back(kNaN);
      continue;
    }
    const Summary& s = o.run().summary;
    const double achieved = s.ice_field ? s.ice_field->concentration : kNaN;
    md << "| " << fixed(conc[i], 2) << " | " << sizes[i] << " | " << fixed(psi, 2) << " | "
       << fmt(s.tow_load->max / 1e6) << " | " << fmt(s.tow_load->mean / 1e6) << " | "
       << fmt(s.ice_load->max / 1e6) << " | " << fmt(s.ice_load->mean / 1e6) << " | "
       << fixed(achieved, 3) << " |\n";
    means.push_back(s.tow_load->mean);
    arr.push_back(
        {{"concentration", conc[i]},
         {"mean_floe_size_m", sizes[i]},
         {"achieved_concentration", number(achieved)},
         {"achieved_mean_floe_size_m", number(s.ice_field ? s.ice_field->mean_floe_size_m : kNaN)},
         {"psi", psi},
         {"tow_force_max_n", s.tow_load->max},
         {"tow_force_mean_n", s.tow_load->mean},
         {"ice_load_max_n", s.ice_load->max},
         {"ice_load_mean_n", s.ice_load->mean}});
    const auto* t = channel(o.run(), "t_s");
    const auto* f = channel(o.run(), "tow_force_n");
    if (t != nullptr && f != nullptr) {
      p.series.push_back({"c = " + fixed(conc[i] * 100, 0) + " %", thin(*t), thin(scaled(*f, 1e-6)),
                          api::SeriesStyle::kLine, ""});
    }
  }
  std::vector<std::string> covers;
  for (double c : conc) covers.push_back(fixed(c * 100, 0));
  const std::string percents = join(covers, ", ", ", ");
  bool rising = means.size() >= 2;
  for (size_t i = 1; i < means.size(); ++i) rising = rising && means[i] > means[i - 1];
  rep.add_check("towed: mean towing force rises with concentration",
                means.empty() ? kNaN : means.back() / 1e6, "increasing over " + percents + " %",
                rising);
  md << "\nCheck: mean towing force rises with concentration: " << pass(rising) << ".\n\n"
     << "![Towing force time series](towed_force.svg)\n\n";
  rep.add_plot("towed_force.svg", p);
  md << "**Where we differ from the paper and why.** The carriage schedule is not published: we "
        "ramp to 0.7 m/s over 120 s, hold it to 2000 s and go to 0.82 m/s from 2100 s, so the "
        "time series cannot be laid over the paper's sample by sample; compare levels, not "
        "timing. The model is 2-D: the 26 m iceberg meets the 1.16 m ice only over the ice "
        "thickness, the floes cannot raft, submerge under the iceberg or break, and the basin's "
        "ice is generated (Voronoi, one relaxation) rather than the measured field. The form "
        "drag's sheltering factor S(c) is reconstructed from the paper's description, not its "
        "formula. The basin walls have the ice-boundary friction 0.05; psi is the nominal "
        "(W - D) / floe size of about 8.\n\n";
  rep.doc["towed"] = {{"cases", arr}, {"mean_force_rises", rising}};
}

void moored_section(Report& rep, const JobOutcome& decay, const OffsetCurve& curve,
                    const std::vector<const JobOutcome*>& sweep, const std::vector<double>& conc,
                    bool quick) {
  const References& R = references();
  const std::string period_name =
      "free decay: period within " + pct(R.free_decay.period_tolerance) + " of 2 pi sqrt(m/K_x)";
  const std::string zeta_name = "free decay: damping ratio within " +
                                pct(R.free_decay.damping_tolerance) + " of " +
                                fmt(R.free_decay.paper_damping_ratio);
  const std::string zeta_band =
      "[" + fmt(R.free_decay.paper_damping_ratio * (1.0 - R.free_decay.damping_tolerance)) + ", " +
      fmt(R.free_decay.paper_damping_ratio * (1.0 + R.free_decay.damping_tolerance)) + "]";
  const std::string kx_pub = sci(R.free_decay.published_kx_n_m);
  std::ostringstream& md = rep.md;
  md << "## 3. Moored Kulluk-like floater (docs/model.md §6.3)\n\n";
  // a. Free decay.
  md << "### 3a. Open-water free decay\n\nThe `kulluk` preset without ice, released from a "
     << fmt(R.free_decay.initial_offset_m) << " m offset in x, " << fmt(R.free_decay.duration_s)
     << " s sampled every " << fmt(R.free_decay.interval_s)
     << " s. Period: mean spacing of the successive positive "
        "peaks of offset_x (parabolic refinement); damping: logarithmic decrement over them.\n\n";
  json jd;
  if (!decay.ok() || !decay.run().summary.mooring) {
    md << failure_line(decay);
    rep.add_check(period_name, kNaN, pct(R.free_decay.period_tolerance), false);
    rep.add_check(zeta_name, kNaN, zeta_band, false);
    jd["error"] = decay.error;
  } else {
    const RunResult& r = decay.run();
    const MooringSummary& m = *r.summary.mooring;
    const Decay d =
        analyse_decay(*channel(r, "t_s"), *channel(r, "offset_x_m"), R.free_decay.peak_floor);
    const double mass = decay.scenario.floater.mass_kg;
    const double expected = 2.0 * std::numbers::pi * std::sqrt(mass / m.kx_n_m);
    const double period_err = d.period_s / expected - 1.0;
    const double zeta_err = d.damping_ratio / R.free_decay.paper_damping_ratio - 1.0;
    const double zeta_expected =
        R.free_decay.paper_damping_ratio * std::sqrt(m.damping_kx_n_m / m.kx_n_m);
    const bool period_ok = std::fabs(period_err) <= R.free_decay.period_tolerance;
    const bool zeta_ok = std::fabs(zeta_err) <= R.free_decay.damping_tolerance;
    rep.add_check(period_name, d.period_s,
                  fixed(expected, 2) + " s +- " + pct(R.free_decay.period_tolerance), period_ok);
    rep.add_check(zeta_name, d.damping_ratio, zeta_band, zeta_ok);
    md << "| quantity | value | reference | check |\n|---|---|---|---|\n"
       << "| K_x of the lines (N/m) | " << fmt(m.kx_n_m) << " | published " << kx_pub << " | |\n"
       << "| K_rot of the lines (N m/rad) | " << fmt(m.krot_nm_rad) << " | published "
       << sci(R.free_decay.published_krot_nm_rad) << " | |\n"
       << "| peaks used | " << d.peak_t.size() << " | | |\n"
       << "| period (s) | " << fixed(d.period_s, 3)
       << " | 2 pi sqrt(m/K_x) = " << fixed(expected, 3) << " s; paper "
       << fixed(R.free_decay.paper_period_s, 2) << " s | " << pass(period_ok) << " ("
       << fixed(period_err * 100, 2) << " %) |\n"
       << "| damping ratio | " << fixed(d.damping_ratio, 4) << " | "
       << fmt(R.free_decay.paper_damping_ratio) << " (Eq. 9 with the published "
       << "K_x gives " << fixed(zeta_expected, 4) << ") | " << pass(zeta_ok) << " ("
       << fixed(zeta_err * 100, 1) << " %) |\n\n"
       << "![Free decay](free_decay.svg)\n\n";
    api::Plot p;
    p.title = "Open-water free decay from " + fmt(R.free_decay.initial_offset_m) + " m";
    p.x = {"time (s)", api::AxisScale::kLinear, 0.0, {}};
    p.y = {"offset x (m)", api::AxisScale::kLinear, {}, {}};
    p.series.push_back(
        {"offset_x", *channel(r, "t_s"), *channel(r, "offset_x_m"), api::SeriesStyle::kLine, ""});
    p.series.push_back({"peaks used", d.peak_t, d.peak_x, api::SeriesStyle::kPoints, ""});
    rep.add_plot("free_decay.svg", p);
    jd = {{"period_s", number(d.period_s)},
          {"expected_period_s", expected},
          {"paper_period_s", R.free_decay.paper_period_s},
          {"period_error", number(period_err)},
          {"damping_ratio", number(d.damping_ratio)},
          {"paper_damping_ratio", R.free_decay.paper_damping_ratio},
          {"expected_damping_ratio_eq9", zeta_expected},
          {"damping_error", number(zeta_err)},
          {"mass_kg", mass},
          {"kx_lines_n_m", m.kx_n_m},
          {"krot_lines_nm_rad", m.krot_nm_rad},
          {"damping_kx_n_m", m.damping_kx_n_m},
          {"natural_period_lines_s", m.natural_period_s},
          {"peak_t_s", d.peak_t},
          {"peak_x_m", d.peak_x},
          {"period_passed", period_ok},
          {"damping_passed", zeta_ok}};
    md << "**Where we differ from the paper and why.** The paper's "
       << fixed(R.free_decay.paper_period_s, 2) << " s is 2 pi sqrt(m / " << kx_pub
       << " N/m). Our lines are a quasi-static elastic catenary built from the published line data "
          "(the paper's per-line curve is a figure only), and they give K_x = "
       << fmt(m.kx_n_m) << " N/m, hence " << fixed(expected, 2)
       << " s; the run follows the lines, not the published stiffness. The damping of Eq. 9 uses "
          "the published K_x, so the effective ratio is "
       << fmt(R.free_decay.paper_damping_ratio) << " sqrt(" << kx_pub
       << " / K_x_lines) = " << fixed(zeta_expected, 4)
       << ", and the catenary spread's mild nonlinearity (3b) makes the decay slightly "
          "amplitude dependent. The published K_rot ("
       << sci(R.free_decay.published_krot_nm_rad) << " N m/rad) and yaw inertia ("
       << sci(R.free_decay.published_yaw_inertia_kg_m2)
       << " kg "
          "m^2) do "
          "not follow from the lines and the hull (a 70 m disc of 2.8e7 kg has about ten times "
          "that inertia, and the lines give K_rot = "
       << fmt(m.krot_nm_rad)
       << " N m/rad); the preset keeps the published numbers as the paper used them. No added "
          "mass or radiation damping of the hull is modelled.\n\n";
  }
  rep.doc["free_decay"] = jd;

  // b. Static offset.
  md << "### 3b. Static offset curve\n\nThe global restoring force of the 12-line catenary spread "
        "(built from the line data as the moored run builds it) against an offset in x.\n\n";
  json jc;
  if (!curve.error.empty()) {
    md << "Building the mooring failed: `" << curve.error << "`\n\n";
    jc["error"] = curve.error;
  } else {
    md << "| offset x (m) | restoring force (MN) | secant stiffness (MN/m) |\n|---|---|---|\n";
    std::vector<double> lin, pub, fmn;
    for (size_t k = 0; k < curve.offset_m.size(); ++k) {
      const double x = curve.offset_m[k], f = curve.force_n[k];
      if (k % 2 == 0) {
        md << "| " << fixed(x, 2) << " | " << fixed(f / 1e6, 3) << " | "
           << (x > 0 ? fixed(f / x / 1e6, 3) : "") << " |\n";
      }
      fmn.push_back(f / 1e6);
      lin.push_back(curve.kx_lines_n_m * x / 1e6);
      pub.push_back(R.free_decay.published_kx_n_m * x / 1e6);
    }
    md << "\nStiffness of the lines at zero offset: K_x = " << fmt(curve.kx_lines_n_m)
       << " N/m (published system stiffness " << kx_pub << " N/m).\n\n"
       << "![Static offset curve](static_offset.svg)\n\n";
    api::Plot p;
    p.title = "Mooring restoring force, 12 catenary lines";
    p.x = {"offset x (m)", api::AxisScale::kLinear, 0.0, {}};
    p.y = {"restoring force (MN)", api::AxisScale::kLinear, 0.0, {}};
    p.series.push_back({"catenary lines", curve.offset_m, fmn, api::SeriesStyle::kLine, ""});
    p.series.push_back(
        {"K_x lines (linear)", curve.offset_m, lin, api::SeriesStyle::kDashedLine, ""});
    p.series.push_back(
        {"published " + kx_pub + " N/m", curve.offset_m, pub, api::SeriesStyle::kDashedLine, ""});
    rep.add_plot("static_offset.svg", p);
    md << "**Where we differ from the paper and why.** The paper publishes its tension-offset "
          "curve "
          "only as a figure; ours comes from the line properties (elastic catenary with seabed "
          "contact, no seabed friction), so its slope at zero is the lines' K_x above rather "
          "than the published "
       << kx_pub << " N/m. Over 0 to " << fmt(curve.offset_m.back())
       << " m the secant stiffness goes from " << fmt(curve.kx_lines_n_m / 1e6) << " to "
       << fmt(curve.force_n.back() / curve.offset_m.back() / 1e6)
       << " MN/m: the lines on the far side lose tension faster than the near ones gain it, "
          "and a linear spring of the published stiffness is a fair stand-in only for small "
          "offsets.\n\n";
    jc = {{"offset_m", curve.offset_m},
          {"restoring_force_n", curve.force_n},
          {"kx_lines_n_m", curve.kx_lines_n_m},
          {"published_kx_n_m", R.free_decay.published_kx_n_m}};
  }
  rep.doc["static_offset"] = jc;

  // c. Sweep.
  md << "### 3c. Concentration sweep\n\n"
     << case_study_ice()
     << (quick ? "; `--quick`: " + quick_field() : "; the preset's 1560 x 1180 m field, 3000 s")
     << ".\n\n| concentration | achieved | floes | max ice load (MN) | mean ice load (MN) | max "
        "mooring load (MN) | max offset (m) |\n|---|---|---|---|---|---|---|\n";
  json arr = json::array();
  std::vector<double> cx, ice_max, moor_max;
  for (size_t i = 0; i < sweep.size(); ++i) {
    const JobOutcome& o = *sweep[i];
    if (!o.ok() || !o.run().summary.ice_load || !o.run().summary.mooring_load) {
      md << "| " << fixed(conc[i], 1) << " | run failed | | | | | |\n";
      arr.push_back({{"concentration", conc[i]}, {"error", o.error}});
      continue;
    }
    const Summary& s = o.run().summary;
    const double off = s.offset ? s.offset->max_m : kNaN;
    md << "| " << fixed(conc[i], 1) << " | "
       << fixed(s.ice_field ? s.ice_field->concentration : kNaN, 3) << " | "
       << (s.ice_field ? s.ice_field->floes : 0) << " | " << fmt(s.ice_load->max / 1e6) << " | "
       << fmt(s.ice_load->mean / 1e6) << " | " << fmt(s.mooring_load->max / 1e6) << " | "
       << fmt(off) << " |\n";
    cx.push_back(conc[i] * 100);
    ice_max.push_back(s.ice_load->max / 1e6);
    moor_max.push_back(s.mooring_load->max / 1e6);
    arr.push_back(
        {{"concentration", conc[i]},
         {"achieved_concentration", number(s.ice_field ? s.ice_field->concentration : kNaN)},
         {"floes", s.ice_field ? s.ice_field->floes : 0},
         {"ice_load_max_n", s.ice_load->max},
         {"ice_load_mean_n", s.ice_load->mean},
         {"mooring_load_max_n", s.mooring_load->max},
         {"mooring_load_mean_n", s.mooring_load->mean},
         {"offset_max_m", number(off)}});
  }
  const bool all_ran = cx.size() == sweep.size() && sweep.size() >= 2;
  const bool rises = all_ran && ice_max.back() > ice_max.front();
  rep.add_check("sweep: max ice load at the highest concentration > at the lowest",
                all_ran ? ice_max.back() / ice_max.front() : kNaN, "ratio > 1", rises);
  bool monotonic = all_ran;
  for (size_t i = 1; monotonic && i < ice_max.size(); ++i) monotonic = ice_max[i] >= ice_max[i - 1];
  if (all_ran && !monotonic) {
    md << "\nThe maximum ice load is not monotonic in concentration at every step: a maximum is "
          "one contact event of one generated field, and at low concentration it depends on "
          "which floes happen to meet the hull; the mean ice load is the steadier measure.\n";
  }
  md << "\nCheck: max ice load at " << fixed(conc.back() * 100, 0) << " % > at "
     << fixed(conc.front() * 100, 0) << " %: " << pass(rises) << ".\n\n"
     << "![Sweep maxima](sweep.svg)\n\n";
  api::Plot ps;
  ps.title = "Maxima against concentration";
  ps.x = {"ice concentration (%)", api::AxisScale::kLinear, {}, {}};
  ps.y = {"load (MN)", api::AxisScale::kLinear, 0.0, {}};
  ps.series.push_back({"max ice load", cx, ice_max, api::SeriesStyle::kLine, "#1f77b4"});
  ps.series.push_back({"", cx, ice_max, api::SeriesStyle::kPoints, "#1f77b4"});
  ps.series.push_back({"max mooring load", cx, moor_max, api::SeriesStyle::kLine, "#d62728"});
  ps.series.push_back({"", cx, moor_max, api::SeriesStyle::kPoints, "#d62728"});
  rep.add_plot("sweep.svg", ps);
  rep.doc["sweep"] = {{"cases", arr}, {"ice_load_rises", rises}};

  // d. Time series and snapshots at the lowest and highest concentration.
  md << "### 3d. Time series and ice-field snapshots at " << fixed(conc.front() * 100, 0)
     << " % and " << fixed(conc.back() * 100, 0) << " %\n\n";
  api::Plot po;
  po.title = "Floater offset in x";
  po.x = {"time (s)", api::AxisScale::kLinear, 0.0, {}};
  po.y = {"offset x (m)", api::AxisScale::kLinear, {}, {}};
  json snaps = json::object();
  for (size_t i : {size_t{0}, sweep.size() - 1}) {
    const JobOutcome& o = *sweep[i];
    const std::string tag = "c" + fixed(conc[i] * 100, 0);
    if (!o.ok()) {
      md << "c = " << fixed(conc[i] * 100, 0) << " %: " << failure_line(o);
      continue;
    }
    const RunResult& r = o.run();
    const auto* t = channel(r, "t_s");
    const auto* ice = channel(r, "ice_global_n");
    const auto* moor = channel(r, "mooring_global_n");
    const auto* ox = channel(r, "offset_x_m");
    if (t && ice && moor) {
      api::Plot p;
      p.title = "Loads at " + fixed(conc[i] * 100, 0) + " % concentration";
      p.x = {"time (s)", api::AxisScale::kLinear, 0.0, {}};
      p.y = {"load (MN)", api::AxisScale::kLinear, 0.0, {}};
      p.series.push_back({"global ice load", thin(*t), thin(scaled(*ice, 1e-6)),
                          api::SeriesStyle::kLine, "#1f77b4"});
      p.series.push_back({"global mooring load", thin(*t), thin(scaled(*moor, 1e-6)),
                          api::SeriesStyle::kLine, "#d62728"});
      rep.add_plot("series_" + tag + ".svg", p);
      md << "![Loads at " << fixed(conc[i] * 100, 0) << " %](series_" << tag << ".svg)\n\n";
    }
    if (t && ox) {
      po.series.push_back({"c = " + fixed(conc[i] * 100, 0) + " %", thin(*t), thin(*ox),
                           api::SeriesStyle::kLine, ""});
    }
    if (!r.frames.empty()) {
      const double mid = 0.5 * o.scenario.duration_s;
      size_t best = 0;
      for (size_t k = 1; k < r.frames.size(); ++k) {
        if (std::fabs(r.frames[k].t_s - mid) < std::fabs(r.frames[best].t_s - mid)) best = k;
      }
      rep.add_svg("snapshot_" + tag + ".svg", api::frame_to_svg(r.frames[best]));
      snaps[tag] = {{"t_s", r.frames[best].t_s}, {"file", "snapshot_" + tag + ".svg"}};
      md << "Ice field at t = " << fixed(r.frames[best].t_s, 0) << " s, " << fixed(conc[i] * 100, 0)
         << " %:\n\n![Snapshot at " << fixed(conc[i] * 100, 0) << " %](snapshot_" << tag
         << ".svg)\n\n";
    }
  }
  rep.add_plot("offset.svg", po);
  md << "![Offset at both concentrations](offset.svg)\n\n";
  rep.doc["snapshots"] = snaps;
  md << "**Where we differ from the paper and why.** The model is 2-D: floes neither break, raft "
        "nor rubble against the hull, and there are no walls: the floes that meet the 70 m hull "
        "are pushed aside into open water, so the loads are those of a managed, unconfined "
        "field, and the paper's 2-D model shares these limits. The ice field is our generated "
        "Voronoi field (one "
        "relaxation), not the paper's, so single peaks differ while the trend with "
        "concentration is what compares. The form drag's sheltering factor S(c) is "
        "reconstructed from the paper's description, not a published formula. The floater "
        "moves on our catenary lines (K_x of the lines, not the published "
     << kx_pub
     << " N/m), with the "
        "published K_rot and yaw inertia for the damping and the yaw motion."
     << (quick ? " In `--quick` the field is " + fmt(R.case_study.quick_field_m) + " x " +
                     fmt(R.case_study.quick_field_m) + " m and the run " +
                     fmt(R.case_study.quick_duration_s) +
                     " s: the ice has not "
                     "passed the floater and the maxima are lower than a full run's."
               : "")
     << "\n\n";
}

// The case study's peaks: `runs[c][k]` is the kulluk case at references().peaks.cases[c] and
// seed references().peaks.seeds[k]. In the full run the median maximum global ice load of
// each cover is a paper target (its Fig. 15 band). In --quick the field is small and the
// run short, so the ice has not passed the floater and the paper's band does not apply:
// the numbers are reported, and the check is the trend only (the median at the highest
// cover above the one at the lowest), which the full run checks too.
void peaks_section(Report& rep, const std::vector<std::vector<const JobOutcome*>>& runs,
                   bool quick) {
  const References& R = references();
  const std::vector<PeakReference>& refs = R.peaks.cases;
  const std::vector<uint64_t>& seeds_used = R.peaks.seeds;
  std::vector<std::string> covers, bands;
  for (const PeakReference& ref : refs) {
    covers.push_back(cover(ref.concentration));
    bands.push_back(fmt(ref.paper_band_n.lo / 1e6) + "-" + fmt(ref.paper_band_n.hi / 1e6) +
                    " MN at " + cover(ref.concentration));
  }
  const std::string lowest = covers.front(), highest = covers.back();
  std::ostringstream& md = rep.md;
  md << "### 3e. Peaks at " << join(covers, ", ", " and ")
     << " against the paper's Fig. 15\n\nThe maximum global ice "
        "load of the kulluk case ("
     << case_study_ice()
     << (quick ? "; `--quick`: " + quick_field() : std::string("; the preset's field, 3000 s"))
     << ") over seeds " << seeds_used.front() << "-" << seeds_used.back()
     << ": one seed is one generated field and a maximum is one contact event of it, so the "
        "level is the median over the seeds, the spread their range. The paper's series peak "
        "at about "
     << join(bands, ", ", " and ")
     << " (read off a figure: a band, not "
        "digits). Factor: the band's centre over our median.\n\n";
  if (quick) {
    md << "In `--quick` the paper's band does not apply (a small field that has not passed the "
          "floater); the numbers are shown for reference and the check is that the median at "
       << highest << " lies above the one at " << lowest
       << ". The full run reports the band as a paper target.\n\n";
  }
  md << "| concentration | maxima over the seeds (MN) | median (MN) | range (MN) | paper "
        "| factor | result |\n|---|---|---|---|---|---|---|\n";
  json cases = json::array();
  std::vector<double> medians;
  api::Plot p;
  p.title = "Maximum global ice load over seeds";
  p.x = {"ice concentration (%)", api::AxisScale::kLinear, 0.0, 100.0};
  p.y = {"max global ice load (MN)", api::AxisScale::kLinear, 0.0, {}};
  std::vector<double> sx, sy, mx, my, bx, by;
  for (size_t c = 0; c < refs.size(); ++c) {
    const PeakReference& ref = refs[c];
    const std::string pc = fixed(ref.concentration * 100, 0);
    std::vector<double> maxima;
    json seeds = json::array(), errors = json::array();
    std::string values;
    for (size_t k = 0; k < seeds_used.size(); ++k) {
      const JobOutcome& o = *runs[c][k];
      seeds.push_back(seeds_used[k]);
      if (!o.ok() || !o.run().summary.ice_load) {
        errors.push_back({{"seed", seeds_used[k]}, {"error", o.error}});
        values += std::string(values.empty() ? "" : ", ") + "failed";
        continue;
      }
      const double m = o.run().summary.ice_load->max;
      maxima.push_back(m);
      values += std::string(values.empty() ? "" : ", ") + fmt(m / 1e6);
      sx.push_back(ref.concentration * 100);
      sy.push_back(m / 1e6);
    }
    // A failed seed leaves the median undefined rather than taken over fewer seeds.
    const double med = maxima.size() == seeds_used.size() ? median(maxima) : kNaN;
    const double lo = maxima.empty() ? kNaN : *std::min_element(maxima.begin(), maxima.end());
    const double hi = maxima.empty() ? kNaN : *std::max_element(maxima.begin(), maxima.end());
    medians.push_back(med);
    Target t{"peaks: median max ice load at " + pc + "% in the paper's " +
                 fmt(ref.paper_band_n.lo / 1e6) + "-" + fmt(ref.paper_band_n.hi / 1e6) + " MN",
             med,
             ref.paper_band_n.lo,
             ref.paper_band_n.hi,
             "N",
             fmt(ref.paper_band_n.lo / 1e6) + "-" + fmt(ref.paper_band_n.hi / 1e6) + " MN"};
    md << "| " << pc << " % | " << values << " | " << fmt(med / 1e6) << " | " << fmt(lo / 1e6)
       << "-" << fmt(hi / 1e6) << " | " << t.band_text << " | " << fixed(t.factor(), 2) << " | "
       << (quick ? "(band does not apply in --quick)" : target_verdict(t)) << " |\n";
    json jc = {{"concentration", ref.concentration},
               {"seeds", seeds},
               {"maxima_n", maxima},
               {"median_n", number(med)},
               {"min_n", number(lo)},
               {"max_n", number(hi)},
               {"paper_band_n", ref.paper_band_n},
               {"factor", number(t.factor())},
               {"errors", errors}};
    if (!quick) jc["met"] = t.met();
    cases.push_back(jc);
    if (!quick) rep.add_target(std::move(t));
    mx.push_back(ref.concentration * 100);
    my.push_back(med / 1e6);
    bx.insert(bx.end(), {ref.concentration * 100, ref.concentration * 100, kNaN});
    by.insert(by.end(), {ref.paper_band_n.lo / 1e6, ref.paper_band_n.hi / 1e6, kNaN});
  }
  const bool all_ran = medians.size() == refs.size() && medians.size() >= 2;
  const bool rises = all_ran && medians.back() > medians.front();
  rep.add_check("peaks: median max ice load at " + highest + " > at " + lowest + " (seeds " +
                    std::to_string(seeds_used.front()) + "-" + std::to_string(seeds_used.back()) +
                    ")",
                all_ran ? medians.back() / medians.front() : kNaN, "ratio > 1", rises);
  md << "\nCheck: median at " << fixed(refs.back().concentration * 100, 0) << " % > median at "
     << fixed(refs.front().concentration * 100, 0) << " %: " << pass(rises) << ".\n\n"
     << "![Peaks over seeds](peaks.svg)\n\n";
  p.series.push_back({"seeds", sx, sy, api::SeriesStyle::kPoints, "#1f77b4"});
  p.series.push_back({"median", mx, my, api::SeriesStyle::kLine, "#d62728"});
  p.series.push_back({"paper Fig. 15 (band)", bx, by, api::SeriesStyle::kLine, "#2ca02c"});
  rep.add_plot("peaks.svg", p);
  std::vector<double> field;
  const JobOutcome& first = *runs.front().front();
  if (first.ok()) {
    field = {first.scenario.ice.field_length_m, first.scenario.ice.field_width_m};
  }
  rep.doc["peaks"] = {
      {"seeds", seeds_used}, {"duration_s", number(first.ok() ? first.scenario.duration_s : kNaN)},
      {"field_m", field},    {"paper_band_applies", !quick},
      {"cases", cases},      {"median_rises", rises}};
}

}  // namespace

JobPlan validation_jobs(bool quick) {
  const References& R = references();
  JobPlan plan;
  std::vector<Job>& jobs = plan.jobs;
  plan.impact_first = jobs.size();
  for (const ImpactReference& ref : R.impact.moduli) {
    jobs.push_back({"impact (timco, E = " + fmt(ref.elastic_modulus_pa / 1e6) + " MPa)",
                    {{"type", "impact"},
                     {"preset", "timco"},
                     {"contact", {{"elastic_modulus_pa", ref.elastic_modulus_pa}}}},
                    1.0});
  }
  plan.towed_first = jobs.size();
  for (const TowedCase& c : R.towed.cases) {
    json r = {
        {"type", "towed"},
        {"preset", "hsva"},
        {"ice", {{"concentration", c.concentration}, {"mean_floe_size_m", c.mean_floe_size_m}}},
        {"output", {{"frames", 3}}}};
    if (quick) {
      r["tow"] = {{"basin_length_m", whole(R.towed.quick_basin_length_m)}};
      r["duration_s"] = whole(R.towed.quick_duration_s);
    }
    jobs.push_back({"towed c=" + fixed(c.concentration, 2), r, 2.0 + c.concentration});
  }
  jobs.push_back({"free decay",
                  {{"type", "moored"},
                   {"preset", "kulluk"},
                   {"duration_s", whole(R.free_decay.duration_s)},
                   {"ice", {{"concentration", 0.0}}},
                   {"floater", {{"initial_offset_m", {R.free_decay.initial_offset_m, 0.0}}}},
                   {"output", {{"interval_s", R.free_decay.interval_s}, {"frames", 2}}}},
                  0.5});
  plan.decay_index = jobs.size() - 1;
  // The case study's field; --quick shrinks it (and the run) the same way for the sweep
  // and the peaks.
  auto moored = [quick, &R](double c) {
    json r = {{"type", "moored"},
              {"preset", "kulluk"},
              {"ice",
               {{"concentration", c},
                {"thickness_m", R.case_study.thickness_m},
                {"mean_floe_size_m", whole(R.case_study.mean_floe_size_m)}}},
              {"water", {{"current_m_s", {R.case_study.current_m_s, 0.0}}}}};
    if (quick) {
      r["ice"]["field_length_m"] = whole(R.case_study.quick_field_m);
      r["ice"]["field_width_m"] = whole(R.case_study.quick_field_m);
      r["duration_s"] = whole(R.case_study.quick_duration_s);
    }
    return r;
  };
  plan.sweep_first = jobs.size();
  for (double c :
       quick ? R.case_study.quick_sweep_concentrations : R.case_study.sweep_concentrations) {
    json r = moored(c);
    r["output"] = {{"frames", 11}};
    jobs.push_back({"sweep c=" + fixed(c, 1), r, 3.0 + c});
  }
  // The peaks over seeds: the sweep's runs at the preset's seed are not reused, so that
  // the peaks are over the reference seeds alone.
  plan.peaks_first = jobs.size();
  for (const PeakReference& ref : R.peaks.cases) {
    for (uint64_t seed : R.peaks.seeds) {
      json r = moored(ref.concentration);
      r["seed"] = seed;
      r["output"] = {{"frames", 0}};
      jobs.push_back({"peaks c=" + fixed(ref.concentration, 1) + " seed " + std::to_string(seed), r,
                      3.0 + ref.concentration});
    }
  }
  return plan;
}

ValidationReport build_report(const JobPlan& plan, const std::vector<JobOutcome>& outcomes,
                              bool quick) {
  const References& R = references();
  const std::vector<Job>& jobs = plan.jobs;
  std::vector<double> tow_conc, tow_size;
  for (const TowedCase& c : R.towed.cases) {
    tow_conc.push_back(c.concentration);
    tow_size.push_back(c.mean_floe_size_m);
  }
  const std::vector<double>& sweep_conc =
      quick ? R.case_study.quick_sweep_concentrations : R.case_study.sweep_concentrations;

  // The static offset curve from the kulluk preset's lines (cheap, no run).
  OffsetCurve curve;
  {
    const api::ParsedScenario k = api::parse_scenario({{"type", "moored"}, {"preset", "kulluk"}});
    if (k.ok()) {
      curve = static_offset_curve(k.scenario, R.static_offset.step_m, R.static_offset.points);
    } else {
      curve.error = api::invalid_scenario_problem(k.errors).to_string();
    }
  }

  std::vector<std::string> peak_covers;
  for (const PeakReference& ref : R.peaks.cases) peak_covers.push_back(cover(ref.concentration));
  Report rep;
  rep.md
      << "# icedem validation report\n\n"
      << "`icedem validate" << (quick ? " --quick" : "") << "` runs the three reference cases "
      << "of docs/model.md §6 and compares them with the paper's numbers: the impact calibration "
         "against Timco (2011), the towed iceberg in the HSVA basin, and the moored "
         "Kulluk-like floater (open-water free decay, static offset curve, concentration "
         "sweep, peaks over seeds). Every run is an independent `run_scenario` of a preset "
         "with a few overrides; all numbers are in report.json."
      << (quick ? " This is the `--quick` variant: shorter towed and moored runs on smaller "
                  "fields (the impacts and the free decay are the full ones)."
                : "")
      << "\n\nTwo kinds of comparison. **Checks** test the model's correctness: the free "
         "decay against the mooring's own stiffness and damping, and trends that must hold "
         "whatever the level (loads rise with concentration, the impact coefficient with "
         "the modulus); the command exits 1 when any check fails. **Paper targets** compare "
         "levels with the paper's published numbers (the impact fit at "
      << join(moduli_mpa(), ", ", " and ")
      << " MPa "
         "and its growth with the modulus; in the full run the case study's "
      << join(peak_covers, ", ", " and ")
      << " "
         "peaks); each is reported met or missed with the remaining factor (the centre of "
         "the target band over our value: x2 below the paper means ours must double), and "
         "a missed target does not change the exit code. No band is widened to pass: a "
         "missed target stays in the report, in report.json under \"targets\" with "
         "\"met\": false, until the model reaches it.\n\n";
  std::vector<const JobOutcome*> impacts, towed, sweep;
  for (size_t i = 0; i < R.impact.moduli.size(); ++i)
    impacts.push_back(&outcomes[plan.impact_first + i]);
  for (size_t i = 0; i < tow_conc.size(); ++i) towed.push_back(&outcomes[plan.towed_first + i]);
  for (size_t i = 0; i < sweep_conc.size(); ++i) sweep.push_back(&outcomes[plan.sweep_first + i]);
  std::vector<std::vector<const JobOutcome*>> peaks(R.peaks.cases.size());
  for (size_t c = 0; c < R.peaks.cases.size(); ++c) {
    for (size_t k = 0; k < R.peaks.seeds.size(); ++k)
      peaks[c].push_back(&outcomes[plan.peaks_first + c * R.peaks.seeds.size() + k]);
  }
  impact_section(rep, impacts);
  towed_section(rep, towed, tow_conc, tow_size, quick);
  moored_section(rep, outcomes[plan.decay_index], curve, sweep, sweep_conc, quick);
  peaks_section(rep, peaks, quick);

  ValidationReport out;
  bool all = true;
  std::ostringstream checks_md;
  checks_md << "## Checks\n\n| check | value | target | result |\n|---|---|---|---|\n";
  json jchecks = json::array();
  for (const Check& c : rep.checks) {
    all = all && c.passed;
    checks_md << "| " << c.name << " | " << fmt(c.value, 4) << " | " << c.target << " | "
              << pass(c.passed) << " |\n";
    jchecks.push_back(
        {{"name", c.name}, {"value", number(c.value)}, {"target", c.target}, {"passed", c.passed}});
  }
  checks_md << "\n" << (all ? "All checks pass." : "Some checks FAIL.") << "\n\n";
  size_t missed = 0;
  checks_md << "## Paper targets\n\n| target | value | band | factor (band centre / value) | "
               "result |\n|---|---|---|---|---|\n";
  json jtargets = json::array();
  for (const Target& t : rep.targets) {
    missed += t.met() ? 0 : 1;
    const double shown = t.unit == "N" ? t.value / 1e6 : t.value;
    checks_md << "| " << t.name << " | " << fmt(shown, 4) << (t.unit == "N" ? " MN" : "") << " | "
              << t.band_text << " | " << fixed(t.factor(), 3) << " | " << target_verdict(t)
              << " |\n";
    jtargets.push_back({{"name", t.name},
                        {"value", number(t.value)},
                        {"unit", t.unit},
                        {"band", {t.lo, t.hi}},
                        {"factor", number(t.factor())},
                        {"met", t.met()}});
  }
  out.targets_line = std::to_string(missed) + " of " + std::to_string(rep.targets.size()) +
                     " paper targets missed";
  checks_md << "\n"
            << out.targets_line
            << (quick ? " (`--quick`: the case study's peaks are not a target on the small "
                        "field, see 3e)"
                      : "")
            << ".\n\n";
  rep.doc["mode"] = quick ? "quick" : "full";
  rep.doc["checks"] = jchecks;
  rep.doc["passed"] = all;
  rep.doc["targets"] = jtargets;
  rep.doc["targets_missed"] = missed;
  rep.doc["references"] = references_json();
  json runs = json::array();
  for (size_t i = 0; i < jobs.size(); ++i) {
    runs.push_back({{"name", jobs[i].name},
                    {"request", jobs[i].request},
                    {"ok", outcomes[i].ok()},
                    {"error", outcomes[i].error}});
  }
  rep.doc["runs"] = runs;

  // The checks table goes right after the intro.
  std::string md = rep.md.str();
  const size_t first_section = md.find("## 1.");
  md.insert(first_section == std::string::npos ? md.size() : first_section, checks_md.str());

  out.markdown = std::move(md);
  out.doc = std::move(rep.doc);
  out.files = std::move(rep.files);
  out.checks = std::move(rep.checks);
  out.targets = std::move(rep.targets);
  out.passed = all;
  out.targets_missed = missed;
  return out;
}

}  // namespace icedem::validation
