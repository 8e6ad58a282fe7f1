#include "validation/analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/mooring_build.h"

namespace icedem::validation {

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<double> growth_ratios(const std::vector<double>& a) {
  std::vector<double> g;
  for (size_t i = 0; i + 1 < a.size(); ++i) g.push_back(a[i + 1] / a[i]);
  return g;
}

double damping_ratio_from_decrement(double decrement) {
  return decrement / std::sqrt(4.0 * std::numbers::pi * std::numbers::pi + decrement * decrement);
}

Decay analyse_decay(const std::vector<double>& t, const std::vector<double>& x, double peak_floor) {
  Decay d;
  for (size_t k = 1; k + 1 < x.size(); ++k) {
    if (!(x[k] > 0.0 && x[k] > x[k - 1] && x[k] >= x[k + 1])) continue;
    const double ym = x[k - 1], y0 = x[k], yp = x[k + 1];
    const double den = ym - 2.0 * y0 + yp;
    const double delta = den != 0.0 ? 0.5 * (ym - yp) / den : 0.0;
    const double dt = t[k + 1] - t[k];
    const double peak = y0 - 0.25 * (ym - yp) * delta;
    if (!d.peak_x.empty() && peak < peak_floor * d.peak_x.front()) break;
    d.peak_t.push_back(t[k] + delta * dt);
    d.peak_x.push_back(peak);
  }
  const size_t n = d.peak_t.size();
  if (n >= 3) {
    d.period_s = (d.peak_t.back() - d.peak_t.front()) / static_cast<double>(n - 1);
    const double decrement =
        std::log(d.peak_x.front() / d.peak_x.back()) / static_cast<double>(n - 1);
    d.damping_ratio = damping_ratio_from_decrement(decrement);
  }
  return d;
}

OffsetCurve static_offset_curve(const Scenario& s, double step_m, int points) {
  OffsetCurve c;
  Result<Mooring> mooring = build_mooring(s);
  if (!mooring.ok()) {
    c.error = mooring.status().ToString();
    return c;
  }
  c.kx_lines_n_m = mooring->line_stiffness().kx_n_m;
  for (int k = 0; k < points; ++k) {
    const double x = step_m * k;
    const Wrench w = mooring->restoring(Pose{{x, 0.0}, 0.0});
    c.offset_m.push_back(x);
    c.force_n.push_back(-w.force.x);
  }
  return c;
}

std::string target_verdict(const Target& t) {
  if (t.met()) return "met";
  const double f = t.factor();
  if (!std::isfinite(f) || f <= 0.0) return "**missed** (no value)";
  return "**missed**, x" + fixed(f >= 1.0 ? f : 1.0 / f, 2) +
         (f >= 1.0 ? " below the paper" : " above the paper");
}

}  // namespace icedem::validation
