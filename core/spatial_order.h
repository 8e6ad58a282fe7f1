// Spatial order of floes: a numbering in which floes that are close in the field are
// close in the World's arrays.
//
// The generator numbers its floes in the order of random generators, so in a field of
// 1e5 floes (about 100 MB of per-body arrays) every contact partner is a cache miss,
// and each pass of a step streams the whole field from memory: per floe-step such a
// field costs several times what a field that fits in the cache does. Numbering the
// floes along a Z-order (Morton) curve over cells of the largest floe size keeps the
// partners of a floe within a few hundred bodies of it, in arrays that stay cached.
//
// It is a different numbering of the same floes: the same physics, but sums over a
// body's contacts are taken in another order, so the results differ at the rounding
// level (and a chaotic pack then differs in every trajectory). Runs use it only when
// the scenario asks (numerics.spatial_order, docs/scenarios.md).
//
// Thread safety: pure function.
#pragma once

#include <cstddef>
#include <vector>

#include "core/vec2.h"

namespace icedem {

// The permutation that puts `floes` (valid outlines) in Z-order of their box centres
// on a grid of cells as large as the largest box side: order[k] is the index of the
// floe that comes k-th. Ties (floes in one cell) keep their given order, so the result
// is a pure function of the outlines.
std::vector<std::size_t> spatial_order(const std::vector<std::vector<Vec2>>& floes);

// Reorders `floes` by spatial_order().
void sort_floes_spatially(std::vector<std::vector<Vec2>>* floes);

}  // namespace icedem
