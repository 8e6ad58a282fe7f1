// The Gumbel fit of run maxima (core/extremes.h) against SciPy's maximum-likelihood
// fit (reference data in data/gumbel_reference.txt, made by gumbel_reference.py), the
// likelihood equations themselves, and the exposure formulas against their closed forms.
#include "core/extremes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace icedem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// SciPy's optimiser stops at its own tolerance (about 1e-8 relative here); ours at
// kGumbelScaleTolerance. Both solve the same equations.
constexpr double kScipyRelTol = 1e-6;

// `n` draws of `law` from `rng`, in order.
std::vector<double> draws(std::mt19937_64& rng, std::extreme_value_distribution<double>& law,
                          std::size_t n) {
  std::vector<double> x(n);
  for (double& v : x) v = law(rng);
  return x;
}

// `n` draws of the Gumbel law (location `mu`, scale `beta`) from a generator seeded `seed`.
std::vector<double> gumbel_sample(std::uint64_t seed, double mu, double beta, std::size_t n) {
  std::mt19937_64 rng(seed);
  std::extreme_value_distribution<double> law(mu, beta);
  return draws(rng, law, n);
}

struct Reference {
  double location, scale;
  std::vector<double> x;
};

std::vector<Reference> read_references() {
  const char* root = std::getenv("ICEDEM_SOURCE_DIR");
  std::string path = std::string(root ? root : ".") + "/tests/core/data/gumbel_reference.txt";
  std::ifstream in(path);
  std::vector<Reference> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream head(line);
    std::size_t n = 0;
    Reference r{};
    head >> n >> r.location >> r.scale;
    std::getline(in, line);
    std::istringstream values(line);
    r.x.resize(n);
    for (double& v : r.x) values >> v;
    out.push_back(r);
  }
  return out;
}

TEST(Gumbel, MatchesScipyMaximumLikelihood) {
  const std::vector<Reference> refs = read_references();
  ASSERT_EQ(refs.size(), 7u) << "tests/core/data/gumbel_reference.txt not found or short";
  for (const Reference& r : refs) {
    Result<GumbelFit> fit = fit_gumbel(r.x);
    ASSERT_TRUE(fit.ok()) << fit.status().message();
    EXPECT_EQ(fit->count, r.x.size());
    EXPECT_NEAR(fit->scale, r.scale, kScipyRelTol * r.scale) << "n = " << r.x.size();
    // The location's error is the scale's times ln-weight terms of order one.
    EXPECT_NEAR(fit->location, r.location, kScipyRelTol * r.scale) << "n = " << r.x.size();
  }
}

TEST(Gumbel, FitSolvesTheLikelihoodEquations) {
  // d lnL / d mu = (n - sum e^-z) / beta = 0 and d lnL / d beta = 0 at the fit.
  const std::vector<double> x = gumbel_sample(11, 3.0e5, 4.0e4, 37);
  Result<GumbelFit> fit = fit_gumbel(x);
  ASSERT_TRUE(fit.ok());
  double sum_e = 0.0, sum_z = 0.0, sum_ze = 0.0;
  for (double v : x) {
    const double z = (v - fit->location) / fit->scale;
    sum_e += std::exp(-z);
    sum_z += z;
    sum_ze += z * std::exp(-z);
  }
  const double n = static_cast<double>(x.size());
  EXPECT_NEAR(sum_e, n, 1e-9 * n);
  EXPECT_NEAR(-n + sum_z - sum_ze, 0.0, 1e-9 * n);
}

TEST(Gumbel, StandardErrorsMatchTheSpreadOverRepeatedFits) {
  // 2000 fits of 40 draws each: the observed spread of the fitted parameters against the
  // asymptotic standard errors (within 10%: n = 40 is past the small-sample bias, and
  // 2000 replications give the spread to about 3%).
  std::mt19937_64 rng(5);
  const double mu = 1.0, beta = 0.25;
  std::extreme_value_distribution<double> law(mu, beta);
  const int reps = 2000;
  double s_mu = 0.0, s_mu2 = 0.0, s_b = 0.0, s_b2 = 0.0, se_mu = 0.0, se_b = 0.0;
  for (int k = 0; k < reps; ++k) {
    const std::vector<double> x = draws(rng, law, 40);
    Result<GumbelFit> fit = fit_gumbel(x);
    ASSERT_TRUE(fit.ok());
    s_mu += fit->location;
    s_mu2 += fit->location * fit->location;
    s_b += fit->scale;
    s_b2 += fit->scale * fit->scale;
    se_mu += fit->location_se / reps;
    se_b += fit->scale_se / reps;
  }
  const double sd_mu = std::sqrt(s_mu2 / reps - (s_mu / reps) * (s_mu / reps));
  const double sd_b = std::sqrt(s_b2 / reps - (s_b / reps) * (s_b / reps));
  EXPECT_NEAR(s_mu / reps, mu, 3.0 * sd_mu / std::sqrt(reps) + 0.01 * beta);
  EXPECT_NEAR(se_mu, sd_mu, 0.10 * sd_mu);
  EXPECT_NEAR(se_b, sd_b, 0.10 * sd_b);
}

TEST(Gumbel, ExposureFormulasAreTheGumbelLawOfTheLargerMaximum) {
  GumbelFit fit;
  fit.location = 0.5e6;
  fit.scale = 0.05e6;
  // One run: the mean of the law, mu + gamma beta.
  EXPECT_DOUBLE_EQ(gumbel_expected_max(fit, 1.0), 0.5e6 + kEulerGamma * 0.05e6);
  // The return level is exceeded by one run with probability 1/N.
  for (double N : {2.0, 3.6, 10.0, 1e6}) {
    const double z = gumbel_return_level(fit, N);
    // 1 - F(z) by expm1, which keeps its digits where F is near 1.
    const double exceed = -std::expm1(-std::exp(-(z - fit.location) / fit.scale));
    EXPECT_NEAR(exceed, 1.0 / N, 1e-9 / N) << N;
  }
  // For large N it tends to the mode of the exposure's maximum, mu + beta ln N.
  EXPECT_NEAR(gumbel_return_level(fit, 1e9), fit.location + fit.scale * std::log(1e9),
              1e-6 * fit.scale);
}

TEST(Gumbel, RefusesWhatHasNoFit) {
  EXPECT_FALSE(fit_gumbel({}).ok());
  EXPECT_FALSE(fit_gumbel({1.0}).ok());
  EXPECT_FALSE(fit_gumbel({2.0, 2.0, 2.0}).ok());
  EXPECT_FALSE(fit_gumbel({1.0, std::nan("")}).ok());
  EXPECT_FALSE(fit_gumbel({1.0, kInf}).ok());
  // Two distinct values are enough (a wide, uncertain fit).
  Result<GumbelFit> two = fit_gumbel({1.0, 2.0});
  ASSERT_TRUE(two.ok());
  EXPECT_GT(two->scale, 0.0);
  EXPECT_GT(two->location_se, 0.0);
}

// The share of 1000 trials of n Gumbel draws whose 95% profile intervals hold the true
// location, scale and return level (exposure 10 runs).
struct Coverage {
  double location, scale, return_level;
};

Coverage profile_coverage(std::size_t n, std::uint64_t seed) {
  const double mu = 0.5e6, beta = 0.06e6, exposure = 10.0;
  GumbelFit truth;
  truth.location = mu;
  truth.scale = beta;
  const double true_level = gumbel_return_level(truth, exposure);
  std::mt19937_64 rng(seed);
  std::extreme_value_distribution<double> law(mu, beta);
  const int trials = 1000;
  int in_mu = 0, in_beta = 0, in_level = 0;
  for (int k = 0; k < trials; ++k) {
    const std::vector<double> x = draws(rng, law, n);
    Result<GumbelFit> fit = fit_gumbel(x);
    EXPECT_TRUE(fit.ok());
    Result<GumbelIntervals> ci = gumbel_profile_intervals(x, *fit, exposure, 0.95);
    EXPECT_TRUE(ci.ok()) << ci.status().message();
    if (!fit.ok() || !ci.ok()) continue;
    in_mu += ci->location.lo <= mu && mu <= ci->location.hi;
    in_beta += ci->scale.lo <= beta && beta <= ci->scale.hi;
    in_level += ci->return_level.lo <= true_level && true_level <= ci->return_level.hi;
  }
  return {in_mu / double(trials), in_beta / double(trials), in_level / double(trials)};
}

TEST(Gumbel, ProfileIntervalsCoverTheTruthAsOftenAsTheyClaim) {
  // 95% intervals from 30 maxima: the coverage over 1000 trials within [93%, 97%] (the
  // binomial spread of 1000 trials at 95% is 0.7%, so this also holds the intervals'
  // own small-sample error to about 1%).
  const Coverage c = profile_coverage(30, 17);
  EXPECT_GE(c.location, 0.93);
  EXPECT_LE(c.location, 0.97);
  EXPECT_GE(c.scale, 0.93);
  EXPECT_LE(c.scale, 0.97);
  EXPECT_GE(c.return_level, 0.93);
  EXPECT_LE(c.return_level, 0.97);
}

TEST(Gumbel, ProfileIntervalEndsLieOnTheLikelihoodThreshold) {
  const std::vector<double> x = gumbel_sample(3, 2.0, 0.5, 8);
  Result<GumbelFit> fit = fit_gumbel(x);
  ASSERT_TRUE(fit.ok());
  Result<GumbelIntervals> ci = gumbel_profile_intervals(x, *fit, 20.0, 0.95);
  ASSERT_TRUE(ci.ok());
  EXPECT_LT(ci->location.lo, fit->location);
  EXPECT_GT(ci->location.hi, fit->location);
  EXPECT_GT(ci->scale.lo, 0.0);
  EXPECT_LT(ci->scale.lo, fit->scale);
  EXPECT_GT(ci->scale.hi, fit->scale);
  const double level = gumbel_return_level(*fit, 20.0);
  EXPECT_LT(ci->return_level.lo, level);
  EXPECT_GT(ci->return_level.hi, level);
  // At a scale end, ln L with the location at its best for that scale is the maximum
  // less chi2_1(0.95) / 2 = 1.9207.
  for (double beta : {ci->scale.lo, ci->scale.hi}) {
    double best = -kInf;
    for (int k = -4000; k <= 4000; ++k) {
      const double mu = fit->location + k * 1e-4;
      best = std::max(best, gumbel_log_likelihood(x, mu, beta));
    }
    EXPECT_NEAR(fit->log_likelihood - best, 1.9207294, 1e-3) << beta;
  }
  // With fewer maxima the scale is less certain: skewed to the right.
  EXPECT_GT(ci->scale.hi - fit->scale, fit->scale - ci->scale.lo);
}

TEST(Gumbel, AndersonDarlingRejectsAboutOneGumbelSampleInTwenty) {
  // Under the null the 5% critical value is exceeded in about 5% of samples; a sample
  // of 200 from a law with a lighter tail than Gumbel's (uniform) nearly always (at 50
  // only about three times in four: the test's power grows with n).
  std::mt19937_64 rng(23);
  std::extreme_value_distribution<double> law(10.0, 3.0);
  std::uniform_real_distribution<double> flat(0.0, 1.0);
  int rejected = 0, rejected_flat = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> x(50), u(200);
    for (double& v : x) v = law(rng);
    for (double& v : u) v = flat(rng);
    const double crit = gumbel_anderson_darling_critical_5pct(x.size());
    rejected += gumbel_anderson_darling(x, *fit_gumbel(x)) > crit;
    rejected_flat += gumbel_anderson_darling(u, *fit_gumbel(u)) >
                     gumbel_anderson_darling_critical_5pct(u.size());
  }
  EXPECT_NEAR(rejected / double(trials), 0.05, 0.015);
  EXPECT_GT(rejected_flat / double(trials), 0.9);
}

TEST(Gumbel, BlockMaximaTakeWholeBlocksOnly) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> v = {1, 5, 2, 0, 7, 3, 9, 4};
  // Blocks [0,3), [3,6), then [6,9) is partial: 6 and 7 only.
  EXPECT_EQ(block_maxima(t, v, 3.0), (std::vector<double>{5, 7}));
  // [0,2) [2,4) [4,6) [6,8): the last holds 6 and 7 but ends at 8 > 7, so it is partial.
  EXPECT_EQ(block_maxima(t, v, 2.0), (std::vector<double>{5, 2, 7}));
  EXPECT_EQ(block_maxima(t, v, 7.0), (std::vector<double>{9}));
  EXPECT_TRUE(block_maxima(t, v, 8.0).empty());
  EXPECT_TRUE(block_maxima(t, v, 0.0).empty());
}

}  // namespace
}  // namespace icedem
