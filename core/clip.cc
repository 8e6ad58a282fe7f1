// Convex-convex intersection by Sutherland-Hodgman clipping (see clip.h).
//
// Numerics. Everything is computed in local coordinates about an origin in the middle
// of the intersection of the two bounding boxes. Bodies can be ~1e5 m from the origin
// and ~1..100 m across, and the subtraction of such an origin from a vertex is exact
// (Sterbenz) whenever the pair is far from the origin compared with its size, so the
// clipping, the area and the centroid keep precision relative to the size of the pair
// rather than to the magnitude of the coordinates.
//
// Degenerate contact. A working vertex exactly on a clip line counts as inside, and
// when it is where the outline leaves or enters the half-plane it is used as the exit
// or entry point itself (no interpolated copy of it is made). So touching edges and
// shared vertices give a polygon of zero area, collinear overlapping edges keep their
// tag, and identical polygons come out unchanged. Vertices that end up within rounding
// of each other (a vertex of one polygon within rounding of an edge line of the other)
// are merged, so that rounding does not invent pairs of crossing points.
#include "core/clip.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/polygon.h"

namespace icedem {

namespace {

constexpr int kCapacity = 2 * kMaxPolygonVertices;

// Consecutive vertices of the overlap closer than
//   kMergeTolerance * size + kMergeUlps * epsilon * magnitude
// are merged, where size is the largest box extent of the pair and magnitude the
// largest coordinate. The first term is well above the rounding of the interpolated
// points (~1e-15 of the size); the second covers the rounding of the input vertices
// themselves (a vertex placed on an edge at 1e5 m is on it only to ~1.5e-11 m; 2 ulps
// were enough in the tests, 8 leave a margin). Both are far below anything physical:
// 1.8e-10 m at 1e5 m, 1e-8 m for a 100 km wall.
constexpr double kMergeTolerance = 1e-13;
constexpr double kMergeUlps = 8.0;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// Two doubles processed together (SSE2 on x86-64, NEON on AArch64; the compiler lowers
// these GNU vector extensions to plain scalar code elsewhere). Each lane does exactly
// the operations the scalar code would, in the same order, so the results are the
// same bits: this is only about doing two vertices or two edges per instruction.
using V2 = double __attribute__((vector_size(16)));
using M2 = int64_t __attribute__((vector_size(16)));

inline V2 load2(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store2(double* p, V2 v) {
  std::memcpy(p, &v, sizeof v);
}
// Bit k set when lane k of a comparison result is true.
inline unsigned lane_bits(M2 m) {
#if defined(__SSE2__)
  return static_cast<unsigned>(_mm_movemask_pd(std::bit_cast<__m128d>(m)));
#else
  return static_cast<unsigned>((m[0] & 1) | (m[1] & 2));
#endif
}
inline V2 splat(double d) {
  return V2{d, d};
}

// A point stored without Vec2's default member initialisers, so that the stack
// buffers below are not zeroed on every call (that alone doubled the cost of a
// floe-floe contact).
struct RawPoint {
  double x;
  double y;
};

// A working polygon: vertices and, for the edge from v[k] to v[k+1], whether it lies
// on an edge line of b (1) or on an edge of a (0). Deliberately left uninitialised:
// only the first n entries are read, and v[n], kept equal to v[0], so that the loops
// need no wrap-around index and the side values can be computed in pairs. A vertex is
// always written whole (one 16-byte store) and read whole or by coordinate: reading
// two coordinates written by separate stores would stall the processor's store
// forwarding, which costs more than the arithmetic here.
struct Working {
  int n;
  RawPoint v[kCapacity + 2];
  uint8_t on_b[kCapacity];

  Vec2 at(int k) const { return {v[k].x, v[k].y}; }
  V2 at2(int k) const { return load2(&v[k].x); }
  void set(int k, V2 p) { store2(&v[k].x, p); }
  void close() { set(n, at2(0)); }
};

// Where the segment p-q crosses the clip line, given the side values sp, sq of strictly
// opposite signs (so the division is safe). Interpolating from the endpoint nearer the
// line keeps the rounding proportional to that (short) distance: it matters for the
// thin slivers of slight overlaps.
Vec2 crossing_point(Vec2 p, Vec2 q, double sp, double sq) {
  if (std::abs(sp) <= std::abs(sq)) return p + (q - p) * (sp / (sp - sq));
  return q + (p - q) * (sq / (sq - sp));
}

// One Sutherland-Hodgman pass: clips `in` (n vertices, closed, side values s[0..n] with
// s[n] == s[0]) by the half-plane s >= 0 into `out` and returns the vertex count.
// A valid convex input gains at most one vertex per pass, so n_a + n_b <= kCapacity
// vertices suffice. kChecked guards memory against numerically degenerate input (long
// runs of collinear vertices along a clip line): the unchecked pass is only used when
// even two output vertices per input vertex would fit.
template <bool kChecked>
[[gnu::always_inline]] inline int clip_pass(const Working& in, int n, const double* s,
                                            Working* out) {
  const uint8_t* tag = in.on_b;
  uint8_t* ot = out->on_b;
  int m = 0;
  const auto push = [&](V2 p, uint8_t t) {
    if (!kChecked || m < kCapacity) {
      out->set(m, p);
      ot[m] = t;
      ++m;
    }
  };
  const auto cross_at = [&](int k, double sp, double sq) {
    const Vec2 c = crossing_point(in.at(k), in.at(k + 1), sp, sq);
    return V2{c.x, c.y};
  };
  for (int k = 0; k < n; ++k) {
    const double sp = s[k];
    const double sq = s[k + 1];
    const V2 p = in.at2(k);
    if (sp >= 0.0) {
      if (sq >= 0.0) {
        push(p, tag[k]);
      } else if (sp > 0.0) {
        // Leaves the half-plane between p and q: p, then the exit point, from which the
        // outline runs along this edge line of b.
        push(p, tag[k]);
        push(cross_at(k, sp, sq), 1);
      } else {
        push(p, 1);  // leaves exactly at p
      }
    } else if (sq > 0.0) {
      // Enters between p and q (when sq == 0 it enters exactly at q, pushed next).
      push(cross_at(k, sp, sq), tag[k]);
    }
  }
  return m;
}

// Clips the working polygon `*cur` by the edge line of b through `base` along `dir`
// (coordinates relative to the pair's origin), swapping `cur` and `next` when the line
// cuts it. `s` is scratch space for the side values. Returns false when nothing is
// left of the polygon: the overlap is empty.
[[gnu::always_inline]] inline bool clip_by_line(Working*& cur, Working*& next, double* s, Vec2 base,
                                                Vec2 dir) {
  // s = cross(dir, p - base): s > 0 strictly inside (left of) the edge line of b,
  // s < 0 outside. Two vertices at a time: v[n] = v[0], so s[n] = s[0] either way.
  // (p - base) * (-dir.y, dir.x) holds the two products of the cross product, the
  // first negated (exactly), and their sum is the cross product to the bit.
  const int n = cur->n;
  const V2 zero = splat(0.0);
  const V2 base2{base.x, base.y};
  const V2 normal2{-dir.y, dir.x};
  // The least and the greatest side value, NaN left out (sk < lo is false for a NaN):
  // a NaN is neither inside nor outside, and the polygon is dropped below.
  V2 lo = splat(std::numeric_limits<double>::infinity());
  V2 hi = -lo;
  for (int k = 0; k < n; k += 2) {
    const V2 d0 = (cur->at2(k) - base2) * normal2;
    const V2 d1 = (cur->at2(k + 1) - base2) * normal2;
    const V2 sk = V2{d0[1], d1[1]} + V2{d0[0], d1[0]};
    store2(s + k, sk);
    lo = sk < lo ? sk : lo;
    hi = sk > hi ? sk : hi;
  }
  s[n] = s[0];
  // The lane past the last vertex (n odd) is vertex 0 again: it changes neither bound.
  if (lane_bits(hi >= zero) == 0) return false;  // a wholly outside this line: no overlap
  if (lane_bits(lo < zero) == 0) return true;    // this line does not cut the polygon
  const int m =
      2 * n <= kCapacity ? clip_pass<false>(*cur, n, s, next) : clip_pass<true>(*cur, n, s, next);
  next->n = m;
  if (m == 0) return false;
  next->close();
  std::swap(cur, next);
  return true;
}

// Whether every vertex of a is outside the edge line of b from b[j] to b[j + 1] by more
// than size * (kSeparationMargin * |dir|_1 * widen + kSeparationTilt * (size + tilt *
// |dir|_1)), the side values computed as clip_by_line computes them but from the world
// coordinates directly, with no pair origin. widen = 1 and tilt = 0 for the separating-line
// shortcut in clip_convex (see there); the proof by an edge line of the other polygon
// widens them (outside_edge_of_a).
constexpr double kSeparationMargin = 1e-10;
constexpr double kSeparationTilt = 1e-13;
// `*most` receives the greatest side value (of a proof; else anything).
[[gnu::always_inline]] inline bool wholly_outside(std::span<const Vec2> a, std::span<const Vec2> b,
                                                  int j, double size, double* most,
                                                  double widen = 1.0, double tilt = 0.0) {
  const int na = static_cast<int>(a.size());
  const int nb = static_cast<int>(b.size());
  const V2 base = load2(&b[j].x);
  const V2 dir = load2(&b[j + 1 == nb ? 0 : j + 1].x) - base;
  const V2 normal2{-dir[1], dir[0]};
  V2 hi = splat(-std::numeric_limits<double>::infinity());
  const auto side = [&](int k0, int k1) {
    const V2 d0 = (load2(&a[k0].x) - base) * normal2;
    const V2 d1 = (load2(&a[k1].x) - base) * normal2;
    const V2 sk = V2{d0[1], d1[1]} + V2{d0[0], d1[0]};
    hi = sk > hi ? sk : hi;
  };
  const int pairs_end = na & ~1;
  for (int k = 0; k < pairs_end; k += 2) side(k, k + 1);
  if (pairs_end < na) side(na - 1, na - 1);  // an odd count takes the last vertex twice
  const double dir_1 = std::abs(dir[0]) + std::abs(dir[1]);
  const double margin =
      size * (kSeparationMargin * dir_1 * widen + kSeparationTilt * (size + tilt * dir_1));
  *most = hi[1] > hi[0] ? hi[1] : hi[0];
  // A NaN side value fails the comparison: no shortcut.
  return lane_bits(hi < splat(-margin)) == 3u;
}
// Whether `frame`'s corner factor holds for a world outline placed with coordinates of
// magnitude (|origin|_inf + radius) at most `magnitude`: u = 16 epsilon magnitude
// and u / |shortest edge| F <= 0.5 (outside_edge_of_a says why).
inline bool corner_factor_holds(const PolygonFrame& frame, double magnitude) {
  const double f = frame.corner_factor;
  return f > 0.0 && 16.0 * kEpsilon * magnitude * frame.max_inverse_length * f <= 0.5;
}

// The proof by an edge line of a: whether every vertex of b is outside the line of a's
// edge j, from a[j] to a[j + 1], by wholly_outside's margin widened for b's corners. Then
// the plain clipping of a by b finds nothing either, though no pass need find a wholly
// outside: were anything left of it, a vertex p of the last working polygon (such a
// polygon has three), p would be inside a's hull up to d = 2e-13 size (the rounding of
// the interpolated points, as in the shortcut's argument in frame_distances) and,
// having passed every edge line of b, inside each up to e = 2e-13 size + 1e-14 size^2 /
// |edge| (its side value off by that times |edge|, the same argument). The points inside
// every edge line of b up to e are the polygon with b's edges moved out by e, whose
// corners are b's moved by e / sin(theta / 2), theta the interior angle there: so p is
// within e F / 2.02 of b, F = frame_b.corner_factor (2.02 over the least sin(theta / 2)
// of the local outline, polygon_corner_factor). Its distance inside a's line would then
// be at least -d and at most b's greatest plus e F, the side values here being off by a
// few ulps of size |dir|; the margin, size |dir|_1 (kSeparationMargin (1 + F) +
// kSeparationTilt F size / |shortest edge of b|) + kSeparationTilt size^2, is 100 times
// those bounds or more, and no p exists. F holds for the world outline, whose vertices
// are within 16 epsilon (|origin|_inf + radius) = u of the frame's placement of the local
// ones (clip.h's REQUIRES), when u / |shortest edge| F <= 0.5: each interior angle is then
// within 4.04 u / |shortest edge| <= the least sin(theta / 2) of the local one, and
// sin(theta / 2) at least half the local least. (The tests catch the proof taken with a
// margin of -1e-12 size |dir|_1, tried; thinner overlaps than that the clipper's merging
// of near vertices leaves empty anyway. None here needs F: it is the argument's bound.)
[[gnu::always_inline]] inline bool outside_edge_of_a(std::span<const Vec2> a,
                                                     std::span<const Vec2> b, int j, double size,
                                                     const PolygonFrame& frame_b, double* most) {
  const double magnitude =
      std::max(std::abs(frame_b.origin.x), std::abs(frame_b.origin.y)) + frame_b.radius;
  if (!corner_factor_holds(frame_b, magnitude)) return false;
  const double f = frame_b.corner_factor;
  return wholly_outside(b, a, j, size, most, 1.0 + f, f * size * frame_b.max_inverse_length);
}

// Whether the boxes overlap or touch (a NaN bound: no). The four comparisons two at a
// time, with no branch between them (they are the same comparisons, so the same answer).
inline bool boxes_meet(const Aabb& a, const Aabb& b) {
#if defined(__SSE2__)
  const __m128d meet = _mm_and_pd(_mm_cmple_pd(_mm_loadu_pd(&a.lo.x), _mm_loadu_pd(&b.hi.x)),
                                  _mm_cmple_pd(_mm_loadu_pd(&b.lo.x), _mm_loadu_pd(&a.hi.x)));
  return _mm_movemask_pd(meet) == 3;
#else
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y;
#endif
}

// The pair's size: the largest extent of the two boxes.
inline double pair_size(const Aabb& a, const Aabb& b) {
  return std::max({a.hi.x - a.lo.x, a.hi.y - a.lo.y, b.hi.x - b.lo.x, b.hi.y - b.lo.y});
}

// The separating-edge memory (clip.h): 1 + j for edge j of b, kFirstEdgeOfA + j for edge j
// of a (j < kEdgesOfA), kNoEdge for a pair that the search found no edge line for.
constexpr uint8_t kNoEdge = 255;
constexpr int kFirstEdgeOfA = kMaxPolygonVertices + 1;
constexpr int kEdgesOfA = kNoEdge - kFirstEdgeOfA;
static_assert(kFirstEdgeOfA < kNoEdge, "an edge's memory is 1 + its index, or above b's");

// The first stage of the framed clipper, on its own so that the pairs it settles (most
// candidates of a dense pack) do not pay for the set-up of the clipping proper: fills
// dist (kMaxPolygonVertices + 2 elements) for clip_convex and returns true when the
// overlap is empty for sure (the separating-line shortcut below). `size` is the pair's
// (pair_size), the boxes meet. `separating_edge` is the caller's memory (clip.h), or null.
// On a true return `*most` is the proof's greatest side value (wholly_outside).
[[gnu::always_inline]] inline bool frame_distances(std::span<const Vec2> a, std::span<const Vec2> b,
                                                   double size, const PolygonFrame& frame_a,
                                                   const PolygonFrame& frame_b, bool try_separation,
                                                   uint8_t* separating_edge, double* dist,
                                                   double* most) {
  const int nb = static_cast<int>(b.size());
  // Warm start: the line that proved the pair apart at the previous call most likely
  // still does (neighbours in a pack move little in a step), and the test below is a
  // proof whichever line it is given (see the shortcut), so it is tried before the
  // distances that choose a line are computed. A memory past b's edges (kNoEdge, or
  // one of another pair) is not tried; one that no longer proves anything costs only
  // this test, and is forgotten below.
  // An edge of a remembered is tried the same way (outside_edge_of_a).
  int remembered = -1;
  if (try_separation && separating_edge != nullptr) {
    const int memory = *separating_edge;
    if (memory >= kFirstEdgeOfA && memory < kNoEdge) {
      const int j = memory - kFirstEdgeOfA;
      if (j < static_cast<int>(a.size())) {
        if (outside_edge_of_a(a, b, j, size, frame_b, most)) return true;
        *separating_edge = 0;
      }
    } else {
      remembered = memory - 1;
      if (remembered >= nb) remembered = -1;
      if (remembered >= 0 && wholly_outside(a, b, remembered, size, most)) return true;
    }
  }

  // With frames: the signed distance from a's centre (its frame's origin) to each edge
  // line of b, positive inside, computed in b's frame, where the edge normals and
  // offsets are constants: a rotation per pair and two multiplications per edge. Two
  // at a time; dist[nb] (the lane past the last edge, nb odd) is not an edge.
  {
    const PolygonFrame& fb = frame_b;
    const Vec2 d = frame_a.origin - fb.origin;
    const double cx = fb.cos_yaw * d.x + fb.sin_yaw * d.y;  // a's centre in b's frame
    const double cy = fb.cos_yaw * d.y - fb.sin_yaw * d.x;
    const V2 cx2 = splat(cx);
    const V2 cy2 = splat(cy);
    // The least distance is tracked along, two lanes at a time (a NaN is never less);
    // the lane past the last edge (nb odd) is left out of it.
    V2 lo = splat(std::numeric_limits<double>::infinity());
    const int pairs_end = nb & ~1;
    for (int j = 0; j < pairs_end; j += 2) {
      const V2 dj =
          cx2 * load2(fb.normal_x + j) + cy2 * load2(fb.normal_y + j) - load2(fb.offset + j);
      store2(dist + j, dj);
      lo = dj < lo ? dj : lo;
    }
    if (pairs_end < nb) {
      const int j = pairs_end;
      const V2 dj =
          cx2 * load2(fb.normal_x + j) + cy2 * load2(fb.normal_y + j) - load2(fb.offset + j);
      store2(dist + j, dj);
      lo = splat(dj[0]) < lo ? splat(dj[0]) : lo;
    }
    const double least = lo[1] < lo[0] ? lo[1] : lo[0];
    // Separating-line shortcut. When a's centre is outside an edge line of b, a may lie
    // wholly outside it, and then the plain clipping ends with nothing: at that line's
    // pass the working polygon, made of a's vertices and of points interpolated
    // between them, is wholly outside (the pass returns false), unless an earlier pass
    // has already emptied it; neither edge test below skips such a line, as a is not
    // inside it. So testing a's vertices against that line, with a margin far above
    // the rounding of the plain clipper's side values, returns the plain result (zero)
    // without the passes before it. The boxes overlap here, so every point and every
    // difference of points in either computation is within 2 size of the others, and
    // each subtraction is off by at most an ulp of that. The plain clipper's side value
    // of a working vertex is then off from the exact one for the world line by
    // (interpolated points: a few ulps of size over at most 2 kMaxPolygonVertices
    // levels, about 2e-13 size) |dir| plus, as its dir is the difference of two
    // rounded vertices relative to the pair's origin, a few ulps of size times |p -
    // base| (below 1e-14 size^2); the side value here, from world differences (each
    // exact by Sterbenz unless within an ulp of size of its true value), is off by a
    // few ulps of size |dir|. kSeparationMargin and kSeparationTilt are 100 times
    // those bounds or more. (The tests catch the shortcut taken with a margin of
    // -1e-13 size |dir|_1.) In a dense pack most candidates that pass the circle test
    // are neighbours a little apart, and this is their usual exit: computing the pair's
    // origin only after it saves that for them. The line tried is the one a's centre
    // is farthest outside; any line would do for the exactness.
    if (try_separation && least < 0.0) {
      // least < 0 is one of dist[0 .. nb - 1]: the search stops there.
      int nearest = 0;
      while (!(dist[nearest] <= least)) ++nearest;
      if (nearest != remembered && wholly_outside(a, b, nearest, size, most)) {
        if (separating_edge != nullptr) *separating_edge = static_cast<uint8_t>(nearest + 1);
        return true;
      }
    }
  }
  if (remembered >= 0) *separating_edge = 0;
  return false;
}

// For a pair that the plain clipping finds apart although the line a's centre is
// farthest outside of did not prove it (a vertex of a reaches past that line, the pair
// being apart along another, or along an edge of a): 1 + the first edge of b whose line
// does (wholly_outside), else kFirstEdgeOfA + the first edge of a whose line does
// (outside_edge_of_a: two convex polygons apart are apart along an edge of one of them),
// else kNoEdge. Such a pair cost a whole clipping at every call; with a line remembered
// it costs one test. A pair that no line proves apart (by less than the margins, or along
// an edge of a past kEdgesOfA) is marked so that it is not searched again while the caller
// keeps the memory (World: until a body is added or removed; it carries the memory to the
// pair's new place when its candidate list is rebuilt).
// `*most` is then the proof's greatest side value.
[[gnu::noinline]] uint8_t separating_edge_of(std::span<const Vec2> a, std::span<const Vec2> b,
                                             double size, const PolygonFrame& frame_b,
                                             double* most) {
  const int nb = static_cast<int>(b.size());
  for (int j = 0; j < nb; ++j) {
    if (wholly_outside(a, b, j, size, most)) return static_cast<uint8_t>(j + 1);
  }
  const int na = std::min(static_cast<int>(a.size()), kEdgesOfA);
  for (int j = 0; j < na; ++j) {
    if (outside_edge_of_a(a, b, j, size, frame_b, most)) {
      return static_cast<uint8_t>(kFirstEdgeOfA + j);
    }
  }
  return kNoEdge;
}

// The room for rounding in the slack of a pair proved apart (separation_slack), relative:
// far above the dozen or so roundings of a few ulps each that it covers, far below
// anything physical (1e-12 of the gap).
constexpr double kSlackRounding = 0x1p-40;

// The slack of a pair that wholly_outside proved apart by b's edge line j with greatest
// side value `most` (< -its margin), for clip.h's SeparationSlack. Why a later call then
// proves it apart by the same line. Write u = epsilon / 2, F(l) = origin + R l a frame's
// exact placement (R = [c -s; s c] of the stored cos and sin, which are within an ulp of
// a rotation: R^T R = sigma^2 I, |sigma^2 - 1| <= 6 u), and, in b's frame, q_k =
// R_b^-1 (a_k - origin_b) for a's exact vertex a_k and l_j, l_j+1 for b's local edge
// (length L). The exact side value of a_k is then cross(d, a_k - b_j) = sigma_b^2 L
// delta_k, delta_k the signed distance of q_k from the local edge line (inside > 0),
// and the computed side value (wholly_outside's, from world vertices each within ev of
// their exact placement) differs from it by at most
//   E = 16 (ev + u (D + W)) (W + D + ev)
// where D bounds |d| and the computed |dir|, and W every |a_k - b_j| (the vertex errors
// move both factors of the cross product, and its two products and sum round). So at
// this call sigma_b^2 L delta_k <= most + E for every k. At the later call each q_k has
// moved by less than the slack s (the caller's side of the contract), so its computed
// side value is below
//   (sigma'^2 / sigma^2) (most + E) + sigma'^2 L s + E,
// which is below -margin' (its margin, at most M) whenever
//   s <= (-most - 2 E - M - 13 u |most|) / ((1 + 6 u) L),
// and wholly_outside of line j (the remembered line, tried first) returns true: the
// empty overlap, the memory kept. With the hint the clipping finds the empty overlap all
// the same (the shortcut's argument above), and leaves the memory too. The bounds hold
// over the whole window because s is capped at r_a + r_b and both origins move by less
// than s: every |origin|_inf + radius is below mag (so ev = 8 epsilon mag is twice the
// contract's vertex error), the pair's size (and D) below S = 2.01 (r_a + r_b) + 3 ev, W
// below 1.01 (lever + r_a + 2 r_b), and the margin below 1.5 S^2 kSeparationMargin +
// 1.1 S^2 kSeparationTilt (|dir|_1 <= 1.415 |dir|). 1 / L is at most (1 + 5 u) times
// the frame's inverse length; kSlackRounding covers the 13 u |most|, the (1 + 6 u) and
// the rounding of the few operations here (each bound above also has a factor of
// about 2 to spare). The lever is |origin_a - origin_b| + r_a with the same room.
// A proof by an edge line of a (outside_edge_of_a) is the same with the roles swapped:
// fa is then b's frame, the polygon whose vertices were tested, and fb a's; its margin is
// below S^2 (1.5 kSeparationMargin (1 + F) + kSeparationTilt (1.1 + 1.5 F S / |shortest
// edge|)), F and the edge of fa's polygon, and the proof holds at the later call too when
// corner_factor_holds(fa, mag) (else no slack).
inline SeparationSlack separation_slack(const PolygonFrame& fa, const PolygonFrame& fb, int j,
                                        double most, bool widened) {
  const double ra = fa.radius, rb = fb.radius;
  const double lever = (norm(fa.origin - fb.origin) + ra) * (1.0 + kSlackRounding);
  const double mag = std::max(std::abs(fa.origin.x), std::abs(fa.origin.y)) +
                     std::max(std::abs(fb.origin.x), std::abs(fb.origin.y)) + 2.0 * (ra + rb);
  const double ev = 8.0 * kEpsilon * mag;
  const double size = 2.01 * (ra + rb) + 3.0 * ev;
  const double reach = 1.01 * (lever + ra + 2.0 * rb);
  const double rounding = 16.0 * (ev + 0.5 * kEpsilon * (size + reach)) * (reach + size + ev);
  if (widened && !corner_factor_holds(fa, mag)) return {0.0, lever};
  const double f = widened ? fa.corner_factor : 0.0;
  const double f_short = f * fa.max_inverse_length;
  const double margin =
      size * size *
      (1.5 * kSeparationMargin * (1.0 + f) + kSeparationTilt * (1.1 + 1.5 * f_short * size));
  const double room = -most * (1.0 - kSlackRounding) - 2.0 * rounding - margin;
  if (!(room > 0.0)) return {0.0, lever};
  return {std::min(room * fb.inverse_length[j] * (1.0 - kSlackRounding), ra + rb), lever};
}

// The slack of a pair proved apart by the line that `memory` (clip.h) names, an edge of
// b or of a.
SeparationSlack slack_of(const PolygonFrame& frame_a, const PolygonFrame& frame_b, uint8_t memory,
                         double most) {
  if (memory >= kFirstEdgeOfA) {
    return separation_slack(frame_b, frame_a, memory - kFirstEdgeOfA, most, true);
  }
  return separation_slack(frame_a, frame_b, memory - 1, most, false);
}

// The core: clips a by b using the two buffers `buf`, fills `*result` (which the caller
// has zeroed), and returns the buffer that holds the overlap polygon in coordinates
// relative to `*origin`, or nullptr when the overlap has no area. box_a and box_b are
// the polygons' bounds, which meet (boxes_meet: the callers reject the pairs whose
// boxes are apart), and size is pair_size of them; frame_a and frame_b their frames, or
// both null; with frames, dist as frame_distances leaves it.
[[gnu::always_inline]] inline const Working* clip_convex(
    std::span<const Vec2> a, std::span<const Vec2> b, const Aabb& box_a, const Aabb& box_b,
    double size, const PolygonFrame* frame_a, const PolygonFrame* frame_b, const double* dist,
    Overlap* result, Working (&buf)[2], Vec2* origin) {
  const int na = static_cast<int>(a.size());
  const int nb = static_cast<int>(b.size());

  const Vec2 o{0.5 * (std::max(box_a.lo.x, box_b.lo.x) + std::min(box_a.hi.x, box_b.hi.x)),
               0.5 * (std::max(box_a.lo.y, box_b.lo.y) + std::min(box_a.hi.y, box_b.hi.y))};
  *origin = o;
  const V2 o2{o.x, o.y};

  // Largest coordinate magnitude: the input vertices are only known to its rounding.
  const double magnitude = std::max(
      {std::abs(box_a.lo.x), std::abs(box_a.lo.y), std::abs(box_a.hi.x), std::abs(box_a.hi.y),
       std::abs(box_b.lo.x), std::abs(box_b.lo.y), std::abs(box_b.hi.x), std::abs(box_b.hi.y)});

  Working* cur = &buf[0];
  Working* next = &buf[1];
  double s[kCapacity + 2];

  // An edge line of b that has all of a strictly on its inner side cannot cut the
  // working polygon (which always lies inside a) and is skipped. Both tests below are
  // conservative by a margin far above rounding, so that they only skip lines that
  // would have left every vertex inside: the result does not depend on which is used.
  // Frames are used when b has no edge shorter than 4 delta (below, a few ulps of the
  // coordinates): the direction of such an edge is not known well enough.
  constexpr double kUlps = 16.0 * kEpsilon;
  const double delta = frame_b != nullptr ? kUlps * (magnitude + size + frame_b->radius) : 0.0;
  if (frame_a != nullptr && frame_b != nullptr && delta * frame_b->max_inverse_length < 0.25) {
    // a lies in the disk of its frame's radius about its frame's origin, whose distance
    // to each edge line of b is dist above. The margin covers the rounding of
    // everything computed here and of the vertices: each vertex of b (relative to o) is
    // within delta of where the frame puts it, which moves its edge line by up to
    // delta (1 + 4 r / length) at a distance r from the vertex (the direction of the
    // edge turns by up to 4 delta / length).
    // The test is made for 64 edges at a time, two at a time: bit j - j0 of `todo` is
    // set when edge j (from b[j] to b[j + 1]) is to be clipped by.
    const PolygonFrame& fa = *frame_a;
    const PolygonFrame& fb = *frame_b;
    for (int k = 0; k < na; ++k) {
      cur->set(k, load2(&a[k].x) - o2);  // a[k] - o
      cur->on_b[k] = 0;
    }
    cur->n = na;
    cur->close();
    const Vec2 d = fa.origin - fb.origin;
    // Bounds the distance from a's centre to any vertex of b.
    const double reach = std::abs(d.x) + std::abs(d.y) + fb.radius;
    const double clear = fa.radius * (1.0 + 1e-9) + 1e-12 * size + delta +
                         kUlps * (magnitude + size + reach + fa.radius + fb.radius);
    const V2 clear2 = splat(clear);
    const V2 tilt2 = splat(4.0 * delta * reach);
    for (int j0 = 0; j0 < nb; j0 += 64) {
      const int j1 = std::min(nb, j0 + 64);
      uint64_t todo = 0;
      for (int j = j0; j < j1; j += 2) {
        const V2 inv_len = load2(fb.inverse_length + j);
        todo |= uint64_t{~lane_bits(load2(dist + j) - clear2 > tilt2 * inv_len) & 3u} << (j - j0);
      }
      if (j1 - j0 < 64) todo &= (uint64_t{1} << (j1 - j0)) - 1;
      for (; todo != 0; todo &= todo - 1) {
        const int j = j0 + std::countr_zero(todo);
        const V2 base = load2(&b[j].x) - o2;                                // b[j] - o
        const V2 dir = (load2(&b[j + 1 == nb ? 0 : j + 1].x) - o2) - base;  // (b[j + 1] - o) - base
        if (!clip_by_line(cur, next, s, {base[0], base[1]}, {dir[0], dir[1]})) return nullptr;
      }
    }
  } else {
    // a lies in the disk of its box centre and its farthest vertex from it. An edge
    // line of b that has the whole disk on its inner side is skipped for the price of
    // one cross product: most of the 64 edges of a structure, about half those of a
    // floe.
    const Vec2 disk_c = (box_a.lo + box_a.hi) * 0.5 - o;
    double disk_r2 = 0.0;
    const V2 c2{disk_c.x, disk_c.y};
    for (int k = 0; k < na; ++k) {
      const V2 p = load2(&a[k].x) - o2;  // a[k] - o
      cur->set(k, p);
      cur->on_b[k] = 0;
      const V2 dd = p - c2;
      const V2 d2 = dd * dd;
      disk_r2 = std::max(disk_r2, d2[0] + d2[1]);  // norm_squared(p - disk_c)
    }
    cur->n = na;
    cur->close();
    const double disk_r = std::sqrt(disk_r2) * (1.0 + 1e-9) + 1e-12 * size;
    const double disk_rm2 = disk_r * disk_r;

    const Vec2 b0 = b[0] - o;
    Vec2 base = b0;  // b[j] - o
    for (int j = 0; j < nb; ++j) {
      const Vec2 q = j + 1 == nb ? b0 : b[j + 1] - o;
      const Vec2 dir = q - base;
      const double sc = cross(dir, disk_c - base);
      if (!(sc > 0.0 && sc * sc > disk_rm2 * norm_squared(dir)) &&
          !clip_by_line(cur, next, s, base, dir)) {
        return nullptr;
      }
      base = q;
    }
  }

  // Merge near-coincident consecutive vertices: drop v[k] when the edge from it is
  // degenerate. The kept v[k+1] keeps its outgoing tag; its incoming edge becomes the
  // one that came into v[k], so the tags stay consistent.
  uint8_t* on_b = cur->on_b;
  int n = cur->n;
  {
    const double tol = kMergeTolerance * size + kMergeUlps * kEpsilon * magnitude;
    const double tol2 = tol * tol;
    // Usually no edge is that short: find out two edges at a time first (v[n + 1] =
    // v[1] makes the lane past the last edge edge 0 again; a NaN length is never short).
    cur->set(n + 1, cur->at2(1));
    V2 shortest = splat(std::numeric_limits<double>::infinity());
    for (int k = 0; k < n; k += 2) {
      const V2 p1 = cur->at2(k + 1);
      const V2 e0 = p1 - cur->at2(k);
      const V2 e1 = cur->at2(k + 2) - p1;
      const V2 sq0 = e0 * e0;
      const V2 sq1 = e1 * e1;
      const V2 d2 = V2{sq0[0], sq1[0]} + V2{sq0[1], sq1[1]};  // norm_squared of the edges
      shortest = d2 < shortest ? d2 : shortest;
    }
    if (lane_bits(shortest <= splat(tol2)) != 0) {
      int m = 0;
      for (int k = 0; k < n; ++k) {
        // v[n] = v[0]: the last edge closes the polygon (and v[k + 1] is not written yet).
        if (norm_squared(cur->at(k + 1) - cur->at(k)) <= tol2) continue;
        cur->set(m, cur->at2(k));
        on_b[m] = on_b[k];
        ++m;
      }
      cur->n = m;
      n = m;
    }
  }
  if (n < 3) return nullptr;

  // Area and centroid relative to the first vertex of the overlap, and in the same
  // pass the crossing points: vertices where an edge of a meets an edge line of b.
  const Vec2 r0 = cur->at(0);
  double area2 = 0.0;
  Vec2 moment6;
  Vec2 lo = r0;
  Vec2 hi = r0;
  Vec2 prev = cur->at(1) - r0;
  int idx[kCapacity];
  int crossings = 0;
  uint8_t in_tag = on_b[n - 1];
  const auto find_crossing = [&](int k) {
    idx[crossings] = k;
    crossings += in_tag != on_b[k] ? 1 : 0;
    in_tag = on_b[k];
  };
  find_crossing(0);
  for (int k = 1; k < n; ++k) {
    const Vec2 vk = cur->at(k);
    lo = {std::min(lo.x, vk.x), std::min(lo.y, vk.y)};
    hi = {std::max(hi.x, vk.x), std::max(hi.y, vk.y)};
    if (k + 1 < n) {
      const Vec2 r = cur->at(k + 1) - r0;
      const double c = cross(prev, r);
      area2 += c;
      moment6 += (prev + r) * c;
      prev = r;
    }
    find_crossing(k);
  }
  // Touching only, or the rounding of a zero-area contact (or NaN input).
  if (!(area2 > 0.0)) return nullptr;
  Vec2 c = r0 + moment6 / (3.0 * area2);
  // The centroid of a convex polygon lies inside its box; clamping only matters for
  // slivers whose area is all rounding, and it keeps the answer inside the overlap.
  c = {std::clamp(c.x, lo.x, hi.x), std::clamp(c.y, lo.y, hi.y)};
  result->area = 0.5 * area2;
  result->centroid = o + c;

  int first_kind = -1;  // on_b of the outgoing edge at the first crossing of a pair
  int best_i = -1;
  int best_j = -1;
  {
    if (crossings == 2) {
      best_i = idx[0];
      best_j = idx[1];
    } else {
      double best = -1.0;
      for (int i = 0; i < crossings; ++i) {
        for (int j = i + 1; j < crossings; ++j) {
          const double d2 = norm_squared(cur->at(idx[j]) - cur->at(idx[i]));
          if (d2 > best) {
            best = d2;
            best_i = idx[i];
            best_j = idx[j];
          }
        }
      }
    }
    if (best_i >= 0) first_kind = on_b[best_i];
  }
  result->crossings = crossings;
  if (crossings >= 2) {
    // p1: where the outline, going counter-clockwise, passes from an edge of a to an
    // edge of b; p2: where it passes from b back to a.
    Vec2 p1 = cur->at(best_i);
    Vec2 p2 = cur->at(best_j);
    const int second_kind = on_b[best_j];
    bool swap_points = false;
    if (first_kind != second_kind) {
      swap_points = first_kind == 0;  // best_i is a b-to-a crossing: it is p2
    } else {
      // Same kind (only with four or more crossings): orient the chord so that its left
      // normal points from a towards b, judged by the vertex means.
      Vec2 ma;
      Vec2 mb;
      for (int k = 0; k < na; ++k) ma += a[k] - o;
      for (int k = 0; k < nb; ++k) mb += b[k] - o;
      ma = ma / static_cast<double>(na);
      mb = mb / static_cast<double>(nb);
      swap_points = dot(perp(p2 - p1), mb - ma) < 0.0;
    }
    if (swap_points) std::swap(p1, p2);
    result->p1 = o + p1;
    result->p2 = o + p2;
  }
  return cur;
}

bool valid_sizes(std::span<const Vec2> a, std::span<const Vec2> b) {
  return a.size() >= 3 && b.size() >= 3 && a.size() <= kMaxPolygonVertices &&
         b.size() <= kMaxPolygonVertices;
}

// The clipping proper for the framed overload, out of line: see frame_distances.
[[gnu::noinline]] Overlap clip_framed(std::span<const Vec2> a, std::span<const Vec2> b,
                                      const Aabb& box_a, const Aabb& box_b, double size,
                                      const PolygonFrame& frame_a, const PolygonFrame& frame_b,
                                      const double* dist) {
  Overlap result;
  if (!valid_sizes(a, b)) return result;  // checked by the caller; tells the compiler so
  Working buf[2];
  Vec2 origin;
  clip_convex(a, b, box_a, box_b, size, &frame_a, &frame_b, dist, &result, buf, &origin);
  return result;
}

// The unframed overloads' clipping (into a zeroed *result), boxes apart rejected first.
const Working* clip_boxed(std::span<const Vec2> a, std::span<const Vec2> b, const Aabb& box_a,
                          const Aabb& box_b, Overlap* result, Working (&buf)[2], Vec2* origin) {
  if (!boxes_meet(box_a, box_b)) return nullptr;
  return clip_convex(a, b, box_a, box_b, pair_size(box_a, box_b), nullptr, nullptr, nullptr, result,
                     buf, origin);
}

}  // namespace

Overlap intersect_convex(std::span<const Vec2> a, std::span<const Vec2> b) {
  Overlap result;
  if (!valid_sizes(a, b)) return result;
  Working buf[2];
  Vec2 origin;
  clip_boxed(a, b, polygon_bounds(a), polygon_bounds(b), &result, buf, &origin);
  return result;
}

Overlap intersect_convex(std::span<const Vec2> a, std::span<const Vec2> b, const Aabb& box_a,
                         const Aabb& box_b) {
  Overlap result;
  if (!valid_sizes(a, b)) return result;
  Working buf[2];
  Vec2 origin;
  clip_boxed(a, b, box_a, box_b, &result, buf, &origin);
  return result;
}

Overlap intersect_convex(std::span<const Vec2> a, std::span<const Vec2> b, const Aabb& box_a,
                         const Aabb& box_b, const PolygonFrame& frame_a,
                         const PolygonFrame& frame_b, bool expect_contact, uint8_t* separating_edge,
                         SeparationSlack* slack) {
  return intersect_convex(FramedPolygon{a, &box_a, &frame_a}, FramedPolygon{b, &box_b, &frame_b},
                          expect_contact, separating_edge, slack);
}

Overlap intersect_convex(const FramedPolygon& pa, const FramedPolygon& pb, bool expect_contact,
                         uint8_t* separating_edge, SeparationSlack* slack) {
  const std::span<const Vec2> a = pa.outline;
  const std::span<const Vec2> b = pb.outline;
  const Aabb& box_a = *pa.box;
  const Aabb& box_b = *pb.box;
  const PolygonFrame& frame_a = *pa.frame;
  const PolygonFrame& frame_b = *pb.frame;
  if (slack != nullptr) slack->slack_m = 0.0;
  if (!valid_sizes(a, b) || !boxes_meet(box_a, box_b)) return {};
  const double size = pair_size(box_a, box_b);
  double dist[kMaxPolygonVertices + 2];
  double most;
  if (frame_distances(a, b, size, frame_a, frame_b, !expect_contact, separating_edge, dist,
                      &most)) {
    // The line that proved it is the one remembered now (with a memory).
    if (slack != nullptr && separating_edge != nullptr) {
      *slack = slack_of(frame_a, frame_b, *separating_edge, most);
    }
    return {};
  }
  const Overlap result = clip_framed(a, b, box_a, box_b, size, frame_a, frame_b, dist);
  // Empty, with no line remembered (frame_distances forgets one that fails), and not
  // searched before: find a line for the next call.
  if (!expect_contact && separating_edge != nullptr && *separating_edge == 0 &&
      !(result.area > 0.0)) {
    *separating_edge = separating_edge_of(a, b, size, frame_b, &most);
    if (slack != nullptr && *separating_edge != kNoEdge) {
      *slack = slack_of(frame_a, frame_b, *separating_edge, most);
    }
  }
  return result;
}

double polygon_frame_edges(std::span<const Vec2> local, double* normal_x, double* normal_y,
                           double* offset, double* inverse_length) {
  double largest = 0.0;
  const std::size_t n = local.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = local[k];
    const Vec2 d = local[k + 1 == n ? 0 : k + 1] - p;
    const double length = norm(d);
    normal_x[k] = -d.y / length;
    normal_y[k] = d.x / length;
    offset[k] = normal_x[k] * p.x + normal_y[k] * p.y;
    inverse_length[k] = 1.0 / length;
    largest = std::max(largest, inverse_length[k]);
  }
  return largest;
}

double polygon_corner_factor(std::span<const Vec2> local) {
  // sin(theta / 2) = sqrt((1 + cos turn) / 2) at each vertex, turn the angle between the
  // edges in and out; the cosine's rounding (a few ulps) moves it by up to about 1e-8
  // near a cusp, which the 1e-7 taken off covers.
  const std::size_t n = local.size();
  double least = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 in = local[k] - local[(k + n - 1) % n];
    const Vec2 out = local[(k + 1) % n] - local[k];
    const double cos_turn = dot(in, out) / (norm(in) * norm(out));
    least = std::min(least, std::sqrt(std::max(0.0, 0.5 * (1.0 + cos_turn))) - 1e-7);
  }
  return least > 0.0 ? 2.02 / least : 0.0;
}

int intersect_convex_polygon(std::span<const Vec2> a, std::span<const Vec2> b, Overlap* overlap,
                             std::span<Vec2> out) {
  Overlap result;
  if (!valid_sizes(a, b)) {
    if (overlap != nullptr) *overlap = result;
    return 0;
  }
  Working buf[2];
  Vec2 origin;
  const Working* poly =
      clip_boxed(a, b, polygon_bounds(a), polygon_bounds(b), &result, buf, &origin);
  if (overlap != nullptr) *overlap = result;
  if (poly == nullptr) return 0;
  const int n = std::min(poly->n, static_cast<int>(out.size()));
  for (int k = 0; k < n; ++k) out[k] = origin + poly->at(k);
  return n;
}

}  // namespace icedem
