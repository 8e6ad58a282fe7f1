#include "core/mooring.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace icedem {
namespace {

std::string num(double v) {
  return message_number(v, 6);
}

bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

}  // namespace

// --- TensionCurve -------------------------------------------------------------------

Status TensionCurve::validate(FieldRef field) const {
  if (offset_m.size() != tension_n.size()) {
    return Status::InvalidArgument("a tension curve needs as many tensions (" +
                                       std::to_string(tension_n.size()) + ") as offsets (" +
                                       std::to_string(offset_m.size()) + ")",
                                   field);
  }
  if (offset_m.size() < 2) {
    return Status::InvalidArgument(
        "a tension curve needs at least 2 (offset, tension) points; got " +
            std::to_string(offset_m.size()),
        field);
  }
  for (size_t k = 0; k < offset_m.size(); ++k) {
    const std::string at = "point " + std::to_string(k) + " (offset " + num(offset_m[k]) +
                           " m, tension " + num(tension_n[k]) + " N)";
    if (!std::isfinite(offset_m[k]) || !std::isfinite(tension_n[k])) {
      return Status::InvalidArgument(at + " is not finite", field);
    }
    if (tension_n[k] < 0.0) {
      return Status::InvalidArgument(at + ": tension must be >= 0 (a line cannot push)", field);
    }
    if (k > 0 && !(offset_m[k] > offset_m[k - 1])) {
      return Status::InvalidArgument(at + ": offsets must be strictly increasing", field);
    }
    if (k > 0 && tension_n[k] < tension_n[k - 1]) {
      return Status::InvalidArgument(at + ": tension must not decrease as the offset grows", field);
    }
  }
  if (!(offset_m.front() <= 0.0 && offset_m.back() >= 0.0)) {
    return Status::InvalidArgument("the curve's offsets [" + num(offset_m.front()) + ", " +
                                       num(offset_m.back()) +
                                       "] m must include 0 (the reference pose)",
                                   field);
  }
  return Status::Ok();
}

double TensionCurve::tension(double d, OutOfRangePolicy policy) const {
  const size_t n = offset_m.size();
  size_t k;  // segment [k, k + 1]
  if (d <= offset_m[0]) {
    if (policy == OutOfRangePolicy::kError || d == offset_m[0]) return tension_n[0];
    k = 0;
  } else if (d >= offset_m[n - 1]) {
    if (policy == OutOfRangePolicy::kError || d == offset_m[n - 1]) return tension_n[n - 1];
    k = n - 2;
  } else {
    // First offset > d; it exists and is not the first.
    const auto it = std::upper_bound(offset_m.begin(), offset_m.end(), d);
    k = static_cast<size_t>(it - offset_m.begin()) - 1;
  }
  const double d0 = offset_m[k], d1 = offset_m[k + 1];
  const double t0 = tension_n[k], t1 = tension_n[k + 1];
  const double t = t0 + (t1 - t0) * ((d - d0) / (d1 - d0));
  return std::max(t, 0.0);
}

// --- Mooring ------------------------------------------------------------------------

Result<Mooring> Mooring::Create(MooringParams params, MooringLineSource source) {
  Mooring m;
  m.source_ = source;
  const auto bad = [](const std::string& msg, FieldRef field) {
    return Status::InvalidArgument(msg, field);
  };
  if (params.lines.empty()) {
    // A spread has no lines field: its line count is mooring.catenary.count.
    return bad("a mooring needs at least one line", source == MooringLineSource::kExplicit
                                                        ? FieldId::kMooringLines
                                                        : FieldId::kMooringCatenaryCount);
  }
  if (!(params.stiffness_scale > 0.0) || !std::isfinite(params.stiffness_scale)) {
    return bad("stiffness scale must be a positive number; got " + num(params.stiffness_scale),
               FieldId::kMooringStiffnessScale);
  }
  if (!(params.damping_ratio >= 0.0 && params.damping_ratio < 1.0)) {
    return bad("damping ratio must be in [0, 1); got " + num(params.damping_ratio),
               FieldId::kMooringDampingRatio);
  }
  // The mass and the yaw inertia are the floater's (they were reported under the
  // mooring, at paths that named no field).
  if (!(params.mass_kg > 0.0) || !std::isfinite(params.mass_kg)) {
    return bad("floater mass must be positive; got " + num(params.mass_kg),
               FieldId::kFloaterMassKg);
  }
  if (!(params.yaw_inertia_kg_m2 > 0.0) || !std::isfinite(params.yaw_inertia_kg_m2)) {
    return bad("floater yaw inertia must be positive; got " + num(params.yaw_inertia_kg_m2),
               FieldId::kFloaterYawInertiaKgM2);
  }
  if (!finite(params.reference_position_m)) {
    // No scenario field: the runs put the reference at the origin. A bad one is the
    // caller's, so the error names no field.
    return bad("reference position must be finite", {});
  }
  const std::pair<const std::optional<double>*, FieldId> given[] = {
      {&params.kx_n_m, FieldId::kMooringKxNM},
      {&params.ky_n_m, FieldId::kMooringKyNM},
      {&params.krot_nm_rad, FieldId::kMooringKrotNmRad}};
  for (const auto& [k, field] : given) {
    if (k->has_value() && !(**k >= 0.0 && std::isfinite(**k))) {
      return bad("a given stiffness must be a finite number >= 0; got " + num(**k), field);
    }
  }

  std::vector<double> distances;
  distances.reserve(params.lines.size());
  for (size_t i = 0; i < params.lines.size(); ++i) {
    const MooringLine& line = params.lines[i];
    if (!finite(line.fairlead_m)) {
      return bad("fairlead must be finite", m.line_field(FieldId::kMooringLineFairleadM, i));
    }
    if (!finite(line.anchor_m)) {
      return bad("anchor must be finite", m.line_field(FieldId::kMooringLineAnchorM, i));
    }
    if (Status s = line.curve.validate(m.line_field(FieldId::kMooringLineCurve, i)); !s.ok()) {
      return s;
    }
    const double dist = norm(line.anchor_m - (params.reference_position_m + line.fairlead_m));
    if (!(dist > 0.0)) {
      return bad("the anchor lies on the fairlead at the reference pose",
                 m.line_field(FieldId::kMooringLineAnchorM, i));
    }
    distances.push_back(dist);
  }
  m.reference_distance_ = std::move(distances);
  m.params_ = std::move(params);
  m.tension_.assign(m.params_.lines.size(), 0.0);
  m.offset_.assign(m.params_.lines.size(), 0.0);

  // Stiffnesses from the lines: central differences of Eq. 8 at the reference pose. The
  // curves are extended linearly here so that a curve starting at d = 0 gives its
  // one-sided slope rather than a flat end.
  const Vec2 ref = m.params_.reference_position_m;
  const double h = kMooringStiffnessStepM, a = kMooringStiffnessStepRad;
  const auto at = [&m](Vec2 position, double yaw) {
    return m.restoring_impl({position, yaw}, OutOfRangePolicy::kExtrapolate, {}, {});
  };
  m.line_stiffness_.kx_n_m =
      -(at(ref + Vec2{h, 0.0}, 0.0).force.x - at(ref - Vec2{h, 0.0}, 0.0).force.x) / (2.0 * h);
  m.line_stiffness_.ky_n_m =
      -(at(ref + Vec2{0.0, h}, 0.0).force.y - at(ref - Vec2{0.0, h}, 0.0).force.y) / (2.0 * h);
  m.line_stiffness_.krot_nm_rad = -(at(ref, a).moment - at(ref, -a).moment) / (2.0 * a);

  const MooringParams& p = m.params_;
  m.stiffness_.kx_n_m = p.kx_n_m.value_or(m.line_stiffness_.kx_n_m);
  m.stiffness_.ky_n_m = p.ky_n_m.value_or(m.line_stiffness_.ky_n_m);
  m.stiffness_.krot_nm_rad = p.krot_nm_rad.value_or(m.line_stiffness_.krot_nm_rad);
  const double z2 = 2.0 * p.damping_ratio;
  m.cx_ = z2 * std::sqrt(std::max(m.stiffness_.kx_n_m, 0.0) * p.mass_kg);
  m.cy_ = z2 * std::sqrt(std::max(m.stiffness_.ky_n_m, 0.0) * p.mass_kg);
  m.crot_ = z2 * std::sqrt(std::max(m.stiffness_.krot_nm_rad, 0.0) * p.yaw_inertia_kg_m2);
  return m;
}

Wrench Mooring::restoring_impl(const Pose& pose, OutOfRangePolicy policy, std::span<double> tension,
                               std::span<double> offset) const {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double scale = params_.stiffness_scale;
  Wrench w;
  for (size_t i = 0; i < params_.lines.size(); ++i) {
    const MooringLine& line = params_.lines[i];
    const Vec2 r = rotate(line.fairlead_m, c, s);
    const Vec2 to_anchor = line.anchor_m - (pose.position + r);
    const double dist = norm(to_anchor);
    const double d = dist - reference_distance_[i];
    const double t = line.curve.tension(scale * d, policy);  // T_s(d) = T(s d)
    if (!tension.empty()) {
      tension[i] = t;
      offset[i] = d;
    }
    if (!(dist > 0.0)) continue;  // fairlead on the anchor: no direction, no force
    const Vec2 f = (t / dist) * to_anchor;
    w.force += f;
    w.moment += cross(r, f);
  }
  return w;
}

Wrench Mooring::restoring(const Pose& pose) const {
  return restoring_impl(pose, params_.out_of_range, {}, {});
}

void Mooring::line_state(const Pose& pose, std::span<double> tension_n,
                         std::span<double> offset_m) const {
  (void)restoring_impl(pose, params_.out_of_range, tension_n, offset_m);
}

Wrench Mooring::damping(const Twist& twist) const {
  return {{-cx_ * twist.velocity.x, -cy_ * twist.velocity.y}, -crot_ * twist.yaw_rate};
}

Wrench Mooring::evaluate(double time_s, const Pose& pose, const Twist& twist) {
  const Wrench restoring = restoring_impl(pose, params_.out_of_range, tension_, offset_);
  const Wrench damped = damping(twist);
  if (params_.out_of_range == OutOfRangePolicy::kError) {
    const double scale = params_.stiffness_scale;
    for (size_t i = 0; i < params_.lines.size(); ++i) {
      const TensionCurve& curve = params_.lines[i].curve;
      if (curve.covers(scale * offset_[i])) continue;
      ++violations_;
      if (!first_) {
        first_ = RangeViolation{static_cast<int>(i), offset_[i], curve.min_offset() / scale,
                                curve.max_offset() / scale, time_s};
      }
    }
  }
  return {restoring.force + damped.force, restoring.moment + damped.moment};
}

double Mooring::natural_period_s(double mass_kg) const {
  if (!(stiffness_.kx_n_m > 0.0)) return std::numeric_limits<double>::infinity();
  return 2.0 * std::numbers::pi * std::sqrt(mass_kg / stiffness_.kx_n_m);
}

std::optional<std::string> Mooring::range_error() const {
  if (!first_) return std::nullopt;
  const RangeViolation& v = *first_;
  std::string msg = "mooring line " + std::to_string(v.line) + " left its tension curve: offset " +
                    num(v.offset_m) + " m at t = " + num(v.time_s) + " s is outside [" +
                    num(v.min_m) + ", " + num(v.max_m) + "] m";
  if (params_.stiffness_scale != 1.0) {
    msg +=
        " (the curve's range divided by the stiffness scale " + num(params_.stiffness_scale) + ")";
  }
  msg += "; " + std::to_string(violations_) +
         " line evaluation(s) were out of range. Extend the curve or declare an extrapolation "
         "policy";
  return msg;
}

Status Mooring::range_status() const {
  const std::optional<std::string> msg = range_error();
  if (!msg) return Status::Ok();
  return Status::OutOfRange(
      *msg, line_field(FieldId::kMooringLineCurve, static_cast<std::size_t>(first_->line)));
}

FieldRef Mooring::line_field(FieldId member, std::size_t i) const {
  // A spread's lines are not in the scenario (a path into mooring.lines named no field
  // for them): the catenary they were built from is what the user changes.
  if (source_ == MooringLineSource::kCatenarySpread) return FieldId::kMooringCatenary;
  return {member, i};
}

void Mooring::clear_range_violations() {
  violations_ = 0;
  first_.reset();
}

}  // namespace icedem
