// Parameter structs of the engine, with the reference values of docs/model.md as in-class
// defaults. Each comment gives unit, meaning and valid range; api/ validates user
// input against these ranges before any of it reaches the core.
#pragma once

#include <cmath>
#include <numbers>

#include "core/vec2.h"

namespace icedem {

// Physical constants of docs/model.md §1.
inline constexpr double kIceDensity = 920.0;     // kg/m^3
inline constexpr double kWaterDensity = 1025.0;  // kg/m^3
inline constexpr double kAddedMass = 0.1;        // C_m, floes only (Eq. 12)

// How the length scale l of Eq. 3 reads a wall or a structure (docs/model.md §2).
enum class LengthScale {
  kHalfSpace,  // the body as r -> infinity: l = 4 r_floe
  kCentroid,   // Eq. 3 with the body's own centroid, as for a floe
};

// Which rate the normal damping of Eq. 4 uses (docs/model.md §2).
enum class NormalDamping {
  kAreaRate,        // 2 zeta_n sqrt(E h m*) (1/l) (A_now - A_prev) / dt (Eq. 4)
  kNormalVelocity,  // 2 zeta_n sqrt(k_n m*) v_n, k_n = E h l_c / l
};

// The contact law of docs/model.md §2.
struct ContactParams {
  double elastic_modulus_pa = 1.0e6;  // E, Pa, > 0. Calibrated (docs/model.md §6.1),
                                      // a contact stiffness, not sea ice's modulus.
  double stiffness_ratio = 0.38;      // eta, tangential/normal stiffness, > 0 (Poisson 0.3)
  double restitution = 0.1;           // e, in (0, 1]; sets zeta_n by Eq. 17
  double friction_ice_ice = 0.3;      // mu, >= 0
  double friction_ice_structure = 0.05;
  double friction_ice_wall = 0.05;
  bool pressure_cap = true;       // apply Eq. 7 (off only in tests of the bare law)
  double pressure_cp_pa = 3.0e6;  // C_P, Pa, > 0 (ISO 19906 pressure-area)
  double pressure_dp = -0.4;      // D_P, in (-1, 0]: pressure falls as area grows
  // Readings of the law where the method leaves room (docs/model.md §2); the defaults
  // are the law as it has always been run here.
  LengthScale wall_length_scale = LengthScale::kHalfSpace;
  LengthScale structure_length_scale = LengthScale::kCentroid;
  NormalDamping damping = NormalDamping::kAreaRate;

  // Normal damping ratio from the restitution coefficient (Eq. 17).
  double normal_damping_ratio() const {
    const double ln_e = std::log(restitution);
    return -ln_e / std::sqrt(std::numbers::pi * std::numbers::pi + ln_e * ln_e);
  }
  // zeta_t = eta * zeta_n (docs/model.md §2.9).
  double tangential_damping_ratio() const { return stiffness_ratio * normal_damping_ratio(); }
};

// How a field of floes weakens form drag (docs/model.md §4).
enum class Sheltering {
  kReconstructed,  // S(c) = max(0, 1 - sqrt(c h / ((1 - c) D)))^2, S = 0 for c >= 1
  kNone,           // S = 1
};

// Water and drag of docs/model.md §4.
struct WaterParams {
  Vec2 current_m_s{0.0, 0.0};            // V_w, m/s
  double density_kg_m3 = kWaterDensity;  // rho_w, kg/m^3, > 0
  bool drag = true;                      // false: no water force (docs/model.md §6.1)
  double form_drag = 1.0;                // C_f of floes, >= 0
  double skin_drag = 0.002;              // C_s of floes, >= 0
  double rotational_drag = 1.0;          // C_r of floes, >= 0
  Sheltering sheltering = Sheltering::kReconstructed;
  double field_concentration = 0.0;  // c of the initial ice field, [0, 1], enters S(c)
};

// Drag on a structure (the towed iceberg of Eq. 19; off for the moored floater).
struct StructureDrag {
  bool enabled = false;
  double form_drag = 0.37;  // C_f of the structure, >= 0
  double draft_m = 0.0;     // h: the submerged depth the drag acts on, m, >= 0
  double width_m = 0.0;     // D: the width facing the flow, m, >= 0
};

}  // namespace icedem
