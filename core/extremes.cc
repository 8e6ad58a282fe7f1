#include "core/extremes.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

namespace icedem {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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
  fit.log_likelihood = gumbel_log_likelihood(maxima, fit.location, fit.scale);
  return fit;
}

double gumbel_expected_max(const GumbelFit& fit, double exposure_over_run) {
  return fit.location + fit.scale * (std::log(exposure_over_run) + kEulerGamma);
}

double gumbel_return_level(const GumbelFit& fit, double exposure_over_run) {
  // -ln(1 - 1/N) by log1p: exact for large N, where 1 - 1/N rounds.
  return fit.location - fit.scale * std::log(-std::log1p(-1.0 / exposure_over_run));
}

double gumbel_log_likelihood(const std::vector<double>& maxima, double location, double scale) {
  double sum = 0.0;
  for (double v : maxima) {
    const double z = (v - location) / scale;
    sum += z + std::exp(-z);
  }
  return -static_cast<double>(maxima.size()) * std::log(scale) - sum;
}

namespace {

// The largest ln L over the scale with the location tied to it by mu = a - beta y (y = 0:
// the location held at a; y = y_N: the return level held at a). One-dimensional, so
// Brent's search over ln beta; the window of +-8 around the fit's ln beta (a factor
// 3000) holds the optimum for every value within a few standard errors of the fit,
// which is where the interval's ends lie.
double profile_over_scale(const std::vector<double>& x, const GumbelFit& fit, double a, double y) {
  const auto negative = [&](double u) {
    const double beta = std::exp(u);
    return -gumbel_log_likelihood(x, a - beta * y, beta);
  };
  const double u0 = std::log(fit.scale);
  const auto [u, neg] = boost::math::tools::brent_find_minima(negative, u0 - 8.0, u0 + 8.0, 52);
  (void)u;
  return -neg;
}

// The two roots of profile(v) = target on either side of `best` (profile(best) is the
// maximum, above target), found by stepping outwards from best by `step`, doubling,
// until the profile drops below target, then TOMS 748 inside that bracket. `floor`
// bounds the lower side (the scale stays positive).
Result<Interval> likelihood_interval(const std::function<double(double)>& profile, double best,
                                     double step, double target, double floor) {
  Interval out;
  const auto f = [&](double v) { return profile(v) - target; };
  boost::math::tools::eps_tolerance<double> tol(40);
  for (int side = -1; side <= 1; side += 2) {
    double inner = best, outer = best;
    double h = step;
    bool bracketed = false;
    for (int k = 0; k < 80; ++k) {
      outer = best + side * h;
      if (side < 0 && outer <= floor) outer = floor + 0.5 * (inner - floor);
      if (f(outer) < 0.0) {
        bracketed = true;
        break;
      }
      inner = outer;
      h *= 2.0;
    }
    if (!bracketed) {
      return Status::FailedPrecondition("the likelihood interval has no end within reach");
    }
    std::uintmax_t iterations = 200;
    const auto [a, b] = side < 0
                            ? boost::math::tools::toms748_solve(f, outer, inner, tol, iterations)
                            : boost::math::tools::toms748_solve(f, inner, outer, tol, iterations);
    (side < 0 ? out.lo : out.hi) = 0.5 * (a + b);
  }
  return out;
}

}  // namespace

Result<GumbelIntervals> gumbel_profile_intervals(const std::vector<double>& maxima,
                                                 const GumbelFit& fit, double exposure_over_run,
                                                 double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    return Status::InvalidArgument("the confidence must lie in (0, 1)");
  }
  if (!(exposure_over_run > 1.0)) {
    return Status::InvalidArgument("the exposure must be longer than one run");
  }
  const double q = boost::math::quantile(boost::math::chi_squared(1.0), confidence);
  const double target = fit.log_likelihood - 0.5 * q;
  const double x_min = *std::min_element(maxima.begin(), maxima.end());
  GumbelIntervals out;

  // The scale: for a fixed beta the location's likelihood equation has the closed form
  // mu = x_min - beta ln((1/n) sum exp(-(x - x_min) / beta)).
  const auto scale_profile = [&](double beta) {
    const Weighted w = weigh(maxima, x_min, beta);
    return gumbel_log_likelihood(maxima, x_min - beta * std::log(w.mean_weight), beta);
  };
  Result<Interval> scale = likelihood_interval(scale_profile, fit.scale, fit.scale_se, target, 0.0);
  if (!scale.ok()) return scale.status();
  out.scale = *scale;

  const auto location_profile = [&](double mu) { return profile_over_scale(maxima, fit, mu, 0.0); };
  Result<Interval> location =
      likelihood_interval(location_profile, fit.location, fit.location_se, target, -kInf);
  if (!location.ok()) return location.status();
  out.location = *location;

  const double y = -std::log(-std::log1p(-1.0 / exposure_over_run));
  const auto level_profile = [&](double z) { return profile_over_scale(maxima, fit, z, y); };
  const double z_hat = fit.location + fit.scale * y;
  // The return level's standard error by the delta method sets the first step.
  const double z_step = std::hypot(fit.location_se, y * fit.scale_se);
  Result<Interval> level = likelihood_interval(level_profile, z_hat, z_step, target, -kInf);
  if (!level.ok()) return level.status();
  out.return_level = *level;
  return out;
}

double gumbel_anderson_darling(const std::vector<double>& maxima, const GumbelFit& fit) {
  std::vector<double> x = maxima;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  // ln F and ln(1 - F) of the Gumbel law, each in the form that keeps its digits:
  // ln F = -e^-z exactly, and ln(1 - F) = ln(-expm1(-e^-z)).
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double z_lo = (x[i] - fit.location) / fit.scale;
    const double z_hi = (x[n - 1 - i] - fit.location) / fit.scale;
    const double log_cdf = -std::exp(-z_lo);
    const double log_sf = std::log(-std::expm1(-std::exp(-z_hi)));
    sum += (2.0 * static_cast<double>(i) + 1.0) * (log_cdf + log_sf);
  }
  const double nn = static_cast<double>(n);
  return -nn - sum / nn;
}

double gumbel_anderson_darling_critical_5pct(std::size_t n) {
  return 0.757 / (1.0 + 0.2 / std::sqrt(static_cast<double>(n)));
}

std::vector<double> block_maxima(const std::vector<double>& t_s, const std::vector<double>& value,
                                 double block_s) {
  std::vector<double> out;
  if (t_s.empty() || t_s.size() != value.size() || !(block_s > 0.0)) return out;
  const double t0 = t_s.front();
  std::size_t block = 0;
  double best = -kInf;
  bool any = false;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    // Block k holds t in [t0 + k block_s, t0 + (k + 1) block_s); a sample on a boundary
    // starts the next block.
    const auto k = static_cast<std::size_t>(std::floor((t_s[i] - t0) / block_s));
    while (k > block) {
      if (any) out.push_back(best);
      best = -kInf;
      any = false;
      ++block;
    }
    best = std::max(best, value[i]);
    any = true;
  }
  // The block the samples end in is whole only when the last sample closes it.
  if (any && t_s.back() - t0 >= static_cast<double>(block + 1) * block_s) out.push_back(best);
  return out;
}

}  // namespace icedem
