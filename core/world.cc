#include "core/world.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <new>
#include <numbers>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace icedem {

namespace {

// Two doubles processed together (a GNU vector extension: SSE2 on x86-64). Each lane
// does what the scalar code would, so the results are the same bits.
using V2 = double __attribute__((vector_size(16)));
using M2 = int64_t __attribute__((vector_size(16)));

// |v| of each lane (the sign bit cleared: a NaN stays NaN).
inline V2 abs2(V2 v) {
  return std::bit_cast<V2>(std::bit_cast<M2>(v) & M2{INT64_MAX, INT64_MAX});
}

// Below 2 - sqrt 2 = 0.5857864...: see move_frame.
constexpr double kTravelChord = 0.5857;

// Whether the processor can ask for a cache line with the intent to write it
// (PREFETCHW), and the asking. A hint: nothing read or written changes.
bool can_prefetch_for_write() {
#if defined(__x86_64__)
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  return __get_cpuid(0x80000001, &eax, &ebx, &ecx, &edx) != 0 && (ecx & (1u << 8)) != 0;
#else
  return false;
#endif
}
const bool kCanPrefetchForWrite = can_prefetch_for_write();

// How many bodies ahead a body pass on threads asks for the lines it will write.
constexpr size_t kClaimAhead = 8;

// Asks for every line of [p, p + bytes).
inline void prefetch_for_write(const void* p, size_t bytes) {
#if defined(__x86_64__)
  const auto* c = static_cast<const char*>(p);
  for (size_t at = 0; at < bytes; at += 64) asm volatile("prefetchw %0" : : "m"(c[at]));
  asm volatile("prefetchw %0" : : "m"(c[bytes - 1]));
#else
  (void)p;
  (void)bytes;
#endif
}

// The room for rounding in the skip of pairs proven apart (travel_bound), relative: as
// the clipper's kSlackRounding (clip.cc), far above the few roundings it covers.
constexpr double kTravelRounding = 0x1p-40;

}  // namespace

World::World(const WorldParams& params) : params_(params), law_(params.contact) {}

Result<BodyId> World::add_body(BodyKind kind, std::span<const Vec2> outline, double mass,
                               double inertia, double thickness, Motion motion,
                               const Twist& twist) {
  if (Status s = validate_convex_polygon(outline); !s.ok()) return s;
  const double area = polygon_area(outline);
  const Vec2 c = polygon_centroid(outline);
  const auto id = static_cast<BodyId>(kind_.size());
  needs_prime_ = true;

  for_each_body_column(*this, [](auto& column) { column.emplace_back(); });
  kind_[id] = kind;
  motion_[id] = motion;
  mass_[id] = mass;
  inertia_[id] = inertia;
  rank_[id] = id;
  const bool moves = kind != BodyKind::kWall;
  inv_mass_[id] = moves && std::isfinite(mass) ? 1.0 / mass : 0.0;
  inv_inertia_[id] = moves && std::isfinite(inertia) ? 1.0 / inertia : 0.0;
  thickness_[id] = thickness;
  area_[id] = area;
  size_[id] = polygon_mean_caliper_diameter(outline);
  double radius = 0.0;
  for (const Vec2& v : outline) radius = std::max(radius, norm(v - c));
  gx_[id].reset(c.x, twist.velocity.x, gear_dt_);
  gy_[id].reset(c.y, twist.velocity.y, gear_dt_);
  gyaw_[id].reset(0.0, twist.yaw_rate, gear_dt_);
  if (motion == Motion::kDriven) driven_twist_[id] = twist;
  vertex_begin_[id] = static_cast<uint32_t>(local_vertices_.size());
  vertex_count_[id] = static_cast<uint32_t>(outline.size());
  for (const Vec2& v : outline) {
    local_vertices_.push_back(v - c);
    world_vertices_.push_back(v);
  }
  PolygonFrame& frame = frames_[id];
  frame.origin = c;
  frame.radius = radius;
  const std::span<const Vec2> local{local_vertices_.data() + vertex_begin_[id], outline.size()};
  frame.max_inverse_length = append_frame_edges(local);
  frame.corner_factor = polygon_corner_factor(local);
  boxes_[id] = polygon_bounds(outline);
  is_large_[id] = kind == BodyKind::kFloe ? 0 : 1;
  travel_[id] = {1.0, 1.0};
  // Drag, external load, forces and loads keep their value-initialised zero.
  assert(columns_have_body_count());
  return id;
}

double World::append_frame_edges(std::span<const Vec2> local) {
  // Keep one element of padding past the last edge (the clipper reads edges in pairs).
  for (auto* v : {&edge_nx_, &edge_ny_, &edge_offset_, &edge_inverse_length_}) {
    if (!v->empty()) v->pop_back();
    v->resize(v->size() + local.size());
  }
  const size_t at = edge_nx_.size() - local.size();
  const double max_inverse_length =
      polygon_frame_edges(local, edge_nx_.data() + at, edge_ny_.data() + at,
                          edge_offset_.data() + at, edge_inverse_length_.data() + at);
  for (auto* v : {&edge_nx_, &edge_ny_, &edge_offset_, &edge_inverse_length_}) v->push_back(0.0);
  return max_inverse_length;
}

Result<BodyId> World::add_structure(const StructureSpec& spec) {
  if (floe_count() > 0) return Status::FailedPrecondition("structures must be added before floes");
  if (!(spec.mass_kg > 0.0) || !(spec.yaw_inertia_kg_m2 > 0.0)) {
    return Status::InvalidArgument("structure mass and yaw inertia must be positive");
  }
  Result<BodyId> id = add_body(BodyKind::kStructure, spec.outline, spec.mass_kg,
                               spec.yaw_inertia_kg_m2, spec.thickness_m, spec.motion, spec.twist);
  if (!id.ok()) return id;
  structure_drag_[*id] = spec.drag;
  if (spec.drag.enabled && params_.water.drag) {
    linear_drag_[*id] = 0.5 * spec.drag.form_drag * params_.water.density_kg_m3 *
                        spec.drag.draft_m * spec.drag.width_m;  // Eq. 19
  }
  first_floe_ = kind_.size();
  return id;
}

Result<BodyId> World::add_wall(Vec2 lo, Vec2 hi) {
  if (floe_count() > 0) return Status::FailedPrecondition("walls must be added before floes");
  if (!(hi.x > lo.x) || !(hi.y > lo.y)) {
    return Status::InvalidArgument("a wall needs hi > lo in x and y");
  }
  const std::vector<Vec2> rect = rectangle_polygon(lo, hi);
  const double inf = std::numeric_limits<double>::infinity();
  Result<BodyId> id = add_body(BodyKind::kWall, rect, inf, inf, 0.0, Motion::kFixed, {});
  if (id.ok()) first_floe_ = kind_.size();
  return id;
}

Result<BodyId> World::add_floe(const FloeSpec& spec) {
  if (!(spec.thickness_m > 0.0) || !(spec.density_kg_m3 > 0.0) || !(spec.added_mass >= 0.0)) {
    return Status::InvalidArgument("floe thickness and density must be positive");
  }
  if (Status s = validate_convex_polygon(spec.outline); !s.ok()) return s;
  const double area = polygon_area(spec.outline);
  const Vec2 c = polygon_centroid(spec.outline);
  const double areal_mass = spec.density_kg_m3 * spec.thickness_m * (1.0 + spec.added_mass);
  const double mass = areal_mass * area;
  const double inertia = areal_mass * polygon_polar_moment(spec.outline, c);
  Result<BodyId> id = add_body(BodyKind::kFloe, spec.outline, mass, inertia, spec.thickness_m,
                               Motion::kFree, spec.twist);
  if (!id.ok()) return id;
  const BodyId b = *id;
  const WaterParams& w = params_.water;
  if (w.drag) {
    const double h = spec.thickness_m, D = size_[b];
    // Sheltering factor S(c) of docs/model.md §4 (RECONSTRUCTED there); the bracket is
    // clipped at 0 so that S stays in [0, 1] and falls monotonically with c.
    double shelter = 1.0;
    if (w.sheltering == Sheltering::kReconstructed) {
      const double c_field = w.field_concentration;
      if (c_field >= 1.0) {
        shelter = 0.0;
      } else if (c_field > 0.0) {
        const double root = std::sqrt(c_field * h / ((1.0 - c_field) * D));
        shelter = std::pow(std::max(0.0, 1.0 - root), 2);
      }
    }
    linear_drag_[b] =
        w.density_kg_m3 * (0.5 * w.form_drag * h * D * shelter + w.skin_drag * area);  // Eq. 10
    spin_drag_[b] = 0.5 * w.rotational_drag * w.density_kg_m3 * (h * D) * (D / 2.0) * (D / 2.0) *
                    (D / 4.0);  // Eq. 11
  }
  return id;
}

Status World::set_external_load(BodyId id, ExternalLoad* load) {
  if (id >= kind_.size() || kind_[id] != BodyKind::kStructure || motion_[id] != Motion::kFree) {
    return Status::InvalidArgument("external loads act on free structures only");
  }
  external_[id] = load;
  return Status::Ok();
}

Status World::set_driven_twist(BodyId id, const Twist& twist) {
  if (id >= kind_.size() || motion_[id] != Motion::kDriven) {
    return Status::InvalidArgument("body is not a driven structure");
  }
  driven_twist_[id] = twist;
  return Status::Ok();
}

Status World::set_floe_ranks(std::span<const uint32_t> ranks) {
  const size_t floes = floe_count();
  if (ranks.size() != floes) return Status::InvalidArgument("one rank per floe");
  if (steps_ > 0 || !needs_prime_) return Status::FailedPrecondition("ranks before the first step");
  std::vector<uint8_t> seen(floes, 0);
  for (const uint32_t r : ranks) {
    if (r >= floes || seen[r] != 0) return Status::InvalidArgument("ranks: not a permutation");
    seen[r] = 1;
  }
  ranked_ = false;
  for (size_t k = 0; k < floes; ++k) {
    rank_[first_floe_ + k] = static_cast<uint32_t>(first_floe_ + ranks[k]);
    ranked_ = ranked_ || ranks[k] != k;
  }
  return Status::Ok();
}

int World::remove_floes(std::span<const uint8_t> remove) {
  assert(remove.size() == floe_count());
  const size_t n = kind_.size();
  // The ranks of the floes that stay, made consecutive again in their order: each less
  // the floes removed below it.
  std::vector<uint32_t> removed_below(n - first_floe_ + 1, 0);
  for (size_t b = first_floe_; b < n; ++b) {
    if (remove[b - first_floe_]) removed_below[rank_[b] - first_floe_ + 1] = 1;
  }
  for (size_t r = 1; r < removed_below.size(); ++r) removed_below[r] += removed_below[r - 1];
  for (size_t b = first_floe_; b < n; ++b) rank_[b] -= removed_below[rank_[b] - first_floe_];
  std::vector<uint32_t> new_index(n);
  size_t write = first_floe_;
  for (size_t b = 0; b < first_floe_; ++b) new_index[b] = static_cast<uint32_t>(b);
  std::vector<Vec2> local, world;
  local.reserve(local_vertices_.size());
  world.reserve(world_vertices_.size());
  for (size_t b = 0; b < first_floe_; ++b) {
    for (uint32_t k = 0; k < vertex_count_[b]; ++k) {
      local.push_back(local_vertices_[vertex_begin_[b] + k]);
      world.push_back(world_vertices_[vertex_begin_[b] + k]);
    }
  }
  for (size_t b = first_floe_; b < n; ++b) {
    if (remove[b - first_floe_]) {
      new_index[b] = UINT32_MAX;
      continue;
    }
    new_index[b] = static_cast<uint32_t>(write);
    const uint32_t begin = vertex_begin_[b], count = vertex_count_[b];
    for_each_body_column(*this, [&](auto& column) { column[write] = column[b]; });
    vertex_begin_[write] = static_cast<uint32_t>(local.size());
    for (uint32_t k = 0; k < count; ++k) {
      local.push_back(local_vertices_[begin + k]);
      world.push_back(world_vertices_[begin + k]);
    }
    ++write;
  }
  const int removed = static_cast<int>(n - write);
  for_each_body_column(*this, [&](auto& column) { column.resize(write); });
  local_vertices_ = std::move(local);
  world_vertices_ = std::move(world);
  for (auto* v : {&edge_nx_, &edge_ny_, &edge_offset_, &edge_inverse_length_}) v->clear();
  for (size_t b = 0; b < write; ++b) {
    append_frame_edges({local_vertices_.data() + vertex_begin_[b], vertex_count_[b]});
  }

  // The remap is monotonic, so the surviving history stays sorted.
  size_t kept = 0;
  for (size_t k = 0; k < history_count_; ++k) {
    const uint32_t a = new_index[history_keys_[k] >> 32];
    const uint32_t c = new_index[history_keys_[k] & UINT32_MAX];
    if (a == UINT32_MAX || c == UINT32_MAX) continue;
    history_keys_[kept] = pair_key({a, c});
    history_[kept] = history_[k];
    ++kept;
  }
  history_count_ = kept;
  contact_count_ = 0;
  contact_runs_.clear();
  memory_bodies_ = 0;  // the pairs' memories name bodies by their old indices
  // The body arrays were rebuilt: the contact sides' pointers are set again at the next
  // evaluation (the new vertex array could sit where a freed one was).
  contact_bodies_vertices_ = nullptr;
  assert(columns_have_body_count());
  return removed;
}

bool World::columns_have_body_count() const {
  bool same = true;
  for_each_body_column(*this, [&](const auto& column) { same &= column.size() == kind_.size(); });
  return same;
}

double World::stable_time_step(double factor) const {
  double best = std::numeric_limits<double>::infinity();
  for (size_t b = first_floe_; b < kind_.size(); ++b) {
    best = std::min(best, contact_time_step(factor, mass_[b], params_.contact.elastic_modulus_pa,
                                            thickness_[b]));
  }
  return std::isfinite(best) ? best : 0.0;  // Eq. 15
}

Status World::set_time_step(double dt, double bound_factor, bool force) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    return Status::InvalidArgument("time step must be positive", FieldId::kNumericsTimeStepS);
  }
  const double bound = stable_time_step(bound_factor);
  if (!force && bound > 0.0 && dt > bound) {
    return Status::InvalidArgument("time step " + std::to_string(dt) +
                                       " s exceeds the stability bound " + std::to_string(bound) +
                                       " s (factor " + std::to_string(bound_factor) +
                                       " of the lightest floe's contact duration)",
                                   FieldId::kNumericsTimeStepS);
  }
  for (size_t b = 0; b < kind_.size(); ++b) {
    gx_[b].rescale(gear_dt_, dt);
    gy_[b].rescale(gear_dt_, dt);
    gyaw_[b].rescale(gear_dt_, dt);
  }
  gear_dt_ = dt;
  dt_ = dt;
  return Status::Ok();
}

Pose World::pose(BodyId b) const {
  return {{gx_[b].r[0], gy_[b].r[0]}, gyaw_[b].r[0]};
}

Twist World::twist(BodyId b) const {
  return {{gx_[b].r[1] / gear_dt_, gy_[b].r[1] / gear_dt_}, gyaw_[b].r[1] / gear_dt_};
}

void World::set_state(BodyId b, const Pose& pose, const Twist& twist) {
  assert(kind_[b] != BodyKind::kWall);
  gx_[b].reset(pose.position.x, twist.velocity.x, gear_dt_);
  gy_[b].reset(pose.position.y, twist.velocity.y, gear_dt_);
  gyaw_[b].reset(pose.yaw, twist.yaw_rate, gear_dt_);
  needs_prime_ = true;
  if (motion_[b] == Motion::kDriven) driven_twist_[b] = twist;
  const auto [cs, sn] = cos_sin(pose.yaw);
  move_frame(b, pose.position, cs, sn);
  Aabb box{{HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL}};
  for (uint32_t k = 0; k < vertex_count_[b]; ++k) {
    const Vec2 v = pose.position + rotate(local_vertices_[vertex_begin_[b] + k], cs, sn);
    world_vertices_[vertex_begin_[b] + k] = v;
    box.lo = {std::min(box.lo.x, v.x), std::min(box.lo.y, v.y)};
    box.hi = {std::max(box.hi.x, v.x), std::max(box.hi.y, v.y)};
  }
  boxes_[b] = box;
}

Vec2 World::water_drag_force(BodyId b) const {
  const Vec2 u = params_.water.current_m_s - twist(b).velocity;
  return linear_drag_[b] * norm(u) * u;
}

template <class F>
void World::for_body_chunks(F&& f) {
  // Below a few hundred bodies a chunk costs less than handing it to another thread.
  constexpr size_t kMinChunkBodies = 512;
  const size_t n = kind_.size();
  const size_t threads = step_threads();
  const size_t chunks = threads == 1 ? 1 : std::clamp<size_t>(n / kMinChunkBodies, 1, 2 * threads);
  if (chunks == 1) {
    f(size_t{0}, n);
    return;
  }
  // Each thread's range in one or two chunks, so that a thread takes (its own block
  // first: core/threads/thread_pool.h) the bodies whose contacts it evaluates.
  const size_t per_thread = std::max<size_t>(1, chunks / threads);
  task_runner_->run(threads * per_thread, [&](size_t c) {
    f(thread_part_begin(per_thread, c), thread_part_begin(per_thread, c + 1));
  });
}

void World::adopt_thread_bounds() {
  const size_t threads = step_threads(), n = kind_.size();
  if (next_thread_bounds_.size() == threads + 1 && next_thread_bounds_.back() == n) {
    thread_bounds_.swap(next_thread_bounds_);
  }
  next_thread_bounds_.clear();
  if (thread_bounds_.size() != threads + 1 || thread_bounds_.back() != n) {
    thread_bounds_.resize(threads + 1);
    for (size_t t = 0; t <= threads; ++t) thread_bounds_[t] = n * t / threads;
  }
}

size_t World::thread_part_begin(size_t parts, size_t k) const {
  const size_t thread = k / parts;
  if (thread + 1 >= thread_bounds_.size()) return thread_bounds_.back();
  const size_t lo = thread_bounds_[thread], hi = thread_bounds_[thread + 1];
  return lo + (hi - lo) * (k % parts) / parts;
}

void World::balance_threads(std::span<const size_t> task_bodies, std::span<const double> cost) {
  // The cost of a task's range taken as spread evenly over its bodies: each thread's
  // new bound is where the summed cost reaches its share. Which thread evaluates what
  // changes no bit of any result, only how long the threads wait for each other.
  //
  // The bounds move at the next step's first body pass (not in this step's pass after
  // the contacts, which would then find the sums of the bodies that changed threads on
  // the other core), half way to the new ones, and only when one has moved by more than
  // a 64th of the bodies: each move carries the bodies between the bounds from one
  // core's cache to the other's, and bounds that followed every step's cost would move
  // at every step.
  const size_t threads = thread_bounds_.size() - 1;
  double total = 0.0;
  for (const double c : cost) total += c;
  if (!(total > 0.0)) return;
  std::vector<size_t>& bounds = next_thread_bounds_;
  bounds = thread_bounds_;
  size_t k = 0;
  double before = 0.0;  // summed cost of the tasks before k
  for (size_t t = 1; t < threads; ++t) {
    const double target = total * static_cast<double>(t) / static_cast<double>(threads);
    while (k + 1 < cost.size() && before + cost[k] < target) before += cost[k++];
    const double into = cost[k] > 0.0 ? std::clamp((target - before) / cost[k], 0.0, 1.0) : 0.0;
    bounds[t] =
        task_bodies[k] +
        static_cast<size_t>(into * static_cast<double>(task_bodies[k + 1] - task_bodies[k]));
  }
  const size_t deadband = bounds.back() / 64;
  bool moves = false;
  for (size_t t = 1; t < threads; ++t) {
    const size_t now = thread_bounds_[t];
    moves |= (bounds[t] > now ? bounds[t] - now : now - bounds[t]) > deadband;
  }
  if (!moves) {
    bounds.clear();
    return;
  }
  // Both sets of bounds rise with t, and so do their means.
  for (size_t t = 1; t < threads; ++t) bounds[t] = (thread_bounds_[t] + bounds[t]) / 2;
}

[[gnu::always_inline]] inline void World::predict_body(size_t b) {
  switch (motion_[b]) {
    case Motion::kFree:
      predict_pair(gx_[b], gy_[b]);
      gyaw_[b].predict();
      break;
    case Motion::kDriven: {
      const Twist& tw = driven_twist_[b];
      gx_[b].r = {gx_[b].r[0] + tw.velocity.x * dt_, tw.velocity.x * dt_, 0, 0, 0, 0};
      gy_[b].r = {gy_[b].r[0] + tw.velocity.y * dt_, tw.velocity.y * dt_, 0, 0, 0, 0};
      gyaw_[b].r = {gyaw_[b].r[0] + tw.yaw_rate * dt_, tw.yaw_rate * dt_, 0, 0, 0, 0};
      break;
    }
    case Motion::kFixed:
      break;
  }
}

// The skip of pairs proven apart: why a pair passed over is one the clipper would have
// found apart, its memory left as it is. At the call that proved it (time m) the clipper
// gave a slack s and a lever (clip.h, SeparationSlack): it stays so while every vertex
// of a, in b's frame, and each frame origin, move by less than s (a and b the clipper's
// arguments, swapped for a proof by an edge line of its first: below, b is the polygon
// whose line proved it). Write u = epsilon / 2
// and F(l) = origin + R l for a frame's exact placement (R from the stored cos and sin,
// |R| = sigma within 3 u of 1, R^-1 = R^T / sigma^2). Between m and a later placement t,
// a's vertex in b's frame, q = R_b^-1 (a_k - origin_b), moves by at most
//   |R_b(t)^-1| (|a_k(t) - a_k(m)| + |origin_b(t) - origin_b(m)|)
//     + |R_b(t)^-1 - R_b(m)^-1| |a_k(m) - origin_b(m)|
//   <= (1 + 3 u) (P_a + P_b + (1 + 3 u) r_a C_a) + ((1 + 7 u) C_b + 14 u) lever_0,
// where P and C are the sums of |origin' - origin| and |R' - R| over the placements in
// between (|R(t) - R(m)| is at most their sum: a difference of two such matrices is a
// scaled rotation, of norm sqrt(dcos^2 + dsin^2)) and lever_0 = |origin_a - origin_b| +
// (1 + 3 u) r_a, below the clipper's lever / (1 + 2^-41). So with
//   X = P_i + P_j + lever (C_i + C_j)
// (both turns at the lever, which over-counts a's own turn, and needs no knowledge of
// which body the clipper took as a) the move in b's frame is below (1 + 3 u) X + 14 u
// lever and each origin's below X. travel_ holds each body's P and C summed with every
// increment rounded up (times 1 + 2^-47, more than its four roundings) and every sum
// stepped to the next double up, so the difference of two stored values bounds the true
// sum in between. travel_bound is X's form from stored values, Y; at the proof the limit
//   (Y(m) + s (1 - k) - lever k) (1 - k),   k = kTravelRounding,
// is kept, and Y(t) < limit gives X < s (1 - k) - lever k <= (s - 14 u lever) / (1 + 3 u)
// (k covers the four roundings of Y at each time and the limit's own): the move is below
// s. Y is monotone in the stored sums, so a slack too small for the roundings never
// skips. The world vertices are within 4 epsilon (|origin|_inf + radius) of F(l):
// place_body rounds each coordinate to within u (2 |origin|_inf + 3.3 r), set_state to u
// (|origin|_inf + 3 r), add_body's outline is within u r of its centroid plus the local
// outline, and walls and fixed structures are never placed again.
[[gnu::always_inline]] inline double World::travel_bound(BodyId i, BodyId j, double lever_m) const {
  const V2 t = V2{travel_[i].path_m, travel_[i].turn} + V2{travel_[j].path_m, travel_[j].turn};
  return t[0] + lever_m * t[1];
}

[[gnu::always_inline]] inline void World::move_frame(size_t b, Vec2 origin, double cos_yaw,
                                                     double sin_yaw) {
  PolygonFrame& f = frames_[b];
  // (|origin' - origin|, |R' - R|) in two lanes, each bounded above (see travel_bound)
  // without a square root, which was a quarter of this pass: with a >= b >= 0 the two
  // components' sizes, |(a, b)| <= a + (sqrt 2 - 1) b (the norm is convex in b/a, and
  // equal to that line at b = 0 and b = a), which is (a + b) - kTravelChord min(a, b)
  // for kTravelChord below 2 - sqrt 2; at most 8% above the norm. In that form a NaN in
  // either component stays NaN (then no skip), whatever min does with it. Its four
  // roundings (the difference, the sum, the product, the subtraction) change it by less
  // than 6 u relative (the subtraction leaves at least 0.41 of the sum), which the
  // factor 1 + 2^-47 covers as it covered the square root's.
  const V2 d_origin = V2{origin.x, origin.y} - V2{f.origin.x, f.origin.y};
  const V2 d_turn = V2{cos_yaw, sin_yaw} - V2{f.cos_yaw, f.sin_yaw};
  const V2 along_x = abs2(V2{d_origin[0], d_turn[0]});
  const V2 along_y = abs2(V2{d_origin[1], d_turn[1]});
  const V2 moved = ((along_x + along_y) - kTravelChord * (along_x < along_y ? along_x : along_y)) *
                   (1.0 + 0x1p-47);
  // The next double up (both are positive, or NaN, which stays NaN: then no skip).
  const V2 sum =
      std::bit_cast<V2>(std::bit_cast<M2>(V2{travel_[b].path_m, travel_[b].turn} + moved) + 1);
  travel_[b] = {sum[0], sum[1]};
  f.origin = origin;
  f.cos_yaw = cos_yaw;
  f.sin_yaw = sin_yaw;
}

[[gnu::always_inline]] inline void World::place_body(size_t b) {
  if (motion_[b] == Motion::kFixed) return;  // walls and fixed structures never move
  const double yaw = gyaw_[b].r[0];
  const auto [cs, sn] = cos_sin(yaw);
  const Vec2* local = local_vertices_.data() + vertex_begin_[b];
  Vec2* world = world_vertices_.data() + vertex_begin_[b];
  // Both coordinates at once: x = p.x + cs lx - sn ly and y = p.y + sn lx - (-cs) ly,
  // the same operations in the same order (and y the same bits, a - (-b) being a + b)
  // as the scalar p + rotate(l, cs, sn); the box takes the first of equal values, as
  // std::min and std::max do.
  const V2 p{gx_[b].r[0], gy_[b].r[0]};
  move_frame(b, {p[0], p[1]}, cs, sn);
  const V2 cs_sn{cs, sn};
  const V2 sn_mcs{sn, -cs};
  V2 lo{HUGE_VAL, HUGE_VAL};
  V2 hi{-HUGE_VAL, -HUGE_VAL};
  const uint32_t count = vertex_count_[b];
  for (uint32_t k = 0; k < count; ++k) {
    const V2 lx{local[k].x, local[k].x};
    const V2 ly{local[k].y, local[k].y};
    const V2 v = (p + cs_sn * lx) - sn_mcs * ly;
    world[k] = {v[0], v[1]};
    lo = v < lo ? v : lo;
    hi = hi < v ? v : hi;
  }
  boxes_[b] = {{lo[0], lo[1]}, {hi[0], hi[1]}};
}

bool World::claims_lines() const {
  return kCanPrefetchForWrite && step_threads() > 1;
}

void World::claim_gear_lines(size_t b) const {
  prefetch_for_write(&gx_[b], sizeof(Gear6));
  prefetch_for_write(&gy_[b], sizeof(Gear6));
  prefetch_for_write(&gyaw_[b], sizeof(Gear6));
}

void World::claim_body_lines(size_t b) const {
  claim_gear_lines(b);
  prefetch_for_write(&frames_[b], sizeof(PolygonFrame));
  prefetch_for_write(&boxes_[b], sizeof(Aabb));
  prefetch_for_write(&travel_[b], sizeof(Travel));
  prefetch_for_write(&force_[b], sizeof(Vec2));
  prefetch_for_write(&moment_[b], sizeof(double));
  prefetch_for_write(&world_vertices_[vertex_begin_[b]], vertex_count_[b] * sizeof(Vec2));
}

void World::start_evaluation(bool predict) {
  // What a body's side of a contact keeps pointing at (outline, box, frame, ...) is
  // set again when the arrays may have moved: after bodies were added or removed, or
  // in a copy of the World.
  const size_t bodies = kind_.size();
  if (contact_bodies_.size() != bodies || contact_bodies_vertices_ != world_vertices_.data()) {
    contact_bodies_.resize(bodies);
    framed_polygons_.resize(bodies);
    for (size_t b = 0; b < bodies; ++b) {
      const uint32_t k = vertex_begin_[b];
      frames_[b].normal_x = edge_nx_.data() + k;
      frames_[b].normal_y = edge_ny_.data() + k;
      frames_[b].offset = edge_offset_.data() + k;
      frames_[b].inverse_length = edge_inverse_length_.data() + k;
      ContactBody& body = contact_bodies_[b];
      body.outline = outline(static_cast<BodyId>(b));
      body.area = area_[b];
      body.half_space = kind_[b] == BodyKind::kWall;
      body.structure = kind_[b] == BodyKind::kStructure;
      body.box = &boxes_[b];
      body.frame = &frames_[b];
      framed_polygons_[b] = {body.outline, body.box, body.frame};
    }
    contact_bodies_vertices_ = world_vertices_.data();
  }
  // One pass over the bodies (one hand-over to the threads, each body's columns read
  // once): every step here is per body and reads only that body, so the bits are the
  // separate passes' whichever range or thread does a body.
  // The broad phase's test that its candidate list still holds is made here too, on
  // each placed box: an AND over the bodies, the same whatever the chunks. It is the
  // one value the chunks share, a flag any of them may only clear.
  //
  // What this pass writes is what the contacts cannot do without for every body: the
  // world outline and box (the broad phase, the clipper), the frame. A body's side of a
  // contact (centroid, velocity, yaw rate) is read only for the few pairs that touch, and
  // is made for them from the Gear values (contact_side), not written here for all: in a
  // field far larger than the caches, each byte a body pass writes is a byte carried to
  // memory and back every step (docs/performance.md, "Large fields"). (Testing the boxes
  // in blocks of 256 bodies right after placing them, while still in the cache, saved
  // their second read but was slower, about 10% of this pass at 101,000 floes.)
  std::atomic<bool> every_box_kept{true};
  // On threads, the lines this pass writes of a body are asked for, with the intent to
  // write them, some bodies ahead. The other thread read some of them in the last
  // contacts (the pairs across the two ranges), and a write to a line another core
  // holds waits for that core to give it up; one after the other, these waits made a
  // thread's share of this pass on two threads slower than the whole pass on one
  // (docs/performance.md, "Threads inside a step"). Asked ahead, they overlap.
  step_threads_ = choose_step_threads();
  adopt_thread_bounds();
  const bool claim_lines = claims_lines();
  for_body_chunks([this, predict, claim_lines, &every_box_kept](size_t from, size_t to) {
    for (size_t b = from; b < to; ++b) {
      if (claim_lines && b + kClaimAhead < to) claim_body_lines(b + kClaimAhead);
      if (predict) predict_body(b);
      place_body(b);
      force_[b] = {};
      moment_[b] = 0.0;
    }
    if (!broad_phase_.keeps(boxes_, from, to)) {
      every_box_kept.store(false, std::memory_order_relaxed);
    }
  });
  every_box_kept_ = every_box_kept.load(std::memory_order_relaxed);
  for (size_t b = 0; b < first_floe_; ++b) {
    contact_force_[b] = {};
    contact_moment_[b] = 0.0;
  }
}

bool World::compute_contact_forces(bool with_correction) {
  broad_phase_.update(boxes_, is_large_, every_box_kept_);
  // Room for every candidate to be a pair and a contact: pairs, records and histories
  // are written in place, and the slot of one that is dropped is reused by the next.
  // The buffers only grow (no value-initialising of a step's worth of slots each
  // step); the counts say how much of each is this step's.
  const size_t candidates = broad_phase_.candidate_count();
  if (separating_edge_rebuilds_ != broad_phase_.rebuilds() ||
      separating_edge_.size() != candidates) {
    carry_pair_memories();
    separating_edge_rebuilds_ = broad_phase_.rebuilds();
  }
  if (ranked_ &&
      (sides_rebuilds_ != broad_phase_.rebuilds() || side_start_.size() != kind_.size() + 1)) {
    rank_candidate_sides();
    sides_rebuilds_ = broad_phase_.rebuilds();
  }
  if (ranked_ && contact_slot_.size() < candidates) contact_slot_.resize(candidates);
  if (pairs_.size() < candidates) {
    pairs_.resize(candidates);
    pair_places_.resize(candidates);
  }
  if (contacts_.size() < candidates) contacts_.resize(candidates);
  if (next_history_.size() < candidates) {
    next_history_keys_.resize(candidates);
    next_history_.resize(candidates);
  }
  stats_ = {};
  contact_count_ = 0;  // an abandoned step leaves no contacts to read
  contact_runs_.clear();
  contacts_gathered_ = false;
  if (step_threads() > 1) return evaluate_contacts_on_threads(candidates, with_correction);
  // In batches of candidates, so that an interruptible step asks its caller between
  // two batches: each batch is filtered into its own pair slots and evaluated straight
  // into the next free contact slots, summed as it goes.
  size_t count = 0;
  BodyPair* const pairs = pairs_.data();
  uint32_t* const places = pair_places_.data();
  if (ranked_) std::fill_n(contact_slot_.begin(), candidates, kNoContact);
  for (size_t begin = 0; begin < candidates; begin += kInterruptPairs) {
    if (begin > 0 && keep_going_ != nullptr && !(*keep_going_)()) {
      abandoned_ = true;
      return false;
    }
    const size_t end = std::min(candidates, begin + kInterruptPairs);
    const size_t kept = broad_phase_.filter(boxes_, begin, end, pairs + begin, places + begin);
    uint64_t passed = 0;
    count += ranked_ ? evaluate_pairs<false>(begin, begin + kept, count, &passed)
                     : evaluate_pairs<true>(begin, begin + kept, count, &passed);
    pairs_passed_over_ += passed;
  }
  if (count > 0) contact_runs_.push_back({0, count});
  contact_count_ = count;
  if (ranked_) {
    // Evaluated but not summed (evaluate_pairs<false>): summed now in rank order.
    for (size_t slot = 0; slot < count; ++slot) count_contact(slot, &stats_);
    sum_ranked_sides(0, kind_.size());
  }
  history_keys_.swap(next_history_keys_);
  history_.swap(next_history_);
  history_count_ = count;
  return false;  // the floes are corrected by finish_step
}

bool World::evaluate_contacts_on_threads(size_t candidates, bool with_correction) {
  // The bodies are cut into `tasks` consecutive ranges, and task k owns the candidates
  // whose first body is in its range k (a consecutive run of the sorted list). In a
  // first run (one per batch, so that an interruptible step asks its caller between
  // them) each task filters and evaluates a batch's share of its candidates into their
  // own slots and notes, per range, the slots of its contacts whose second body lies in
  // another range. In a second run task m sums the contacts of its range's bodies in
  // the pairs' order: first those noted for it by the tasks before it (their first
  // bodies are lower), then its own, slot by slot (with floe ranks, each body's in its
  // partners' rank order: sum_ranked_sides); and packs its histories (the next
  // step searches them) after the lower tasks'. So a body's force is summed only by
  // the task that owns it, in the one-thread loop's order (the same bits whatever the
  // number of threads or tasks), and it is not carried from core to core to be summed:
  // in a field numbered in spatial order the pairs across two ranges are few.
  const size_t threads = step_threads();
  // Each thread's range of bodies (thread_bounds) cut into up to four tasks (each
  // thread takes its own first), none of fewer than kMinTaskCandidates candidates on
  // average: handing out smaller ones would cost more than their contacts.
  constexpr size_t kMinTaskCandidates = 128;
  const size_t per_thread = std::clamp<size_t>(candidates / (kMinTaskCandidates * threads), 1, 4);
  const size_t tasks = threads * per_thread;
  task_bodies_.resize(tasks + 1);
  for (size_t k = 0; k <= tasks; ++k) task_bodies_[k] = thread_part_begin(per_thread, k);
  const size_t rounds = std::max<size_t>(1, (candidates + kInterruptPairs - 1) / kInterruptPairs);
  const std::span<const BodyPair> list = broad_phase_.candidates();
  task_candidates_.resize(tasks + 1);
  for (size_t k = 0; k < tasks; ++k) {
    task_candidates_[k] = static_cast<size_t>(
        std::lower_bound(list.begin(), list.end(), task_bodies_[k],
                         [](const BodyPair& p, size_t b) { return p.first < b; }) -
        list.begin());
  }
  task_candidates_[tasks] = candidates;
  task_cost_.assign(tasks, 0.0);
  task_runs_.assign(tasks * rounds, {0, 0});
  task_passed_over_.assign(tasks * rounds, 0);
  if (foreign_slots_.size() < tasks * tasks) foreign_slots_.resize(tasks * tasks);
  for (size_t k = 0; k < tasks * tasks; ++k) foreign_slots_[k].clear();

  BodyPair* const pairs = pairs_.data();
  uint32_t* const places = pair_places_.data();
  for (size_t r = 0; r < rounds; ++r) {
    if (r > 0 && keep_going_ != nullptr && !(*keep_going_)()) {
      abandoned_ = true;
      return false;
    }
    task_runner_->run(tasks, [&](size_t k) {
      const size_t begin = task_candidates_[k], end = task_candidates_[k + 1];
      if (ranked_ && r == 0)
        std::fill(contact_slot_.begin() + begin, contact_slot_.begin() + end, kNoContact);
      const size_t per_round = (end - begin + rounds - 1) / rounds;
      const size_t from = std::min(end, begin + r * per_round);
      const size_t to = std::min(end, from + per_round);
      const size_t kept = broad_phase_.filter(boxes_, from, to, pairs + from, places + from);
      uint64_t& passed = task_passed_over_[k * rounds + r];
      const size_t made = evaluate_pairs<false>(from, from + kept, from, &passed);
      task_runs_[k * rounds + r] = {from, made};
      // The cost in counts (a step reads no clock), weighted by what each costs, about
      // (measured in a dense pack): a candidate filtered 4 ns, one past the skip 40 ns,
      // a contact 400 ns.
      task_cost_[k] += static_cast<double>((to - from) + 10 * (kept - passed) + 100 * made);
      const size_t* const task_begin = task_bodies_.data();
      // With ranks the sums follow candidate_sides_ instead: no slots to note.
      for (size_t slot = from; !ranked_ && slot < from + made; ++slot) {
        const size_t j = contacts_[slot].j;  // unranked: the pair's second body
        if (j < task_bodies_[k + 1]) continue;
        const size_t owner = static_cast<size_t>(
            std::upper_bound(task_begin, task_begin + tasks + 1, j) - task_begin - 1);
        foreign_slots_[k * tasks + owner].push_back(static_cast<uint32_t>(slot));
      }
    });
  }

  // Where each task's histories go, and the records' runs in the pairs' order.
  size_t count = 0;
  task_first_history_.resize(tasks);
  for (size_t k = 0; k < tasks; ++k) {
    task_first_history_[k] = count;
    for (size_t r = 0; r < rounds; ++r) {
      const SlotRun& run = task_runs_[k * rounds + r];
      pairs_passed_over_ += task_passed_over_[k * rounds + r];
      if (run.count == 0) continue;
      contact_runs_.push_back(run);
      count += run.count;
    }
  }
  // The last step's histories were read in the first run only: the packed ones go there.
  if (history_.size() < count) {
    history_.resize(count);
    history_keys_.resize(count);
  }
  task_stats_.assign(tasks, {});
  const bool claim_lines = claims_lines();
  task_runner_->run(tasks, [&](size_t m) {
    // With ranks, each body's sides are summed in its partners' rank order at the end
    // instead (sum_ranked_sides).
    const size_t lo = task_bodies_[m], end = task_bodies_[m + 1];
    for (size_t k = 0; k < m; ++k) {
      for (const uint32_t slot : foreign_slots_[k * tasks + m]) add_to_second_body(slot);
    }
    StepStats& stats = task_stats_[m];
    size_t packed = task_first_history_[m];
    for (size_t r = 0; r < rounds; ++r) {
      const SlotRun& run = task_runs_[m * rounds + r];
      for (size_t slot = run.first; slot < run.first + run.count; ++slot, ++packed) {
        if (!ranked_) {
          add_to_first_body(slot);
          if (contacts_[slot].j < end) add_to_second_body(slot);
        }
        count_contact(slot, &stats);
        history_[packed] = next_history_[slot];
        history_keys_[packed] = next_history_keys_[slot];
      }
    }
    if (ranked_) sum_ranked_sides(lo, end);
    // The task's floes have their contact sums now (no other task adds to them): in a
    // step, their water force and correction follow here, while their lines are in this
    // core's cache, instead of in a pass of finish_step's after one more hand-over.
    if (with_correction) correct_floes(lo, end, claim_lines);
  });
  for (const StepStats& s : task_stats_) {
    stats_.contacts += s.contacts;
    stats_.invalid_contacts += s.invalid_contacts;
    stats_.capped_contacts += s.capped_contacts;
    stats_.max_pressure_pa = std::max(stats_.max_pressure_pa, s.max_pressure_pa);
  }
  contact_count_ = count;
  history_count_ = count;
  // The body passes cost the same for every body: about 60 ns a body-step for the two,
  // 15 in the units above.
  for (size_t k = 0; k < tasks; ++k) {
    task_cost_[k] += 15.0 * static_cast<double>(task_bodies_[k + 1] - task_bodies_[k]);
  }
  balance_threads(task_bodies_, task_cost_);
  return with_correction;
}

void World::carry_pair_memories() {
  // The candidate lists before and after a rebuild are both sorted by pair: one merge
  // finds each new candidate's old place, if it had one. A memory is about its pair and
  // bodies alone (the separating-line byte is only a line to try first; the limit is
  // the travel the two bodies may reach, which goes on being summed whatever the broad
  // phase does), so it holds across a rebuild; not across a change of the bodies
  // (remove_floes renumbers them, add_body adds one), after which every memory starts
  // at 0.
  const std::span<const BodyPair> now = broad_phase_.candidates();
  next_separating_edge_.assign(now.size(), 0);
  next_apart_.assign(now.size(), {});
  if (memory_bodies_ == kind_.size()) {
    size_t o = 0;
    const size_t old_count = memory_pairs_.size();
    for (size_t k = 0; k < now.size(); ++k) {
      const uint64_t key = pair_key(now[k]);
      while (o < old_count && pair_key(memory_pairs_[o]) < key) ++o;
      if (o < old_count && pair_key(memory_pairs_[o]) == key) {
        next_separating_edge_[k] = separating_edge_[o];
        next_apart_[k] = apart_[o];
      }
    }
  }
  separating_edge_.swap(next_separating_edge_);
  apart_.swap(next_apart_);
  memory_pairs_.assign(now.begin(), now.end());
  memory_bodies_ = kind_.size();
}

std::span<const ContactRecord> World::contacts() const {
  if (contact_runs_.size() <= 1 && !ranked_) {
    return {contacts_.data() + (contact_runs_.empty() ? 0 : contact_runs_[0].first),
            contact_count_};
  }
  if (!contacts_gathered_) {
    gathered_contacts_.clear();
    for (const SlotRun& run : contact_runs_) {
      gathered_contacts_.insert(gathered_contacts_.end(), contacts_.begin() + run.first,
                                contacts_.begin() + run.first + run.count);
    }
    if (ranked_) {
      // In the order of the world built in rank order (by its pairs: the records' i and
      // j are already that world's first and second).
      std::sort(gathered_contacts_.begin(), gathered_contacts_.end(),
                [this](const ContactRecord& a, const ContactRecord& b) {
                  return rank_[a.i] != rank_[b.i] ? rank_[a.i] < rank_[b.i]
                                                  : rank_[a.j] < rank_[b.j];
                });
    }
    contacts_gathered_ = true;
  }
  return gathered_contacts_;
}

ContactBody World::contact_side(BodyId b, double inv_dt) const {
  ContactBody side = contact_bodies_[b];
  side.centroid = {gx_[b].r[0], gy_[b].r[0]};
  side.velocity = {gx_[b].r[1] * inv_dt, gy_[b].r[1] * inv_dt};
  side.yaw_rate = gyaw_[b].r[1] * inv_dt;
  return side;
}

template <bool kAccumulate>
size_t World::evaluate_pairs(size_t begin, size_t end, size_t first_slot, uint64_t* passed_over) {
  const ContactParams& cp = params_.contact;
  const uint64_t* const old_keys = history_keys_.data();
  const size_t old_count = history_count_;
  // The old history is sorted by key, as the pairs are: find this range's start once,
  // then walk along with the pairs.
  size_t h = begin < end ? static_cast<size_t>(std::lower_bound(old_keys, old_keys + old_count,
                                                                pair_key(pairs_[begin])) -
                                               old_keys)
                         : old_count;
  // Two passes. The first drops the pairs the skip passes over, keeping the others in
  // order in the same slots (pairs_, pair_places_ from `begin`): a pair's memory is
  // changed only by its own evaluation, and the travels not at all during the contacts,
  // so the test gives the same answer in a pass of its own. The second evaluates the
  // rest. Each pass also asks for what it will read 32 pairs ahead (a hint: the
  // second bodies of a large field are anywhere in memory, and a pass that waited on
  // each in turn, after a branch that is hard to predict, is bound by memory latency;
  // 16 ahead did about as well, the broad phase's 48 better than 24).
  constexpr size_t kPrefetchAhead = 32;
  const double inv_dt = 1.0 / dt_;
  size_t live_end = begin;
  for (size_t p = begin; p < end; ++p) {
    if (p + kPrefetchAhead < end) __builtin_prefetch(&travel_[pairs_[p + kPrefetchAhead].second]);
    const BodyPair pair = pairs_[p];
    const uint32_t place = pair_places_[p];
    // Proven apart at an earlier step with a slack the bodies have not moved through
    // since: a call would find it apart by its remembered line and change nothing (see
    // travel_bound). Most neighbours of a dense pack are passed over here.
    const ApartMemory& apart = apart_[place];
    pairs_[live_end] = pair;
    pair_places_[live_end] = place;
    live_end += travel_bound(pair.first, pair.second, apart.lever_m) < apart.limit_m ? 0 : 1;
  }
  const uint64_t passed = (end - begin) - (live_end - begin);
  size_t count = first_slot;
  for (size_t p = begin; p < live_end; ++p) {
    if (p + kPrefetchAhead < live_end) {
      const BodyPair ahead = pairs_[p + kPrefetchAhead];
      __builtin_prefetch(&frames_[ahead.first].origin);
      __builtin_prefetch(&frames_[ahead.first].radius);
      __builtin_prefetch(&frames_[ahead.second].origin);
      __builtin_prefetch(&frames_[ahead.second].radius);
    }
    const BodyPair& pair = pairs_[p];
    BodyId i = pair.first, j = pair.second;
    ApartMemory& apart = apart_[pair_places_[p]];
    // Boxes overlap but the bounding circles do not: no contact, and no clipping. In a
    // dense pack this rejects a good part of the candidates for one distance test.
    // Both from the bodies' frames, whose origins are their centroids (body_centroid)
    // and which hold their radii.
    const Vec2 ci = body_centroid(i), cj = body_centroid(j);
    const double reach = frames_[i].radius + frames_[j].radius;
    if (kind_[i] != BodyKind::kWall && norm_squared(cj - ci) > reach * reach) continue;
    // With ranks, the pair as the world built in rank order has it (the first body the
    // lower rank: a large body still, when there is one). Everything below but the
    // history's key (this world's pair) follows the order: the clipper and the law
    // take the bodies in it, and the separating line remembered is of the second one.
    if (ranked_ && rank_[i] > rank_[j]) std::swap(i, j);

    const uint64_t key = pair_key(pair);
    while (h < old_count && old_keys[h] < key) ++h;
    const ContactHistory* const old = h < old_count && old_keys[h] == key ? &history_[h] : nullptr;
    // evaluate_contact in its halves: most candidates that get this far do not touch,
    // and for them nothing more is computed or written (no pair constants, no history
    // copy, no zeroed result). A stored history always has area_prev > 0.
    // The slack is measured only for the skip (with it off, nothing of it is computed).
    SeparationSlack slack;
    const Overlap o = contact_overlap(
        framed_polygons_[i], framed_polygons_[j], old != nullptr && old->area_prev > 0.0,
        &separating_edge_[pair_places_[p]], skip_pairs_apart_ ? &slack : nullptr);
    apart.limit_m = 0.0;
    if (slack.slack_m > 0.0) {
      constexpr double k = kTravelRounding;
      apart.lever_m = slack.lever_m;
      apart.limit_m =
          (travel_bound(i, j, slack.lever_m) + (slack.slack_m * (1.0 - k) - slack.lever_m * k)) *
          (1.0 - k);
    }
    if (!(o.area > 0.0)) continue;

    // Pair constants: i < j and large bodies come first, so a floe is always j
    // unless both are floes.
    PairConstants pc;
    if (kind_[i] == BodyKind::kFloe) {
      pc = {std::min(thickness_[i], thickness_[j]), mass_[i] * mass_[j] / (mass_[i] + mass_[j]),
            cp.friction_ice_ice};
    } else if (kind_[i] == BodyKind::kStructure) {
      const bool free = motion_[i] == Motion::kFree;
      pc = {thickness_[i] > 0.0 ? thickness_[i] : thickness_[j],
            free ? mass_[i] * mass_[j] / (mass_[i] + mass_[j]) : mass_[j],
            cp.friction_ice_structure};
    } else {
      pc = {thickness_[j], mass_[j], cp.friction_ice_wall};
    }
    const ContactBody bi = contact_side(i, inv_dt), bj = contact_side(j, inv_dt);
    ContactHistory* const history = &next_history_[count];
    *history = old != nullptr ? *old : ContactHistory{};
    // Constructed in place: the result is written straight into the record.
    ::new (&contacts_[count]) ContactRecord{i, j, contact_law(bi, bj, o, pc, law_, dt_, history)};
    if (ranked_) contact_slot_[pair_places_[p]] = static_cast<uint32_t>(count);
    next_history_keys_[count] = key;
    if constexpr (kAccumulate) accumulate_contact(count);
    ++count;
  }
  *passed_over = passed;
  return count - first_slot;
}

void World::count_contact(size_t slot, StepStats* stats) const {
  const ContactResult& r = contacts_[slot].result;
  ++stats->contacts;
  stats->invalid_contacts += r.valid ? 0 : 1;
  stats->capped_contacts += r.pressure_capped ? 1 : 0;
  stats->max_pressure_pa = std::max(stats->max_pressure_pa, r.pressure_pa);
}

void World::add_to_first_body(size_t slot) {
  const ContactRecord& record = contacts_[slot];
  const BodyId i = record.i;
  const Vec2 f = record.result.force_on_j;
  const double mi = -cross(record.result.point - body_centroid(i), f);
  force_[i] -= f;
  moment_[i] += mi;
  if (is_large_[i]) {
    contact_force_[i] -= f;
    contact_moment_[i] += mi;
  }
}

void World::add_to_second_body(size_t slot) {
  const ContactRecord& record = contacts_[slot];
  const BodyId j = record.j;
  const Vec2 f = record.result.force_on_j;
  force_[j] += f;
  moment_[j] += cross(record.result.point - body_centroid(j), f);
}

void World::rank_candidate_sides() {
  const std::span<const BodyPair> list = broad_phase_.candidates();
  const size_t bodies = kind_.size();
  // Counted by body (side_start_[b] the end of b's block after the sums), placed by body
  // from each block's end down (which leaves side_start_[b] its start), then each body's
  // few sides sorted by partner rank.
  side_start_.assign(bodies + 1, 0);
  for (const BodyPair& p : list) {
    ++side_start_[p.first];
    ++side_start_[p.second];
  }
  for (size_t b = 1; b <= bodies; ++b) side_start_[b] += side_start_[b - 1];
  candidate_sides_.resize(2 * list.size());
  for (size_t k = 0; k < list.size(); ++k) {
    const BodyPair& p = list[k];
    const uint32_t first_is_i = rank_[p.first] < rank_[p.second] ? 1 : 0;
    candidate_sides_[--side_start_[p.first]] = static_cast<uint32_t>(2 * k) + first_is_i;
    candidate_sides_[--side_start_[p.second]] = static_cast<uint32_t>(2 * k) + (1 - first_is_i);
  }
  const auto partner_rank = [this, list](uint32_t side) {
    const BodyPair& p = list[side >> 1];
    // The record's i is the lower rank: side & 1 says whether this side's body is it.
    const uint32_t a = rank_[p.first], b = rank_[p.second];
    return (side & 1) != 0 ? std::max(a, b) : std::min(a, b);
  };
  for (size_t b = 0; b < bodies; ++b) {
    uint32_t* const first = candidate_sides_.data() + side_start_[b];
    uint32_t* const last = candidate_sides_.data() + side_start_[b + 1];
    std::sort(first, last,
              [&](uint32_t x, uint32_t y) { return partner_rank(x) < partner_rank(y); });
  }
}

void World::sum_ranked_sides(size_t lo, size_t hi) {
  const uint32_t* const slots = contact_slot_.data();
  for (size_t e = side_start_[lo]; e < side_start_[hi]; ++e) {
    const uint32_t side = candidate_sides_[e];
    const uint32_t slot = slots[side >> 1];
    if (slot == kNoContact) continue;
    if ((side & 1) != 0) {
      add_to_first_body(slot);
    } else {
      add_to_second_body(slot);
    }
  }
}

void World::accumulate_contact(size_t slot) {
  count_contact(slot, &stats_);
  add_to_first_body(slot);
  add_to_second_body(slot);
}

[[gnu::always_inline]] inline void World::add_water_force(size_t b, double inv_dt) {
  if (motion_[b] != Motion::kFree) return;
  if (linear_drag_[b] != 0.0) {
    const Vec2 u = params_.water.current_m_s - Vec2{gx_[b].r[1] * inv_dt, gy_[b].r[1] * inv_dt};
    force_[b] += linear_drag_[b] * norm(u) * u;
  }
  if (spin_drag_[b] != 0.0) {
    const double w = gyaw_[b].r[1] * inv_dt;
    moment_[b] -= spin_drag_[b] * std::abs(w) * w;
  }
}

void World::compute_external_loads() {
  const double inv_dt = 1.0 / dt_;
  for (size_t b = 0; b < first_floe_; ++b) {
    external_force_[b] = {};
    external_moment_[b] = 0.0;
    if (external_[b] == nullptr) continue;
    const Pose p{{gx_[b].r[0], gy_[b].r[0]}, gyaw_[b].r[0]};
    const Twist t{{gx_[b].r[1] * inv_dt, gy_[b].r[1] * inv_dt}, gyaw_[b].r[1] * inv_dt};
    const Wrench w = external_[b]->evaluate(time_ + dt_, p, t);
    external_force_[b] = w.force;
    external_moment_[b] = w.moment;
    force_[b] += w.force;
    moment_[b] += w.moment;
  }
}

[[gnu::always_inline]] inline void World::correct_body(size_t b) {
  if (motion_[b] != Motion::kFree) return;
  correct_pair(gx_[b], gy_[b], force_[b].x * inv_mass_[b], force_[b].y * inv_mass_[b], dt_);
  gyaw_[b].correct(moment_[b] * inv_inertia_[b], dt_);
}

void World::finish_step(bool floes_corrected) {
  // A body's force is its contact sum, then the water's, then (structures) the
  // external load's, added in that order as in evaluate_forces(); the structures come
  // first, on this thread (the external loads are the caller's objects), and the floes,
  // which have no external load, then get their water force and correction in one pass
  // (on threads already done with their sums: the order of two bodies' steps is not in
  // either's bits).
  const double inv_dt = 1.0 / dt_;
  for (size_t b = 0; b < first_floe_; ++b) add_water_force(b, inv_dt);
  compute_external_loads();
  for (size_t b = 0; b < first_floe_; ++b) correct_body(b);
  // On threads the Gear values' lines are asked for ahead, as in start_evaluation: the
  // contacts on the other thread read those of the bodies they touch. (The contacts on
  // threads may have done the floes already: evaluate_contacts_on_threads.)
  if (floes_corrected) return;
  const bool claim_lines = claims_lines();
  for_body_chunks(
      [this, claim_lines](size_t from, size_t to) { correct_floes(from, to, claim_lines); });
}

void World::correct_floes(size_t from, size_t to, bool claim_lines) {
  const double inv_dt = 1.0 / dt_;
  // In blocks: a block's water forces, then its corrections. Each correction waits on
  // its force's square root; with a body's whole step after it in the loop, that wait
  // held up the next bodies too (a fifth of this pass's samples). A body's operations
  // and their order are the same either way.
  constexpr size_t kBlock = 16;
  for (size_t first = std::max(from, first_floe_); first < to; first += kBlock) {
    const size_t last = std::min(first + kBlock, to);
    // The lines are asked for in the first loop, which is the first to touch them.
    for (size_t b = first; b < last; ++b) {
      if (claim_lines && b + kClaimAhead < to) claim_gear_lines(b + kClaimAhead);
      add_water_force(b, inv_dt);
    }
    for (size_t b = first; b < last; ++b) correct_body(b);
  }
}

void World::evaluate_forces() {
  compute_contact_forces();
  if (abandoned_) return;
  const double inv_dt = 1.0 / dt_;
  for (size_t b = 0; b < kind_.size(); ++b) add_water_force(b, inv_dt);
  compute_external_loads();
}

// Gear's values start with zero acceleration; the first corrector would then spread
// the whole initial acceleration over c_k and lose most of the first step's velocity
// change. Evaluating the forces at the initial state and setting r[2] from them (as
// Allen & Tildesley advise) removes that start-up error.
void World::prime() {
  start_evaluation(false);
  time_ -= dt_;  // external loads see the current time, not the next step's
  evaluate_forces();
  time_ += dt_;
  for (size_t b = 0; b < kind_.size(); ++b) {
    if (motion_[b] != Motion::kFree) continue;
    gx_[b].r[2] = 0.5 * dt_ * dt_ * force_[b].x * inv_mass_[b];
    gy_[b].r[2] = 0.5 * dt_ * dt_ * force_[b].y * inv_mass_[b];
    gyaw_[b].r[2] = 0.5 * dt_ * dt_ * moment_[b] * inv_inertia_[b];
  }
  needs_prime_ = false;
}

// The plain forms cannot be interrupted, so a world they see was never abandoned by
// them; stepping one abandoned by an interruptible call is a caller's bug.
void World::prepare() {
  assert(!abandoned_);
  prepare(KeepGoing{});
}

void World::step() {
  assert(!abandoned_);
  step(KeepGoing{});
}

bool World::prepare(const KeepGoing& keep_going) {
  assert(dt_ > 0.0);
  if (abandoned_) return false;
  keep_going_ = keep_going ? &keep_going : nullptr;
  if (needs_prime_) prime();
  keep_going_ = nullptr;
  return !abandoned_;
}

bool World::step(const KeepGoing& keep_going) {
  assert(dt_ > 0.0);
  if (abandoned_) return false;
  keep_going_ = keep_going ? &keep_going : nullptr;
  if (needs_prime_) prime();
  bool floes_corrected = false;
  if (!abandoned_) {
    start_evaluation(true);
    floes_corrected = compute_contact_forces(/*with_correction=*/true);
  }
  keep_going_ = nullptr;
  if (abandoned_) return false;
  finish_step(floes_corrected);
  time_ += dt_;
  ++steps_;
  return true;
}

}  // namespace icedem
