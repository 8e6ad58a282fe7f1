// Scenario: a fully resolved job, as plain data (no JSON: api/ parses, validates and
// fills the defaults, then hands one of these to run_scenario()).
//
// Three types (docs/model.md §6): a moored floater in drifting ice (`moored`), a towed
// structure in an ice basin (`towed`), and the isolated-floe wall impacts of the
// contact calibration (`impact`). Every field has the value of the reference case as
// its in-class default where one exists; api/ overlays presets and the request.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/vec2.h"

namespace icedem {

enum class ScenarioType { kMoored, kTowed, kImpact };

struct IceSpec {
  double concentration = 0.5;      // target area fraction [0, 1); 0 = open water
  double thickness_m = 1.0;        // > 0
  double mean_floe_size_m = 50.0;  // > 0, mean caliper diameter
  double field_length_m = 1560.0;  // along the drift (x), > 0
  double field_width_m = 1180.0;   // across the drift (y), > 0
  double density_kg_m3 = kIceDensity;
  int tessellations = 2;  // >= 1 (partial CVT: 2 = one relaxation)
  // User-placed floes (world frame, m), replacing the generated field when non-empty.
  std::vector<std::vector<Vec2>> floes_m;
};

struct FloaterSpec {
  double diameter_m = 70.0;     // circular waterline (a regular polygon of equal area)
  int vertices = 64;            // of the circle polygon, 8..128
  std::vector<Vec2> polygon_m;  // alternative to the circle: body-frame outline
  double mass_kg = 2.8e7;
  double yaw_inertia_kg_m2 = 1.64e9;
  Vec2 initial_offset_m;    // start displaced from the mooring's equilibrium
  Vec2 drive_velocity_m_s;  // the prescribed velocity in mooring mode "driven"
  StructureDrag drag;       // off in the reference case
};

struct MooringLineSpec {
  Vec2 fairlead_m;          // body frame, relative to the floater's centroid
  Vec2 anchor_m;            // world frame (the floater's reference centroid at 0,0)
  std::vector<Vec2> curve;  // (offset_m, tension_n) pairs
  // Minimum breaking load of the line, N, > 0; absent: no safety factor is reported.
  std::optional<double> mbl_n;
};

struct CatenarySpec {
  int count = 12;
  double water_depth_m = 32.0;      // fairlead height above the seabed
  double length_m = 650.0;          // unstretched line length
  double ea_n = 5.0e8;              // axial rigidity
  double wet_weight_n_m = 2011.0;   // 205 kg/m in water
  double pretension_n = 2.0e6;      // horizontal tension at zero offset
  double first_heading_deg = 15.0;  // heading of the first line, degrees from +x
  double seabed_friction = 0.0;     // C_B, >= 0
  std::optional<double> mbl_n;      // minimum breaking load of each line, N, > 0 (optional)
};

// moored: free on its lines; fixed: held still (the mooring carries the ice load);
// driven: moved at floater.drive_velocity_m_s (a vessel transiting the ice).
enum class MooringMode { kMoored, kFixed, kDriven };
enum class CurveRangePolicy { kError, kExtrapolate };

struct MooringSpec {
  MooringMode mode = MooringMode::kMoored;
  double stiffness_scale = 1.0;        // > 0; the paper's soft case is 0.05
  double damping_ratio = 0.04;         // zeta_moor, [0, 1)
  std::vector<MooringLineSpec> lines;  // explicit lines, or (when empty) the catenary spread
  CatenarySpec catenary;
  std::optional<double> kx_n_m, ky_n_m, krot_nm_rad;  // damping stiffnesses; derived when absent
  CurveRangePolicy out_of_range = CurveRangePolicy::kError;
};

struct TowSpec {
  // Carriage speed schedule: piecewise linear (time_s, speed_m_s), held after the last.
  // The carriage ramps up over 120 s (about six periods of the iceberg on its legs, so
  // that the start excites little oscillation: the legs have no damping of their own).
  std::vector<Vec2> speed_schedule{{0.0, 0.0}, {120.0, 0.7}, {2000.0, 0.7}, {2100.0, 0.82}};
  double line_stiffness_n_m = 4.78e6;  // k_tow = E_t A_t / l_t of each leg
  double line_length_m = 400.0;        // l_t, unstretched
  double leg_angle_deg = 84.6;         // each leg's angle from the lateral (y) axis
  double iceberg_diameter_m = 76.0;
  double iceberg_thickness_m = 26.0;  // draft for drag and contact
  double iceberg_density_kg_m3 = 887.0;
  double form_drag = 0.37;  // C_f of Eq. 19
  double basin_width_m = 400.0;
  double basin_length_m = 3120.0;
};

// How an impacting floe meets the wall: at a random heading, with its longest edge flat against
// it, or each impact one of the two with equal odds (a field's floes meet a structure
// both ways).
enum class ImpactOrientation { kRandom, kEdge, kMixed };

// How an impacting floe is driven (docs/model.md §6.1). Free: no water, it flies at its
// speed until it touches and then only the contact acts on it. Current: a held speed,
// the floe drifting in a current of its own speed (water drag on, added mass still 0),
// so nothing acts on it until it touches, and the current keeps pushing it through the
// contact as the drift pushes a field floe onto a structure.
enum class ImpactDrive { kFree, kCurrent };

struct ImpactSpec {
  int count = 530;
  ImpactOrientation orientation = ImpactOrientation::kEdge;
  // Kinetic energy is drawn log-uniformly over this range (GJ, docs/model.md §6.1), the
  // speed and thickness log-uniformly over theirs; the floe's size then follows from
  // the mass the energy needs, clamped to the size range (the energy is recomputed).
  double min_energy_gj = 1e-12, max_energy_gj = 1.0;
  double min_size_m = 0.05, max_size_m = 1000.0;  // floe mean caliper diameter
  double min_thickness_m = 0.1, max_thickness_m = 5.0;
  double min_speed_m_s = 0.05, max_speed_m_s = 5.0;
  // The floe starts this fraction of its size clear of the wall, [0, 0.1]. With no
  // water it flies at its speed until it touches, so the gap only sets where the
  // first contact falls within a step.
  double start_gap_fraction = 1e-3;
  ImpactDrive drive = ImpactDrive::kFree;
};

struct NumericsSpec {
  std::optional<double> time_step_s;  // absent: the automatic step
  double time_step_factor = 0.05;     // Eq. 15 factor (see docs/model.md on stability)
  bool force_time_step = false;       // accept a time_step_s above the bound
  // Number the floes in spatial order at set-up (core/spatial_order.h): several times
  // faster per floe-step in fields of 1e5 floes, the same physics, other bits.
  bool spatial_order = false;
  // Threads the run may use (>= 1). Not part of the result: every count gives the same
  // bits; the caller caps it (icedem run --threads, icedem serve --threads-per-job).
  int threads = 1;
};

struct OutputSpec {
  double interval_s = 0.5;  // series sampling interval
  int frames = 10;          // snapshots over the run
  // Moored: add the series channels line_K_tension_n (K = 1..lines), the fairlead
  // tension of every line. Off by default so that default series stay small.
  bool line_tensions = false;
};

struct LayoutSpec {
  double upstream_gap_m = 10.0;       // ice field's downstream edge to the floater's upstream side
  double outflow_distance_m = 300.0;  // floes this far past the floater leave the run
};

struct Scenario {
  ScenarioType type = ScenarioType::kMoored;
  std::string preset;  // the preset it was resolved from (informational)
  uint64_t seed = 1;
  double duration_s = 3000.0;
  IceSpec ice;
  WaterParams water{.current_m_s = {0.5, 0.0}};  // the reference drift of docs/model.md §6.3
  double added_mass = kAddedMass;                // C_m of floes
  ContactParams contact;
  FloaterSpec floater;
  MooringSpec mooring;
  TowSpec tow;
  ImpactSpec impact;
  NumericsSpec numerics;
  OutputSpec output;
  LayoutSpec layout;
};

}  // namespace icedem
