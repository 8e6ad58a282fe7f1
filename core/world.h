// World: the bodies of one simulation and their contacts, advanced by a pure step.
//
// step() does no I/O, reads no clock and starts no threads: the same world stepped the
// same number of times gives the same bits. Bodies are stored as contiguous arrays
// (structure of arrays); one step allocates nothing once its buffers have grown.
//
// Bodies and their indices. Structures and walls (the "large" bodies) are added first,
// floes after them: a large body's index (the BodyId add_* returns) stays valid for
// the world's life, while floe indices may change when floes are removed (removal
// keeps the floes' relative order).
//
// Motion: a floe is always free (x, y, yaw integrated with Gear's predictor-corrector,
// core/gear.h). A structure is free, fixed, or driven at a prescribed velocity. Walls
// never move. A free structure may carry an ExternalLoad (mooring, towing lines).
//
// Threads: step() starts none, but it may spread the contact evaluation and the
// per-body passes over a TaskRunner (core/parallel.h) its caller hands it with
// set_task_runner() (large enough fields: see there). Each thread has a range of the
// bodies, the same in every pass, balanced by the cost of their contacts; each task
// writes only its own slots, and each body's sums are made by the task that owns it, in
// the pairs' order, so the result is the same bits whatever the runner.
//
// Thread safety: a World is used by one thread at a time.
#pragma once

#include <cassert>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "core/broadphase.h"
#include "core/contact.h"
#include "core/gear.h"
#include "core/parallel.h"
#include "core/params.h"
#include "core/polygon.h"
#include "core/status.h"

namespace icedem {

using BodyId = uint32_t;

enum class BodyKind : uint8_t { kFloe, kStructure, kWall };
enum class Motion : uint8_t { kFree, kFixed, kDriven };

struct Pose {
  Vec2 position;     // of the centroid, m
  double yaw = 0.0;  // rad, counter-clockwise
};
struct Twist {
  Vec2 velocity;          // m/s
  double yaw_rate = 0.0;  // rad/s
};
struct Wrench {
  Vec2 force;           // N
  double moment = 0.0;  // N m, about the body's centroid
};

// A force on a structure from outside the ice (mooring lines, towing legs).
// evaluate() is called once per step with the predicted state and must be a pure
// function of its arguments and the load's own parameters (determinism).
class ExternalLoad {
 public:
  virtual ~ExternalLoad() = default;
  virtual Wrench evaluate(double time_s, const Pose& pose, const Twist& twist) = 0;
};

struct FloeSpec {
  std::vector<Vec2> outline;  // world frame, convex, counter-clockwise, m
  double thickness_m = 1.0;   // > 0
  double density_kg_m3 = kIceDensity;
  double added_mass = kAddedMass;  // C_m: mass and inertia are multiplied by (1 + C_m)
  Twist twist;                     // initial velocity
};

struct StructureSpec {
  std::vector<Vec2> outline;       // world frame, convex, counter-clockwise, m
  double mass_kg = 1.0;            // > 0 (user-given, not derived from the shape)
  double yaw_inertia_kg_m2 = 1.0;  // > 0
  Motion motion = Motion::kFixed;
  Twist twist;               // initial velocity; the prescribed one when driven
  StructureDrag drag;        // water drag on the structure (off by default)
  double thickness_m = 0.0;  // 0 = contacts use the floe's thickness (docs/model.md §2.4)
};

// Eq. 15 for one floe of mass m (added mass included) and thickness h: the time step
// factor * pi * sqrt(m / (E h)), s. World::stable_time_step() and the cost estimate
// (core/run.h) both use it.
inline double contact_time_step(double factor, double mass_kg, double elastic_modulus_pa,
                                double thickness_m) {
  return factor * std::numbers::pi * std::sqrt(mass_kg / (elastic_modulus_pa * thickness_m));
}

struct WorldParams {
  ContactParams contact;
  WaterParams water;
};

// Statistics of the last step.
struct StepStats {
  int contacts = 0;              // pairs with positive overlap area
  int invalid_contacts = 0;      // of which containments (no outline crossing)
  int capped_contacts = 0;       // of which limited by the pressure cap
  double max_pressure_pa = 0.0;  // largest F_n / (h l_c) over the contacts
};

// One contact of the last step, for tests, frames and diagnostics.
struct ContactRecord {
  BodyId i;
  BodyId j;
  ContactResult result;
};

class World {
 public:
  explicit World(const WorldParams& params);

  // --- Building. REQUIRES for add_structure/add_wall: no floe added yet.
  Result<BodyId> add_structure(const StructureSpec& spec);
  Result<BodyId> add_wall(Vec2 lo, Vec2 hi);
  Result<BodyId> add_floe(const FloeSpec& spec);
  // The load stays owned by the caller and must outlive the world's use of it.
  // REQUIRES: `id` is a free structure.
  Status set_external_load(BodyId id, ExternalLoad* load);
  // Prescribed velocity of a driven structure from the next step on.
  Status set_driven_twist(BodyId id, const Twist& twist);

  // The floes' ranks: ranks[k] is floe first_floe() + k's place in the numbering whose
  // results this world is to give. Contacts are then oriented (the first body the lower
  // rank) and each body's contacts summed in its partners' rank order, so a world whose
  // floes were added in another order (the spatial order, for the threads: see
  // core/run.cc) gives the bits of the world built in rank order (tested). The ranks
  // follow the floes through remove_floes. Without a call, a floe's rank is its index.
  // REQUIRES: ranks a permutation of 0 .. floe_count() - 1; before the first step.
  Status set_floe_ranks(std::span<const uint32_t> ranks);
  bool ranked() const { return ranked_; }
  // Floe b's rank, 0 .. floe_count() - 1 (b - first_floe() without set_floe_ranks).
  uint32_t floe_rank(BodyId b) const { return rank_[b] - static_cast<uint32_t>(first_floe_); }

  // Removes the floes for which remove[k - first_floe()] is non-zero (k a floe index).
  // Contact history of the surviving pairs is kept. Returns the number removed.
  // REQUIRES: remove.size() == floe_count().
  int remove_floes(std::span<const uint8_t> remove);

  // The threads step() may use (null, the default: the calling thread alone). The
  // runner stays owned by the caller and must outlive the world's use of it. Changes
  // no bit of any result.
  //
  // A world of fewer than `min_bodies` bodies, or whose last step had fewer than
  // `min_candidates` candidate pairs, is stepped on the calling thread all the same. A
  // step of a small field is short (about 100 us for 1,200 floes in a dense pack), and
  // a thread that works on bodies another core has just written waits on that core's
  // cache. Measured on two cores (docs/performance.md, "Threads inside a step"), two
  // threads against one: with the floes laid out in the generator's (random) order,
  // 1,226 floes in a dense pack 1.25 times slower, 3,000 floes 0.89 of the time, 10,100
  // 0.86. Tests pass 0 to spread any world.
  static constexpr size_t kMinThreadedBodies = 3'000;
  // For floes laid out in spatial order (numerics.spatial_order, or ranked:
  // set_floe_ranks; the runs do one or the other on threads), where each thread's part
  // of the field is compact and so is what it reads of the other's, what counts is the
  // work of a step: 1,010 floes at half cover (about 1,200 candidate pairs a step) ran
  // 1.39 times slower on two threads, 2,000 (2,400) 0.78 of the time, 1,226 in a dense
  // pack (about 4,000) 0.72-0.86 (by the VM's period; ranked the same), 3,000 at half
  // cover 0.74.
  static constexpr size_t kMinThreadedCandidatesSpatialOrder = 2'000;
  void set_task_runner(TaskRunner* runner, size_t min_bodies = kMinThreadedBodies,
                       size_t min_candidates = 0) {
    task_runner_ = runner;
    min_threaded_bodies_ = min_bodies;
    min_threaded_candidates_ = min_candidates;
  }

  // Whether a candidate pair proven apart at an earlier step, with a slack its bodies
  // have not moved through since, is passed over without calling the clipper (true, the
  // default). For tests and benchmarks, which compare the two: the bits are the same.
  void set_skip_pairs_apart(bool skip) {
    skip_pairs_apart_ = skip;
    if (!skip) apart_.assign(apart_.size(), {});
  }
  // How many candidate pairs it has passed over since the world was built (a cost, not a
  // result).
  uint64_t pairs_passed_over() const { return pairs_passed_over_; }

  // --- Time step (docs/model.md §7).
  // dt = factor * pi * sqrt(min over floes of m / (E h)); 0 when there is no floe.
  double stable_time_step(double factor) const;
  // Sets dt (s). A dt larger than the bound stable_time_step(bound_factor) is refused
  // (InvalidArgument naming kNumericsTimeStepS) unless `force`. Changing dt keeps
  // every body's state (the integrator's scaled derivatives are rescaled).
  // REQUIRES: dt > 0 before the first step().
  Status set_time_step(double dt, double bound_factor, bool force);
  double time_step() const { return dt_; }

  // --- Stepping. Advances every body by one time step. REQUIRES: time_step() > 0.
  void step();
  // Evaluates the forces at the current state to start the integrator, which the first
  // step() after building or set_state() otherwise does itself (so that step costs two
  // force evaluations). Calling it first changes no bit of any later step. It lets a
  // caller poll for cancellation between the two halves of that first step, and makes
  // contact_load() and external_load() report the loads of the initial configuration
  // before any step (a series' row at t = 0). Does nothing when the integrator is
  // already started. REQUIRES: time_step() > 0.
  void prepare();

  // Interruptible forms, for runs that must stop within a fraction of a second even
  // when one step of a dense field of a quarter of a million floes takes about a second.
  // `keep_going` is asked between batches of kInterruptPairs contact candidates (never
  // inside a contact); when it answers false the step is abandoned part way, the call
  // returns false and the world is left between two states: the caller must drop it
  // (every later step or prepare returns false at once). A call that runs to its end
  // returns true and gives the same bits as the plain form; `keep_going` sees nothing
  // of the world, so the result cannot depend on it.
  using KeepGoing = std::function<bool()>;
  static constexpr size_t kInterruptPairs = 8192;
  bool step(const KeepGoing& keep_going);
  bool prepare(const KeepGoing& keep_going);
  bool abandoned() const { return abandoned_; }
  double time() const { return time_; }
  int64_t steps() const { return steps_; }

  // --- State.
  size_t body_count() const { return kind_.size(); }
  size_t floe_count() const { return kind_.size() - first_floe_; }
  BodyId first_floe() const { return static_cast<BodyId>(first_floe_); }
  BodyKind kind(BodyId b) const { return kind_[b]; }
  Pose pose(BodyId b) const;
  Twist twist(BodyId b) const;
  double mass(BodyId b) const { return mass_[b]; }
  double yaw_inertia(BodyId b) const { return inertia_[b]; }
  double thickness(BodyId b) const { return thickness_[b]; }
  double area(BodyId b) const { return area_[b]; }
  // Mean caliper diameter D of the body's outline, m.
  double size(BodyId b) const { return size_[b]; }
  // World-frame outline at the last step's positions (predicted positions of that step).
  std::span<const Vec2> outline(BodyId b) const {
    return {world_vertices_.data() + vertex_begin_[b], vertex_count_[b]};
  }
  // Outline in the body frame (centroid at the origin, yaw 0).
  std::span<const Vec2> local_outline(BodyId b) const {
    return {local_vertices_.data() + vertex_begin_[b], vertex_count_[b]};
  }
  // Sets a body's pose and velocity directly (tests, scenario set-up). Resets its
  // integrator history. REQUIRES: not a wall.
  void set_state(BodyId b, const Pose& pose, const Twist& twist);

  // Contact force and moment on a structure or wall from all its ice contacts in the
  // last step (the ice load), and the external load applied to it.
  Wrench contact_load(BodyId b) const { return {contact_force_[b], contact_moment_[b]}; }
  Wrench external_load(BodyId b) const { return {external_force_[b], external_moment_[b]}; }
  const StepStats& stats() const { return stats_; }
  // The broad phase: how often it rebuilt its candidate list (a cost, not a result).
  const SkinBroadPhase& broad_phase() const { return broad_phase_; }
  // The contacts of the last step, in the pairs' order (with ranks, the order and the
  // bodies' roles of the world built in rank order). On threads, or with ranks, a step
  // leaves them where each task wrote them; the first call after such a step gathers
  // them (into the World: const, but not to be called from two threads at once).
  std::span<const ContactRecord> contacts() const;
  const WorldParams& params() const { return params_; }
  Vec2 water_drag_force(BodyId b) const;

 private:
  Result<BodyId> add_body(BodyKind kind, std::span<const Vec2> outline, double mass, double inertia,
                          double thickness, Motion motion, const Twist& twist);
  void prime();
  // Before a force evaluation, in one pass over the bodies: predicts them (`predict`:
  // a step's, not the start-up evaluation's), places their outlines, frames and boxes
  // and clears their force sums.
  void start_evaluation(bool predict);
  // The forces at the placed state: contacts, water, external loads.
  void evaluate_forces();
  // Calls f(from, to) on consecutive ranges of the bodies covering them all, in
  // parallel on the task runner when there are enough bodies: for per-body work only
  // (each body's bits are then the same whichever range or thread computes it).
  template <class F>
  void for_body_chunks(F&& f);
  // On threads: thread t's bodies are [thread_bounds_[t], thread_bounds_[t + 1]), in the
  // body passes and (by their first body) in the contacts; equal ranges at first, then
  // balanced by balance_threads after each step's contacts, from each task's cost (in
  // counts) and range of bodies, into next_thread_bounds_ (empty: keep), which
  // adopt_thread_bounds (start_evaluation) takes on.
  void adopt_thread_bounds();
  void balance_threads(std::span<const size_t> task_bodies, std::span<const double> cost);
  // With each thread's range cut into `parts` equal parts, numbered in order, the first
  // body of part k (k = threads * parts: the body count).
  size_t thread_part_begin(size_t parts, size_t k) const;
  std::vector<size_t> thread_bounds_;
  std::vector<size_t> next_thread_bounds_;
  // The per-body steps, of one body.
  void predict_body(size_t b);
  void place_body(size_t b);  // outline, frame and box at the body's (predicted) pose
  // Asks for the cache lines place_body and the sums' clearing write of body b (and the
  // corrector, of its Gear values), with the intent to write them (a hint), when
  // claims_lines(): on threads, where the other core may hold them.
  void claim_body_lines(size_t b) const;
  void claim_gear_lines(size_t b) const;
  bool claims_lines() const;
  // `with_correction` (a step's): on threads, each task corrects its floes right after
  // their sums (correct_floes); returns whether it did, which finish_step is told.
  bool compute_contact_forces(bool with_correction = false);
  // Evaluates the pairs pairs_[begin, end) (filtered there from the candidates of the
  // same places by the caller's chunk): the touching ones' records, histories
  // and keys go to the slots from `first_slot` (<= begin) on, in pair order; returns how
  // many. kAccumulate: also adds each to the sums (accumulate_contact) as it goes.
  // `*passed_over` is how many of them the skip of pairs proven apart passed over.
  template <bool kAccumulate>
  size_t evaluate_pairs(size_t begin, size_t end, size_t first_slot, uint64_t* passed_over);
  // Body b's side of a contact at its placed state (inv_dt = 1 / dt_): its part of
  // contact_bodies_ (outline, area, kind, box, frame) with its centroid, velocity and yaw
  // rate from the Gear values.
  ContactBody contact_side(BodyId b, double inv_dt) const;
  // Body b's centroid at its placed state, {gx_[b].r[0], gy_[b].r[0]}, read from its frame,
  // which every placement (place_body, set_state, add_body; walls and fixed structures
  // are never placed again, nor do they move) puts there: one load near the radius the
  // circle test reads with it, in place of two arrays.
  Vec2 body_centroid(BodyId b) const {
    assert(frames_[b].origin.x == gx_[b].r[0] && frames_[b].origin.y == gy_[b].r[0]);
    return frames_[b].origin;
  }
  // The contacts of a step on threads, from the broad phase's `candidates` on (world.cc
  // says how): the same records, sums, histories and stats_ as the one-thread loop.
  bool evaluate_contacts_on_threads(size_t candidates, bool with_correction);
  // Adds the contact in slot `slot` to the forces, moments, loads and stats_: its
  // count to *stats, its force and moment to its first body's sums (and loads, for a
  // large body), and to its second body's.
  void accumulate_contact(size_t slot);
  // With ranks (set_floe_ranks), a body's contacts are summed in its partners' rank
  // order, the one-thread loop's order in the world built in rank order. That order is
  // fixed with the candidate list: at each rebuild rank_candidate_sides lists every
  // candidate's two sides, body by body (side_start_[b] to side_start_[b + 1]), each
  // body's in its partners' rank order, as 2 * the pair's place + 1 when the body is the
  // contact record's i (the lower rank), + 0 when it is its j. A step notes each touching
  // pair's slot at its place (contact_slot_; kNoContact for the others) and
  // sum_ranked_sides adds the bodies [lo, hi)'s sides whose pair touched, in that order:
  // no sort per step (which cost a tenth of a dense pack's run on one thread).
  static constexpr uint32_t kNoContact = UINT32_MAX;
  std::vector<uint32_t> candidate_sides_, side_start_, contact_slot_;
  uint64_t sides_rebuilds_ = 0;  // the broad phase's rebuilds() candidate_sides_ is for
  void rank_candidate_sides();
  void sum_ranked_sides(size_t lo, size_t hi);
  bool ranked_ = false;  // set_floe_ranks gave ranks other than the indices
  void count_contact(size_t slot, StepStats* stats) const;
  void add_to_first_body(size_t slot);
  void add_to_second_body(size_t slot);
  // The floes among the bodies [from, to): water force added to their sums, then Gear's
  // correction (finish_step's per-body part); claim_lines as in start_evaluation.
  void correct_floes(size_t from, size_t to, bool claim_lines);
  // Adds the water's drag force and moment to a free body's sums (inv_dt = 1 / dt_).
  void add_water_force(size_t b, double inv_dt);
  void compute_external_loads();
  void correct_body(size_t b);
  // After a step's contact forces: the water's and the external loads, and the
  // correction of every free body (of the structures alone when `floes_corrected`: the
  // contacts on threads did the floes, compute_contact_forces).
  void finish_step(bool floes_corrected);

  WorldParams params_;
  ContactLaw law_;
  double dt_ = 0.0;
  double gear_dt_ = 1.0;  // the step the Gear values are scaled with (dt_ once set)
  double time_ = 0.0;
  int64_t steps_ = 0;
  size_t first_floe_ = 0;
  bool needs_prime_ = true;                // the Gear accelerations must be set from the forces
  bool abandoned_ = false;                 // a step was interrupted part way: the state is unusable
  const KeepGoing* keep_going_ = nullptr;  // during an interruptible call, else null
  TaskRunner* task_runner_ = nullptr;      // the caller's, or null (serial)
  size_t min_threaded_bodies_ = kMinThreadedBodies;
  size_t min_threaded_candidates_ = 0;
  // How many threads this evaluation spreads its work over: 1 without a runner or below
  // the bounds; chosen by start_evaluation (choose_step_threads), for the whole
  // evaluation.
  size_t step_threads_ = 1;
  size_t step_threads() const { return step_threads_; }
  size_t choose_step_threads() const {
    return task_runner_ != nullptr && kind_.size() >= min_threaded_bodies_ &&
                   broad_phase_.candidate_count() >= min_threaded_candidates_
               ? task_runner_->concurrency()
               : 1;
  }

  // How far a body has moved since it was added, bounded from above: the sums over its
  // placements of |origin' - origin| (path_m) and of |R' - R| (turn, R its frame's
  // rotation), both started at 1 (only differences are used; no subnormals) and each
  // rounded up. Kept for the skip of pairs proven apart (world.cc, travel_bound).
  struct Travel {
    double path_m;
    double turn;
  };

  // Per body (index = BodyId): one std::vector column each, listed once here. Every
  // column is visited by for_each_body_column(): add_body() appends a value-initialised
  // element to each before setting its own values, remove_floes() compacts each, so a
  // new column is declared, grown and compacted by adding its line (value-initialised
  // is then its default: zero, null, kFloe, kFree, empty drag).
#define ICEDEM_WORLD_BODY_COLUMNS(X)                                                    \
  X(BodyKind, kind_)                                                                    \
  X(Motion, motion_)                                                                    \
  X(double, mass_)                                                                      \
  X(double, inertia_)                                                                   \
  X(double, inv_mass_)                                                                  \
  X(double, inv_inertia_)                                                               \
  X(double, thickness_)                                                                 \
  X(double, area_)                                                                      \
  X(double, size_)                                                                      \
  X(double, linear_drag_) /* k of F = k |u| u, kg/m (floes; structures with drag) */    \
  X(double, spin_drag_)   /* k of M = -k |w| w, kg m^2 (floes) */                       \
  X(Gear6, gx_)                                                                         \
  X(Gear6, gy_)                                                                         \
  X(Gear6, gyaw_)                                                                       \
  X(Twist, driven_twist_)                                                               \
  X(ExternalLoad*, external_)                                                           \
  X(uint32_t, vertex_begin_) /* the body's first vertex in the vertex arrays */         \
  X(uint32_t, vertex_count_)                                                            \
  X(Aabb, boxes_)                                                                       \
  /* The body frames the clipper uses (clip.h): pose and radius; their pointers into */ \
  /* the edge arrays below are set before each use. */                                  \
  X(PolygonFrame, frames_)                                                              \
  X(uint8_t, is_large_)                                                                 \
  X(Vec2, force_)                                                                       \
  X(double, moment_)                                                                    \
  X(Vec2, contact_force_)                                                               \
  X(Vec2, external_force_)                                                              \
  X(double, contact_moment_)                                                            \
  X(double, external_moment_)                                                           \
  X(StructureDrag, structure_drag_)                                                     \
  X(Travel, travel_)                                                                    \
  X(uint32_t, rank_) /* set_floe_ranks: large bodies first, then floes by rank */
#define ICEDEM_WORLD_DECLARE_COLUMN(type, name) std::vector<type> name;
  ICEDEM_WORLD_BODY_COLUMNS(ICEDEM_WORLD_DECLARE_COLUMN)
#undef ICEDEM_WORLD_DECLARE_COLUMN
  // Calls f(column) for every per-body column of `self` (a World, const or not).
  template <class Self, class F>
  static void for_each_body_column(Self& self, F&& f) {
#define ICEDEM_WORLD_VISIT_COLUMN(type, name) f(self.name);
    ICEDEM_WORLD_BODY_COLUMNS(ICEDEM_WORLD_VISIT_COLUMN)
#undef ICEDEM_WORLD_VISIT_COLUMN
  }
  // Every column has one element per body (checked in debug builds).
  bool columns_have_body_count() const;

  // Per vertex, in the bodies' order (vertex_begin_, vertex_count_): the outline in the
  // body frame and in the world frame, and the constants of the edge from each vertex
  // in the body frame (with one element of padding at the end).
  std::vector<Vec2> local_vertices_, world_vertices_;
  std::vector<double> edge_nx_, edge_ny_, edge_offset_, edge_inverse_length_;
  double append_frame_edges(std::span<const Vec2> local);  // returns max_inverse_length

  // Contacts: candidate pairs of this step and the history of the touching pairs,
  // both sorted by pair, merged in one pass each step.
  SkinBroadPhase broad_phase_;   // the grid's pairs, from a list kept across steps
  bool every_box_kept_ = false;  // by the last start_evaluation: the list still holds
  // This step's pairs, and each one's place in the broad phase's candidate list: in
  // place in slots as long as that list, each chunk from its first candidate's on.
  std::vector<BodyPair> pairs_;
  std::vector<uint32_t> pair_places_;
  // Per place in the broad phase's candidate list: the clipper's memory of the pair's
  // separating line (clip.h), from one step to the next; carried to the pair's new place
  // at each rebuild of the list (carry_pair_memories; separating_edge_rebuilds_ is the
  // broad phase's rebuilds() it was placed for). It changes no bit of any result, only
  // what the clipper tries first.
  std::vector<uint8_t> separating_edge_;
  uint64_t separating_edge_rebuilds_ = 0;
  // The candidate list the memories are placed for, and the body count they were made
  // with (0 after remove_floes: then they start again at 0).
  std::vector<BodyPair> memory_pairs_;
  size_t memory_bodies_ = 0;
  std::vector<uint8_t> next_separating_edge_;  // scratch of carry_pair_memories
  void carry_pair_memories();
  // Per place, kept and carried with separating_edge_: a pair the clipper last proved apart
  // by the remembered line stays apart while its bodies' travel_bound stays below
  // limit_m (0: not proven); lever_m is the clipper's (clip.h, SeparationSlack).
  struct ApartMemory {
    double limit_m = 0.0;
    double lever_m = 0.0;
  };
  std::vector<ApartMemory> apart_, next_apart_;
  bool skip_pairs_apart_ = true;
  // The bound on the pair's travel that apart_ is compared with (world.cc).
  double travel_bound(BodyId i, BodyId j, double lever_m) const;
  // Moves body b's frame to a new pose, adding the move to its travel_.
  void move_frame(size_t b, Vec2 origin, double cos_yaw, double sin_yaw);
  // A pair as one sortable key: first in the high half, second in the low half.
  static uint64_t pair_key(BodyPair p) {
    return uint64_t{p.first} << 32 | p.second;
  }
  // The buffers only grow: the first history_count_ of history_ are the last step's.
  std::vector<uint64_t> history_keys_, next_history_keys_;
  std::vector<ContactHistory> history_, next_history_;
  size_t history_count_ = 0;
  // The records of the last step's contacts: contact_runs_ are the (first slot, count)
  // of each run of them, in order; the vector only grows, so that the records are
  // written in place. They are not moved into one run after a threaded step (nothing
  // in a step reads them again; contacts() gathers them into gathered_contacts_).
  std::vector<ContactRecord> contacts_;
  size_t contact_count_ = 0;
  struct SlotRun {
    size_t first, count;
  };
  std::vector<SlotRun> contact_runs_;
  mutable std::vector<ContactRecord> gathered_contacts_;
  mutable bool contacts_gathered_ = false;
  // evaluate_contacts_on_threads' scratch, per task k (and round r): its first candidate
  // (k) and where its packed histories start; its records (k * rounds + r), and pairs
  // passed over; the slots of its contacts whose second body is in task m's range
  // (k * tasks + m); its contacts' statistics.
  std::vector<size_t> task_candidates_, task_first_history_, task_bodies_;
  std::vector<double> task_cost_;
  std::vector<SlotRun> task_runs_;
  std::vector<uint64_t> task_passed_over_;
  std::vector<std::vector<uint32_t>> foreign_slots_;
  std::vector<StepStats> task_stats_;
  uint64_t pairs_passed_over_ = 0;
  // Per body: its side of a contact but for the motion (contact_side adds it).
  std::vector<ContactBody> contact_bodies_;
  std::vector<FramedPolygon> framed_polygons_;     // per body, its outline, box and frame
  const Vec2* contact_bodies_vertices_ = nullptr;  // world_vertices_.data() they were set for
  StepStats stats_;
};
#undef ICEDEM_WORLD_BODY_COLUMNS

}  // namespace icedem
