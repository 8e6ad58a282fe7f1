// Towing (docs/model.md §5.2): a virtual carriage moves along +x on a prescribed
// piecewise-linear speed schedule and pulls the towed body through two linear legs.
//
// Each leg joins an attachment point on the body (body frame) to a point on the
// carriage; its tension is k_tow * max(stretch, 0) along the leg (a slack leg carries
// no compression). The towing force is the resultant of the two tensions.
//
// Thread safety: evaluate() keeps no state between calls except the last tensions it
// computed (for output); one Tow per World.
#pragma once

#include <array>
#include <vector>

#include "core/status.h"
#include "core/world.h"

namespace icedem {

struct TowLeg {
  Vec2 body_point_m;      // attachment on the towed body, body frame (relative to centroid)
  Vec2 carriage_point_m;  // attachment on the carriage, relative to the carriage position
  double stiffness_n_m;   // k_tow = E_t A_t / l_t, > 0
  double length_m;        // unstretched length l_t, > 0
};

class Tow : public ExternalLoad {
 public:
  // `schedule`: (time_s, speed_m_s) points, times strictly increasing, speed held
  // constant before the first and after the last point. `carriage_x0` is the carriage
  // position at t = 0 (m, along x).
  static Result<Tow> Create(std::vector<Vec2> schedule, double carriage_x0,
                            std::array<TowLeg, 2> legs);

  Wrench evaluate(double time_s, const Pose& pose, const Twist& twist) override;

  // Carriage speed and position at time t (the position is the integral of the
  // piecewise-linear speed, exact).
  double carriage_speed(double time_s) const;
  double carriage_x(double time_s) const;
  const std::array<TowLeg, 2>& legs() const { return legs_; }

 private:
  Tow(std::vector<Vec2> schedule, double x0, std::array<TowLeg, 2> legs)
      : schedule_(std::move(schedule)), x0_(x0), legs_(legs) {}
  std::vector<Vec2> schedule_;  // (t, v)
  double x0_;
  std::array<TowLeg, 2> legs_;
};

}  // namespace icedem
