// Gear's fifth-order predictor-corrector for second-order equations, with six scaled
// values per coordinate (Allen & Tildesley, Computer Simulation of Liquids, §3.2 and
// appendix E): r[k] = dt^k / k! * d^k q / dt^k, k = 0..5.
//
// One step: predict() extrapolates every r[k] by its Taylor series (Pascal's
// triangle); the caller evaluates the acceleration at the predicted position and
// velocity; correct() moves every r[k] by c[k] times the difference between that
// acceleration and the predicted one. Forces that depend on velocity are evaluated on
// the predicted velocity r[1] / dt.
//
// Thread safety: plain values.
#pragma once

#include <array>

namespace icedem {

// Corrector coefficients for the six-value scheme. c0 = 3/16 rather than 3/20 because
// our forces depend on velocity (drag, contact and mooring damping): Allen & Tildesley
// recommend 3/16 for that case (after Gear 1971).
inline constexpr std::array<double, 6> kGearCorrector = {3.0 / 16.0,  251.0 / 360.0, 1.0,
                                                         11.0 / 18.0, 1.0 / 6.0,     1.0 / 60.0};

// Gear's predictor on six scaled values r[0..5] of an arithmetic type T (double, or a GNU
// vector of doubles whose lanes are separate coordinates: a scalar operand is then
// applied to every lane). One form for both, so that every lane does the scalar
// operations in the same order and comes out the same bits.
template <class T>
inline void pascal_predict(T* r) {
  r[0] += r[1] + r[2] + r[3] + r[4] + r[5];
  r[1] += 2.0 * r[2] + 3.0 * r[3] + 4.0 * r[4] + 5.0 * r[5];
  r[2] += 3.0 * r[3] + 6.0 * r[4] + 10.0 * r[5];
  r[3] += 4.0 * r[4] + 10.0 * r[5];
  r[4] += 5.0 * r[5];
}

// Gear's corrector on six scaled values r[0..5] of type T as above (a vector's lanes each
// with its own acceleration), in one form for both for the same reason.
template <class T>
inline void gear_correct(T* r, T acceleration, double dt) {
  const T delta = 0.5 * dt * dt * acceleration - r[2];
  for (int k = 0; k < 6; ++k) r[k] += kGearCorrector[k] * delta;
}

struct Gear6 {
  std::array<double, 6> r{};  // scaled derivatives; r[0] is the coordinate itself

  // Written out rather than as a Pascal matrix times the vector (Eigen): the matrix form
  // sums in another order (75% of states differ in some bit) and took 41% more
  // instructions (docs/architecture.md, "Libraries").
  void predict() { pascal_predict(r.data()); }
  // `acceleration` evaluated at the predicted state; REQUIRES: predict() just ran.
  void correct(double acceleration, double dt) { gear_correct(r.data(), acceleration, dt); }
  double position() const { return r[0]; }
  double velocity(double dt) const { return r[1] / dt; }
  double acceleration(double dt) const { return 2.0 * r[2] / (dt * dt); }

  // Starts from position q and velocity v with all higher derivatives zero.
  void reset(double q, double v, double dt) { r = {q, v * dt, 0.0, 0.0, 0.0, 0.0}; }
  // Re-expresses the scaled values for a new step (r[k] scales as dt^k).
  void rescale(double dt_old, double dt_new) {
    const double s = dt_new / dt_old;
    double f = 1.0;
    for (int k = 1; k < 6; ++k) {
      f *= s;
      r[k] *= f;
    }
  }
};

// predict() of two coordinates at once (a body's x and y), two doubles per instruction
// (a GNU vector extension: SSE2 on x86-64, plain scalar code elsewhere). Each lane does
// predict()'s operations in predict()'s order, so both come out the same bits as two
// calls of it; the pair takes about a quarter fewer instructions.
inline void predict_pair(Gear6& x, Gear6& y) {
  using V2 = double __attribute__((vector_size(16)));
  V2 r[6];
  for (int k = 0; k < 6; ++k) r[k] = V2{x.r[k], y.r[k]};
  pascal_predict(r);
  for (int k = 0; k < 5; ++k) {
    x.r[k] = r[k][0];
    y.r[k] = r[k][1];
  }
}

// correct() of two coordinates at once (a body's x and y, with their accelerations), as
// predict_pair is two predict() calls: the same bits as two calls of correct().
inline void correct_pair(Gear6& x, Gear6& y, double acceleration_x, double acceleration_y,
                         double dt) {
  using V2 = double __attribute__((vector_size(16)));
  V2 r[6];
  for (int k = 0; k < 6; ++k) r[k] = V2{x.r[k], y.r[k]};
  gear_correct(r, V2{acceleration_x, acceleration_y}, dt);
  for (int k = 0; k < 6; ++k) {
    x.r[k] = r[k][0];
    y.r[k] = r[k][1];
  }
}

}  // namespace icedem
