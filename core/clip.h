// Convex-convex intersection: the overlap of two bodies (docs/model.md §2, items 1-2).
//
// This is the hot path of the engine: it runs for every candidate pair at every step.
// It clips one polygon against the half-planes of the other (Sutherland-Hodgman on
// fixed-capacity stack buffers: no allocation), tracking for each edge of the
// working polygon whether it lies on an edge of `a` or of `b`. A vertex where an
// `a` edge meets a `b` edge is a crossing point of the two outlines.
//
// Boost.Geometry is the reference this is tested against (tests/core/clip_test.cc).
//
// Thread safety: pure functions, but for the framed overloads' `separating_edge`, the
// caller's memory of a pair, which they update (one thread a pair).
#pragma once

#include <cstdint>
#include <span>

#include "core/polygon.h"
#include "core/vec2.h"

namespace icedem {

struct Overlap {
  double area = 0.0;  // area of the overlap polygon, m^2 (0 when the polygons do not overlap)
  Vec2 centroid;      // centroid of the overlap polygon (meaningful when area > 0)
  // Outline crossing points found. 2 in the normal case; more for deep or degenerate
  // overlaps; 0 when one polygon contains the other (or they do not overlap).
  int crossings = 0;
  // The two crossing points farthest apart (meaningful when crossings >= 2). The
  // contact chord is p2 - p1; its length is the contact length l_c.
  // Orientation: going counter-clockwise round the overlap, p1 is where the outline
  // passes from an edge of `a` to an edge of `b`, and p2 where it passes from `b` back
  // to `a`. So perp(p2 - p1) (the chord turned +90 degrees) points out of `a` into `b`:
  // `b` is on the left of the chord. Swapping the arguments swaps p1 and p2. If the two
  // farthest crossings are of the same kind (only possible with 4 or more crossings)
  // they are ordered so that perp(p2 - p1) has a non-negative component along the
  // vector from the vertex mean of `a` to that of `b`.
  // Degenerate contacts: when the overlap has no area (touching edges, a shared vertex,
  // no contact) everything is zero. When one polygon contains the other (identical
  // polygons included), area is the smaller polygon's and crossings is 0.
  Vec2 p1;
  Vec2 p2;
};

// Intersects convex counter-clockwise polygons `a` and `b`.
// REQUIRES: both valid (see validate_convex_polygon), each at most kMaxPolygonVertices.
Overlap intersect_convex(std::span<const Vec2> a, std::span<const Vec2> b);

// The same, given the polygons' bounding boxes (polygon_bounds of each, or boxes
// equal to them: the result is then bit for bit that of the overload above). The
// engine keeps every body's box up to date, and computing them is a good part of
// the cost of a small pair.
Overlap intersect_convex(std::span<const Vec2> a, std::span<const Vec2> b, const Aabb& box_a,
                         const Aabb& box_b);

// A polygon described in a body frame, as the engine keeps its bodies: a frame origin
// and rotation, and constants of the outline in that frame. With it the clipper rejects
// the edges that cannot cut the other polygon from a few multiplications each, instead
// of computing them in the pair's coordinates. It only ever rejects edges that would
// not have changed the overlap, so the result is bit for bit that of the overloads above.
struct PolygonFrame {
  Vec2 origin;           // the frame's origin in the world, m
  double cos_yaw = 1.0;  // the frame's rotation: world vertex k is
  double sin_yaw = 0.0;  //   origin + rotate(local vertex k, cos_yaw, sin_yaw)
  double radius = 0.0;   // largest |local vertex|, m
  // Per edge k, from local vertex k to k + 1 (to 0 for the last): the unit inward
  // normal, normal . (local vertex k), and 1 / |edge|. Each array is readable one
  // element past the last edge (the value there is not used).
  const double* normal_x = nullptr;
  const double* normal_y = nullptr;
  const double* offset = nullptr;
  const double* inverse_length = nullptr;
  double max_inverse_length = 0.0;  // of all edges (1 / the shortest edge's length)
  // polygon_corner_factor of the local outline; 0 (unknown) leaves out the proofs that
  // need it (a pair proved apart by an edge line of the other polygon).
  double corner_factor = 0.0;
};

// Fills the per-edge arrays of a PolygonFrame (each of local.size() elements) for the
// outline `local` given in the frame, and returns their max_inverse_length.
// REQUIRES: `local` valid (validate_convex_polygon).
double polygon_frame_edges(std::span<const Vec2> local, double* normal_x, double* normal_y,
                           double* offset, double* inverse_length);

// 2.02 over the least sin(theta / 2) of the outline's interior angles theta, less a
// rounding allowance (how far past a corner the outline moves when each edge line is
// moved out by one unit, twice over); 0 for an outline with a corner too sharp to tell.
double polygon_corner_factor(std::span<const Vec2> local);

// How far a pair that the framed clipper proved apart may move and stay so. When a call
// leaves `*separating_edge` = 1 + j (an edge of b) having proved, at this call, that the
// line of b's edge j has every vertex of a outside it (the separating-line test, with
// its margin), it sets slack_m > 0 when the proof holds with room to spare; and so too
// for a memory of an edge of a (129 + j), with a and b swapped in all that follows. Then a
// later call for the same pair (the same outlines and frames' local constants, the
// memory left as this call left it) returns the empty overlap (without the hint, at its
// first test, of the remembered line) and leaves the memory as it is, whatever its hint,
// provided that between the two calls
//  - every vertex of a, carried into b's frame (local = R_b^-1 (world - origin_b), R_b
//    the frame's [cos -sin; sin cos] as stored, applied to each frame's exact
//    placement origin + R (local vertex)), has moved by less than slack_m, and
//  - each frame's origin has moved by less than slack_m,
// and each world vertex is within 4 epsilon (|origin|_inf + radius) of its frame's
// exact placement at both calls (epsilon = 2^-52; World places its bodies so, world.cc).
// A caller may then skip the later call: it would have changed nothing. lever_m bounds,
// at this call, the distance from b's frame origin to every vertex of a: the arm by
// which a turn of either frame moves a's vertices in b's frame, per unit of |R' - R|.
// slack_m is at most the sum of the frames' radii. The argument is in clip.cc
// (separation_slack).
struct SeparationSlack {
  double slack_m = 0.0;  // 0: nothing proved with room to spare
  double lever_m = 0.0;
};

// intersect_convex with the polygons' frames. REQUIRES: each world outline is its frame
// applied to its local outline, up to a rounding of a few ulps of the coordinates (as
// the engine computes them; at most 16 epsilon (|origin|_inf + radius)), and box_a, box_b
// are their bounds as above.
// `expect_contact` is a hint: true (the pair touched at the previous step, say) skips
// the test for a separating line that pays off only for pairs a little apart. The
// result is the same bits either way; only the cost differs.
// `separating_edge`, when not null, is the caller's memory of the pair from one call to
// the next (the same a and b, in the same order; start it at 0): 1 + the index of the
// edge of b whose line last proved the pair apart (a wholly outside it), 129 + the index
// of such an edge of a (b wholly outside it; only for the first 126 edges of a, and only
// where frame_b's corner_factor is known), 255 when a search found no such edge of either,
// else 0. That line is tried first, before the others are looked at, and
// the memory is updated. The result is the same bits whatever it holds (a line is only
// ever taken when it proves what the plain clipping finds).
// `slack`, when not null (with `separating_edge`), receives what the call proved about a
// pair it found apart by an edge line (SeparationSlack above), or a zero slack_m.
Overlap intersect_convex(std::span<const Vec2> a, std::span<const Vec2> b, const Aabb& box_a,
                         const Aabb& box_b, const PolygonFrame& frame_a,
                         const PolygonFrame& frame_b, bool expect_contact = false,
                         uint8_t* separating_edge = nullptr, SeparationSlack* slack = nullptr);

// A polygon as the engine keeps it for the framed overload: its world outline, its
// bounding box and its frame (REQUIRES as there).
struct FramedPolygon {
  std::span<const Vec2> outline;
  const Aabb* box = nullptr;
  const PolygonFrame* frame = nullptr;
};

// The framed overload, each polygon's three parts in one struct: the engine calls it for
// every candidate pair, and passing two pointers costs a fraction of passing the ten
// words of the parts. The same result, bit for bit.
Overlap intersect_convex(const FramedPolygon& a, const FramedPolygon& b,
                         bool expect_contact = false, uint8_t* separating_edge = nullptr,
                         SeparationSlack* slack = nullptr);

// As intersect_convex, and also writes the overlap polygon (counter-clockwise) into
// `out`, returning its vertex count. REQUIRES: out.size() >= a.size() + b.size().
int intersect_convex_polygon(std::span<const Vec2> a, std::span<const Vec2> b, Overlap* overlap,
                             std::span<Vec2> out);

}  // namespace icedem
