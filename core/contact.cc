#include "core/contact.h"

#include <algorithm>
#include <cmath>

namespace icedem {

namespace {

// The length scale l of Eq. 3 is floored at this fraction of the smaller body's size
// (sqrt of its area): l -> 0 when the overlap centroid reaches a body's centroid, which
// only happens in a pathological, deep overlap, and must not give an infinite force.
constexpr double kMinLengthScaleFraction = 1e-3;

Vec2 unit_or(Vec2 v, Vec2 fallback) {
  const double len = norm(v);
  return len > 0.0 ? v / len : fallback;
}

}  // namespace

ContactResult evaluate_contact(const ContactBody& i, const ContactBody& j,
                               const PairConstants& pair, const ContactLaw& law, double dt,
                               ContactHistory* history) {
  // A pair that touched at the previous step most likely still does: the clipper's
  // test for a separating line would be wasted on it (the result is the same).
  const Overlap o = contact_overlap(i, j, history->area_prev > 0.0);
  if (!(o.area > 0.0)) {
    *history = {};
    return {};
  }
  return contact_law(i, j, o, pair, law, dt, history);
}

ContactResult contact_law(const ContactBody& i, const ContactBody& j, const Overlap& o,
                          const PairConstants& pair, const ContactLaw& law, double dt,
                          ContactHistory* history) {
  const ContactParams& params = law.params;
  // Normal and tangent (item 2). n points from i into j: we orient it with the smaller
  // body's centroid, which lies close behind the overlap (a wall's centroid can be a
  // kilometre away and says nothing about the side it was hit on).
  // The unit vector from i's centroid to j's: only needed for a tie or a containment.
  const auto centroid_line = [&] { return unit_or(j.centroid - i.centroid, Vec2{1.0, 0.0}); };
  const bool i_is_reference = !i.half_space && (j.half_space || i.area <= j.area);
  const Vec2 side = i_is_reference ? o.centroid - i.centroid : j.centroid - o.centroid;
  Vec2 n;
  bool valid = true;
  double contact_length;
  if (o.crossings >= 2 && o.p1 != o.p2) {
    const Vec2 chord = o.p2 - o.p1;
    contact_length = norm(chord);
    n = perp(chord / contact_length);
    const double s = dot(n, side);
    if (s < 0.0 || (s == 0.0 && dot(n, centroid_line()) < 0.0)) n = -n;
  } else {
    // One outline inside the other: no chord. Counted by the caller as invalid.
    valid = false;
    n = centroid_line();
    contact_length = std::sqrt(o.area);
  }
  const Vec2 t{n.y, -n.x};

  // Length scale (item 3, Eq. 3); a half-space has r -> infinity, so l -> 4 r of the
  // other body. A wall is one by default, a structure is not (docs/model.md §2).
  const auto as_half_space = [&params](const ContactBody& b) {
    if (b.half_space) return params.wall_length_scale == LengthScale::kHalfSpace;
    if (b.structure) return params.structure_length_scale == LengthScale::kHalfSpace;
    return false;
  };
  const double r1 = norm(o.centroid - i.centroid);
  const double r2 = norm(o.centroid - j.centroid);
  double l;
  if (as_half_space(j)) {
    l = 4.0 * r1;
  } else if (as_half_space(i)) {
    l = 4.0 * r2;
  } else {
    l = r1 + r2 > 0.0 ? 4.0 * r1 * r2 / (r1 + r2) : 0.0;
  }
  const double smaller_area = i.half_space   ? j.area
                              : j.half_space ? i.area
                                             : std::min(i.area, j.area);
  l = std::max(l, kMinLengthScaleFraction * std::sqrt(smaller_area));

  const double E = params.elastic_modulus_pa;
  const double h = pair.thickness_m;
  const double sqrt_ehm = std::sqrt(E * h * pair.reduced_mass_kg);

  // The velocities of the two bodies at c: the relative sliding for friction, and the
  // approach speed for the normal-velocity damping.
  const Vec2 vi = i.velocity + cross(i.yaw_rate, o.centroid - i.centroid);
  const Vec2 vj = j.velocity + cross(j.yaw_rate, o.centroid - j.centroid);

  // Normal force (items 4-7).
  const double f_spring = E * h * o.area / l;  // Eq. 2
  double f_damp;
  if (params.damping == NormalDamping::kAreaRate) {
    f_damp = 2.0 * law.zeta_n * sqrt_ehm / l * (o.area - history->area_prev) / dt;  // Eq. 4
  } else {
    // A dashpot 2 zeta_n sqrt(k_n m*) on the approach speed, with k_n = E h l_c / l the
    // tangent stiffness dF_ns/dd of an edge-on overlap (dA = l_c dd): the damping ratio
    // Eq. 17 was solved for, whatever l and l_c are. v_n > 0 while j approaches i.
    const double k_n = E * h * contact_length / l;
    const double v_n = dot(vi - vj, n);
    f_damp = 2.0 * law.zeta_n * std::sqrt(k_n * pair.reduced_mass_kg) * v_n;
  }
  double fn = std::max(f_spring + f_damp, 0.0);    // Eq. 1a
  const double contact_area = h * contact_length;  // A_c
  // pow() only where the cap could bind (rare at E = 1 MPa): pressure_cap_may_bind.
  bool capped = false;
  if (params.pressure_cap && contact_area > 0.0 &&
      pressure_cap_may_bind(fn, contact_area, params)) {
    const double f_max = params.pressure_cp_pa * std::pow(contact_area, 1.0 + params.pressure_dp);
    if (fn > f_max) {  // Eq. 7
      fn = f_max;
      capped = true;
    }
  }

  // Tangential force (items 8-10): relative sliding velocity of j on i at c.
  const double vt = dot(vj - vi, t);
  const double eta = params.stiffness_ratio;
  const double limit = pair.friction * fn;
  double f_ts = dot(history->tangential_spring, t) + eta * E * h * vt * dt;  // Eq. 5
  f_ts = std::clamp(f_ts, -limit, limit);
  const double f_td = 2.0 * law.zeta_t * law.sqrt_eta * sqrt_ehm * vt;  // Eq. 6
  const double ft = std::clamp(f_ts + f_td, -limit, limit);             // Eq. 1b

  history->tangential_spring = f_ts * t;
  history->area_prev = o.area;
  // Every field written once, straight into the caller's result (no zeroing first).
  return {.touching = true,
          .valid = valid,
          .point = o.centroid,
          .normal = n,
          .tangent = t,
          .area = o.area,
          .contact_length = contact_length,
          .normal_force = fn,
          .tangential_force = ft,
          .pressure_capped = capped,
          .pressure_pa = contact_area > 0.0 ? fn / contact_area : 0.0,
          // On j: pushed along n away from i, and dragged against its sliding along t.
          .force_on_j = fn * n - ft * t};
}

}  // namespace icedem
