#include "validation/references.h"

#include <stdexcept>

#include "validation/reference_files.h"

namespace icedem::validation {

using nlohmann::json;

// The table's JSON form, read from validation/references.json and written back by
// references_json(): each section's members under their own names.
void to_json(json& j, const Band& band) {
  j = {band.lo, band.hi};
}
void from_json(const json& j, Band& band) {
  band = {j.at(0).get<double>(), j.at(1).get<double>()};
}
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ImpactReference, elastic_modulus_pa, paper_coefficient)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ImpactReferences, timco_mean_coefficient,
                                   timco_upper_coefficient, exponent, moduli, tolerance,
                                   growth_band)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TowedCase, concentration, mean_floe_size_m)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TowedReferences, cases, quick_basin_length_m, quick_duration_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FreeDecayReferences, initial_offset_m, duration_s, interval_s,
                                   peak_floor, paper_period_s, paper_damping_ratio,
                                   period_tolerance, damping_tolerance, published_kx_n_m,
                                   published_krot_nm_rad, published_yaw_inertia_kg_m2)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(StaticOffsetReferences, step_m, points)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CaseStudyReferences, thickness_m, current_m_s, mean_floe_size_m,
                                   quick_field_m, quick_duration_s, sweep_concentrations,
                                   quick_sweep_concentrations)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PeakReference, concentration, paper_band_n)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PeakReferences, seeds, cases)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(References, impact, towed, free_decay, static_offset, case_study,
                                   peaks)

const References& references() {
  // Parsed once. The file is the repository's (tests/validation reads it), so a missing
  // or mistyped number throws in the tests, not in a user's run.
  static const References table = [] {
    for (const EmbeddedFile& f : embedded_reference_files()) {
      if (f.name == "references.json") return json::parse(f.text).get<References>();
    }
    throw std::logic_error("validation/references.json is not embedded");
  }();
  return table;
}

json references_json() {
  return references();
}

}  // namespace icedem::validation
