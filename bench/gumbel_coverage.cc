// How often the 95% profile-likelihood intervals of core/extremes.h hold the truth, by
// the number of maxima (seeds) fitted: 2000 trials of Gumbel draws per sample size.
// Prints a Markdown table (docs/studies.md, "How far to trust the intervals").
//
//     build/release/bench/gumbel_coverage
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "core/extremes.h"

int main() {
  const double mu = 0.5e6, beta = 0.06e6, exposure = 10.0;
  icedem::GumbelFit truth;
  truth.location = mu;
  truth.scale = beta;
  const double level = icedem::gumbel_return_level(truth, exposure);
  std::printf(
      "| maxima (seeds) | location | scale | return level (10 runs) | mean of the fitted "
      "scale / true |\n|---|---|---|---|---|\n");
  for (std::size_t n : {3, 5, 10, 20, 30, 50, 100}) {
    std::mt19937_64 rng(1000 + n);
    std::extreme_value_distribution<double> law(mu, beta);
    const int trials = 2000;
    int ok = 0, in_mu = 0, in_beta = 0, in_level = 0;
    double scale_sum = 0.0;
    for (int k = 0; k < trials; ++k) {
      std::vector<double> x(n);
      for (double& v : x) v = law(rng);
      icedem::Result<icedem::GumbelFit> fit = icedem::fit_gumbel(x);
      if (!fit.ok()) continue;
      icedem::Result<icedem::GumbelIntervals> ci =
          icedem::gumbel_profile_intervals(x, *fit, exposure, 0.95);
      if (!ci.ok()) continue;
      ++ok;
      scale_sum += fit->scale;
      in_mu += ci->location.lo <= mu && mu <= ci->location.hi;
      in_beta += ci->scale.lo <= beta && beta <= ci->scale.hi;
      in_level += ci->return_level.lo <= level && level <= ci->return_level.hi;
    }
    std::printf("| %zu | %.1f%% | %.1f%% | %.1f%% | %.3f |\n", n, 100.0 * in_mu / ok,
                100.0 * in_beta / ok, 100.0 * in_level / ok, scale_sum / ok / beta);
  }
  return 0;
}
