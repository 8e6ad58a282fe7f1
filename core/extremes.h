// Extreme-value statistics of run maxima: the Gumbel (type I) fit a designer needs to
// turn "the largest load of each of n seeds" into a design load for an exposure.
//
// Model: the maximum of one run of length T is Gumbel distributed,
//   F(x) = exp(-exp(-(x - location) / scale)),
// the law of the largest of many weakly dependent peaks with exponential-type tails
// (ice loads, mooring loads and offsets are of that type). The maximum over an
// exposure X made of N = X / T independent runs is then Gumbel with the same scale
// and location + scale ln N, which gives the expected maximum and the return level
// below.
//
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <vector>

#include "core/status.h"

namespace icedem {

// Euler-Mascheroni constant: the mean of the standard Gumbel law.
inline constexpr double kEulerGamma = 0.57721566490153286;

struct GumbelFit {
  double location = 0.0;        // mu, the unit of the maxima: the mode of one run's maximum
  double scale = 0.0;           // beta > 0, same unit: the spread of one run's maximum
  double location_se = 0.0;     // standard errors of the two, same unit (asymptotic,
  double scale_se = 0.0;        // from the expected Fisher information at the fit)
  double log_likelihood = 0.0;  // ln L at the fit (the density's unit is 1 / the maxima's)
  std::size_t count = 0;        // number of maxima fitted
};

// Relative tolerance on the scale at which the maximum-likelihood iteration stops.
inline constexpr double kGumbelScaleTolerance = 1e-12;

// Maximum-likelihood fit of the maxima (one per run). Needs at least two values that
// are finite and not all equal (FailedPrecondition otherwise: a zero spread has no
// Gumbel fit). The standard errors are beta sqrt(1.1087 / n) and beta sqrt(0.6079 / n)
// (the inverse of n times the Gumbel law's Fisher information), which are only
// asymptotically right: with a handful of seeds they say how uncertain the fit is to
// an order of magnitude, not to a digit.
Result<GumbelFit> fit_gumbel(const std::vector<double>& maxima);

// The expected maximum over an exposure of `exposure_over_run` run lengths (X / T,
// > 0; 1 gives the mean of one run's maximum): location + scale (ln N + gamma).
double gumbel_expected_max(const GumbelFit& fit, double exposure_over_run);

// The return level of the exposure: the load one run exceeds with probability
// 1 / N, N = exposure_over_run (> 1), i.e. the level exceeded once on average in the
// exposure: location - scale ln(-ln(1 - 1/N)). For large N it is the most probable
// maximum of the exposure, location + scale ln N.
double gumbel_return_level(const GumbelFit& fit, double exposure_over_run);

// ln L of the maxima under Gumbel(location, scale): -n ln beta - sum z - sum e^-z.
double gumbel_log_likelihood(const std::vector<double>& maxima, double location, double scale);

// A two-sided confidence interval, in the unit of the maxima.
struct Interval {
  double lo = 0.0, hi = 0.0;
};

struct GumbelIntervals {
  Interval location, scale, return_level;
};

// Profile-likelihood confidence intervals at `confidence` (in (0, 1), e.g. 0.95) for the
// location, the scale and the return level of an exposure of `exposure_over_run` (> 1)
// run lengths: every value whose profile log-likelihood lies within
// chi2_1(confidence) / 2 of the maximum. Unlike fit +- 1.96 se, they are not symmetric
// and they keep the scale positive; like every likelihood interval they are
// asymptotic: with a handful of maxima they cover the truth less often than stated
// (docs/studies.md gives the measured coverage by sample size). `fit` must be
// fit_gumbel(maxima).
Result<GumbelIntervals> gumbel_profile_intervals(const std::vector<double>& maxima,
                                                 const GumbelFit& fit, double exposure_over_run,
                                                 double confidence);

// Goodness of fit: the Anderson-Darling statistic A^2 of the maxima against the fitted
// law (the squared distance of the empirical distribution from the fitted one,
// weighted towards the tails). Compared with the critical values for a Gumbel law
// with both parameters estimated (Stephens 1977: about 0.757 at the 5% level for large
// n), a larger A^2 says the maxima are not Gumbel distributed.
double gumbel_anderson_darling(const std::vector<double>& maxima, const GumbelFit& fit);

// The asymptotic 5% critical value of gumbel_anderson_darling for n maxima (Stephens'
// small-sample correction A^2 (1 + 0.2 / sqrt(n)) applied to the bound instead).
double gumbel_anderson_darling_critical_5pct(std::size_t n);

// Block maxima of one run: the largest value in each whole block of `block_s` seconds
// of the samples (t_s[i], value[i]), blocks starting at t_s[0]; a last partial block
// is dropped (its maximum belongs to a shorter exposure). Blocks of one run are only
// independent when a block is long against the load's correlation time.
std::vector<double> block_maxima(const std::vector<double>& t_s, const std::vector<double>& value,
                                 double block_s);

}  // namespace icedem
