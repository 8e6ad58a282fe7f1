// Ice field generation (see ice_field.h and docs/model.md, "Ice field").
//
// The Voronoi diagram itself comes from Boost.Polygon, which works on 32-bit integer
// coordinates and is exact for them. We use only its topology: for every generator,
// the generators whose cells share an edge with its cell (its Delaunay neighbours).
// The cell, clipped to the domain, is then the domain rectangle cut by the bisector
// half-planes of those neighbours, computed in double precision relative to the
// generator (so that the ~1e3..1e4 m distance from the origin costs no digits). This
// handles the infinite edges of the hull cells without special cases.
#include "core/ice_field.h"

#include <algorithm>
#include <boost/polygon/voronoi.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "core/clip.h"
#include "core/polygon.h"
#include "core/random.h"

namespace icedem {

namespace {

using Poly = std::vector<Vec2>;

// Generators are snapped to integers in [-2^29, 2^29] along the longer side of the
// domain (the same step along both axes, so that the snapped diagram is the image of
// the real one under a similarity).
constexpr double kGridSteps = 1073741824.0;  // 2^30
constexpr double kGridOffset = 536870912.0;  // 2^29

// Vertices closer than this fraction of a cell's size to each other, or to the chord
// of their two neighbours, are dropped: clipping produces them where a bisector passes
// (almost) through a corner, and they would fail the convexity check by rounding.
constexpr double kVertexMergeTolerance = 1e-9;

// Mean caliper diameter of a Voronoi cell of mean area a, as a multiple of sqrt(a),
// for the default two tessellations, boundary cells included: measured 1.355 to 1.388
// over the test grid (c = 0.2..0.9, D = 30..80 m on 1560 x 1180 m). One tessellation
// gives about 1.41, ten about 1.31 (a regular hexagon: 1.2408). Only the first guess of
// the generator count depends on it; with it the search usually ends after one or two
// trials.
constexpr double kSizePerSqrtArea = 1.36;

constexpr int kMaxSearchTrials = 40;

// Keeps the part of the convex polygon `in` where dot(p, d) <= h (Sutherland-Hodgman
// for one half-plane), writing it to `out`.
void clip_half_plane(const Poly& in, Vec2 d, double h, Poly* out) {
  out->clear();
  const std::size_t n = in.size();
  if (n == 0) return;
  Vec2 p = in[n - 1];
  double sp = dot(p, d) - h;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 q = in[k];
    const double sq = dot(q, d) - h;
    if ((sp <= 0.0) != (sq <= 0.0)) {
      const double t = sp / (sp - sq);
      out->push_back(p + (q - p) * t);
    }
    if (sq <= 0.0) out->push_back(q);
    p = q;
    sp = sq;
  }
}

// Removes near-duplicate consecutive vertices and vertices (almost) on the chord of
// their neighbours, in place. `size` is the polygon's extent, m.
void remove_degenerate_vertices(Poly* poly, double size) {
  const double eps = kVertexMergeTolerance * size;
  bool changed = true;
  while (changed && poly->size() >= 3) {
    changed = false;
    // Near-duplicates (the wrap-around pair included).
    Poly& p = *poly;
    std::size_t w = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (w > 0 && norm(p[k] - p[w - 1]) <= eps) {
        changed = true;
        continue;
      }
      p[w++] = p[k];
    }
    p.resize(w);
    while (p.size() >= 2 && norm(p.back() - p.front()) <= eps) {
      p.pop_back();
      changed = true;
    }
    if (p.size() < 3) break;
    // Near-collinear vertices: one at a time, then re-examine.
    const std::size_t n = p.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 a = p[(k + n - 1) % n];
      const Vec2 b = p[(k + 1) % n];
      const Vec2 chord = b - a;
      const double len = norm(chord);
      if (len <= eps || std::abs(cross(chord, p[k] - a)) <= eps * len) {
        p.erase(p.begin() + static_cast<std::ptrdiff_t>(k));
        changed = true;
        break;
      }
    }
  }
  if (poly->size() < 3) poly->clear();
}

// Largest extent of a polygon's bounding box.
double extent(const Poly& p) {
  const Aabb b = polygon_bounds(p);
  return std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
}

// Cells between two polls of IceFieldSpec::keep_going: a few milliseconds of work.
constexpr std::size_t kPollCells = 1024;

// True when the generation should go on (`keep_going` empty or saying so).
bool going(const std::function<bool()>* keep_going) {
  return keep_going == nullptr || !*keep_going || (*keep_going)();
}

Status cancelled() {
  return Status::Cancelled("the ice field generation was cancelled");
}

// Boost's builder calls _insert_new_edge on its output about three times per site as
// it sweeps; polling there (every kPollEdges calls) makes the one long piece of the
// generation, the construction of a diagram of 1e5 sites and more (~0.5-1 s), as
// interruptible as the rest. A stop throws BuildCancelled out of construct_voronoi:
// the builder holds only standard containers, so unwinding frees them, and the
// half-built diagram is discarded. The diagram itself is exactly the plain one (the
// calls are forwarded untouched), so fields and the golden hash do not change.
struct BuildCancelled {};
constexpr std::size_t kPollEdges = 4096;

class CancellableDiagram : public boost::polygon::voronoi_diagram<double> {
 public:
  using Base = boost::polygon::voronoi_diagram<double>;
  explicit CancellableDiagram(const std::function<bool()>* keep_going) : keep_going_(keep_going) {}

  template <typename CT>
  std::pair<void*, void*> _insert_new_edge(const boost::polygon::detail::site_event<CT>& site1,
                                           const boost::polygon::detail::site_event<CT>& site2) {
    poll();
    return Base::_insert_new_edge(site1, site2);
  }
  template <typename CT1, typename CT2>
  std::pair<void*, void*> _insert_new_edge(const boost::polygon::detail::site_event<CT1>& site1,
                                           const boost::polygon::detail::site_event<CT1>& site3,
                                           const boost::polygon::detail::circle_event<CT2>& circle,
                                           void* data12, void* data23) {
    poll();
    return Base::_insert_new_edge(site1, site3, circle, data12, data23);
  }

 private:
  void poll() {
    if (++edges_ % kPollEdges == 0 && !going(keep_going_)) throw BuildCancelled{};
  }
  const std::function<bool()>* keep_going_;
  std::size_t edges_ = 0;
};

// The Voronoi cells (see clipped_voronoi_cells) of `generators`; empty cells all round
// when `keep_going` said stop.
std::vector<Poly> tessellate(std::span<const Vec2> generators, Vec2 lo, Vec2 hi,
                             const std::function<bool()>* keep_going = nullptr) {
  namespace bp = boost::polygon;
  const std::size_t n = generators.size();
  std::vector<Poly> cells(n);
  if (n == 0) return cells;

  const double side = std::max(hi.x - lo.x, hi.y - lo.y);
  const double scale = kGridSteps / side;
  std::vector<bp::point_data<int32_t>> points;
  points.reserve(n);
  std::vector<Vec2> snapped(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double qx = std::round((generators[i].x - lo.x) * scale) - kGridOffset;
    const double qy = std::round((generators[i].y - lo.y) * scale) - kGridOffset;
    points.emplace_back(static_cast<int32_t>(qx), static_cast<int32_t>(qy));
    snapped[i] = {std::clamp(lo.x + (qx + kGridOffset) / scale, lo.x, hi.x),
                  std::clamp(lo.y + (qy + kGridOffset) / scale, lo.y, hi.y)};
  }

  if (!going(keep_going)) return {};
  CancellableDiagram diagram(keep_going);
  try {
    bp::construct_voronoi(points.begin(), points.end(), &diagram);
  } catch (const BuildCancelled&) {
    return {};
  }
  if (!going(keep_going)) return {};

  Poly work;
  Poly next;
  work.reserve(32);
  next.reserve(32);
  std::size_t done = 0;
  for (const auto& cell : diagram.cells()) {
    if (++done % kPollCells == 0 && !going(keep_going)) return {};
    const std::size_t i = cell.source_index();
    const Vec2 g = snapped[i];
    // The domain rectangle relative to the generator, counter-clockwise.
    work = {lo - g, Vec2{hi.x, lo.y} - g, hi - g, Vec2{lo.x, hi.y} - g};
    if (const auto* start = cell.incident_edge()) {
      const auto* e = start;
      do {
        const Vec2 d = snapped[e->twin()->cell()->source_index()] - g;
        clip_half_plane(work, d, 0.5 * dot(d, d), &next);
        std::swap(work, next);
        e = e->next();
      } while (e != start && !work.empty());
    }
    remove_degenerate_vertices(&work, extent(work));
    Poly& out = cells[i];
    out.reserve(work.size());
    for (const Vec2 v : work) out.push_back(v + g);
  }
  return cells;
}

Status invalid(std::string message, FieldRef field) {
  return Status::InvalidArgument(std::move(message), field);
}

std::string num(double v) {
  return message_number(v, 6);
}

// The domain is no scenario field (its errors used to name a path that named none): its
// length (x) and width (y) are the ice field's, so a bad extent names the one it comes
// from (make_field, core/run.cc, names the basin's instead for a towed run).
Status validate_domain(Vec2 lo, Vec2 hi) {
  const bool x_finite = std::isfinite(lo.x) && std::isfinite(hi.x);
  if (!x_finite || !std::isfinite(lo.y) || !std::isfinite(hi.y)) {
    return invalid("the domain corners must be finite",
                   x_finite ? FieldId::kIceFieldWidthM : FieldId::kIceFieldLengthM);
  }
  if (!(lo.x < hi.x) || !(lo.y < hi.y)) {
    return invalid("the domain must have positive length and width (lo < hi)",
                   lo.x < hi.x ? FieldId::kIceFieldWidthM : FieldId::kIceFieldLengthM);
  }
  return Status::Ok();
}

// One trial of the generation with n generators: the tessellated, relaxed and
// scaled field with its report.
Result<IceField> generate_with(const IceFieldSpec& spec, int n) {
  if (!going(&spec.keep_going)) return cancelled();
  Rng rng(spec.seed);
  std::vector<Vec2> generators(static_cast<std::size_t>(n));
  for (Vec2& g : generators) {
    g.x = rng.uniform(spec.lo.x, spec.hi.x);
    g.y = rng.uniform(spec.lo.y, spec.hi.y);
  }
  std::vector<Poly> cells;
  for (int t = 0; t < spec.tessellations; ++t) {
    if (t > 0) {
      generators.clear();
      for (const Poly& c : cells) {
        if (!c.empty()) generators.push_back(polygon_centroid(c));
      }
    }
    cells = tessellate(generators, spec.lo, spec.hi, &spec.keep_going);
    if (cells.size() != generators.size()) return cancelled();  // stopped part-way
  }

  IceField field;
  field.lo = spec.lo;
  field.hi = spec.hi;
  field.floes.reserve(cells.size());
  const double alpha = std::sqrt(spec.concentration);
  for (Poly& c : cells) {
    if (c.empty()) continue;
    const Vec2 centroid = polygon_centroid(c);
    for (Vec2& v : c) v = centroid + (v - centroid) * alpha;
    field.floes.push_back(std::move(c));
  }
  for (std::size_t k = 0; k < field.floes.size(); ++k) {
    if (k % kPollCells == kPollCells - 1 && !going(&spec.keep_going)) return cancelled();
    const Status s = validate_convex_polygon(field.floes[k]);
    if (!s.ok()) {
      return Status::Internal("generated floe " + std::to_string(k) +
                              " is not a valid polygon: " + s.message());
    }
  }
  field.report = describe_field(field.floes, spec.lo, spec.hi);
  field.report.generators = n;
  return field;
}

// Uniform grid over boxes for finding the overlapping pairs among many boxes of
// similar size. Each box is listed in every cell it covers; a pair is reported by
// the one cell holding the lower-left corner of the intersection of the two boxes,
// so each overlapping pair is visited exactly once.
class BoxGrid {
 public:
  BoxGrid(std::span<const Aabb> boxes, Vec2 lo, Vec2 hi) : boxes_(boxes), lo_(lo) {
    const std::size_t n = boxes.size();
    // Cell: the median box extent, enlarged if the grid would have more than ~4 cells
    // per box.
    std::vector<double> ext(n);
    for (std::size_t k = 0; k < n; ++k) {
      ext[k] = std::max(boxes[k].hi.x - boxes[k].lo.x, boxes[k].hi.y - boxes[k].lo.y);
    }
    double h = 0.0;
    if (n > 0) {
      std::nth_element(ext.begin(), ext.begin() + static_cast<std::ptrdiff_t>(n / 2), ext.end());
      h = ext[n / 2];
    }
    const double len = hi.x - lo.x;
    const double wid = hi.y - lo.y;
    const double max_cells = 4.0 * static_cast<double>(std::max<std::size_t>(n, 1));
    h = std::max({h, std::sqrt(len * wid / max_cells), 1e-12 * std::max(len, wid)});
    inv_h_ = 1.0 / h;
    nx_ = static_cast<int>(std::clamp(std::ceil(len * inv_h_), 1.0, max_cells));
    ny_ = static_cast<int>(std::clamp(std::ceil(wid * inv_h_), 1.0, max_cells));

    // Counting sort of (cell, box) entries.
    start_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      for_cells(boxes[k], [&](std::size_t c) { ++start_[c + 1]; });
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    entries_.resize(start_.back());
    for (std::size_t k = 0; k < n; ++k) {
      for_cells(boxes[k], [&](std::size_t c) { entries_[fill[c]++] = static_cast<uint32_t>(k); });
    }
  }

  // Calls f(i, j), i < j, once for each pair of overlapping boxes.
  template <typename F>
  void for_each_pair(F&& f) const {
    for_each_pair_until([&](uint32_t i, uint32_t j) {
      f(i, j);
      return true;
    });
  }

  // The same, stopping as soon as f returns false or more than `max_tests` pairs of
  // boxes sharing a cell have been examined; returns the number examined.
  template <typename F>
  uint64_t for_each_pair_until(F&& f, uint64_t max_tests = UINT64_MAX) const {
    uint64_t tests = 0;
    for (std::size_t c = 0; c + 1 < start_.size(); ++c) {
      for (std::size_t a = start_[c]; a < start_[c + 1]; ++a) {
        for (std::size_t b = a + 1; b < start_[c + 1]; ++b) {
          if (++tests > max_tests) return tests;
          const uint32_t i = std::min(entries_[a], entries_[b]);
          const uint32_t j = std::max(entries_[a], entries_[b]);
          const Aabb& bi = boxes_[i];
          const Aabb& bj = boxes_[j];
          if (!bi.overlaps(bj)) continue;
          const Vec2 corner{std::max(bi.lo.x, bj.lo.x), std::max(bi.lo.y, bj.lo.y)};
          if (cell_of(corner) != c) continue;
          if (!f(i, j)) return tests;
        }
      }
    }
    return tests;
  }

 private:
  int coord(double v, double lo, int cells) const {
    const double q = std::floor((v - lo) * inv_h_);
    return static_cast<int>(std::clamp(q, 0.0, static_cast<double>(cells - 1)));
  }
  std::size_t cell_of(Vec2 p) const {
    return static_cast<std::size_t>(coord(p.y, lo_.y, ny_)) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(coord(p.x, lo_.x, nx_));
  }
  template <typename F>
  void for_cells(const Aabb& b, F&& f) const {
    const int x0 = coord(b.lo.x, lo_.x, nx_);
    const int x1 = coord(b.hi.x, lo_.x, nx_);
    const int y0 = coord(b.lo.y, lo_.y, ny_);
    const int y1 = coord(b.hi.y, lo_.y, ny_);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        f(static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
          static_cast<std::size_t>(x));
      }
    }
  }

  std::span<const Aabb> boxes_;
  Vec2 lo_;
  double inv_h_ = 1.0;
  int nx_ = 1;
  int ny_ = 1;
  std::vector<std::size_t> start_;
  std::vector<uint32_t> entries_;
};

}  // namespace

std::vector<std::vector<Vec2>> clipped_voronoi_cells(std::span<const Vec2> generators, Vec2 lo,
                                                     Vec2 hi,
                                                     const std::function<bool()>& keep_going) {
  return tessellate(generators, lo, hi, keep_going ? &keep_going : nullptr);
}

IceFieldReport describe_field(std::span<const std::vector<Vec2>> floes, Vec2 lo, Vec2 hi) {
  IceFieldReport r;
  r.floes = static_cast<int>(floes.size());
  const double domain_area = (hi.x - lo.x) * (hi.y - lo.y);
  double area = 0.0;
  std::vector<double> sizes;
  sizes.reserve(floes.size());
  for (const auto& f : floes) {
    area += polygon_area(f);
    sizes.push_back(polygon_mean_caliper_diameter(f));
  }
  r.concentration = domain_area > 0.0 ? area / domain_area : 0.0;
  r.concentration_before_exclusion = r.concentration;
  if (sizes.empty()) return r;

  double sum = 0.0;
  r.min_floe_size_m = sizes[0];
  r.max_floe_size_m = sizes[0];
  for (const double s : sizes) {
    sum += s;
    r.min_floe_size_m = std::min(r.min_floe_size_m, s);
    r.max_floe_size_m = std::max(r.max_floe_size_m, s);
  }
  r.mean_floe_size_m = sum / static_cast<double>(sizes.size());

  FloeSizeHistogram& h = r.histogram;
  const double lo_s = r.min_floe_size_m;
  const double hi_s = r.max_floe_size_m;
  if (!(hi_s > lo_s)) {
    h.edges_m = {lo_s, hi_s};
    h.counts = {r.floes};
    return r;
  }
  const int bins = kFloeSizeHistogramBins;
  const double width = (hi_s - lo_s) / bins;
  h.edges_m.resize(static_cast<std::size_t>(bins) + 1);
  for (int k = 0; k <= bins; ++k) h.edges_m[static_cast<std::size_t>(k)] = lo_s + width * k;
  h.edges_m.back() = hi_s;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  for (const double s : sizes) {
    int k = static_cast<int>(std::floor((s - lo_s) / width));
    k = std::clamp(k, 0, bins - 1);
    // Rounding in the bin index: move to the bin whose edges hold s.
    while (k > 0 && s < h.edges_m[static_cast<std::size_t>(k)]) --k;
    while (k < bins - 1 && s >= h.edges_m[static_cast<std::size_t>(k) + 1]) ++k;
    ++h.counts[static_cast<std::size_t>(k)];
  }
  return r;
}

Result<IceField> generate_ice_field(const IceFieldSpec& spec) {
  if (Status s = validate_domain(spec.lo, spec.hi); !s.ok()) return s;
  const double c = spec.concentration;
  if (!std::isfinite(c) || c < 0.0 || c >= 1.0) {
    return invalid("concentration must be in [0, 1); got " + num(c), FieldId::kIceConcentration);
  }
  const double target = spec.mean_floe_size_m;
  if (!std::isfinite(target) || target <= 0.0) {
    return invalid("mean floe size must be positive; got " + num(target),
                   FieldId::kIceMeanFloeSizeM);
  }
  if (spec.tessellations < 1 || spec.tessellations > kMaxTessellations) {
    return invalid("tessellations must be in 1.." + std::to_string(kMaxTessellations) + "; got " +
                       std::to_string(spec.tessellations),
                   FieldId::kIceTessellations);
  }
  const double tol = spec.size_tolerance;
  if (!std::isfinite(tol) || tol <= 0.0 || tol > 0.5) {
    // No scenario field (its error used to name a path that named none): the runs leave
    // the default, so a bad tolerance is the caller's and the error names no field.
    return invalid("size tolerance must be in (0, 0.5]; got " + num(tol), {});
  }
  const double length = spec.hi.x - spec.lo.x;
  const double width = spec.hi.y - spec.lo.y;
  const double diagonal = std::sqrt(length * length + width * width);
  // A single cell is the whole domain, whose mean caliper diameter is its diagonal:
  // floes cannot be larger than sqrt(c) times that.
  const double largest = (c > 0.0 ? std::sqrt(c) : 1.0) * diagonal;
  if (target > largest * (1.0 + tol)) {
    return invalid("a mean floe size of " + num(target) + " m does not fit in the " + num(length) +
                       " x " + num(width) + " m domain at concentration " + num(c) +
                       " (the largest possible, one floe made from the whole domain, measures " +
                       num(largest) + " m)",
                   FieldId::kIceMeanFloeSizeM);
  }

  if (c == 0.0) {
    IceField field;
    field.lo = spec.lo;
    field.hi = spec.hi;
    field.report = describe_field(field.floes, spec.lo, spec.hi);
    return field;
  }

  // First guess: cells of area A / n measure k sqrt(A / n); floes sqrt(c) times that.
  const double domain_area = length * width;
  const double cell_size = target / std::sqrt(c);
  const double estimate =
      domain_area * (kSizePerSqrtArea / cell_size) * (kSizePerSqrtArea / cell_size);
  if (estimate > 1.5 * kMaxIceFieldGenerators) {
    return invalid("a mean floe size of " + num(target) + " m in this domain needs about " +
                       num(estimate) + " floes; at most " + std::to_string(kMaxIceFieldGenerators) +
                       " are supported",
                   FieldId::kIceMeanFloeSizeM);
  }
  int n = static_cast<int>(
      std::clamp(std::round(estimate), 1.0, static_cast<double>(kMaxIceFieldGenerators)));

  // Search on n. Mean size falls roughly as n^(-1/2): without a bracket, step by that
  // law; with generator counts on both sides of the target, interpolate log n linearly
  // in log size, kept strictly inside the bracket (so the bracket always shrinks).
  struct Trial {
    int n = 0;
    double size = 0.0;
  };
  Trial big;    // latest trial with floes too big (size > target): more generators needed
  Trial small;  // latest trial with floes too small
  Trial best;
  for (int trial = 0; trial < kMaxSearchTrials; ++trial) {
    Result<IceField> field = generate_with(spec, n);
    if (!field.ok()) return field;
    const double size = field->report.mean_floe_size_m;
    if (std::abs(size / target - 1.0) <= tol) return field;
    if (best.n == 0 || std::abs(size / target - 1.0) < std::abs(best.size / target - 1.0)) {
      best = {n, size};
    }
    if (size > target) {
      big = {n, size};
    } else {
      small = {n, size};
    }
    double next = 0.0;
    if (big.n > 0 && small.n > 0) {
      const int a = std::min(big.n, small.n);
      const int b = std::max(big.n, small.n);
      if (b - a <= 1) break;
      const double t =
          (std::log(target) - std::log(big.size)) / (std::log(small.size) - std::log(big.size));
      next = std::exp(std::log(big.n) + t * (std::log(small.n) - std::log(big.n)));
      const double margin = std::max(1.0, (b - a) / 16.0);
      next = std::clamp(std::round(next), a + margin, b - margin);
      next = std::clamp(std::round(next), a + 1.0, b - 1.0);
    } else {
      const double ratio = size / target;
      next = std::round(n * ratio * ratio);
      if (size > target) {
        if (n >= kMaxIceFieldGenerators) break;
        next = std::clamp(next, n + 1.0, static_cast<double>(kMaxIceFieldGenerators));
      } else {
        if (n <= 1) break;
        next = std::clamp(next, 1.0, n - 1.0);
      }
    }
    n = static_cast<int>(next);
  }
  return invalid("cannot reach a mean floe size of " + num(target) + " m within " +
                     num(100.0 * tol) + "% in this domain: the closest was " + num(best.size) +
                     " m with " + std::to_string(best.n) +
                     " generators (the domain may be too small for floes this size)",
                 FieldId::kIceMeanFloeSizeM);
}

Result<IceField> explicit_ice_field(std::vector<std::vector<Vec2>> floes, Vec2 lo, Vec2 hi) {
  if (Status s = validate_domain(lo, hi); !s.ok()) return s;
  const std::size_t n = floes.size();
  std::vector<Aabb> boxes(n);
  std::vector<double> areas(n);
  for (std::size_t k = 0; k < n; ++k) {
    const FieldRef floe{FieldId::kIceFloesM, k};
    if (Status s = validate_convex_polygon(floes[k], floe); !s.ok()) return s;
    boxes[k] = polygon_bounds(floes[k]);
    if (boxes[k].lo.x < lo.x || boxes[k].lo.y < lo.y || boxes[k].hi.x > hi.x ||
        boxes[k].hi.y > hi.y) {
      return invalid("floe " + std::to_string(k) + " is not inside the ice domain [" + num(lo.x) +
                         ", " + num(hi.x) + "] x [" + num(lo.y) + ", " + num(hi.y) + "] m",
                     floe);
    }
    areas[k] = polygon_area(floes[k]);
  }
  // The first offending pair in (later index, earlier index) order, so that the
  // error does not depend on the grid.
  uint32_t bad_i = 0;
  uint32_t bad_j = 0;
  double bad_area = 0.0;
  bool found = false;
  const BoxGrid grid(boxes, lo, hi);
  grid.for_each_pair([&](uint32_t i, uint32_t j) {
    if (found && (j > bad_j || (j == bad_j && i > bad_i))) return;
    const double a = intersect_convex(floes[i], floes[j]).area;
    if (a > kFloeOverlapTolerance * std::min(areas[i], areas[j])) {
      found = true;
      bad_i = i;
      bad_j = j;
      bad_area = a;
    }
  });
  if (found) {
    return invalid("floe " + std::to_string(bad_j) + " overlaps floe " + std::to_string(bad_i) +
                       " (overlap area " + num(bad_area) + " m^2)",
                   FieldRef{FieldId::kIceFloesM, bad_j});
  }
  IceField field;
  field.lo = lo;
  field.hi = hi;
  field.floes = std::move(floes);
  field.report = describe_field(field.floes, lo, hi);
  return field;
}

FloeOverlapSearch find_overlapping_floes(std::span<const std::vector<Vec2>> floes, Vec2 lo, Vec2 hi,
                                         std::size_t max_overlaps, uint64_t max_candidates) {
  FloeOverlapSearch out;
  const std::size_t n = floes.size();
  if (n < 2) return out;
  std::vector<Aabb> boxes(n);
  std::vector<double> areas(n);
  for (std::size_t k = 0; k < n; ++k) {
    boxes[k] = polygon_bounds(floes[k]);
    areas[k] = polygon_area(floes[k]);
  }
  const BoxGrid grid(boxes, lo, hi);
  out.candidates = grid.for_each_pair_until(
      [&](uint32_t i, uint32_t j) {
        const double a = intersect_convex(floes[i], floes[j]).area;
        if (a > kFloeOverlapTolerance * std::min(areas[i], areas[j])) {
          out.overlaps.push_back({i, j, a});
          if (out.overlaps.size() >= max_overlaps) {
            out.complete = false;
            return false;
          }
        }
        return true;
      },
      max_candidates);
  if (out.candidates > max_candidates) {
    out.complete = false;
    out.over_budget = true;
  }
  std::sort(out.overlaps.begin(), out.overlaps.end(),
            [](const FloeOverlap& a, const FloeOverlap& b) {
              return a.later != b.later ? a.later < b.later : a.earlier < b.earlier;
            });
  return out;
}

int exclude_overlapping(IceField* field, std::span<const std::vector<Vec2>> obstacles) {
  std::vector<Aabb> obstacle_boxes;
  obstacle_boxes.reserve(obstacles.size());
  for (const auto& o : obstacles) obstacle_boxes.push_back(polygon_bounds(o));
  auto& floes = field->floes;
  std::size_t w = 0;
  for (std::size_t k = 0; k < floes.size(); ++k) {
    const Aabb box = polygon_bounds(floes[k]);
    bool hit = false;
    for (std::size_t o = 0; o < obstacles.size() && !hit; ++o) {
      hit = box.overlaps(obstacle_boxes[o]) && intersect_convex(floes[k], obstacles[o]).area > 0.0;
    }
    if (hit) continue;
    if (w != k) floes[w] = std::move(floes[k]);
    ++w;
  }
  const int removed = static_cast<int>(floes.size() - w);
  floes.resize(w);
  IceFieldReport r = describe_field(floes, field->lo, field->hi);
  r.generators = field->report.generators;
  r.concentration_before_exclusion = field->report.concentration_before_exclusion;
  r.removed_floes = field->report.removed_floes + removed;
  field->report = std::move(r);
  return removed;
}

}  // namespace icedem
