// A command-line face of core/extremes.h for tests/core/gumbel_scipy_test.py: reads the
// exposure (in run lengths) and then the maxima from standard input, prints the fit,
// its log-likelihood, the Anderson-Darling statistic and its 5% critical value, and
// the 95% profile intervals of location, scale and return level, on one line.
#include <cstdio>
#include <iostream>
#include <vector>

#include "core/extremes.h"

int main() {
  double exposure = 0.0;
  std::cin >> exposure;
  std::vector<double> x;
  for (double v; std::cin >> v;) x.push_back(v);
  icedem::Result<icedem::GumbelFit> fit = icedem::fit_gumbel(x);
  if (!fit.ok()) {
    std::fprintf(stderr, "%s\n", fit.status().message().c_str());
    return 1;
  }
  icedem::Result<icedem::GumbelIntervals> ci =
      icedem::gumbel_profile_intervals(x, *fit, exposure, 0.95);
  if (!ci.ok()) {
    std::fprintf(stderr, "%s\n", ci.status().message().c_str());
    return 1;
  }
  std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
              fit->location, fit->scale, fit->log_likelihood,
              icedem::gumbel_anderson_darling(x, *fit),
              icedem::gumbel_anderson_darling_critical_5pct(x.size()), ci->location.lo,
              ci->location.hi, ci->scale.lo, ci->scale.hi, ci->return_level.lo, ci->return_level.hi,
              icedem::gumbel_return_level(*fit, exposure));
  return 0;
}
