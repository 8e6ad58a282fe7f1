#include "core/broadphase.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace icedem {
namespace {

// The cell is made this much larger than the largest small-body box, and also at
// least kAbsoluteMargin times the largest coordinate magnitude, so that rounding in
// the box centres and in the cell-index division can never put two overlapping (or
// touching) boxes two cells apart.
constexpr double kRelativeMargin = 1.01;
constexpr double kAbsoluteMargin = 1e-9;

// The grid never has more than this many cells per small body (plus a constant), so
// that a sparse field spread over a huge area costs O(n) memory and time.
constexpr double kMaxCellsPerBody = 4.0;
constexpr double kMaxCellsConstant = 64.0;

// Without a branch: the order of two neighbours in the grid is close to random, and a
// branch on it would often be mispredicted.
BodyPair ordered_pair(uint32_t a, uint32_t b) {
  const uint32_t lo = b < a ? b : a;
  return {lo, a ^ b ^ lo};
}

// Two doubles processed together (a GNU vector extension: SSE2 on x86-64). Each lane
// does what the scalar code would, so the results are the same bits.
using V2 = double __attribute__((vector_size(16)));

inline V2 load2(const Vec2& p) {
  V2 v;
  std::memcpy(&v, &p, sizeof v);
  return v;
}

inline V2 load2u(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Aabb::overlaps (touching counts) without short-circuit evaluation, so that all four
// comparisons are made (two at a time with SSE2) and no branch depends on the outcome.
inline std::size_t overlap_flag(const Aabb& a, const Aabb& b) {
#if defined(__SSE2__)
  const __m128d m = _mm_and_pd(_mm_cmple_pd(_mm_loadu_pd(&a.lo.x), _mm_loadu_pd(&b.hi.x)),
                               _mm_cmple_pd(_mm_loadu_pd(&b.lo.x), _mm_loadu_pd(&a.hi.x)));
  return _mm_movemask_pd(m) == 3 ? 1 : 0;
#else
  return static_cast<std::size_t>(
      static_cast<unsigned>(a.lo.x <= b.hi.x) & static_cast<unsigned>(b.lo.x <= a.hi.x) &
      static_cast<unsigned>(a.lo.y <= b.hi.y) & static_cast<unsigned>(b.lo.y <= a.hi.y));
#endif
}

}  // namespace

void BroadPhase::find_pairs(std::span<const Aabb> boxes, std::span<const uint8_t> is_large,
                            std::vector<BodyPair>* pairs) {
  assert(boxes.size() == is_large.size());
  pairs->clear();
  box_tests_ = 0;
  small_.clear();
  large_.clear();

  const std::size_t n = boxes.size();
  for (std::size_t k = 0; k < n; ++k) {
    (is_large[k] != 0 ? large_ : small_).push_back(static_cast<uint32_t>(k));
  }
  const std::size_t m = small_.size();
  if (m == 0) return;  // only large bodies (or none): large-large pairs are never reported

  // Extent of the small bodies: largest box side, range of box centres, largest
  // coordinate magnitude. Each is a running max or min, x and y side by side in the two
  // lanes (taking the first of equal values, as std::min and std::max do).
  V2 extent2{0.0, 0.0};
  V2 scale2{0.0, 0.0};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  V2 c_min{kInf, kInf};
  V2 c_max{-kInf, -kInf};
  const V2 half{0.5, 0.5};
  for (const uint32_t b : small_) {
    const V2 lo = load2(boxes[b].lo);
    const V2 hi = load2(boxes[b].hi);
    const V2 ext = hi - lo;
    extent2 = extent2 < ext ? ext : extent2;
    const V2 abs_lo = lo < 0.0 ? -lo : lo;
    const V2 abs_hi = hi < 0.0 ? -hi : hi;
    scale2 = scale2 < abs_lo ? abs_lo : scale2;
    scale2 = scale2 < abs_hi ? abs_hi : scale2;
    const V2 c = half * (lo + hi);
    c_min = c < c_min ? c : c_min;
    c_max = c_max < c ? c : c_max;
  }
  const double max_extent = std::max(extent2[0], extent2[1]);
  const double scale = std::max(scale2[0], scale2[1]);
  const double cx_min = c_min[0], cy_min = c_min[1], cx_max = c_max[0], cy_max = c_max[1];
  const double span_x = cx_max - cx_min;
  const double span_y = cy_max - cy_min;

  double cell = kRelativeMargin * max_extent + kAbsoluteMargin * scale;
  if (!(cell > 0.0)) cell = 1.0;  // every box is the point (0, 0)
  const auto cell_count = [&](double c) {
    return (std::floor(span_x / c) + 1.0) * (std::floor(span_y / c) + 1.0);
  };
  const double max_cells = kMaxCellsPerBody * static_cast<double>(m) + kMaxCellsConstant;
  if (cell_count(cell) > max_cells) {
    // Start where each axis alone has at most max_cells cells (so the count is finite),
    // then grow geometrically: O(log max_cells) steps.
    cell = std::max(cell, std::max(span_x, span_y) / max_cells);
    while (cell_count(cell) > max_cells) cell *= 2.0;
  }
  const auto nx = static_cast<uint32_t>(std::floor(span_x / cell)) + 1;
  const auto ny = static_cast<uint32_t>(std::floor(span_y / cell)) + 1;
  const std::size_t num_cells = std::size_t{nx} * ny;

  // Counting sort of the small bodies by the cell of their box centre.
  cell_of_.resize(m);
  cell_start_.resize(num_cells + 1);
  std::memset(cell_start_.data(), 0, cell_start_.size() * sizeof(uint32_t));
  for (std::size_t k = 0; k < m; ++k) {
    const Aabb& box = boxes[small_[k]];
    const double cx = 0.5 * (box.lo.x + box.hi.x);
    const double cy = 0.5 * (box.lo.y + box.hi.y);
    const uint32_t ix = std::min(static_cast<uint32_t>((cx - cx_min) / cell), nx - 1);
    const uint32_t iy = std::min(static_cast<uint32_t>((cy - cy_min) / cell), ny - 1);
    const uint32_t c = iy * nx + ix;
    cell_of_[k] = c;
    ++cell_start_[c];
  }
  // Inclusive prefix sums: cell_start_[c] is the end of cell c; placing the bodies in
  // reverse order while decrementing turns it into the start (and keeps the order).
  for (std::size_t c = 1; c < num_cells; ++c) cell_start_[c] += cell_start_[c - 1];
  cell_start_[num_cells] = static_cast<uint32_t>(m);
  sorted_.resize(m);
  sorted_boxes_.resize(m);
  for (std::size_t k = m; k-- > 0;) {
    const uint32_t slot = --cell_start_[cell_of_[k]];
    sorted_[slot] = small_[k];
    sorted_boxes_[slot] = boxes[small_[k]];
  }
  // The same boxes as four coordinate arrays, so that one box is tested against two
  // neighbours at once.
  // Lowest box bottom per cell, for skipping the cells above (see below).
  cell_lo_y_.assign(num_cells, kInf);
  for (std::size_t k = 0; k < m; ++k) {
    double& lo = cell_lo_y_[cell_of_[k]];
    lo = std::min(lo, boxes[small_[k]].lo.y);
  }
  for (std::vector<double>* v : {&lo_x_, &lo_y_, &hi_x_, &hi_y_}) v->resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const Aabb& b = sorted_boxes_[k];
    lo_x_[k] = b.lo.x;
    lo_y_[k] = b.lo.y;
    hi_x_[k] = b.hi.x;
    hi_y_[k] = b.hi.y;
  }

  // Candidate pairs are written to found_ unconditionally and kept by advancing the
  // count on overlap: the outcome of a box test is close to random, and a branch on it
  // would be mispredicted about once per test. `make_room` grows found_ (only) so
  // that the next `more` candidates fit.
  std::size_t found = 0;
  const auto make_room = [&](std::size_t more) {
    if (found + more > found_.size()) found_.resize(std::max(2 * found_.size(), found + more));
  };

  // Small-small pairs over the half neighbourhood: the cell itself, its east
  // neighbour and the three cells of the row above. Each pair of neighbouring cells
  // is visited once. Cells are row-major, so the cell and its east neighbour are one
  // contiguous range of sorted_, and so are the (up to) three cells above.
  uint64_t tests = 0;
  for (uint32_t iy = 0; iy < ny; ++iy) {
    for (uint32_t ix = 0; ix < nx; ++ix) {
      const std::size_t c = std::size_t{iy} * nx + ix;
      const uint32_t begin = cell_start_[c];
      const uint32_t end = cell_start_[c + 1];
      if (begin == end) continue;
      const uint32_t east_end = ix + 1 < nx ? cell_start_[c + 2] : end;
      uint32_t north_begin = 0;
      uint32_t north_end = 0;
      double north_lo_y = kInf;  // lowest box bottom among the cells above
      if (iy + 1 < ny) {
        const std::size_t row = std::size_t{iy + 1} * nx;
        const std::size_t west = row + (ix > 0 ? ix - 1 : 0);
        const std::size_t east = row + std::min(ix + 1, nx - 1);
        north_begin = cell_start_[west];
        north_end = cell_start_[east + 1];
        north_lo_y = std::min(std::min(cell_lo_y_[west], cell_lo_y_[row + ix]), cell_lo_y_[east]);
      }
      // Tests in this cell: sum over its b bodies k of (east_end - k - 1) + north size.
      const std::size_t b = end - begin;
      const std::size_t cell_tests =
          b * (east_end - begin) - b * (b + 1) / 2 + b * (north_end - north_begin);
      make_room(cell_tests);
      tests += cell_tests;
      BodyPair* const out = found_.data();
      for (uint32_t k = begin; k < end; ++k) {
        const Aabb box = sorted_boxes_[k];
        const uint32_t body = sorted_[k];
        const V2 ax0{box.lo.x, box.lo.x};
        const V2 ay0{box.lo.y, box.lo.y};
        const V2 ax1{box.hi.x, box.hi.x};
        const V2 ay1{box.hi.y, box.hi.y};
        // Aabb::overlaps (touching counts) of `box` with the neighbours [l, l_end): two
        // at a time, each lane making the scalar comparisons (so the same outcome).
        const auto test_range = [&](uint32_t l, const uint32_t l_end) {
          for (; l + 2 <= l_end; l += 2) {
            const auto hit = (ax0 <= load2u(&hi_x_[l])) & (load2u(&lo_x_[l]) <= ax1) &
                             (ay0 <= load2u(&hi_y_[l])) & (load2u(&lo_y_[l]) <= ay1);
            out[found] = ordered_pair(body, sorted_[l]);
            found += static_cast<std::size_t>(hit[0] & 1);
            out[found] = ordered_pair(body, sorted_[l + 1]);
            found += static_cast<std::size_t>(hit[1] & 1);
          }
          if (l < l_end) {
            out[found] = ordered_pair(body, sorted_[l]);
            found += overlap_flag(box, sorted_boxes_[l]);
          }
        };
        test_range(k + 1, east_end);
        // A box ending below every box above cannot overlap any of them: skip the tests
        // (a branch, taken for the floes in the lower part of their cell), and do not
        // count them (make_room above reserved for them all).
        if (!(box.hi.y < north_lo_y)) {
          test_range(north_begin, north_end);
        } else {
          tests -= north_end - north_begin;
        }
      }
    }
  }

  // Large bodies against every small body. Here a branch on the outcome is cheaper: a
  // wall or a structure touches few of the floes, so it is well predicted, and comparing
  // first along the large box's shorter side rejects most floes at once.
  const auto test_large = [&](const uint32_t big, auto along_x_first) {
    const Aabb box = boxes[big];
    const Aabb* const small_boxes = sorted_boxes_.data();
    for (std::size_t k = 0; k < m; ++k) {
      const Aabb& b = small_boxes[k];
      const bool x = box.lo.x <= b.hi.x && b.lo.x <= box.hi.x;
      const bool y = box.lo.y <= b.hi.y && b.lo.y <= box.hi.y;
      if (along_x_first ? (x && y) : (y && x)) {
        make_room(1);
        found_[found++] = ordered_pair(big, sorted_[k]);
      }
    }
  };
  for (const uint32_t big : large_) {
    const Aabb& box = boxes[big];
    if (box.hi.x - box.lo.x <= box.hi.y - box.lo.y) {
      test_large(big, std::true_type{});
    } else {
      test_large(big, std::false_type{});
    }
  }
  tests += uint64_t{large_.size()} * m;
  box_tests_ = tests;

  // Sort by (first, second): a counting sort by first, then a sort by second of each
  // run of equal first: an insertion sort, a body having only a few neighbours, or
  // std::sort for the long runs (a large body touching many floes). O(pairs + bodies)
  // in a floe field, where a comparison sort of all the pairs would cost about as much
  // as the whole grid pass.
  key_count_.resize(n + 1);
  std::memset(key_count_.data(), 0, key_count_.size() * sizeof(uint32_t));
  uint32_t* const start = key_count_.data();
  for (std::size_t k = 0; k < found; ++k) ++start[found_[k].first + 1];
  for (std::size_t i = 1; i <= n; ++i) start[i] += start[i - 1];
  pairs->resize(found);
  BodyPair* const out = pairs->data();
  // start[b] is where the run of first == b begins; advancing it while placing leaves
  // it at the run's end, which is the next run's beginning.
  for (std::size_t k = 0; k < found; ++k) out[start[found_[k].first]++] = found_[k];
  std::size_t begin = 0;
  for (std::size_t b = 0; b < n; ++b) {
    const std::size_t end = start[b];
    if (end - begin > 64) {
      std::sort(out + begin, out + end, [](BodyPair p, BodyPair q) { return p.second < q.second; });
      begin = end;
      continue;
    }
    for (std::size_t k = begin + 1; k < end; ++k) {
      const BodyPair q = out[k];
      std::size_t l = k;
      for (; l > begin && q.second < out[l - 1].second; --l) out[l] = out[l - 1];
      out[l] = q;
    }
    begin = end;
  }
}

namespace {

// The margin is this fraction of the mean small-body box side. The candidates grow
// with m/D (the neighbours within 2m of a floe's box) and the rebuilds fall as D/m;
// for the kulluk preset's 50 m floes (a rebuild every 58 steps at c = 0.9) the sum is
// near its minimum and flat: callgrind over 300 s at c = 0.9 counts 12.81e9 / 12.79e9
// / 12.84e9 instructions at 0.025 / 0.05 / 0.1 (167 / 84 / 43 rebuilds in 4,842 steps).
constexpr double kSkinFraction = 0.05;

}  // namespace

bool SkinBroadPhase::same_bodies(std::span<const uint8_t> is_large) const {
  const std::size_t n = is_large.size();
  if (grown_.size() != n || is_large_.size() != n) return false;
  return n == 0 || std::memcmp(is_large_.data(), is_large.data(), n) == 0;
}

bool SkinBroadPhase::keeps(std::span<const Aabb> boxes, std::size_t from, std::size_t to) const {
  if (to > grown_.size()) return false;
  // In blocks, without a branch inside one: nearly every call passes, and a failing one
  // stops at the end of its block.
  constexpr std::size_t kBlock = 256;
  for (std::size_t begin = from; begin < to; begin += kBlock) {
    const std::size_t end = std::min(to, begin + kBlock);
    unsigned inside = 1;
    for (std::size_t k = begin; k < end; ++k) {
      const Aabb& b = boxes[k];
      const Aabb& g = grown_[k];
      inside &= static_cast<unsigned>(g.lo.x <= b.lo.x) & static_cast<unsigned>(g.lo.y <= b.lo.y) &
                static_cast<unsigned>(b.hi.x <= g.hi.x) & static_cast<unsigned>(b.hi.y <= g.hi.y);
    }
    if (inside == 0) return false;
  }
  return true;
}

bool SkinBroadPhase::still_valid(std::span<const Aabb> boxes,
                                 std::span<const uint8_t> is_large) const {
  return same_bodies(is_large) && keeps(boxes, 0, boxes.size());
}

void SkinBroadPhase::rebuild(std::span<const Aabb> boxes, std::span<const uint8_t> is_large) {
  ++rebuilds_;
  const std::size_t n = boxes.size();
  double side_sum = 0.0;
  std::size_t small = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (is_large[k] != 0) continue;
    side_sum += (boxes[k].hi.x - boxes[k].lo.x) + (boxes[k].hi.y - boxes[k].lo.y);
    ++small;
  }
  // No small body: no pair either way, and m = 0 keeps the grown boxes the boxes.
  margin_m_ = small > 0 ? kSkinFraction * side_sum / (2.0 * static_cast<double>(small)) : 0.0;
  // lo - m <= lo and hi + m >= hi for any finite m >= 0, rounding included: each box
  // lies in its grown box at the rebuild itself.
  grown_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    grown_[k] = {{boxes[k].lo.x - margin_m_, boxes[k].lo.y - margin_m_},
                 {boxes[k].hi.x + margin_m_, boxes[k].hi.y + margin_m_}};
  }
  is_large_.assign(is_large.begin(), is_large.end());
  grid_.find_pairs(grown_, is_large_, &candidates_);
}

void SkinBroadPhase::update(std::span<const Aabb> boxes, std::span<const uint8_t> is_large) {
  assert(boxes.size() == is_large.size());
  ++calls_;
  if (!still_valid(boxes, is_large)) rebuild(boxes, is_large);
}

void SkinBroadPhase::update(std::span<const Aabb> boxes, std::span<const uint8_t> is_large,
                            bool every_box_kept) {
  assert(boxes.size() == is_large.size());
  ++calls_;
  if (!every_box_kept || !same_bodies(is_large)) rebuild(boxes, is_large);
}

// Every candidate is written to its slot and kept by advancing the count when the
// boxes overlap (the grid's test, branch-free), so the kept ones stay in order.
template <bool kPlaces>
std::size_t SkinBroadPhase::filter_into(std::span<const Aabb> boxes, std::size_t from,
                                        std::size_t to, BodyPair* out, uint32_t* out_place) const {
  std::size_t kept = 0;
  // The second body of a pair is anywhere among the bodies (the first ones come in order):
  // its box is asked for kPrefetchAhead candidates before it is tested, so that the
  // loads of a large field overlap instead of waiting on memory one by one (a hint:
  // nothing read or written changes).
  constexpr std::size_t kPrefetchAhead = 48;
  const std::size_t prefetch_to =
      std::min(to, candidates_.size() - std::min(candidates_.size(), kPrefetchAhead));
  for (std::size_t k = from; k < to; ++k) {
    const BodyPair p = candidates_[k];
    if (k < prefetch_to) __builtin_prefetch(&boxes[candidates_[k + kPrefetchAhead].second]);
    out[kept] = p;
    if constexpr (kPlaces) out_place[kept] = static_cast<uint32_t>(k);
    kept += overlap_flag(boxes[p.first], boxes[p.second]);
  }
  return kept;
}
std::size_t SkinBroadPhase::filter(std::span<const Aabb> boxes, std::size_t from, std::size_t to,
                                   BodyPair* out, uint32_t* out_place) const {
  return filter_into<true>(boxes, from, to, out, out_place);
}

void SkinBroadPhase::find_pairs(std::span<const Aabb> boxes, std::span<const uint8_t> is_large,
                                std::vector<BodyPair>* pairs) {
  update(boxes, is_large);
  const std::size_t count = candidates_.size();
  pairs->resize(count);
  pairs->resize(filter_into<false>(boxes, 0, count, pairs->data(), nullptr));
}

std::vector<BodyPair> find_pairs_brute_force(std::span<const Aabb> boxes,
                                             std::span<const uint8_t> is_large) {
  assert(boxes.size() == is_large.size());
  std::vector<BodyPair> pairs;
  const auto n = static_cast<uint32_t>(boxes.size());
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) {
      if (is_large[i] != 0 && is_large[j] != 0) continue;
      if (boxes[i].overlaps(boxes[j])) pairs.push_back({i, j});
    }
  }
  return pairs;  // generated in (first, second) order
}

}  // namespace icedem
