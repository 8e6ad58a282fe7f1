// Ice field generation (docs/model.md §3): a broken-ice field of convex floes in a
// rectangular domain, at a target concentration and mean floe size.
//
// generate_ice_field() places n generators uniformly at random (our seeded Rng) in the
// domain, computes their Voronoi tessellation clipped to the domain (Boost.Polygon's
// voronoi gives the neighbours; each cell is the domain rectangle clipped by the
// bisectors of its neighbours), relaxes it `tessellations - 1` times towards a
// centroidal tessellation (each time the cells' area centroids are the new
// generators), and scales every cell about its centroid by sqrt(c). The number of
// generators is searched for so that the mean floe size meets the request within the
// tolerance. explicit_ice_field() validates user-placed floes instead.
// exclude_overlapping() then removes the floes that overlap structures or walls.
//
// Floe size everywhere here is polygon_mean_caliper_diameter (twice the mean
// centroid-to-vertex distance), in metres. Coordinates are world-frame metres, x along
// the drift. docs/model.md ("Ice field") records the choices made.
//
// Errors are returned as Status (never thrown), naming the offending scenario field
// (kCancelled when IceFieldSpec::keep_going said stop): kIceConcentration,
// kIceMeanFloeSizeM, kIceTessellations, kIceFieldLengthM or kIceFieldWidthM for a bad
// domain extent, FieldRef{kIceFloesM, k} for explicit floe k; a bad size_tolerance (no
// scenario field) names none.
//
// Thread safety: pure functions of their arguments (no shared state); a call may run
// on any thread concurrently with others.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/status.h"
#include "core/vec2.h"

namespace icedem {

// Largest number of generators generate_ice_field() will use (a request that would
// need more is refused on kIceMeanFloeSizeM): bounds memory and time.
inline constexpr int kMaxIceFieldGenerators = 4'000'000;
// Largest `tessellations` accepted (many relaxations make unnaturally round floes and
// cost one Voronoi diagram each per trial).
inline constexpr int kMaxTessellations = 100;

struct IceFieldSpec {
  Vec2 lo;  // domain rectangle, m; REQUIRES lo < hi component-wise, finite
  Vec2 hi;
  double concentration = 0.5;      // target area fraction, [0, 1); 0 = open water (no floes)
  double mean_floe_size_m = 50.0;  // requested mean caliper diameter, > 0
  int tessellations = 2;           // Voronoi tessellations, 1..kMaxTessellations (1 = plain)
  uint64_t seed = 1;
  double size_tolerance = 0.02;  // accepted |achieved / requested - 1| of the mean size, (0, 0.5]
  // Asked every few thousand cells (and between the phases of each trial) whether to
  // go on; false stops the generation with kCancelled. Empty = never stop. Lets a
  // caller cancel a huge field within a fraction of a second without the generator
  // knowing about threads or clocks.
  std::function<bool()> keep_going;
};

// Floe size distribution: counts[k] floes have a size in [edges_m[k], edges_m[k+1])
// (the last bin is closed on the right). 20 equal bins from the smallest to the largest
// floe size; a single bin [size, size] when all floes have the same size; no bins
// (both vectors empty) when there is no floe. edges_m.size() == counts.size() + 1
// whenever there is a floe.
struct FloeSizeHistogram {
  std::vector<double> edges_m;
  std::vector<int> counts;
};
inline constexpr int kFloeSizeHistogramBins = 20;

struct IceFieldReport {
  int floes = 0;
  int generators = 0;          // Voronoi generators used (0 for an explicit field)
  double concentration = 0.0;  // achieved now: total floe area / domain area
  // Achieved before any exclude_overlapping() (equal to `concentration` until then).
  double concentration_before_exclusion = 0.0;
  double mean_floe_size_m = 0.0;  // over the floes; all three 0 when there is no floe
  double min_floe_size_m = 0.0;
  double max_floe_size_m = 0.0;
  FloeSizeHistogram histogram;
  int removed_floes = 0;  // removed by exclude_overlapping() (all calls together)
};

struct IceField {
  Vec2 lo;  // the domain rectangle, m
  Vec2 hi;
  // Convex counter-clockwise outlines (world frame, m), each valid for
  // validate_convex_polygon, inside the domain, no two overlapping.
  std::vector<std::vector<Vec2>> floes;
  IceFieldReport report;
};

// docs/model.md §3, steps 1-5 and 7. The result is a pure function of the spec (the same
// spec gives the same floes, bit for bit, on the same build). Errors:
// InvalidArgument naming the offending field for an invalid spec; on
// kIceMeanFloeSizeM also when the domain is too small for floes of that size or
// the size cannot be met within the tolerance.
Result<IceField> generate_ice_field(const IceFieldSpec& spec);

// Two floes overlap when their common area exceeds this fraction of the smaller one's
// area: sharing an edge (or rounding at the level of the coordinates' last digits) is
// not an overlap.
inline constexpr double kFloeOverlapTolerance = 1e-9;

// User-placed floes. Each must be a valid convex counter-clockwise polygon
// (validate_convex_polygon; field FieldRef{kIceFloesM, k}), lie inside the domain [lo, hi]
// (touching its boundary is allowed), and overlap no other floe (an overlap area above
// kFloeOverlapTolerance of the smaller floe's area is an error naming both indices, on the
// field of the later one). Cost grows about linearly with the number of floes for
// floes of similar size (a uniform grid over the floe boxes).
Result<IceField> explicit_ice_field(std::vector<std::vector<Vec2>> floes, Vec2 lo, Vec2 hi);

// One overlapping pair found by find_overlapping_floes: indices, earlier < later.
struct FloeOverlap {
  std::size_t earlier = 0;
  std::size_t later = 0;
  double area_m2 = 0.0;
};
struct FloeOverlapSearch {
  std::vector<FloeOverlap> overlaps;  // sorted by (later, earlier)
  bool complete = true;               // false: stopped at max_overlaps or at the candidate budget
  bool over_budget = false;           // stopped because the candidates exceeded max_candidates
  uint64_t candidates = 0;            // box pairs examined
};

// The pairs of `floes` that overlap (as explicit_ice_field judges it), found with the
// same grid over their boxes, for reporting every offending pair at once (api/ checks
// a request's floes with it before accepting the job). Stops after `max_overlaps`
// pairs, or once more than `max_candidates` box pairs have been examined (floes of very
// unequal size or packed slivers: the grid degrades towards all pairs, and the caller
// refuses such a field rather than spend unbounded time on it).
// REQUIRES: every floe valid for validate_convex_polygon; lo < hi.
FloeOverlapSearch find_overlapping_floes(std::span<const std::vector<Vec2>> floes, Vec2 lo, Vec2 hi,
                                         std::size_t max_overlaps, uint64_t max_candidates);

// docs/model.md §3.6: removes every floe whose overlap with any obstacle (structure or wall
// outline) has positive area, keeping the others in order; adds the number removed to
// report.removed_floes and recomputes the rest of the report (except `generators`
// and `concentration_before_exclusion`). Returns the number removed.
// REQUIRES: field != nullptr; every obstacle valid for validate_convex_polygon.
int exclude_overlapping(IceField* field, std::span<const std::vector<Vec2>> obstacles);

// The report of `floes` in the domain [lo, hi]: count, concentration (also stored as
// concentration_before_exclusion), size statistics and histogram. generators and
// removed_floes are left 0. REQUIRES: lo < hi; floes valid polygons.
IceFieldReport describe_field(std::span<const std::vector<Vec2>> floes, Vec2 lo, Vec2 hi);

// The Voronoi tessellation of `generators` clipped to the rectangle [lo, hi]: cells[i]
// is the cell of generators[i] (counter-clockwise, consecutive near-duplicate and
// near-collinear vertices removed), or empty when generators[i] repeats an earlier
// generator after quantisation (the generators are snapped to an integer grid of
// about 2^30 steps over the longer side of the domain, which Boost.Polygon requires;
// the cells are those of the snapped points). Exposed for tests and reuse.
// `keep_going`, when given, is asked before and after the diagram is built, every
// 4,096 edges while it is built and every 1,024 cells after: a "no" gives an empty
// result at once. REQUIRES: lo < hi; every generator inside [lo, hi].
std::vector<std::vector<Vec2>> clipped_voronoi_cells(std::span<const Vec2> generators, Vec2 lo,
                                                     Vec2 hi,
                                                     const std::function<bool()>& keep_going = {});

}  // namespace icedem
