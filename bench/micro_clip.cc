// Micro-benchmarks of intersect_convex, the contact kernel's hot path.
//
// Each benchmark cycles through a fixed set of pre-generated pairs (different shapes,
// rotations and approach directions) so that the branch predictor cannot learn one
// case. Typical contacts are slight: the penetration is ~1% of the floe size.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/clip.h"
#include "core/polygon.h"
#include "core/random.h"

namespace icedem {
namespace {

constexpr int kPairs = 256;  // power of two: the index wraps with a mask

struct Pair {
  std::vector<Vec2> a;
  std::vector<Vec2> b;
};

// A floe: an irregular convex n-gon of mean radius `r`, vertices at jittered angles.
std::vector<Vec2> floe(Rng& rng, Vec2 center, double r, int n) {
  std::vector<Vec2> p;
  const double step = 2.0 * std::numbers::pi / n;
  const double phase = rng.uniform(0.0, step);
  for (int k = 0; k < n; ++k) {
    const double t = phase + step * (k + rng.uniform(-0.25, 0.25));
    p.push_back(center + Vec2{r * std::cos(t), r * std::sin(t)});
  }
  return p;
}

Vec2 direction(double t) {
  return {std::cos(t), std::sin(t)};
}

// Pairs whose centres are `gap` apart along a random direction, gap chosen so that
// the polygons overlap by `penetration` (a fraction of the radius, roughly).
std::vector<Pair> floe_pairs(double penetration) {
  Rng rng(1);
  std::vector<Pair> pairs;
  const Vec2 origin{4.0e3, -2.5e3};  // a typical distance from the domain origin
  while (static_cast<int>(pairs.size()) < kPairs) {
    const double r = rng.uniform(3.0, 8.0);
    const Vec2 d = direction(rng.uniform(0.0, 2.0 * std::numbers::pi));
    Pair p{floe(rng, origin, r, 8), floe(rng, origin + d * (2.0 * r * (1.0 - penetration)), r, 8)};
    if (validate_convex_polygon(p.a).ok() && validate_convex_polygon(p.b).ok() &&
        intersect_convex(p.a, p.b).area > 0.0) {
      pairs.push_back(std::move(p));
    }
  }
  return pairs;
}

std::vector<Pair> structure_pairs() {
  Rng rng(2);
  std::vector<Pair> pairs;
  const Vec2 center{1.0e3, 1.0e3};
  const double radius = 30.0;  // a 60 m circular structure as a 64-gon
  const std::vector<Vec2> structure = circle_polygon(center, 2.0 * radius, 64);
  while (static_cast<int>(pairs.size()) < kPairs) {
    const double r = rng.uniform(3.0, 8.0);
    const Vec2 d = direction(rng.uniform(0.0, 2.0 * std::numbers::pi));
    Pair p{floe(rng, center + d * (radius + 0.98 * r), r, 8), structure};
    if (validate_convex_polygon(p.a).ok() && intersect_convex(p.a, p.b).area > 0.0) {
      pairs.push_back(std::move(p));
    }
  }
  return pairs;
}

void run(benchmark::State& state, const std::vector<Pair>& pairs, bool swap) {
  int i = 0;
  for (auto _ : state) {
    const Pair& p = pairs[static_cast<std::size_t>(i)];
    const Overlap o = swap ? intersect_convex(p.b, p.a) : intersect_convex(p.a, p.b);
    benchmark::DoNotOptimize(o);
    i = (i + 1) & (kPairs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// A polygon as the engine holds it: bounding box and body frame (clip.h), so that the
// clipper can take its fast path.
struct Framed {
  std::vector<Vec2> local;
  std::vector<double> nx, ny, offset, inverse_length;  // one element of padding each
  Aabb box;
  PolygonFrame frame;
};

Framed framed(const std::vector<Vec2>& outline) {
  Framed f;
  const Vec2 c = polygon_centroid(outline);
  for (const Vec2 v : outline) {
    f.local.push_back(v - c);
    f.frame.radius = std::max(f.frame.radius, norm(v - c));
  }
  for (auto* v : {&f.nx, &f.ny, &f.offset, &f.inverse_length}) v->resize(outline.size() + 1);
  f.frame.max_inverse_length = polygon_frame_edges(f.local, f.nx.data(), f.ny.data(),
                                                   f.offset.data(), f.inverse_length.data());
  f.frame.origin = c;
  f.frame.normal_x = f.nx.data();
  f.frame.normal_y = f.ny.data();
  f.frame.offset = f.offset.data();
  f.frame.inverse_length = f.inverse_length.data();
  f.box = polygon_bounds(outline);
  return f;
}

void run_framed(benchmark::State& state, const std::vector<Pair>& pairs) {
  std::vector<std::pair<Framed, Framed>> framed_pairs;
  for (const Pair& p : pairs) framed_pairs.emplace_back(framed(p.a), framed(p.b));
  int i = 0;
  for (auto _ : state) {
    const Pair& p = pairs[static_cast<std::size_t>(i)];
    const auto& [fa, fb] = framed_pairs[static_cast<std::size_t>(i)];
    const Overlap o = intersect_convex(p.a, p.b, fa.box, fb.box, fa.frame, fb.frame);
    benchmark::DoNotOptimize(o);
    i = (i + 1) & (kPairs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// Pairs of 8-gon floes whose boxes overlap but which do not touch: broad-phase candidates
// that are not contacts. The second floe's centre lies `distance_of(rng)` radii from the
// first's, at the angle `angle_of(rng)`; a draw whose floes touch or whose boxes miss is
// dropped.
std::vector<Pair> apart_pairs(uint64_t seed, double (*angle_of)(Rng&),
                              double (*distance_of)(Rng&)) {
  Rng rng(seed);
  std::vector<Pair> out;
  const Vec2 origin{4.0e3, -2.5e3};
  while (static_cast<int>(out.size()) < kPairs) {
    const double r = rng.uniform(3.0, 8.0);
    const Vec2 d = direction(angle_of(rng));
    std::vector<Vec2> a = floe(rng, origin, r, 8);
    const double centres_m = distance_of(rng) * r;
    Pair p{std::move(a), floe(rng, origin + d * centres_m, r, 8)};
    if (polygon_bounds(p.a).overlaps(polygon_bounds(p.b)) &&
        intersect_convex(p.a, p.b).area == 0.0) {
      out.push_back(std::move(p));
    }
  }
  return out;
}

// Along a diagonal the boxes of two round floes overlap while the floes miss.
std::vector<Pair> miss_pairs() {
  return apart_pairs(
      3, [](Rng& rng) { return std::numbers::pi / 4.0 + rng.uniform(-0.1, 0.1); },
      [](Rng&) { return 2.3; });
}

// Neighbours in a dense pack: the floes' bounding circles overlap (the engine's circle
// test passes them on) but the floes are a little apart. At 90% cover most candidate
// pairs are like this; with frames the separating-line shortcut answers them.
std::vector<Pair> near_miss_pairs() {
  return apart_pairs(
      15, [](Rng& rng) { return rng.uniform(0.0, 2.0 * std::numbers::pi); },
      [](Rng& rng) { return rng.uniform(1.6, 2.0); });
}

// How a benchmark clips its pairs: a by b, b by a, or a by b with the boxes and frames the
// engine holds (its fast paths).
enum class Clip { kFirstBySecond, kSecondByFirst, kFramed };

struct Case {
  const char* name;
  std::vector<Pair> (*make_pairs)();
  Clip clip;
};

const Case kCases[] = {
    // Two 8-gon floes in slight contact (the common case in a pack).
    {"BM_Clip_Floe8_Floe8_Slight", [] { return floe_pairs(0.01); }, Clip::kFirstBySecond},
    // The same pairs as the engine clips them: with boxes and frames.
    {"BM_Clip_Floe8_Floe8_Slight_Framed", [] { return floe_pairs(0.01); }, Clip::kFramed},
    // Two 8-gon floes overlapping deeply (a ridging event; rare).
    {"BM_Clip_Floe8_Floe8_Deep", [] { return floe_pairs(0.5); }, Clip::kFirstBySecond},
    // A floe against a 64-gon structure, floe first (the floe is clipped by 64 lines).
    {"BM_Clip_Floe8_Structure64", structure_pairs, Clip::kFirstBySecond},
    // The same pairs as the engine clips them: with boxes and frames.
    {"BM_Clip_Floe8_Structure64_Framed", structure_pairs, Clip::kFramed},
    // The same pairs, structure first (the 64-gon is clipped by 8 lines).
    {"BM_Clip_Structure64_Floe8", structure_pairs, Clip::kSecondByFirst},
    // Boxes overlap but the floes do not touch: a broad-phase candidate that is not a contact.
    {"BM_Clip_Floe8_Floe8_Miss", miss_pairs, Clip::kFirstBySecond},
    // Neighbours a little apart in a dense pack, plain and with frames.
    {"BM_Clip_Floe8_Floe8_NearMiss", near_miss_pairs, Clip::kFirstBySecond},
    {"BM_Clip_Floe8_Floe8_NearMiss_Framed", near_miss_pairs, Clip::kFramed},
};

// Each case under its name, in the table's order; its pairs are made on its first run,
// before the timed loop, and kept for the repetitions.
[[maybe_unused]] const bool kRegistered = [] {
  for (const Case& c : kCases) {
    benchmark::RegisterBenchmark(c.name,
                                 [c, pairs = std::vector<Pair>()](benchmark::State& state) mutable {
                                   if (pairs.empty()) pairs = c.make_pairs();
                                   if (c.clip == Clip::kFramed) {
                                     run_framed(state, pairs);
                                   } else {
                                     run(state, pairs, c.clip == Clip::kSecondByFirst);
                                   }
                                 });
  }
  return true;
}();

}  // namespace
}  // namespace icedem
