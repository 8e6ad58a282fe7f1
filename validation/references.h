// The reference numbers of `icedem validate` (docs/model.md §6), as data in one place,
// validation/references.json (embedded at build time): the paper's published values,
// the bands and tolerances the checks and targets use, and the parameters of the
// reference cases the report runs. The report's prose, its report.json (under
// "references"), `icedem validate --list-references` and the tests
// (tests/cli/validate_test.sh, tests/validation/) all read them from here; nothing else
// spells them. Sources: docs/model.md §6 (the paper's values and the published Kulluk
// data); the tolerances and bands are this project's, chosen once and never widened to
// pass (docs/validation.md, introduction). A section per case, every member named as
// its key in the file.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace icedem::validation {

// A closed interval [lo, hi], written as the JSON array [lo, hi].
struct Band {
  double lo, hi;
};
void to_json(nlohmann::json& j, const Band& band);
void from_json(const nlohmann::json& j, Band& band);

// The paper's DEM impact fit at one contact modulus (its Fig. 6).
struct ImpactReference {
  double elastic_modulus_pa;
  double paper_coefficient;  // a of F = a E_k^0.532 (MN, GJ)
};

// §6.1 Impact calibration (preset `timco`): Timco (2011) and the paper's Fig. 6 at 1, 10
// and 100 MPa (growth x2.19, x2.16).
struct ImpactReferences {
  double timco_mean_coefficient;   // Timco (2011): F = 61.7 E_k^0.532 on average
  double timco_upper_coefficient;  // and 388 E_k^0.532 as the upper bound
  double exponent;                 // Timco's exponent, held in every fit
  std::vector<ImpactReference> moduli;
  double tolerance;  // target: each fitted a within this fraction of the paper's
  Band growth_band;  // target: a(10 E) / a(E) in [lo, hi]
};

// One concentration of the towed iceberg in the HSVA basin (docs/model.md §6.2).
struct TowedCase {
  double concentration;
  double mean_floe_size_m;
};

// §6.2 Towed iceberg (preset `hsva`): the HSVA concentrations and mean floe sizes.
struct TowedReferences {
  std::vector<TowedCase> cases;
  double quick_basin_length_m, quick_duration_s;  // `--quick`
};

// §6.3 Moored floater (preset `kulluk`): open-water free decay from 2 m, 200 s sampled
// every 0.1 s; period and damping ratio.
struct FreeDecayReferences {
  double initial_offset_m, duration_s, interval_s;
  double peak_floor;      // peaks below this fraction of the first are left out (noise)
  double paper_period_s;  // the paper's 18.78 s = 2 pi sqrt(m / K_x published)
  double paper_damping_ratio;
  double period_tolerance;   // check: |T / 2 pi sqrt(m / K_x lines) - 1| <= this
  double damping_tolerance;  // check: |zeta / paper_damping_ratio - 1| <= this
  double published_kx_n_m, published_krot_nm_rad, published_yaw_inertia_kg_m2;
};

// Static offset curve: restoring force at offsets 0, step, ..., (points - 1) step in x
// (0 to 5 m).
struct StaticOffsetReferences {
  double step_m;
  int points;
};

// The case study's field (sweep and peaks): h 1 m, drift 0.5 m/s, 50 m floes; `--quick`
// shrinks the field and the run (400 x 400 m for 400 s).
struct CaseStudyReferences {
  double thickness_m, current_m_s, mean_floe_size_m;
  double quick_field_m, quick_duration_s;
  std::vector<double> sweep_concentrations, quick_sweep_concentrations;
};

// The case study's maximum global ice load at one cover (the paper's Fig. 15), read off
// a figure as a band.
struct PeakReference {
  double concentration;
  Band paper_band_n;
};

// The peaks over seeds (in the full run a paper target per cover): Fig. 15 shows about
// 0.5-0.7 MN at 20% and 1.5-2 MN at 90%; the median over three seeds.
struct PeakReferences {
  std::vector<uint64_t> seeds;
  std::vector<PeakReference> cases;
};

struct References {
  ImpactReferences impact;
  TowedReferences towed;
  FreeDecayReferences free_decay;
  StaticOffsetReferences static_offset;
  CaseStudyReferences case_study;
  PeakReferences peaks;
};

// The one table (validation/references.json, parsed on the first call).
const References& references();

// The table as JSON, every number with its unit in its key: what report.json holds under
// "references" and `icedem validate --list-references` prints.
nlohmann::json references_json();

}  // namespace icedem::validation
