// Broad phase on floe fields at 50% areal coverage (box area / domain area).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/broadphase.h"
#include "core/random.h"

namespace icedem {
namespace {

struct Field {
  std::vector<Aabb> boxes;
  std::vector<uint8_t> is_large;
};

// `n` floe boxes with sides uniform in 20..80 m, centres uniform in a domain of the
// 1560 x 1180 m aspect ratio sized so that the boxes cover half of it; optionally the
// 70 m structure and four edge walls as large bodies.
Field floe_field(int n, bool with_structure) {
  Rng rng(20240601u + static_cast<uint64_t>(n));
  std::vector<Vec2> sizes(static_cast<std::size_t>(n));
  double area = 0.0;
  for (Vec2& s : sizes) {
    s = {rng.uniform(20.0, 80.0), rng.uniform(20.0, 80.0)};
    area += s.x * s.y;
  }
  const double aspect = 1560.0 / 1180.0;
  const double height = std::sqrt(2.0 * area / aspect);
  const double width = aspect * height;
  Field f;
  for (const Vec2& s : sizes) {
    const Vec2 c{rng.uniform(0.0, width), rng.uniform(0.0, height)};
    f.boxes.push_back({{c.x - 0.5 * s.x, c.y - 0.5 * s.y}, {c.x + 0.5 * s.x, c.y + 0.5 * s.y}});
    f.is_large.push_back(0);
  }
  if (with_structure) {
    const Vec2 c{0.5 * width, 0.5 * height};
    f.boxes.push_back({{c.x - 35.0, c.y - 35.0}, {c.x + 35.0, c.y + 35.0}});
    f.boxes.push_back({{0.0, -10.0}, {width, 0.0}});
    f.boxes.push_back({{0.0, height}, {width, height + 10.0}});
    f.boxes.push_back({{-10.0, 0.0}, {0.0, height}});
    f.boxes.push_back({{width, 0.0}, {width + 10.0, height}});
    f.is_large.insert(f.is_large.end(), 5, 1);
  }
  return f;
}

void run(benchmark::State& state, bool with_structure) {
  const Field f = floe_field(static_cast<int>(state.range(0)), with_structure);
  BroadPhase bp;
  std::vector<BodyPair> pairs;
  for (auto _ : state) {
    bp.find_pairs(f.boxes, f.is_large, &pairs);
    benchmark::DoNotOptimize(pairs.data());
    benchmark::ClobberMemory();
  }
  state.counters["pairs"] = static_cast<double>(pairs.size());
  state.counters["box_tests"] = static_cast<double>(bp.last_box_tests());
  state.counters["bodies/s"] = benchmark::Counter(static_cast<double>(f.boxes.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

void BM_BroadPhaseFloes(benchmark::State& state) {
  run(state, false);
}
void BM_BroadPhaseFloesStructureWalls(benchmark::State& state) {
  run(state, true);
}

void BM_BroadPhaseBruteForce(benchmark::State& state) {
  const Field f = floe_field(static_cast<int>(state.range(0)), false);
  for (auto _ : state) {
    std::vector<BodyPair> pairs = find_pairs_brute_force(f.boxes, f.is_large);
    benchmark::DoNotOptimize(pairs.data());
  }
}

BENCHMARK(BM_BroadPhaseFloes)->Arg(600)->Arg(10000);
BENCHMARK(BM_BroadPhaseFloesStructureWalls)->Arg(600)->Arg(10000);
BENCHMARK(BM_BroadPhaseBruteForce)->Arg(600);

}  // namespace
}  // namespace icedem
