#include "validation/references.h"

namespace icedem::validation {

namespace {

using nlohmann::json;

// The numbers themselves. Sources: docs/model.md §6 (the paper's values and the
// published Kulluk data); the tolerances and bands are this project's, chosen once and
// never widened to pass (docs/validation.md, introduction).
const References kReferences{
    // §6.1: Timco (2011) and the paper's Fig. 6 at 1, 10 and 100 MPa (growth x2.19, x2.16).
    .timco_mean_coefficient = 61.7,
    .timco_upper_coefficient = 388.0,
    .timco_exponent = 0.532,
    .impacts = {{1e6, 75.8}, {1e7, 165.7}, {1e8, 357.3}},
    .impact_tolerance = 0.25,
    .growth_lo = 1.8,
    .growth_hi = 2.6,
    // §6.2: the HSVA concentrations and mean floe sizes.
    .towed = {{0.40, 40.3}, {0.71, 41.8}, {0.86, 43.7}},
    .towed_quick_basin_length_m = 500.0,
    .towed_quick_duration_s = 300.0,
    // §6.3: free decay from 2 m, 200 s sampled every 0.1 s; period and damping ratio.
    .decay_initial_offset_m = 2.0,
    .decay_duration_s = 200.0,
    .decay_interval_s = 0.1,
    .decay_peak_floor = 0.02,
    .paper_period_s = 18.78,
    .paper_damping_ratio = 0.04,
    .period_tolerance = 0.01,
    .damping_tolerance = 0.10,
    .published_kx_n_m = 3.13e6,
    .published_krot_nm_rad = 6.35e8,
    .published_yaw_inertia_kg_m2 = 1.64e9,
    // Offsets 0 to 5 m.
    .offset_curve_step_m = 0.25,
    .offset_curve_points = 21,
    // The case study: h 1 m, 0.5 m/s, 50 m floes; --quick on 400 x 400 m for 400 s.
    .moored_thickness_m = 1.0,
    .moored_current_m_s = 0.5,
    .moored_mean_floe_size_m = 50.0,
    .moored_quick_field_m = 400.0,
    .moored_quick_duration_s = 400.0,
    .sweep_concentrations = {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9},
    .sweep_quick_concentrations = {0.2, 0.5, 0.9},
    // Fig. 15: about 0.5-0.7 MN at 20% and 1.5-2 MN at 90%; the median over three seeds.
    .peaks = {{0.2, 0.5e6, 0.7e6}, {0.9, 1.5e6, 2.0e6}},
    .peak_seeds = {21, 22, 23},
};

}  // namespace

const References& references() {
  return kReferences;
}

json references_json() {
  const References& r = kReferences;
  json moduli = json::array();
  for (const ImpactReference& m : r.impacts) {
    moduli.push_back(
        {{"elastic_modulus_pa", m.elastic_modulus_pa}, {"paper_coefficient", m.paper_coefficient}});
  }
  json towed = json::array();
  for (const TowedCase& c : r.towed) {
    towed.push_back({{"concentration", c.concentration}, {"mean_floe_size_m", c.mean_floe_size_m}});
  }
  json peaks = json::array();
  for (const PeakReference& p : r.peaks) {
    peaks.push_back({{"concentration", p.concentration}, {"paper_band_n", {p.lo_n, p.hi_n}}});
  }
  return {
      {"impact",
       {{"timco_mean_coefficient", r.timco_mean_coefficient},
        {"timco_upper_coefficient", r.timco_upper_coefficient},
        {"exponent", r.timco_exponent},
        {"moduli", moduli},
        {"tolerance", r.impact_tolerance},
        {"growth_band", {r.growth_lo, r.growth_hi}}}},
      {"towed",
       {{"cases", towed},
        {"quick_basin_length_m", r.towed_quick_basin_length_m},
        {"quick_duration_s", r.towed_quick_duration_s}}},
      {"free_decay",
       {{"initial_offset_m", r.decay_initial_offset_m},
        {"duration_s", r.decay_duration_s},
        {"interval_s", r.decay_interval_s},
        {"peak_floor", r.decay_peak_floor},
        {"paper_period_s", r.paper_period_s},
        {"paper_damping_ratio", r.paper_damping_ratio},
        {"period_tolerance", r.period_tolerance},
        {"damping_tolerance", r.damping_tolerance},
        {"published_kx_n_m", r.published_kx_n_m},
        {"published_krot_nm_rad", r.published_krot_nm_rad},
        {"published_yaw_inertia_kg_m2", r.published_yaw_inertia_kg_m2}}},
      {"static_offset", {{"step_m", r.offset_curve_step_m}, {"points", r.offset_curve_points}}},
      {"case_study",
       {{"thickness_m", r.moored_thickness_m},
        {"current_m_s", r.moored_current_m_s},
        {"mean_floe_size_m", r.moored_mean_floe_size_m},
        {"quick_field_m", r.moored_quick_field_m},
        {"quick_duration_s", r.moored_quick_duration_s},
        {"sweep_concentrations", r.sweep_concentrations},
        {"quick_sweep_concentrations", r.sweep_quick_concentrations}}},
      {"peaks", {{"seeds", r.peak_seeds}, {"cases", peaks}}},
  };
}

}  // namespace icedem::validation
