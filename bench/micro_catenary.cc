// Micro-benchmarks of the elastic catenary solve (core/catenary.h): one Newton solve
// of the two profile equations, and the tabulation of a whole tension-offset curve
// (the moored run's set-up), on the Kulluk line of docs/model.md §6.3.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/catenary.h"

namespace icedem {
namespace {

// Spans from just above the slack limit to the taut range, cycled so that the
// solver sees grounded, suspended and taut lines in turn.
std::vector<double> spans(const CatenaryLine& line) {
  const double lo = catenary_slack_span(line) + 0.5;
  const double hi = 660.0;  // beyond the unstretched length: a taut, fully suspended line
  std::vector<double> out;
  for (int k = 0; k < 256; ++k) out.push_back(lo + (hi - lo) * k / 255.0);
  return out;
}

void BM_SolveCatenary(benchmark::State& state) {
  const CatenaryLine line;  // Kulluk defaults
  const std::vector<double> x = spans(line);
  size_t k = 0;
  for (auto _ : state) {
    Result<CatenaryState> s = solve_catenary(line, x[k++ & 255]);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SolveCatenary);

void BM_CatenaryCurve(benchmark::State& state) {
  const CatenaryLine line;
  for (auto _ : state) {
    Result<CatenaryCurve> c = catenary_curve(line, 2.0e6);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_CatenaryCurve);

}  // namespace
}  // namespace icedem
