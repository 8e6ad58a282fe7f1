// Vec2: a 2-D vector in the water plane (x along the drift, y across it), SI metres
// or whatever the context says. A plain aggregate so that arrays of it are contiguous
// and trivially copyable; the hot loops of the engine use it directly.
#pragma once

#include <cmath>

namespace icedem {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr Vec2& operator*=(double s) {
    x *= s;
    y *= s;
    return *this;
  }
  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {a.x * s, a.y * s}; }
  friend constexpr Vec2 operator/(Vec2 a, double s) { return {a.x / s, a.y / s}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) = default;
};

constexpr double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
// z-component of the 3-D cross product (a, 0) x (b, 0).
constexpr double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
// (a, 0) x (0, 0, w) for a scalar yaw rate w: the velocity term w x r is cross(w, r).
constexpr Vec2 cross(double w, Vec2 r) {
  return {-w * r.y, w * r.x};
}
// The vector rotated +90 degrees.
constexpr Vec2 perp(Vec2 a) {
  return {-a.y, a.x};
}
// sqrt of the square, not std::hypot: hypot guards against overflow we cannot reach
// (coordinates are metres) and costs several times more in the contact kernel.
inline double norm(Vec2 a) {
  return std::sqrt(a.x * a.x + a.y * a.y);
}
constexpr double norm_squared(Vec2 a) {
  return a.x * a.x + a.y * a.y;
}
inline Vec2 rotate(Vec2 a, double cos_t, double sin_t) {
  return {cos_t * a.x - sin_t * a.y, sin_t * a.x + cos_t * a.y};
}

// std::cos(angle) and std::sin(angle), bit for bit, for less at an angle of zero: there
// cos is exactly 1 and sin the angle itself (+0 or -0), which is what the library
// returns (tested). A body that has never turned keeps a yaw of exactly zero (its yaw
// rate and every higher Gear value stay 0): most floes of a half-covered field away
// from the structure, for which the sine and cosine were a tenth of their step.
struct CosSin {
  double cos;
  double sin;
};
inline CosSin cos_sin(double angle_rad) {
  if (angle_rad == 0.0) return {1.0, angle_rad};
  return {std::cos(angle_rad), std::sin(angle_rad)};
}

}  // namespace icedem
