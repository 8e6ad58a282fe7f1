// run_scenario(): builds the bodies of a resolved Scenario, steps the World and
// gathers the series, the summary and the frames a user reads.
//
// Pure computation: no I/O, no clock, starts no threads (the caller may hand it
// some: `tasks` below). Progress and cancellation go
// through a RunObserver the caller supplies (the CLI prints, the server stores and
// checks a cancel flag); wall-clock figures are the caller's to add.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/catenary.h"
#include "core/parallel.h"
#include "core/scenario.h"
#include "core/stats.h"
#include "core/status.h"
#include "core/vec2.h"

namespace icedem {

// Time series sampled at Scenario::output.interval_s: one column per channel, named
// with its unit (t_s, ice_fx_n, ...; docs/api.md, "Stable names").
struct Series {
  std::vector<std::string> channels;
  std::vector<std::vector<double>> columns;  // columns[c][k]: channel c at sample k
  size_t samples() const { return columns.empty() ? 0 : columns[0].size(); }
  int index_of(const std::string& channel) const;
};

struct FloeSizeBin {
  double lo_m, hi_m;
  int count;
};

struct IceFieldSummary {
  int floes = 0;  // in the run at t = 0 (after exclusion)
  int generators = 0;
  double concentration = 0.0;  // achieved, before exclusion
  double mean_floe_size_m = 0.0, min_floe_size_m = 0.0, max_floe_size_m = 0.0;
  int removed_floes = 0;  // overlapping a structure or wall at t = 0
  std::vector<FloeSizeBin> size_histogram;
};

struct OffsetSummary {
  double max_m = 0.0, max_x_m = 0.0, min_x_m = 0.0, max_y_m = 0.0, min_y_m = 0.0;
  double max_abs_yaw_rad = 0.0;
};

// One mooring line's extremes over the run (docs/mooring.md, "Per-line results"):
// maxima over the initial state and every step, not the sampled series.
struct LineSummary {
  double heading_deg = 0.0;              // fairlead -> anchor at the reference pose, [0, 360)
  double max_tension_n = 0.0;            // tension at the fairlead, N
  double max_anchor_horizontal_n = 0.0;  // horizontal pull on the anchor, N
  double max_anchor_vertical_n = 0.0;    // upward pull on the anchor, N
  std::optional<double> safety_factor;   // MBL / max_tension_n when the MBL is given
};

struct MooringSummary {
  // The stiffnesses the lines themselves give at zero offset (stiffness scale
  // included), and the natural period 2 pi sqrt(m / K_x) they give.
  double kx_n_m = 0.0, ky_n_m = 0.0, krot_nm_rad = 0.0, natural_period_s = 0.0;
  // The stiffnesses the damping of Eq. 9 uses: given by the scenario, or the lines'.
  double damping_kx_n_m = 0.0, damping_ky_n_m = 0.0, damping_krot_nm_rad = 0.0;
  // Per line, in the order of the scenario's lines (or of the catenary spread's headings).
  std::vector<LineSummary> lines;
};

struct ImpactRecord {
  double kinetic_energy_gj, peak_force_mn, impact_speed_m_s, rebound_speed_m_s;
  double size_m, thickness_m;
};

struct ImpactSummary {
  double coefficient = 0.0;  // a of F = a E^0.532 (MN, GJ), least squares in log space
  double exponent = 0.532;
  std::vector<ImpactRecord> impacts;
};

struct NumericsSummary {
  double time_step_s = 0.0;
  int64_t steps = 0;
  double floe_steps = 0.0;       // sum over steps of the floes in the run
  int64_t invalid_contacts = 0;  // containment contacts over the run (docs/model.md §2.2)
  int64_t capped_contacts = 0;   // contacts limited by the pressure cap over the run
  double max_pressure_pa = 0.0;
  int outflow_floes = 0;  // floes that left past the structure
};

struct Summary {
  std::optional<LoadStatistics> ice_load, mooring_load, tow_load;
  std::optional<OffsetSummary> offset;
  std::optional<MooringSummary> mooring;
  std::optional<IceFieldSummary> ice_field;
  std::optional<ImpactSummary> impact;
  NumericsSummary numerics;
};

// A snapshot for the SVG frames.
struct Frame {
  double t_s = 0.0;
  std::vector<std::vector<Vec2>> floes;
  std::vector<std::vector<Vec2>> structures;  // floater / iceberg, walls
  std::vector<std::pair<Vec2, Vec2>> lines;   // mooring or towing lines (fairlead, anchor)
};

struct RunResult {
  Series series;
  Summary summary;
  std::vector<Frame> frames;
  std::vector<std::string> warnings;  // things a user should know (e.g. curve range left)
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Called every few hundred steps with the fraction done (0..1) and a short message.
  // Returning false cancels the run (run_scenario then returns kCancelled).
  virtual bool on_progress(double fraction, const std::string& message) = 0;
};

// Runs the scenario. REQUIRES: the scenario was validated by api/ (ranges hold); the
// core still refuses what it cannot simulate with a Status naming the field.
// `tasks` (optional, the caller's) are the threads the world may spread a step over
// (World::set_task_runner); the result is the same bits with or without them, so the
// caller sizes it from numerics.threads and its own limits. An impact run's single
// floe is always stepped serially.
Result<RunResult> run_scenario(const Scenario& scenario, RunObserver* observer,
                               TaskRunner* tasks = nullptr);

// What a run will cost, estimated before any work starts (no field is generated),
// for the service's guard rails. The time step follows the run's own rule (the same
// functions); the floes are the explicit ones (their real areas) or the field's
// count from its real size, concentration and floe size. Large counts are doubles:
// a hostile scenario may ask for 1e300 steps.
struct CostEstimate {
  double floes = 0.0;        // in the run at t = 0 (before exclusion); 1 for impacts
  double time_step_s = 0.0;  // automatic (lightest floe, structure's cap) or the user's
  double steps = 0.0;
  double floe_steps = 0.0;  // floes x steps: the CPU cost
  int series_channels = 0;
  double series_samples = 0.0;  // per channel
  double series_bytes = 0.0;    // all channels as stored (8 bytes a value)
  int frames = 0;
  double frame_bytes = 0.0;  // the SVG text of all frames
  // Peak resident memory of the run, bytes: field generation, bodies, contacts and
  // broad phase, series, frames and their SVG text, the stored copies, and the
  // process's own base (so it bounds the RSS of `icedem run`; docs/performance.md).
  double memory_bytes = 0.0;
};

// InvalidArgument (naming the field) when the cost cannot be estimated: no positive
// finite time step, a floater or mooring the run could not build, a non-finite figure.
Result<CostEstimate> estimate_cost(const Scenario& scenario);

// One line of the catenary spread `spec` describes (every line of it is the same),
// for the moored run, its per-line results and the validation's offset curve.
CatenaryLine catenary_line(const CatenarySpec& spec);

}  // namespace icedem
