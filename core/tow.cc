#include "core/tow.h"

#include <algorithm>
#include <cmath>

namespace icedem {

Result<Tow> Tow::Create(std::vector<Vec2> schedule, double carriage_x0,
                        std::array<TowLeg, 2> legs) {
  if (schedule.empty()) {
    return Status::InvalidArgument("the speed schedule needs at least one point",
                                   FieldId::kTowSpeedSchedule);
  }
  for (size_t k = 0; k < schedule.size(); ++k) {
    if (!std::isfinite(schedule[k].x) || !std::isfinite(schedule[k].y)) {
      return Status::InvalidArgument("not a finite number",
                                     FieldRef{FieldId::kTowSpeedSchedule, k});
    }
    if (k > 0 && !(schedule[k].x > schedule[k - 1].x)) {
      return Status::InvalidArgument("times must be strictly increasing",
                                     FieldRef{FieldId::kTowSpeedSchedule, k, 0});
    }
  }
  for (const TowLeg& leg : legs) {
    if (!(leg.stiffness_n_m > 0.0) || !(leg.length_m > 0.0)) {
      return Status::InvalidArgument("tow legs need positive stiffness and length", FieldId::kTow);
    }
  }
  return Tow(std::move(schedule), carriage_x0, legs);
}

double Tow::carriage_speed(double t) const {
  if (t <= schedule_.front().x) return schedule_.front().y;
  if (t >= schedule_.back().x) return schedule_.back().y;
  const auto it = std::upper_bound(schedule_.begin(), schedule_.end(), t,
                                   [](double tt, const Vec2& p) { return tt < p.x; });
  const Vec2 b = *it, a = *(it - 1);
  return a.y + (b.y - a.y) * (t - a.x) / (b.x - a.x);
}

double Tow::carriage_x(double t) const {
  // Integral of the piecewise-linear speed from 0 to t.
  auto integral_to = [&](double tt) {
    double x = 0.0;
    double t_prev = 0.0;
    double v_prev = carriage_speed(0.0);
    // Walk the schedule's knots between 0 and tt (trapezoids are exact for linear pieces).
    for (const Vec2& knot : schedule_) {
      if (knot.x <= t_prev) continue;
      if (knot.x >= tt) break;
      x += 0.5 * (v_prev + knot.y) * (knot.x - t_prev);
      t_prev = knot.x;
      v_prev = knot.y;
    }
    x += 0.5 * (v_prev + carriage_speed(tt)) * (tt - t_prev);
    return x;
  };
  return x0_ + (t >= 0.0 ? integral_to(t) : carriage_speed(0.0) * t);
}

Wrench Tow::evaluate(double time_s, const Pose& pose, const Twist&) {
  const Vec2 carriage{carriage_x(time_s), 0.0};
  const double cs = std::cos(pose.yaw), sn = std::sin(pose.yaw);
  Wrench w;
  for (const TowLeg& leg : legs_) {
    const Vec2 r = rotate(leg.body_point_m, cs, sn);
    const Vec2 attach = pose.position + r;
    const Vec2 d = carriage + leg.carriage_point_m - attach;
    const double len = norm(d);
    const double tension = leg.stiffness_n_m * std::max(len - leg.length_m, 0.0);
    if (tension <= 0.0 || len <= 0.0) continue;
    const Vec2 f = tension * (d / len);
    w.force += f;
    w.moment += cross(r, f);
  }
  return w;
}

}  // namespace icedem
