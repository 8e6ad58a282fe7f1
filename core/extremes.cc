#include "core/extremes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace icedem {

namespace {

// The weighted mean and variance of the maxima under weights exp(-(x - x_min) / beta):
// the likelihood equations are written in them. Shifting by x_min keeps every weight in
// (0, 1] (the smallest maximum weighs exactly 1), so nothing overflows whatever the
// unit or level of the maxima.
struct Weighted {
  double mean_weight = 0.0;  // (1/n) sum w
  double mean = 0.0;         // sum w x / sum w
  double variance = 0.0;     // sum w (x - mean)^2 / sum w
};

Weighted weigh(const std::vector<double>& x, double x_min, double beta) {
  double sw = 0.0, swx = 0.0;
  for (double v : x) {
    const double w = std::exp(-(v - x_min) / beta);
    sw += w;
    swx += w * v;
  }
  Weighted out;
  out.mean_weight = sw / static_cast<double>(x.size());
  out.mean = swx / sw;
  double swd = 0.0;
  for (double v : x) swd += std::exp(-(v - x_min) / beta) * (v - out.mean) * (v - out.mean);
  out.variance = swd / sw;
  return out;
}

}  // namespace

Result<GumbelFit> fit_gumbel(const std::vector<double>& maxima) {
  const std::size_t n = maxima.size();
  if (n < 2) return Status::FailedPrecondition("a Gumbel fit needs at least two maxima");
  for (double v : maxima) {
    if (!std::isfinite(v)) return Status::FailedPrecondition("a maximum is not finite");
  }
  const auto [lo_it, hi_it] = std::minmax_element(maxima.begin(), maxima.end());
  const double x_min = *lo_it, x_max = *hi_it;
  if (!(x_max > x_min)) {
    return Status::FailedPrecondition("the maxima are all equal: no spread to fit");
  }
  double mean = 0.0;
  for (double v : maxima) mean += v;
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (double v : maxima) var += (v - mean) * (v - mean);
  var /= static_cast<double>(n);

  // The scale's likelihood equation g(beta) = beta - mean + m(beta) = 0, with m the
  // weighted mean above. m rises from x_min (beta -> 0) to the plain mean (beta -> inf)
  // and dm/dbeta = Var_w / beta^2, so g is strictly increasing: one root, bracketed by
  // (0, mean - x_min] (there g >= 0 because m >= x_min). Newton steps from the method of
  // moments start, kept inside the bracket (bisection when a step leaves it).
  double lo = 0.0, hi = mean - x_min;
  double beta = std::clamp(std::sqrt(6.0 * var) / std::numbers::pi, 0.5 * hi * 1e-3, hi);
  for (int iter = 0; iter < 200; ++iter) {
    const Weighted w = weigh(maxima, x_min, beta);
    const double g = beta - mean + w.mean;
    if (g > 0.0) {
      hi = beta;
    } else {
      lo = beta;
    }
    const double dg = 1.0 + w.variance / (beta * beta);
    double next = beta - g / dg;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool converged = std::fabs(next - beta) <= kGumbelScaleTolerance * beta;
    beta = next;
    if (converged) break;
  }
  const Weighted w = weigh(maxima, x_min, beta);
  GumbelFit fit;
  fit.count = n;
  fit.scale = beta;
  fit.location = x_min - beta * std::log(w.mean_weight);
  // Inverse expected information of n observations: Var(mu) = beta^2 / n (1 + 6 (1 -
  // gamma)^2 / pi^2), Var(beta) = 6 beta^2 / (pi^2 n).
  const double pi2 = std::numbers::pi * std::numbers::pi;
  const double nn = static_cast<double>(n);
  fit.location_se =
      beta * std::sqrt((1.0 + 6.0 * (1.0 - kEulerGamma) * (1.0 - kEulerGamma) / pi2) / nn);
  fit.scale_se = beta * std::sqrt(6.0 / (pi2 * nn));
  return fit;
}

double gumbel_expected_max(const GumbelFit& fit, double exposure_over_run) {
  return fit.location + fit.scale * (std::log(exposure_over_run) + kEulerGamma);
}

double gumbel_return_level(const GumbelFit& fit, double exposure_over_run) {
  // -ln(1 - 1/N) by log1p: exact for large N, where 1 - 1/N rounds.
  return fit.location - fit.scale * std::log(-std::log1p(-1.0 / exposure_over_run));
}

}  // namespace icedem
