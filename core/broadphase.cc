#include "core/broadphase.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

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

BodyPair ordered_pair(uint32_t a, uint32_t b) {
  return a < b ? BodyPair{a, b} : BodyPair{b, a};
}

// Aabb::overlaps (touching counts) without short-circuit evaluation, so that the
// compiler evaluates all four comparisons and no branch depends on the outcome.
inline std::size_t overlap_flag(const Aabb& a, const Aabb& b) {
  return static_cast<std::size_t>(
      static_cast<unsigned>(a.lo.x <= b.hi.x) & static_cast<unsigned>(b.lo.x <= a.hi.x) &
      static_cast<unsigned>(a.lo.y <= b.hi.y) & static_cast<unsigned>(b.lo.y <= a.hi.y));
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
  // coordinate magnitude.
  double max_extent = 0.0;
  double scale = 0.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double cx_min = kInf, cx_max = -kInf, cy_min = kInf, cy_max = -kInf;
  for (const uint32_t b : small_) {
    const Aabb& box = boxes[b];
    max_extent = std::max({max_extent, box.hi.x - box.lo.x, box.hi.y - box.lo.y});
    scale = std::max(
        {scale, std::abs(box.lo.x), std::abs(box.hi.x), std::abs(box.lo.y), std::abs(box.hi.y)});
    const double cx = 0.5 * (box.lo.x + box.hi.x);
    const double cy = 0.5 * (box.lo.y + box.hi.y);
    cx_min = std::min(cx_min, cx);
    cx_max = std::max(cx_max, cx);
    cy_min = std::min(cy_min, cy);
    cy_max = std::max(cy_max, cy);
  }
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
  cell_start_.assign(num_cells + 1, 0);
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
      if (iy + 1 < ny) {
        const std::size_t row = std::size_t{iy + 1} * nx;
        north_begin = cell_start_[row + (ix > 0 ? ix - 1 : 0)];
        north_end = cell_start_[row + std::min(ix + 1, nx - 1) + 1];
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
        for (uint32_t l = k + 1; l < east_end; ++l) {
          out[found] = ordered_pair(body, sorted_[l]);
          found += overlap_flag(box, sorted_boxes_[l]);
        }
        for (uint32_t l = north_begin; l < north_end; ++l) {
          out[found] = ordered_pair(body, sorted_[l]);
          found += overlap_flag(box, sorted_boxes_[l]);
        }
      }
    }
  }

  // Large bodies against every small body.
  for (const uint32_t big : large_) {
    const Aabb box = boxes[big];
    make_room(m);
    BodyPair* const out = found_.data();
    for (std::size_t k = 0; k < m; ++k) {
      out[found] = ordered_pair(big, sorted_[k]);
      found += overlap_flag(box, sorted_boxes_[k]);
    }
  }
  tests += uint64_t{large_.size()} * m;
  box_tests_ = tests;

  // Sort by (first, second): stable counting sort by second, then by first. O(pairs +
  // bodies), where a comparison sort of the pairs would cost about as much as the
  // whole grid pass.
  const auto counting_sort = [&](std::span<const BodyPair> in, BodyPair* out, auto key) {
    key_count_.assign(n + 1, 0);
    for (const BodyPair& q : in) ++key_count_[key(q) + 1];
    for (std::size_t i = 1; i < n; ++i) key_count_[i] += key_count_[i - 1];
    for (const BodyPair& q : in) out[key_count_[key(q)]++] = q;
  };
  by_second_.resize(found);
  pairs->resize(found);
  counting_sort(std::span<const BodyPair>(found_.data(), found), by_second_.data(),
                [](BodyPair q) { return q.second; });
  counting_sort(by_second_, pairs->data(), [](BodyPair q) { return q.first; });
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
