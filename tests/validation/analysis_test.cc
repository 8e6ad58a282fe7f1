// The validation library's analysis against hand calculations: the median, growth
// ratios, the damping ratio of a logarithmic decrement, the free-decay analysis of a
// known damped cosine, the remaining factor and verdict of a target, and the static
// offset curve of hand-solvable moorings built through core's build_mooring().
#include "validation/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "api/scenario_json.h"
#include "core/run.h"
#include "validation/reference_files.h"
#include "validation/references.h"

namespace icedem::validation {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Median, OddEvenAndEmpty) {
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);  // (2 + 3) / 2
  EXPECT_EQ(median({7.0}), 7.0);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(GrowthRatios, PowerLawInTheModulus) {
  // a = 50 E^0.34 at E = 1, 10, 100: each decade multiplies a by 10^0.34.
  const std::vector<double> a{50.0, 50.0 * std::pow(10.0, 0.34), 50.0 * std::pow(100.0, 0.34)};
  const std::vector<double> g = growth_ratios(a);
  ASSERT_EQ(g.size(), 2u);
  constexpr double kRounding = 1e-12;
  EXPECT_NEAR(g[0], std::pow(10.0, 0.34), kRounding);
  EXPECT_NEAR(g[1], std::pow(10.0, 0.34), kRounding);
  EXPECT_TRUE(growth_ratios({1.0}).empty());
}

TEST(DampingRatio, FromTheDecrementOfAKnownRatio) {
  // A damped oscillator of ratio zeta has the decrement 2 pi zeta / sqrt(1 - zeta^2).
  constexpr double kRounding = 1e-14;
  for (double zeta : {0.0, 0.04, 0.3}) {
    const double decrement = 2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta);
    EXPECT_NEAR(damping_ratio_from_decrement(decrement), zeta, kRounding) << zeta;
  }
}

// x(t) = 2 exp(-zeta wn t) cos(wd t), sampled every 0.1 s over 200 s. x' = 0 where
// tan(wd t) = -zeta wn / wd, so the positive peaks are at wd t_k = 2 pi k - asin(zeta):
// exactly one damped period Td = 2 pi / wd apart, each exp(-zeta wn Td) of the one before,
// with x(t_k) = 2 exp(-zeta wn t_k) sqrt(1 - zeta^2).
struct DampedCosine {
  double wn = 2.0 * kPi / 19.0, zeta = 0.04;
  double wd() const { return wn * std::sqrt(1.0 - zeta * zeta); }
  double period() const { return 2.0 * kPi / wd(); }
  std::vector<double> t, x;
  DampedCosine() {
    for (int k = 0; k <= 2000; ++k) {
      t.push_back(0.1 * k);
      x.push_back(2.0 * std::exp(-zeta * wn * t.back()) * std::cos(wd() * t.back()));
    }
  }
};

TEST(AnalyseDecay, PeriodAndDampingOfADampedCosine) {
  const DampedCosine s;
  const Decay d = analyse_decay(s.t, s.x, 0.02);
  // 200 s hold 10.5 periods of 19.015 s; the peak at t = 0 is not a sample's interior
  // maximum, so the peaks are those at Td, 2 Td, ..., 10 Td (the last 2 exp(-2.5) = 0.16 m,
  // above 2% of the first).
  ASSERT_EQ(d.peak_t.size(), 10u);
  // Parabolic refinement at 190 samples a period locates a peak to about 1e-6 s.
  constexpr double kRefinement = 1e-5;  // relative
  const double t1 = (2.0 * kPi - std::asin(s.zeta)) / s.wd();
  EXPECT_NEAR(d.peak_t.front() / t1, 1.0, kRefinement);
  EXPECT_NEAR(
      d.peak_x.front() / (2.0 * std::exp(-s.zeta * s.wn * t1) * std::sqrt(1.0 - s.zeta * s.zeta)),
      1.0, kRefinement);
  EXPECT_NEAR(d.period_s / s.period(), 1.0, kRefinement);
  EXPECT_NEAR(d.damping_ratio / s.zeta, 1.0, kRefinement);
}

TEST(AnalyseDecay, PeakFloorEndsTheSearch) {
  const DampedCosine s;
  // The peaks shrink by exp(-zeta wn Td) = 0.777 a period: the second and third are 0.777
  // and 0.604 of the first, the fourth 0.469 < 0.5.
  const Decay d = analyse_decay(s.t, s.x, 0.5);
  EXPECT_EQ(d.peak_t.size(), 3u);
  EXPECT_TRUE(std::isfinite(d.period_s));
  // Fewer than three peaks give no period and no damping.
  const Decay two = analyse_decay(s.t, s.x, 0.7);
  EXPECT_EQ(two.peak_t.size(), 2u);
  EXPECT_TRUE(std::isnan(two.period_s));
  EXPECT_TRUE(std::isnan(two.damping_ratio));
}

TEST(Target, FactorMetAndVerdict) {
  // The impact target at 1 MPa: the paper's 75.8 +- 25%.
  Target below{"a", 50.0, 0.75 * 75.8, 1.25 * 75.8, "", ""};
  EXPECT_FALSE(below.met());
  EXPECT_NEAR(below.factor(), 75.8 / 50.0, 1e-12);  // 1.516: ours must grow by half
  EXPECT_EQ(target_verdict(below), "**missed**, x1.52 below the paper");
  Target above{"a", 476.6, 0.75 * 357.3, 1.25 * 357.3, "", ""};
  EXPECT_NEAR(above.factor(), 357.3 / 476.6, 1e-12);
  EXPECT_EQ(target_verdict(above), "**missed**, x1.33 above the paper");  // 476.6 / 357.3
  Target inside{"a", 155.9, 0.75 * 165.7, 1.25 * 165.7, "", ""};
  EXPECT_TRUE(inside.met());
  EXPECT_EQ(target_verdict(inside), "met");
  Target edge{"g", 2.6, 1.8, 2.6, "", ""};  // the band is closed
  EXPECT_TRUE(edge.met());
  Target failed{"a", kNaN, 1.0, 2.0, "", ""};
  EXPECT_FALSE(failed.met());
  EXPECT_EQ(target_verdict(failed), "**missed** (no value)");
}

// Two curve lines along x, fairleads at +-35 m, anchors at +-535 m, each with the linear
// curve T(d) = T0 + k d over d in [-1, 1] m. An offset x shortens the +x line (d = -x)
// and stretches the -x one (d = +x): the restoring force is T(x) - T(-x) = 2 k x.
Scenario two_line_scenario(CurveRangePolicy policy, double stiffness_scale) {
  constexpr double kT0 = 1.0e6, kK = 1.0e5;
  Scenario s;
  s.type = ScenarioType::kMoored;
  s.mooring.out_of_range = policy;
  s.mooring.stiffness_scale = stiffness_scale;
  // Damping stiffnesses given: they set the damping, never the restoring force.
  s.mooring.kx_n_m = 3.13e6;
  s.mooring.ky_n_m = 3.13e6;
  s.mooring.krot_nm_rad = 6.35e8;
  const std::vector<Vec2> curve{{-1.0, kT0 - kK}, {0.0, kT0}, {1.0, kT0 + kK}};
  s.mooring.lines = {MooringLineSpec{{35.0, 0.0}, {535.0, 0.0}, curve, std::nullopt},
                     MooringLineSpec{{-35.0, 0.0}, {-535.0, 0.0}, curve, std::nullopt}};
  return s;
}

constexpr double kCurveK = 1.0e5;
constexpr double kForceRounding = 1e-6;  // N, on forces of 1e6 N

TEST(StaticOffsetCurve, ExtrapolatedLinearLinesGiveTwoKX) {
  const OffsetCurve c =
      static_offset_curve(two_line_scenario(CurveRangePolicy::kExtrapolate, 1.0), 0.25, 21);
  ASSERT_TRUE(c.error.empty()) << c.error;
  ASSERT_EQ(c.offset_m.size(), 21u);
  EXPECT_EQ(c.offset_m.back(), 5.0);
  for (size_t k = 0; k < c.offset_m.size(); ++k) {
    EXPECT_NEAR(c.force_n[k], 2.0 * kCurveK * c.offset_m[k], kForceRounding) << c.offset_m[k];
  }
  // The lines' own stiffness, not the damping's 3.13e6 N/m.
  EXPECT_NEAR(c.kx_lines_n_m, 2.0 * kCurveK, 1e-3);
}

TEST(StaticOffsetCurve, ErrorPolicyHoldsTheEndTension) {
  // Past d = 1 m the curve's end values hold: the force stays at 2 k (1 m).
  const OffsetCurve c =
      static_offset_curve(two_line_scenario(CurveRangePolicy::kError, 1.0), 0.25, 21);
  ASSERT_TRUE(c.error.empty()) << c.error;
  for (size_t k = 0; k < c.offset_m.size(); ++k) {
    EXPECT_NEAR(c.force_n[k], 2.0 * kCurveK * std::min(c.offset_m[k], 1.0), kForceRounding)
        << c.offset_m[k];
  }
}

TEST(StaticOffsetCurve, StiffnessScaleSoftensAndWidensTheCurve) {
  // T_s(d) = T(s d): slope s k, range |d| <= 1 / s = 2 m.
  const OffsetCurve c =
      static_offset_curve(two_line_scenario(CurveRangePolicy::kError, 0.5), 0.25, 21);
  ASSERT_TRUE(c.error.empty()) << c.error;
  for (size_t k = 0; k < c.offset_m.size(); ++k) {
    EXPECT_NEAR(c.force_n[k], 2.0 * 0.5 * kCurveK * std::min(c.offset_m[k], 2.0), kForceRounding)
        << c.offset_m[k];
  }
}

TEST(StaticOffsetCurve, SameMooringAsTheMooredRun) {
  // The kulluk preset without ice for one second: the run reports the lines' K_x of the
  // mooring it built; the curve's mooring is built by the same core function.
  const api::ParsedScenario p = api::parse_scenario({{"type", "moored"},
                                                     {"preset", "kulluk"},
                                                     {"duration_s", 1},
                                                     {"ice", {{"concentration", 0.0}}}});
  ASSERT_TRUE(p.ok());
  Result<RunResult> run = run_scenario(p.scenario, nullptr);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_TRUE(run->summary.mooring);
  const OffsetCurve c = static_offset_curve(p.scenario, 0.25, 3);
  ASSERT_TRUE(c.error.empty()) << c.error;
  EXPECT_EQ(c.kx_lines_n_m, run->summary.mooring->kx_n_m);
  EXPECT_NEAR(c.force_n[0], 0.0, 1e-6 * run->summary.mooring->kx_n_m);  // symmetric spread
  EXPECT_GT(c.force_n[2], c.force_n[1]);
}

TEST(References, BandsHoldThePapersOwnNumbers) {
  // A target the paper itself misses would be a wrong band, not a model error.
  const References& r = references();
  ASSERT_GE(r.impact.moduli.size(), 2u);
  std::vector<double> paper;
  for (const ImpactReference& m : r.impact.moduli) paper.push_back(m.paper_coefficient);
  for (double g : growth_ratios(paper)) {
    EXPECT_GE(g, r.impact.growth_band.lo);
    EXPECT_LE(g, r.impact.growth_band.hi);
  }
  for (size_t i = 0; i + 1 < r.impact.moduli.size(); ++i) {  // one decade of E apart
    EXPECT_NEAR(r.impact.moduli[i + 1].elastic_modulus_pa / r.impact.moduli[i].elastic_modulus_pa,
                10.0, 1e-12);
  }
  // A level over seeds needs at least three distinct seeds (docs/model.md §6.3).
  ASSERT_GE(r.peaks.seeds.size(), 3u);
  for (size_t i = 0; i + 1 < r.peaks.seeds.size(); ++i)
    EXPECT_LT(r.peaks.seeds[i], r.peaks.seeds[i + 1]);
  for (const PeakReference& p : r.peaks.cases) EXPECT_LT(p.paper_band_n.lo, p.paper_band_n.hi);
}

// The published numbers of docs/model.md §6, typed here from the paper and the Kulluk
// data rather than read back from validation/references.json, so that a mistyped number
// in the file fails. (The tolerances and bands of the checks are the project's own
// choice, stated in docs/validation.md; FileHoldsExactlyTheTable covers their keys.)
TEST(References, TheTableHoldsThePublishedNumbers) {
  const References& r = references();
  EXPECT_EQ(r.impact.timco_mean_coefficient, 61.7);  // Timco (2011)
  EXPECT_EQ(r.impact.timco_upper_coefficient, 388.0);
  EXPECT_EQ(r.impact.exponent, 0.532);
  ASSERT_EQ(r.impact.moduli.size(), 3u);  // Fig. 6 at 1, 10 and 100 MPa
  const double moduli_pa[] = {1e6, 1e7, 1e8}, fig6[] = {75.8, 165.7, 357.3};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.impact.moduli[i].elastic_modulus_pa, moduli_pa[i]);
    EXPECT_EQ(r.impact.moduli[i].paper_coefficient, fig6[i]);
  }
  ASSERT_EQ(r.towed.cases.size(), 3u);  // the HSVA concentrations and mean floe sizes
  const double c[] = {0.40, 0.71, 0.86}, size_m[] = {40.3, 41.8, 43.7};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.towed.cases[i].concentration, c[i]);
    EXPECT_EQ(r.towed.cases[i].mean_floe_size_m, size_m[i]);
  }
  EXPECT_EQ(r.free_decay.paper_period_s, 18.78);
  EXPECT_EQ(r.free_decay.paper_damping_ratio, 0.04);
  EXPECT_EQ(r.free_decay.published_kx_n_m, 3.13e6);
  EXPECT_EQ(r.free_decay.published_krot_nm_rad, 6.35e8);
  EXPECT_EQ(r.free_decay.published_yaw_inertia_kg_m2, 1.64e9);
  ASSERT_EQ(r.peaks.cases.size(), 2u);  // Fig. 15: 0.5-0.7 MN at 20%, 1.5-2 MN at 90%
  EXPECT_EQ(r.peaks.cases[0].concentration, 0.2);
  EXPECT_EQ(r.peaks.cases[0].paper_band_n.lo, 0.5e6);
  EXPECT_EQ(r.peaks.cases[0].paper_band_n.hi, 0.7e6);
  EXPECT_EQ(r.peaks.cases[1].concentration, 0.9);
  EXPECT_EQ(r.peaks.cases[1].paper_band_n.lo, 1.5e6);
  EXPECT_EQ(r.peaks.cases[1].paper_band_n.hi, 2.0e6);
}

TEST(References, FileHoldsExactlyTheTable) {
  // A key of validation/references.json the table does not read (a typo, a number put in
  // the wrong section) would be silently dropped: the table written back is the file.
  const std::vector<EmbeddedFile>& files = embedded_reference_files();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].name, "references.json");
  EXPECT_EQ(references_json(), nlohmann::json::parse(files[0].text));
}

}  // namespace
}  // namespace icedem::validation
