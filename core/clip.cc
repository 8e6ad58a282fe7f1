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
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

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

// A point stored without Vec2's default member initialisers, so that the stack
// buffers below are not zeroed on every call (that alone doubled the cost of a
// floe-floe contact).
struct RawPoint {
  double x;
  double y;
  Vec2 get() const { return {x, y}; }
  void set(Vec2 p) {
    x = p.x;
    y = p.y;
  }
};

// A working polygon: vertices and, for the edge from v[k] to v[k+1], whether it lies
// on an edge line of b (1) or on an edge of a (0). Deliberately left uninitialised:
// only the first n entries are ever read.
struct Working {
  int n;
  RawPoint v[kCapacity];
  uint8_t on_b[kCapacity];

  Vec2 at(int k) const { return v[k].get(); }
  void push(Vec2 p, uint8_t tag) {
    // A valid convex input gains at most one vertex per clip, so n_a + n_b <= kCapacity
    // vertices suffice; the guard only protects memory against numerically degenerate
    // input (long runs of collinear vertices along a clip line).
    if (n < kCapacity) {
      v[n].set(p);
      on_b[n] = tag;
      ++n;
    }
  }
};

struct Box {
  Vec2 lo;
  Vec2 hi;
};

Box bounds_of(std::span<const Vec2> poly) {
  Box box{poly[0], poly[0]};
  for (const Vec2 p : poly) {
    box.lo.x = std::min(box.lo.x, p.x);
    box.lo.y = std::min(box.lo.y, p.y);
    box.hi.x = std::max(box.hi.x, p.x);
    box.hi.y = std::max(box.hi.y, p.y);
  }
  return box;
}

// Where the segment p-q crosses the clip line, given the side values sp, sq of strictly
// opposite signs (so the division is safe). Interpolating from the endpoint nearer the
// line keeps the rounding proportional to that (short) distance: it matters for the
// thin slivers of slight overlaps.
Vec2 crossing_point(Vec2 p, Vec2 q, double sp, double sq) {
  if (std::abs(sp) <= std::abs(sq)) return p + (q - p) * (sp / (sp - sq));
  return q + (p - q) * (sq / (sq - sp));
}

// The core: clips a by b using the two buffers `buf`, fills `*result`, and returns the
// buffer that holds the overlap polygon in coordinates relative to `*origin`, or
// nullptr when the overlap has no area.
const Working* clip_convex(std::span<const Vec2> a, std::span<const Vec2> b, Overlap* result,
                           Working (&buf)[2], Vec2* origin) {
  *result = Overlap{};
  const int na = static_cast<int>(a.size());
  const int nb = static_cast<int>(b.size());
  if (na < 3 || nb < 3 || na > kMaxPolygonVertices || nb > kMaxPolygonVertices) return nullptr;

  // Quick rejection on the bounding boxes.
  const Box box_a = bounds_of(a);
  const Box box_b = bounds_of(b);
  if (!(box_a.lo.x <= box_b.hi.x && box_b.lo.x <= box_a.hi.x && box_a.lo.y <= box_b.hi.y &&
        box_b.lo.y <= box_a.hi.y)) {
    return nullptr;
  }
  const Vec2 o{0.5 * (std::max(box_a.lo.x, box_b.lo.x) + std::min(box_a.hi.x, box_b.hi.x)),
               0.5 * (std::max(box_a.lo.y, box_b.lo.y) + std::min(box_a.hi.y, box_b.hi.y))};
  *origin = o;
  const double size = std::max({box_a.hi.x - box_a.lo.x, box_a.hi.y - box_a.lo.y,
                                box_b.hi.x - box_b.lo.x, box_b.hi.y - box_b.lo.y});
  // Largest coordinate magnitude: the input vertices are only known to its rounding.
  const double magnitude = std::max(
      {std::abs(box_a.lo.x), std::abs(box_a.lo.y), std::abs(box_a.hi.x), std::abs(box_a.hi.y),
       std::abs(box_b.lo.x), std::abs(box_b.lo.y), std::abs(box_b.hi.x), std::abs(box_b.hi.y)});

  buf[0].n = 0;
  Working* cur = &buf[0];
  Working* next = &buf[1];
  for (int k = 0; k < na; ++k) cur->push(a[k] - o, 0);

  // The working polygon always lies inside a, so inside the disk of a's box centre and
  // the farthest vertex from it. An edge line of b that has the whole disk on its inner
  // side cannot cut the working polygon and is skipped for the price of one cross
  // product: most of the 64 edges of a structure, about half those of a floe. The
  // margin (far above rounding) only makes the skip test conservative.
  const Vec2 disk_c = (box_a.lo + box_a.hi) * 0.5 - o;
  double disk_r2 = 0.0;
  for (int k = 0; k < na; ++k) disk_r2 = std::max(disk_r2, norm_squared(cur->at(k) - disk_c));
  const double disk_r = std::sqrt(disk_r2) * (1.0 + 1e-9) + 1e-12 * size;
  const double disk_rm2 = disk_r * disk_r;

  double s[kCapacity];
  for (int j = 0; j < nb; ++j) {
    const Vec2 base = b[j] - o;
    const Vec2 dir = (b[j + 1 == nb ? 0 : j + 1] - o) - base;
    const double sc = cross(dir, disk_c - base);
    if (sc > 0.0 && sc * sc > disk_rm2 * norm_squared(dir)) continue;
    // s > 0: strictly inside (left of) the edge line of b; s < 0: outside.
    bool any_out = false;
    bool any_in = false;
    const int n = cur->n;
    for (int k = 0; k < n; ++k) {
      s[k] = cross(dir, cur->at(k) - base);
      if (s[k] < 0.0) {
        any_out = true;
      } else if (s[k] >= 0.0) {
        any_in = true;
      }  // NaN is neither: the polygon is dropped below.
    }
    if (!any_in) return nullptr;  // a lies wholly outside this edge line: no overlap
    if (!any_out) continue;       // this edge line does not cut the working polygon

    next->n = 0;
    for (int k = 0; k < n; ++k) {
      const int k1 = k + 1 == n ? 0 : k + 1;
      const double sp = s[k];
      const double sq = s[k1];
      const Vec2 p = cur->at(k);
      if (sp >= 0.0) {
        if (sq >= 0.0) {
          next->push(p, cur->on_b[k]);
        } else if (sp > 0.0) {
          // Leaves the half-plane between p and q: p, then the exit point, from which the
          // outline runs along this edge line of b.
          next->push(p, cur->on_b[k]);
          next->push(crossing_point(p, cur->at(k1), sp, sq), 1);
        } else {
          next->push(p, 1);  // leaves exactly at p
        }
      } else if (sq > 0.0) {
        // Enters between p and q (when sq == 0 it enters exactly at q, pushed next).
        next->push(crossing_point(p, cur->at(k1), sp, sq), cur->on_b[k]);
      }
    }
    std::swap(cur, next);
    if (cur->n == 0) return nullptr;
  }

  // Merge near-coincident consecutive vertices: drop v[k] when the edge from it is
  // degenerate. The kept v[k+1] keeps its outgoing tag; its incoming edge becomes the
  // one that came into v[k], so the tags stay consistent.
  {
    const double tol = kMergeTolerance * size + kMergeUlps * kEpsilon * magnitude;
    const double tol2 = tol * tol;
    const int n = cur->n;
    const Vec2 first = cur->at(0);
    int m = 0;
    for (int k = 0; k < n; ++k) {
      const Vec2 q = k + 1 == n ? first : cur->at(k + 1);
      if (norm_squared(q - cur->at(k)) <= tol2) continue;
      cur->v[m] = cur->v[k];
      cur->on_b[m] = cur->on_b[k];
      ++m;
    }
    cur->n = m;
  }
  const int n = cur->n;
  if (n < 3) return nullptr;

  // Area and centroid relative to the first vertex of the overlap.
  const Vec2 r0 = cur->at(0);
  double area2 = 0.0;
  Vec2 moment6;
  Vec2 lo = r0;
  Vec2 hi = r0;
  Vec2 prev = cur->at(1) - r0;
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
  }
  // Touching only, or the rounding of a zero-area contact (or NaN input).
  if (!(area2 > 0.0)) return nullptr;
  Vec2 c = r0 + moment6 / (3.0 * area2);
  // The centroid of a convex polygon lies inside its box; clamping only matters for
  // slivers whose area is all rounding, and it keeps the answer inside the overlap.
  c = {std::clamp(c.x, lo.x, hi.x), std::clamp(c.y, lo.y, hi.y)};
  result->area = 0.5 * area2;
  result->centroid = o + c;

  // Crossing points: vertices where an edge of a meets an edge line of b.
  int first_kind = -1;  // on_b of the outgoing edge at the first crossing of a pair
  int crossings = 0;
  int best_i = -1;
  int best_j = -1;
  {
    int idx[kCapacity];
    for (int k = 0; k < n; ++k) {
      const uint8_t in_tag = cur->on_b[k == 0 ? n - 1 : k - 1];
      if (in_tag != cur->on_b[k]) idx[crossings++] = k;
    }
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
    if (best_i >= 0) first_kind = cur->on_b[best_i];
  }
  result->crossings = crossings;
  if (crossings >= 2) {
    // p1: where the outline, going counter-clockwise, passes from an edge of a to an
    // edge of b; p2: where it passes from b back to a.
    Vec2 p1 = cur->at(best_i);
    Vec2 p2 = cur->at(best_j);
    const int second_kind = cur->on_b[best_j];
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

}  // namespace

Overlap intersect_convex(std::span<const Vec2> a, std::span<const Vec2> b) {
  Overlap result;
  Working buf[2];
  Vec2 origin;
  clip_convex(a, b, &result, buf, &origin);
  return result;
}

int intersect_convex_polygon(std::span<const Vec2> a, std::span<const Vec2> b, Overlap* overlap,
                             std::span<Vec2> out) {
  Overlap result;
  Working buf[2];
  Vec2 origin;
  const Working* poly = clip_convex(a, b, &result, buf, &origin);
  if (overlap != nullptr) *overlap = result;
  if (poly == nullptr) return 0;
  const int n = std::min(poly->n, static_cast<int>(out.size()));
  for (int k = 0; k < n; ++k) out[k] = origin + poly->at(k);
  return n;
}

}  // namespace icedem
