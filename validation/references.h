// The reference numbers of `icedem validate` (docs/model.md §6), as data in one place:
// the paper's published values, the bands and tolerances the checks and targets use,
// and the parameters of the reference cases the report runs. The report's prose, its
// report.json (under "references"), `icedem validate --list-references` and the tests
// (tests/cli/validate_test.sh, tests/validation/) all read them from here; nothing else
// spells them.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace icedem::validation {

// The paper's DEM impact fit at one contact modulus (its Fig. 6).
struct ImpactReference {
  double elastic_modulus_pa;
  double paper_coefficient;  // a of F = a E_k^0.532 (MN, GJ)
};

// One concentration of the towed iceberg in the HSVA basin (docs/model.md §6.2).
struct TowedCase {
  double concentration;
  double mean_floe_size_m;
};

// The case study's maximum global ice load at one cover (the paper's Fig. 15), read off
// a figure as a band.
struct PeakReference {
  double concentration;
  double lo_n, hi_n;
};

struct References {
  // §6.1 Impact calibration (preset `timco`).
  double timco_mean_coefficient;   // Timco (2011): F = 61.7 E_k^0.532 on average
  double timco_upper_coefficient;  // and 388 E_k^0.532 as the upper bound
  double timco_exponent;           // the exponent held in every fit
  std::vector<ImpactReference> impacts;
  double impact_tolerance;      // target: each fitted a within this fraction of the paper's
  double growth_lo, growth_hi;  // target: a(10 E) / a(E) in [lo, hi]

  // §6.2 Towed iceberg (preset `hsva`).
  std::vector<TowedCase> towed;
  double towed_quick_basin_length_m, towed_quick_duration_s;  // `--quick`

  // §6.3 Moored floater (preset `kulluk`): open-water free decay.
  double decay_initial_offset_m, decay_duration_s, decay_interval_s;
  double decay_peak_floor;  // peaks below this fraction of the first are left out (noise)
  double paper_period_s;    // the paper's 18.78 s = 2 pi sqrt(m / K_x published)
  double paper_damping_ratio;
  double period_tolerance;   // check: |T / 2 pi sqrt(m / K_x lines) - 1| <= this
  double damping_tolerance;  // check: |zeta / paper_damping_ratio - 1| <= this
  double published_kx_n_m, published_krot_nm_rad, published_yaw_inertia_kg_m2;

  // Static offset curve: restoring force at offsets 0, step, ..., (points - 1) step in x.
  double offset_curve_step_m;
  int offset_curve_points;

  // The case study's field (sweep and peaks): h, drift, floe size; `--quick` shrinks the
  // field and the run.
  double moored_thickness_m, moored_current_m_s, moored_mean_floe_size_m;
  double moored_quick_field_m, moored_quick_duration_s;
  std::vector<double> sweep_concentrations, sweep_quick_concentrations;

  // The peaks over seeds (in the full run a paper target per cover).
  std::vector<PeakReference> peaks;
  std::vector<uint64_t> peak_seeds;
};

// The one table (validation/references.cc).
const References& references();

// The table as JSON, every number with its unit in its key: what report.json holds under
// "references" and `icedem validate --list-references` prints.
nlohmann::json references_json();

}  // namespace icedem::validation
