#include "core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace icedem {
namespace {

TEST(Rng, SameSeedSameSequenceOtherSeedOtherSequence) {
  Rng a(42), b(42), c(43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differ += x != c.next_u64();
  }
  EXPECT_GT(differ, 990);
}

TEST(Rng, GoldenFirstValuesPinTheGenerator) {
  // xoshiro256** seeded through SplitMix64 from 1. Any change to the generator changes
  // every ice field of every seed, so its first outputs are pinned here.
  Rng r(1);
  EXPECT_EQ(r.next_u64(), 0xb3f2af6d0fc710c5ULL);
  EXPECT_EQ(r.next_u64(), 0x853b559647364ceaULL);
  EXPECT_EQ(r.next_u64(), 0x92f89756082a4514ULL);
  Rng q(1);
  EXPECT_EQ(q.uniform(), 0.70292183315885048);
}

TEST(Rng, UniformHasTheMomentsOfU01) {
  Rng r(7);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0, lo = 1.0, hi = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    sum += u;
    sum2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  // Standard error of the mean is sqrt(1/12/n) = 6.5e-4: 5 sigma below 3.3e-3.
  EXPECT_NEAR(sum / n, 0.5, 3.3e-3);
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12.0, 2e-3);
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
}

TEST(Rng, BelowCoversEveryValueAndStaysInRange) {
  Rng r(3);
  std::vector<int> counts(10, 0);
  for (int i = 0; i < 10000; ++i) {
    const uint64_t k = r.below(10);
    ASSERT_LT(k, 10u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 1000, 150);  // ~5 sigma of a binomial(1e4, 0.1)
}

TEST(Rng, LogUniformMedianIsGeometricMean) {
  Rng r(11);
  int below = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) below += r.log_uniform(1e-6, 1.0) < 1e-3;
  EXPECT_NEAR(static_cast<double>(below) / n, 0.5, 0.02);
}

}  // namespace
}  // namespace icedem
