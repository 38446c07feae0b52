// An indexed min-heap in three tiers, with the interface and the order of BasicIndexedHeap (the
// same total order: key, tie, state index), for a queue whose pops take states inserted a few
// thousand insertions before, as MRA*'s anchor does (docs/architecture.md, "The anchor's heap").
//
// Why: MRA*'s anchor orders by g + h0 with a consistent h0, so it expands a band of the map and
// pops states it inserted 2,000-16,000 insertions earlier (Octopus problem 36: 97% of its 2.5 M
// pops), while the heap holds millions of entries. In one heap of millions, a pop's sift-down
// follows the band's entries through cold cache lines at every level. Here new states enter a
// small young tier; when it holds `limit` entries the previous young tier moves into the old tier
// and the full one becomes the previous, so a state stays young for at least `limit` insertions.
// The band's pops and inserts then run in two small heaps that stay in cache; only states left
// over after two generations reach the large old tier. A pop takes the smallest of the three
// tops, so the heap pops exactly what one heap of the same entries pops.
//
// A decrease-key stays in the tier that holds the state. Every tier writes its positions into one
// shared lane (TaggedLanePositions: the top two bits name the tier), so finding a state's tier
// costs no more than finding its position. `limit` 0 puts every state in the old tier: one plain
// heap. Tiers hold at most 2^30 - 1 entries each.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <mra/search/indexed_heap.hpp>
#include <mra/search/zeroed_array.hpp>
#include <stdexcept>

namespace mra::search {

class GenerationalHeap {
 public:
  using Tier = BasicIndexedHeap<TaggedLanePositions>;

  // The lane of `array` this heap's positions use (as LanePositions::bind), and the young tier's
  // size (0: no young tiers).
  void bind(ZeroedArray<uint32_t>* array, uint32_t shift, uint32_t lane, uint32_t limit) {
    for (uint32_t t = 0; t < 3; ++t) tiers_[t].positions().bind(array, shift, lane, t);
    lane_.bind(array, shift, lane);
    limit_ = limit;
  }

  bool empty() const { return best_ < 0; }
  size_t size() const { return tiers_[0].size() + tiers_[1].size() + tiers_[2].size(); }
  double min_key() const {
    return best_ < 0 ? std::numeric_limits<double>::infinity() : tiers_[best_].min_key();
  }
  uint32_t top() const { return tiers_[best_].top(); }
  double top_tie() const { return tiers_[best_].top_tie(); }
  bool contains(uint32_t id) const { return lane_.has(id); }

  void reset() {
    for (Tier& t : tiers_) t.reset();
    young_ = 1;
    best_ = -1;
  }
  void prefault(size_t entries) {
    tiers_[0].prefault(entries);
    tiers_[1].prefault(entries);
    tiers_[2].prefault(entries);
  }
  void clear() {
    for (Tier& t : tiers_) t.clear();
    best_ = -1;
  }

  // As BasicIndexedHeap::push_or_decrease.
  void push_or_decrease(uint32_t id, double key, double tie) {
    const uint32_t raw = lane_.raw(id);
    if (raw != 0) {
      const uint32_t tier = raw >> TaggedLanePositions::kTagShift;
      tiers_[tier].push_or_decrease(id, key, tie);
      // Only a key that dropped can change the best top.
      if (tier != uint32_t(best_) && tiers_[tier].top() == id) choose_best();
      return;
    }
    if (limit_ == 0) {
      push_old(id, key, tie);
    } else {
      tiers_[young_].push_new(id, key, tie);
      if (tiers_[young_].size() >= limit_) rotate();
    }
    choose_best();
  }

  uint32_t pop() {
    const uint32_t id = tiers_[best_].pop();
    choose_best();
    return id;
  }

  // The i-th entry over the tiers (i < size()), in no particular order.
  uint32_t id_at(size_t i) const {
    for (const Tier& t : tiers_) {
      if (i < t.size()) return t.id_at(i);
      i -= t.size();
    }
    return BasicIndexedHeap<TaggedLanePositions>::kAbsent;
  }

  // As BasicIndexedHeap::rekey, in every tier.
  template <class KeyOf>
  void rekey(KeyOf key_of) {
    for (Tier& t : tiers_) t.rekey(key_of);
    choose_best();
  }

  size_t memory_bytes() const {
    return tiers_[0].memory_bytes() + tiers_[1].memory_bytes() + tiers_[2].memory_bytes();
  }

  // For tests: the entries of tier t (0 old, 1 and 2 young).
  size_t tier_size(uint32_t t) const { return tiers_[t].size(); }

 private:
  void push_old(uint32_t id, double key, double tie) {
    if (tiers_[0].size() >= TaggedLanePositions::kPositionMask)
      throw std::length_error("a GenerationalHeap tier holds at most 2^30 - 1 entries");
    tiers_[0].push_new(id, key, tie);
  }
  // The young tier is full: the previous one moves into the old tier and becomes the young one,
  // empty; the full one is the previous.
  void rotate() {
    Tier& previous = tiers_[3 - young_];
    if (tiers_[0].size() + previous.size() > TaggedLanePositions::kPositionMask)
      throw std::length_error("a GenerationalHeap tier holds at most 2^30 - 1 entries");
    previous.move_all_into(tiers_[0]);
    young_ = 3 - young_;
  }
  void choose_best() {
    int best = -1;
    for (int t = 0; t < 3; ++t)
      if (!tiers_[t].empty() && (best < 0 || tiers_[t].top_before(tiers_[best]))) best = t;
    best_ = best;
  }

  Tier tiers_[3];
  LanePositions lane_;
  uint32_t limit_ = 0;
  uint32_t young_ = 1;  // the tier new states enter (1 or 2)
  int best_ = -1;       // the tier whose top goes first, -1 when all are empty
};

}  // namespace mra::search
