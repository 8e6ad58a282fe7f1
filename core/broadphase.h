// Broad phase: the candidate pairs whose bounding boxes overlap.
//
// Floes go into a uniform grid whose cell is at least as large as the largest floe
// box, so overlapping boxes always sit in the same or adjacent cells and each floe
// is compared only with its neighbours: cost grows linearly with the number of
// floes at a fixed floe size and concentration (the ice fields we simulate). The
// grid is rebuilt every step by a counting sort into reused arrays (no allocation
// once warm); we prefer it to sort-and-sweep because a 1-D sweep over a wide field
// still meets every floe in the same x-strip, and to a tree because the floes are
// of similar size. The few large bodies (structures, walls) are tested against
// every floe box directly: O(floes x large bodies).
//
// Thread safety: a BroadPhase is used by one thread at a time.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/polygon.h"

namespace icedem {

// A candidate pair of body indices, first < second.
struct BodyPair {
  uint32_t first;
  uint32_t second;
  friend bool operator==(BodyPair, BodyPair) = default;
  // Order by (first, second): the pair list is sorted so that results do not depend
  // on grid layout and so that contact history can be merged in one pass.
  friend bool operator<(BodyPair a, BodyPair b) {
    return a.first != b.first ? a.first < b.first : a.second < b.second;
  }
};

class BroadPhase {
 public:
  // Finds every pair (i, j), i < j, whose boxes overlap, where at least one of the two
  // is a small body (`is_large[k]` false). Large-large pairs (a structure against a
  // wall, two walls) are never reported: they do not interact. Writes them sorted
  // into `pairs` (cleared first).
  // REQUIRES: boxes.size() == is_large.size(), every box finite with lo <= hi.
  void find_pairs(std::span<const Aabb> boxes, std::span<const uint8_t> is_large,
                  std::vector<BodyPair>* pairs);

  // Number of box-overlap tests the last find_pairs call performed (grid and large
  // bodies together): a property of the algorithm that tests can bound.
  uint64_t last_box_tests() const { return box_tests_; }

 private:
  std::vector<uint32_t> small_;       // indices of small bodies
  std::vector<uint32_t> large_;       // indices of large bodies
  std::vector<uint32_t> cell_of_;     // per small body (parallel to small_): its cell
  std::vector<uint32_t> cell_start_;  // prefix sums: bodies of cell c at [start[c], start[c+1])
  std::vector<uint32_t> sorted_;      // small body indices sorted by cell
  std::vector<Aabb> sorted_boxes_;    // their boxes, parallel to sorted_ (cache locality)
  std::vector<double> lo_x_, lo_y_;   // the same boxes' corners, one array per coordinate
  std::vector<double> hi_x_, hi_y_;
  std::vector<double> cell_lo_y_;    // per cell: the lowest lo.y of its boxes (inf if empty)
  std::vector<BodyPair> found_;      // pairs in grid order (written branch-free)
  std::vector<uint32_t> key_count_;  // counting-sort run starts over body indices
  uint64_t box_tests_ = 0;           // box tests in the last call
};

// The same pairs as BroadPhase, from a candidate (Verlet, or skin) list that is kept
// from step to step. At a rebuild every box is grown by a margin m on each side, the
// grid finds the pairs of grown boxes (the candidates, sorted) and each body's grown
// box is kept. At a later call, if every body's box still lies inside its kept grown
// box (and the small/large marks are unchanged), every overlapping pair is among the
// candidates (A overlaps B, A inside A', B inside B' => A' overlaps B'), so the
// candidates that pass the grid's own box test are exactly the grid's pairs, in the
// same sorted order: the same bits, whatever happened before. Otherwise it rebuilds.
// The call then costs a containment test per body and a box test per candidate,
// instead of the grid's sort and neighbourhood tests, until a body has moved or turned
// by about m. Large bodies are grown and tested the same way (a wall never moves, a
// moored structure slowly).
//
// Thread safety: used by one thread at a time, except that keeps() and filter(), which
// only read, may run on several threads at once between two calls of update().
class SkinBroadPhase {
 public:
  // Writes into `pairs` exactly what BroadPhase::find_pairs(boxes, is_large, pairs)
  // would. REQUIRES: as BroadPhase::find_pairs.
  void find_pairs(std::span<const Aabb> boxes, std::span<const uint8_t> is_large,
                  std::vector<BodyPair>* pairs);
  // The candidate list since the last rebuild: a place in it names the same pair from
  // one call to the next until rebuilds() changes, so a caller can keep what it learns
  // about a pair (the clipper's memory of a separating line, say) by its place.
  std::span<const BodyPair> candidates() const { return candidates_; }

  // find_pairs in its two halves, for a caller that filters and uses the pairs in the
  // same pieces (World filters a range of candidates and evaluates its pairs on one
  // thread). update() makes the candidate list good for `boxes` (rebuilding it when a
  // box left its grown box or a mark changed); filter() then writes the candidates
  // [from, to) whose boxes overlap to `out`, in order, with their places in the
  // candidate list to `out_place`, and returns how many. Joined in order over
  // consecutive ranges covering [0, candidate_count()), the filtered pieces are
  // find_pairs' pairs, with their places. `out` and `out_place` need room for
  // to - from elements: each candidate is written there before the test decides
  // whether the next one overwrites it.
  // REQUIRES: as find_pairs, and filter's boxes are update's.
  void update(std::span<const Aabb> boxes, std::span<const uint8_t> is_large);
  // update() for a caller that has asked keeps() of every body itself, in a pass over
  // its bodies it makes anyway: `every_box_kept` is the AND of the answers.
  void update(std::span<const Aabb> boxes, std::span<const uint8_t> is_large, bool every_box_kept);
  // Whether the boxes of bodies [from, to) lie in their boxes kept at the last rebuild,
  // grown by m (false if any of them came after it).
  bool keeps(std::span<const Aabb> boxes, std::size_t from, std::size_t to) const;
  std::size_t filter(std::span<const Aabb> boxes, std::size_t from, std::size_t to, BodyPair* out,
                     uint32_t* out_place) const;

  uint64_t calls() const { return calls_; }
  uint64_t rebuilds() const { return rebuilds_; }
  // Candidates kept since the last rebuild, and the margin they were found with, m.
  std::size_t candidate_count() const { return candidates_.size(); }
  double margin_m() const { return margin_m_; }

 private:
  // Every box inside its kept grown box, and the same marks.
  bool still_valid(std::span<const Aabb> boxes, std::span<const uint8_t> is_large) const;
  // The same bodies with the same marks as at the last rebuild.
  bool same_bodies(std::span<const uint8_t> is_large) const;
  void rebuild(std::span<const Aabb> boxes, std::span<const uint8_t> is_large);
  // filter(), with the places written only when kPlaces (find_pairs has no use for them).
  template <bool kPlaces>
  std::size_t filter_into(std::span<const Aabb> boxes, std::size_t from, std::size_t to,
                          BodyPair* out, uint32_t* out_place) const;

  BroadPhase grid_;
  std::vector<Aabb> grown_;           // per body: its box at the last rebuild, grown by m
  std::vector<uint8_t> is_large_;     // the marks at the last rebuild
  std::vector<BodyPair> candidates_;  // pairs of grown boxes, sorted
  double margin_m_ = 0.0;
  uint64_t calls_ = 0;
  uint64_t rebuilds_ = 0;
};

// Reference: every overlapping pair by the all-pairs test, sorted. For tests only.
std::vector<BodyPair> find_pairs_brute_force(std::span<const Aabb> boxes,
                                             std::span<const uint8_t> is_large);

}  // namespace icedem
