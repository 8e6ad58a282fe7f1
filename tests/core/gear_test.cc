// Gear's six-value predictor-corrector on problems with known solutions.
#include "core/gear.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

namespace icedem {
namespace {

// Integrates x'' = -w^2 x from x = 1, v = 0 over `periods` periods with `steps_per_period`
// steps and returns the largest position error against cos(w t).
double oscillator_error(int steps_per_period, int periods) {
  const double w = 2.0 * std::numbers::pi;  // period 1 s
  const double dt = 1.0 / steps_per_period;
  Gear6 g;
  // Exact initial derivatives, so that only the method's own error is measured.
  g.r = {1.0, 0.0, -w * w * dt * dt / 2.0, 0.0, std::pow(w * dt, 4) / 24.0, 0.0};
  double worst = 0.0;
  for (int n = 1; n <= steps_per_period * periods; ++n) {
    g.predict();
    g.correct(-w * w * g.position(), dt);
    worst = std::max(worst, std::abs(g.position() - std::cos(w * n * dt)));
  }
  return worst;
}

TEST(Gear, HarmonicOscillatorConvergesAtLeastFourthOrder) {
  // Halving dt must cut the error at least 16-fold (fourth order or better).
  double previous = oscillator_error(25, 10);
  for (int spp : {50, 100, 200}) {
    const double e = oscillator_error(spp, 10);
    EXPECT_GE(previous / e, 16.0) << "steps per period " << spp << ": " << previous << " -> " << e;
    previous = e;
  }
  EXPECT_LT(previous, 1e-6);
}

TEST(Gear, ConstantAccelerationIsExact) {
  // q'' = g has the polynomial solution q = g t^2 / 2, which the scheme reproduces.
  const double dt = 0.01, acc = 9.81;
  Gear6 g;
  g.reset(0.0, 0.0, dt);
  g.r[2] = 0.5 * acc * dt * dt;
  for (int n = 1; n <= 1000; ++n) {
    g.predict();
    g.correct(acc, dt);
  }
  const double t = 1000 * dt;
  EXPECT_NEAR(g.position(), 0.5 * acc * t * t, 1e-9 * 0.5 * acc * t * t);
  EXPECT_NEAR(g.velocity(dt), acc * t, 1e-9 * acc * t);
}

TEST(Gear, RescaleKeepsThePhysicalDerivatives) {
  Gear6 g;
  g.r = {1.0, 0.2, 0.03, 0.004, 0.0005, 0.00006};
  const double v = g.velocity(0.1), a = g.acceleration(0.1);
  g.rescale(0.1, 0.05);
  EXPECT_DOUBLE_EQ(g.velocity(0.05), v);
  EXPECT_DOUBLE_EQ(g.acceleration(0.05), a);
  EXPECT_DOUBLE_EQ(g.r[5], 0.00006 / 32.0);
}

// predict_pair is World's form of two predict() calls (a body's x and y): the same
// bits, on states of every scale and sign, zeros of both signs, subnormals, infinities
// and NaN among them. A NaN result need only be a NaN on both sides: which operand's NaN
// an x86 addition passes on depends on the operand order the compiler picks for a
// commutative + or *, not on the arithmetic (a -O0 build differs there).
bool SameValue(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

// A state value of any scale and sign, one in eight a special one (zeros of both signs,
// subnormals, the largest finite values, an infinity, NaN).
double GearValue(std::mt19937_64& g) {
  const double special[] = {0.0,
                            -0.0,
                            5e-324,
                            -5e-324,
                            1e308,
                            -1e308,
                            std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN()};
  if (g() % 8 == 0) return special[g() % 8];
  const double mantissa = static_cast<double>(g() >> 11) * 0x1p-53 - 0.5;
  return std::ldexp(mantissa, static_cast<int>(g() % 120) - 60);
}

// 20000 pairs of Gear states of GearValue's: `pair(g, x, y, px, py)` steps x and y one by
// one and px, py (copies of them) as a pair; every value must come out the same.
template <class Step>
void ExpectPairIsTwoSingles(uint64_t seed, Step pair) {
  std::mt19937_64 g(seed);
  for (int k = 0; k < 20000; ++k) {
    Gear6 x, y;
    for (std::size_t i = 0; i < 6; ++i) {
      x.r[i] = GearValue(g);
      y.r[i] = GearValue(g);
    }
    Gear6 px = x, py = y;
    pair(g, x, y, px, py);
    for (std::size_t i = 0; i < 6; ++i) {
      ASSERT_TRUE(SameValue(x.r[i], px.r[i]))
          << k << " x " << i << ": " << x.r[i] << " vs " << px.r[i];
      ASSERT_TRUE(SameValue(y.r[i], py.r[i]))
          << k << " y " << i << ": " << y.r[i] << " vs " << py.r[i];
    }
  }
}

TEST(Gear, PredictPairIsTwoPredictsBitForBit) {
  ExpectPairIsTwoSingles(1515, [](std::mt19937_64&, Gear6& x, Gear6& y, Gear6& px, Gear6& py) {
    x.predict();
    y.predict();
    predict_pair(px, py);
  });
}

// correct_pair is World's form of two correct() calls, each coordinate with its own
// acceleration: the same bits, on the same kinds of values (and time steps of every scale).
TEST(Gear, CorrectPairIsTwoCorrectsBitForBit) {
  ExpectPairIsTwoSingles(1516, [](std::mt19937_64& g, Gear6& x, Gear6& y, Gear6& px, Gear6& py) {
    const double ax = GearValue(g), ay = GearValue(g);
    const double dt =
        std::ldexp(static_cast<double>(g() >> 11) * 0x1p-53 + 0.5, static_cast<int>(g() % 20) - 12);
    x.correct(ax, dt);
    y.correct(ay, dt);
    correct_pair(px, py, ax, ay, dt);
  });
}

}  // namespace
}  // namespace icedem
