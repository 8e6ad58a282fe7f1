// SampleStats: statistics of a quantity over every time step of a run (the summary's
// max, mean, std and percentiles are over every step, not over the decimated series).
//
// Keeps every sample (8 bytes a step: 30,000 steps are 240 kB) so that percentiles are
// exact. Thread safety: one writer.
#pragma once

#include <cstddef>
#include <vector>

namespace icedem {

struct LoadStatistics {
  double max = 0.0, mean = 0.0, std = 0.0, p50 = 0.0, p90 = 0.0, p99 = 0.0;
};

class SampleStats {
 public:
  void add(double v) { samples_.push_back(v); }
  size_t count() const { return samples_.size(); }
  // Percentiles by linear interpolation between order statistics (type 7); the
  // standard deviation is the population one. All zero when empty.
  LoadStatistics summarize() const;

 private:
  std::vector<double> samples_;
};

}  // namespace icedem
