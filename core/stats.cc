#include "core/stats.h"

#include <algorithm>
#include <cmath>

namespace icedem {

LoadStatistics SampleStats::summarize() const {
  LoadStatistics s;
  if (samples_.empty()) return s;
  std::vector<double> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  const double n = static_cast<double>(sorted.size());
  double sum = 0.0;
  for (double v : sorted) sum += v;
  s.mean = sum / n;
  double var = 0.0;
  for (double v : sorted) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / n);
  s.max = sorted.back();
  auto pct = [&](double q) {
    const double pos = q * (n - 1.0);
    const auto lo = static_cast<size_t>(std::floor(pos));
    const size_t hi = std::min(lo + 1, sorted.size() - 1);
    return sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - static_cast<double>(lo));
  };
  s.p50 = pct(0.5);
  s.p90 = pct(0.9);
  s.p99 = pct(0.99);
  return s;
}

}  // namespace icedem
