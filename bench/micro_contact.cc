// One evaluation of the contact law (overlap, normal, forces, history) for the two
// contacts that dominate a run: floe against floe, floe against a 64-gon structure.
#include <benchmark/benchmark.h>

#include "core/contact.h"
#include "core/polygon.h"

namespace icedem {
namespace {

// evaluate_contact() of bi and bj again and again, the history reset each time so that
// every call does the same work.
void run_contact(benchmark::State& state, const ContactBody& bi, const ContactBody& bj,
                 const PairConstants& pair) {
  const ContactLaw params{ContactParams{}};
  ContactHistory history;
  for (auto _ : state) {
    history.area_prev = 1.0;
    benchmark::DoNotOptimize(evaluate_contact(bi, bj, pair, params, 0.2, &history));
  }
}

void BM_ContactFloeFloe(benchmark::State& state) {
  const auto a = regular_polygon({0.0, 0.0}, 25.0, 8, 0.1);
  const auto b = regular_polygon({48.0, 3.0}, 25.0, 8, 0.3);
  const ContactBody bi{a, {0.0, 0.0}, {0.5, 0.0}, 0.01, polygon_area(a), false};
  const ContactBody bj{b, {48.0, 3.0}, {0.3, 0.05}, -0.01, polygon_area(b), false};
  run_contact(state, bi, bj, PairConstants{1.0, 1.0e6, 0.3});
}
BENCHMARK(BM_ContactFloeFloe);

void BM_ContactFloeStructure(benchmark::State& state) {
  const auto s = circle_polygon({0.0, 0.0}, 70.0, 64);
  const auto f = regular_polygon({58.0, 4.0}, 25.0, 8, 0.2);
  const ContactBody bi{s, {0.0, 0.0}, {0.0, 0.0}, 0.0, polygon_area(s), false};
  const ContactBody bj{f, {58.0, 4.0}, {-0.5, 0.0}, 0.0, polygon_area(f), false};
  run_contact(state, bi, bj, PairConstants{1.0, 1.0e6, 0.05});
}
BENCHMARK(BM_ContactFloeStructure);

}  // namespace
}  // namespace icedem
