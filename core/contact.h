// The contact law between two overlapping convex bodies (docs/model.md §2, Eqs. 1-7, 17).
//
// evaluate_contact() is a pure function: given the two bodies' current outlines,
// centroids, velocities and the pair's history, it returns the force on body j (the
// force on i is its negative) and the updated history. World calls it for every
// overlapping pair; tests call it directly.
//
// Thread safety: pure function.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "core/clip.h"
#include "core/params.h"
#include "core/vec2.h"

namespace icedem {

// What a contact remembers from one step to the next (reset when the pair separates).
struct ContactHistory {
  Vec2 tangential_spring;  // F_ts as a vector, N (kept as a vector so that a flip of the
                           // chord's orientation between steps cannot flip its sign)
  double area_prev = 0.0;  // overlap area at the previous step, m^2
};

// One side of a contact.
struct ContactBody {
  std::span<const Vec2> outline;  // world-frame convex polygon, counter-clockwise
  Vec2 centroid;                  // m
  Vec2 velocity;                  // m/s (predicted)
  double yaw_rate = 0.0;          // rad/s (predicted)
  double area = 0.0;              // m^2, of the outline
  // A wall: its centroid says nothing about the side it was hit on, and its length
  // scale is read by ContactParams::wall_length_scale (a half-space by default).
  bool half_space = false;
  // A structure (floater, iceberg): its length scale is read by
  // ContactParams::structure_length_scale (its centroid by default).
  bool structure = false;
  // Optional: the outline's bounding box (polygon_bounds of it), when the caller keeps
  // it anyway; it saves the clipper computing it. Results are the same either way.
  const Aabb* box = nullptr;
  // Optional, with box: the outline's frame (clip.h), when the caller keeps its bodies
  // in one. Again the results are the same; it only makes the clipping cheaper.
  const PolygonFrame* frame = nullptr;
};

// Pair-specific constants the caller resolves once per pair type.
struct PairConstants {
  double thickness_m;      // h: the thinner floe's, or the floe's against a structure or wall
  double reduced_mass_kg;  // m*: m_i m_j / (m_i + m_j), or the floe's mass against an
                           // immovable, fixed or driven body
  double friction;         // mu of this pair type
};

struct ContactResult {
  bool touching = false;          // overlap area > 0
  bool valid = true;              // false: containment (no outline crossing), n from centroids
  Vec2 point;                     // c, the overlap centroid, where both forces act
  Vec2 normal;                    // n, unit, from i into j
  Vec2 tangent;                   // t, unit, the chord direction
  double area = 0.0;              // overlap area A, m^2
  double contact_length = 0.0;    // l_c = |p2 - p1|, m
  double normal_force = 0.0;      // F_n >= 0, N (after the pressure cap)
  double tangential_force = 0.0;  // F_t, N: friction on j is -F_t t; |F_t| <= mu F_n
  bool pressure_capped = false;
  double pressure_pa = 0.0;  // F_n / (h l_c)
  Vec2 force_on_j;           // F_n n - F_t t, N (the force on i is -force_on_j)
};

// The contact parameters with the constants derived from them computed once (the
// damping ratios of Eq. 17 cost a logarithm each).
struct ContactLaw {
  explicit ContactLaw(const ContactParams& p)
      : params(p),
        zeta_n(p.normal_damping_ratio()),
        zeta_t(p.tangential_damping_ratio()),
        sqrt_eta(std::sqrt(p.stiffness_ratio)) {}
  ContactParams params;
  double zeta_n;
  double zeta_t;
  double sqrt_eta;
};

// Evaluates the contact law for bodies i and j over one step of length dt (s),
// updating `history` in place. When the bodies do not overlap the history is reset.
// REQUIRES: dt > 0, outlines valid.
ContactResult evaluate_contact(const ContactBody& i, const ContactBody& j,
                               const PairConstants& pair, const ContactLaw& law, double dt,
                               ContactHistory* history);

// evaluate_contact in its two halves, for a caller that has most of its candidate pairs
// apart (a dense pack): it can clip first, and resolve the pair's constants, fetch its
// history and write a result only for the pairs that touch. Together they give
// evaluate_contact's result and history to the bit.
// The overlap of i and j; `expect_contact` is the clipper's hint (clip.h): pass
// history.area_prev > 0, as evaluate_contact does. `separating_edge` is the framed
// clipper's memory of the pair (clip.h), kept by the caller for the pair (i, j) from
// one step to the next, or null; like the hint, it changes no bit of the result.
// Inline: it runs for every candidate pair, most of which it rejects in a few hundred
// instructions, and the call itself was a tenth of that.
// This form takes bodies with boxes and frames as the clipper's FramedPolygon (World
// keeps one per body: the cheapest form to pass); the ContactBody form below calls it
// when both bodies have them.
// `slack` (with `separating_edge`) receives what the clipper proved (clip.h), or null.
inline Overlap contact_overlap(const FramedPolygon& i, const FramedPolygon& j, bool expect_contact,
                               uint8_t* separating_edge = nullptr,
                               SeparationSlack* slack = nullptr) {
  // The clipper clips the first polygon by the edge lines of the second, skipping the
  // lines that cannot cut it: it is cheaper with the polygon of fewer vertices first
  // (the floe against a 64-gon structure). Putting a wall second whatever the counts
  // would save a little more (2% on drift-field) but changes wall contacts at the
  // rounding level, and with them every trajectory of a chaotic pack: not worth the
  // published numbers. The chord's orientation does not matter here, n is oriented below.
  const bool i_first = i.outline.size() <= j.outline.size();
  return intersect_convex(i_first ? i : j, i_first ? j : i, expect_contact, separating_edge, slack);
}
inline Overlap contact_overlap(const ContactBody& i, const ContactBody& j, bool expect_contact) {
  if (i.box != nullptr && j.box != nullptr && i.frame != nullptr && j.frame != nullptr) {
    return contact_overlap(FramedPolygon{i.outline, i.box, i.frame},
                           FramedPolygon{j.outline, j.box, j.frame}, expect_contact);
  }
  // Without frames: the plain or the boxed clipper, the order chosen as above.
  const bool i_first = i.outline.size() <= j.outline.size();
  const ContactBody& first = i_first ? i : j;
  const ContactBody& second = i_first ? j : i;
  if (first.box == nullptr || second.box == nullptr) {
    return intersect_convex(first.outline, second.outline);
  }
  return intersect_convex(first.outline, second.outline, *first.box, *second.box);
}
// Whether the pressure cap of Eq. 7 could bind a normal force of `normal_force_n` on a
// contact area of `contact_area_m2` (h l_c, > 0): false only when that force is sure to
// be at most C_P A_c^(1 + D_P) as std::pow computes it, so that contact_law need not
// call pow. With 1 + D_P in (0, 1] the cap is at least C_P min(A_c, 1) (A_c^e >= A_c
// below 1 m^2, >= 1 above), and std::pow is within an ulp of the power: the bound is
// taken 2^-48 lower than that to be below the computed cap whatever its rounding.
inline bool pressure_cap_may_bind(double normal_force_n, double contact_area_m2,
                                  const ContactParams& params) {
  if (!(params.pressure_dp <= 0.0 && params.pressure_dp > -1.0)) return true;
  constexpr double kBelowRounding = 1.0 - 0x1p-48;
  return !(normal_force_n <=
           params.pressure_cp_pa * std::min(contact_area_m2, 1.0) * kBelowRounding);
}

// The law given that overlap, updating `history` in place. REQUIRES: o.area > 0.
ContactResult contact_law(const ContactBody& i, const ContactBody& j, const Overlap& o,
                          const PairConstants& pair, const ContactLaw& law, double dt,
                          ContactHistory* history);

}  // namespace icedem
