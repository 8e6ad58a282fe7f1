// Pieces shared by the three scenario runners (core/run_*.cc). Internal to core/.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/ice_field.h"
#include "core/run.h"
#include "core/world.h"

namespace icedem::internal {

// The world parameters of a scenario (contact law, water, sheltering concentration).
WorldParams world_params(const Scenario& s);

// Adds the floes of a field to the world, each moving at `velocity`; polls `observer`
// every few thousand floes (kCancelled when it says stop). `ranked`: added in spatial
// order and ranked in the given one (World::set_floe_ranks), for the threads: the same
// bits as added in the given order.
Status add_floes(World* world, const std::vector<std::vector<Vec2>>& floes, double thickness_m,
                 double density_kg_m3, double added_mass, Vec2 velocity, RunObserver* observer,
                 bool ranked = false);

// The generated or explicit ice field of a scenario over the rectangle [lo, hi]. The
// generator polls `observer` as it goes (kCancelled when it says stop).
Result<IceField> make_field(const Scenario& s, Vec2 lo, Vec2 hi, RunObserver* observer);

IceFieldSummary field_summary(const IceFieldReport& report);

// Whether the run numbers its floes in spatial order (numerics.spatial_order; a
// generated field only: explicit floes keep the indices their errors name).
bool orders_floes_spatially(const Scenario& s);
// Whether the run lays its floes out in spatial order in the World, ranked in their own
// order (add_floes' `ranked`): when it may step on more than one thread and does not
// number them spatially anyway. Each thread's range of bodies is then a compact part
// of the field, so that few of its contacts read bodies the other threads write
// (docs/performance.md, "Threads inside a step"), with the results of the floes' own
// numbering, bit for bit.
bool ranks_floes(const Scenario& s, const TaskRunner* tasks);
// Hands `world` the caller's threads (may be null), with the size from which a step
// spreads over them that the floes' layout calls for (World's two bounds).
void give_threads(World* world, const Scenario& s, TaskRunner* tasks);

// The time step: the user's (checked against the bound unless forced) or the
// automatic one, never above `dt_cap` (the structure's own dynamics).
Status choose_time_step(const Scenario& s, World* world, double dt_cap);
// Starts the integrator (World::prepare, one force evaluation) and then polls the
// observer, so that a dense field's first step is not two force evaluations without a
// poll between them. Same bits as leaving it to the first step.
Status start_world(World* world, RunObserver* observer);
// What an interruptible World::step asks between batches of contacts: the observer,
// with the fraction done so far (read through `fraction` at each call).
World::KeepGoing keep_going_within_step(RunObserver* observer, const double* fraction,
                                        const char* message);
// The automatic rule itself: the floes' stable step `stable_dt` (0 = no floe), capped
// at `dt_cap`. Shared by choose_time_step() and estimate_cost().
double automatic_time_step(double stable_dt, double dt_cap);

// The structures' bounds on the time step (50 steps a period of their own dynamics),
// shared by the runners and estimate_cost(): the moored floater on its lines (1 s when
// the lines give no stiffness), the towed iceberg on its legs.
Result<double> moored_time_step_cap(const Scenario& s);
double towed_iceberg_mass_kg(const Scenario& s);
double towed_time_step_cap(const Scenario& s);

// Cancellation by work done, not by clock: a run polls its observer each time about
// kPollFloeSteps floe-steps have passed (and at least every 200 steps), so that a
// dismissal bites within a fraction of a second even with a million floes.
inline constexpr double kPollFloeSteps = 20000.0;
class WorkPoll {
 public:
  // Counts one step over `floes` floes; true when the observer should be asked.
  bool step(size_t floes) {
    work_ += static_cast<double>(floes) + 1.0;
    if (work_ < kPollFloeSteps && ++steps_ < 200) return false;
    work_ = 0.0;
    steps_ = 0;
    return true;
  }

 private:
  double work_ = 0.0;
  int steps_ = 0;
};

// The rows of a series of `duration_s` sampled every `interval_s`: k = 0 .. floor(duration /
// interval), so t = 0 and t = duration when the interval divides it. Rounding may
// leave the quotient a hair below its integer (0.3 / 0.1 = 2.9999999999999996: t = 0.3
// was asked for), and that is the integer. Infinite or huge for a vanishing interval;
// shared by the runners and estimate_cost(), so the estimate is the count a run writes.
double series_sample_count(double duration_s, double interval_s);
// The most rows a run writes: beyond 2^53 the index k, and so t_k = k interval, is no
// longer exact in a double. The service's cost limit is far below.
inline constexpr double kMaxSeriesSamples = 9007199254740992.0;
// series_sample_count() of the scenario, refused (naming /output/interval_s) beyond
// kMaxSeriesSamples.
Result<size_t> series_rows(const Scenario& s);

// The series and the frames of a run (docs/model.md §7, "Outputs"). Row k is at
// t_k = k * interval exactly (from its index, never accumulated), whatever the step:
// the state at the step at or before t_k and the one after it, linearly interpolated
// in time (the state itself when a step ends at t_k). Row 0 is the initial state.
// Several rows fall between two steps when the step is longer than the interval. The
// summary's statistics are the runners', over every step, not over these rows.
class Recorder {
 public:
  // `channels` without the time: the series has "t_s" (t_k) first, then these.
  Recorder(const std::vector<std::string>& channels, double interval_s, size_t samples, int frames,
           double duration_s);
  // The state at time t, one value per channel: first the initial one (t = 0), then
  // each step's with t increasing. Writes the rows with t_k in (previous t, t].
  void offer(double t, const std::vector<double>& values);
  // After the last step: rows still due (t_k past the last step's time by the rounding
  // of the step count or of the accumulated time) hold the last state.
  void finish();
  bool frame_due(double t) const;
  void add_frame(Frame frame);
  Series take_series() { return std::move(series_); }
  std::vector<Frame> take_frames() { return std::move(frames_); }

 private:
  // Appends row t_k: the previous state weighted 1 - w, the new one w.
  void write_row(double t_k, double w, const std::vector<double>& values);

  Series series_;
  double interval_;
  size_t samples_;
  size_t next_ = 0;  // the index of the next row due
  bool have_previous_ = false;
  double previous_t_ = 0.0;
  std::vector<double> previous_;  // the state offered last
  std::vector<double> frame_times_;
  size_t next_frame_ = 0;
  std::vector<Frame> frames_;
};

// A frame of the world: floes, the large bodies, and the given lines.
Frame snapshot(const World& world, double t, std::vector<std::pair<Vec2, Vec2>> lines);

// Removes floes whose centroid lies beyond `limit` along `direction` (unit), or behind
// `-back_limit`; returns how many left.
int remove_outflow(World* world, Vec2 direction, double limit, double back_limit);

// Per-step bookkeeping of the structure runs: the offset extremes of the structure
// (its displacement d and yaw) and the world's contact statistics.
void record_step(const World& world, Vec2 d, double yaw, OffsetSummary* offset,
                 NumericsSummary* numerics);

// Calls the observer; false means cancel.
bool report_progress(RunObserver* observer, double fraction, const std::string& message);

// The structure's state after a step, as the step loop of run_structure() needs it.
struct StructureState {
  Wrench ice;              // the ice load on the structure (World::contact_load)
  double support_n = 0.0;  // |force| of the structure on its mooring or towing system, N
  Vec2 offset_m;           // the displacement the offset summary records, m
  double yaw_rad = 0.0;    // the yaw the offset summary records, rad
};

// What the moored and the towed run do differently around one shared step loop.
struct StructureRun {
  const char* message = "";           // shown with the progress
  std::vector<std::string> channels;  // of the series, without t_s
  // The state the world reports now (time t, s) and its series row, one value per
  // channel. Called for the initial state (t = 0) and after every step.
  std::function<Status(double t, StructureState* state, std::vector<double>* row)> read;
  // The lines a frame at time t draws (mooring lines, towing legs).
  std::function<std::vector<std::pair<Vec2, Vec2>>(double t)> frame_lines;
  // Every 200 steps (and after the last one when tidy_after_last_step): removes the
  // floes that have left and returns how many, or an error that ends the run.
  std::function<Result<int>()> tidy;
  bool tidy_after_last_step = false;
};

// The run of a structure in the world built so far: chooses the time step (capped at
// `dt_cap`, s), records frame and row 0, steps to s.duration_s, polls the observer
// (by work done and after the last step) and fills the result's series, frames, ice
// load, offset and numerics; `support_load` gets the statistics of
// StructureState::support_n over every step. `rows` is series_rows(s).
Status run_structure(const Scenario& s, size_t rows, double dt_cap, World* world,
                     const StructureRun& run, RunObserver* observer, RunResult* result,
                     LoadStatistics* support_load);

// An impact that has not ended after this many steps is abandoned (it cannot happen
// with a valid law: a guard, not physics). The cost estimate's worst case too.
inline constexpr int kMaxStepsPerImpact = 200000;

Result<RunResult> run_moored(const Scenario& s, RunObserver* observer, TaskRunner* tasks);
Result<RunResult> run_towed(const Scenario& s, RunObserver* observer, TaskRunner* tasks);
Result<RunResult> run_impact(const Scenario& s, RunObserver* observer);

}  // namespace icedem::internal
