// The Gumbel fit of run maxima (core/extremes.h) against SciPy's maximum-likelihood
// fit (reference data in data/gumbel_reference.txt, made by gumbel_reference.py), the
// likelihood equations themselves, and the exposure formulas against their closed forms.
#include "core/extremes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace icedem {
namespace {

// SciPy's optimiser stops at its own tolerance (about 1e-8 relative here); ours at
// kGumbelScaleTolerance. Both solve the same equations.
constexpr double kScipyRelTol = 1e-6;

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
  std::mt19937_64 rng(11);
  std::extreme_value_distribution<double> law(3.0e5, 4.0e4);
  std::vector<double> x(37);
  for (double& v : x) v = law(rng);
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
    std::vector<double> x(40);
    for (double& v : x) v = law(rng);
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
  EXPECT_FALSE(fit_gumbel({1.0, INFINITY}).ok());
  // Two distinct values are enough (a wide, uncertain fit).
  Result<GumbelFit> two = fit_gumbel({1.0, 2.0});
  ASSERT_TRUE(two.ok());
  EXPECT_GT(two->scale, 0.0);
  EXPECT_GT(two->location_se, 0.0);
}

}  // namespace
}  // namespace icedem
