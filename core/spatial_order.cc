#include "core/spatial_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "core/polygon.h"

namespace icedem {
namespace {

// The bits of v spread to the even positions of the result (v < 2^32).
uint64_t spread_bits(uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}

}  // namespace

std::vector<std::size_t> spatial_order(const std::vector<std::vector<Vec2>>& floes) {
  const std::size_t n = floes.size();
  std::vector<Vec2> centre(n);
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double cell = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Aabb box = polygon_bounds(floes[k]);
    centre[k] = (box.lo + box.hi) * 0.5;
    lo = {std::min(lo.x, centre[k].x), std::min(lo.y, centre[k].y)};
    cell = std::max({cell, box.hi.x - box.lo.x, box.hi.y - box.lo.y});
  }
  if (!(cell > 0.0)) cell = 1.0;
  // A cell index is at most 2^31: a field up to 2^31 floe sizes across keeps its order
  // (beyond, the far floes share the last cell and keep their given order).
  const auto index = [&](double d) {
    return static_cast<uint64_t>(std::min(std::floor(d / cell), 2147483648.0));
  };
  std::vector<std::pair<uint64_t, std::size_t>> keyed(n);
  for (std::size_t k = 0; k < n; ++k) {
    const uint64_t ix = index(centre[k].x - lo.x);
    const uint64_t iy = index(centre[k].y - lo.y);
    keyed[k] = {spread_bits(ix) | spread_bits(iy) << 1, k};
  }
  std::sort(keyed.begin(), keyed.end());  // (key, index): ties in the given order
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keyed[k].second;
  return order;
}

void sort_floes_spatially(std::vector<std::vector<Vec2>>* floes) {
  const std::vector<std::size_t> order = spatial_order(*floes);
  std::vector<std::vector<Vec2>> sorted;
  sorted.reserve(order.size());
  for (const std::size_t k : order) sorted.push_back(std::move((*floes)[k]));
  *floes = std::move(sorted);
}

}  // namespace icedem
