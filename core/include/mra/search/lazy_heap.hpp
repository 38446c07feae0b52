// The engine's OPEN lists: a binary min-heap in IndexedHeap's total order (heap_entry.hpp) that
// keeps no positions. A lower key for a state already in the heap is pushed as a second entry
// (lazy decrease-key); the older entry stays behind it and is dropped when it reaches the top.
//
// Why: IndexedHeap writes a state's position at every level a sift moves it, and on a large search
// those writes go to states all over the map; MRA* (Alg. 1) keeps each state in up to four heaps,
// and those stores were the largest part of its cost per expansion over WA-High's (issue 8,
// seventh and eighth passes in docs/benchmarks.md). Here a sift moves entries only.
//
// What the heap knows per state is one presence flag, in its lane of an array the engine shares
// among its queues (lane q of state s at (s << shift) | q): set on push, cleared on pop. It is
// written once per push and pop, not per level. An entry is stale iff its state's flag is clear:
//   - a state's entries are pushed with keys that never rise (g only improves, h is fixed per
//     queue, and the tie and the id are the state's), so its newest entry is its smallest, and
//     it pops first (or an equal copy of it does);
//   - popping it clears the flag, so every older entry of that state is stale from then on, and
//     pop() drops stale entries from the top before it returns. The top is therefore never stale
//     after any push or pop, and empty(), top(), min_key() and top_tie() read a valid entry;
//   - a state pushed again after its pop (possible only where the engine drops a state without
//     closing it, MraVariant::kSharedActions) sets the flag again; its new entry is smaller than
//     or equal to every old one, so it still pops first and clears the flag for them.
// The valid entries are then exactly IndexedHeap's nodes, and as the order is total, the pops
// are the same states in the same order: the searches are identical. size() counts valid
// entries (the states present), as IndexedHeap's does; the stored entries are at most one per
// push.
//
// Precondition (the engine's offer() meets it): a push of a present state never carries a larger
// key than its present one. IndexedHeap ignores such a push; this heap cannot tell.
#pragma once

#include <mra/search/heap_entry.hpp>
#include <mra/search/zeroed_array.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>

namespace mra::search {

class LazyHeap {
 public:
  // The engine grows `present` for every state it numbers, resets it and counts its memory.
  void bind(ZeroedArray<uint8_t>* present, uint32_t shift, uint32_t lane) {
    present_ = present;
    shift_ = shift;
    lane_ = lane;
  }

  bool empty() const { return nodes_.empty(); }
  size_t size() const { return count_; }
  double min_key() const {
    return nodes_.empty() ? std::numeric_limits<double>::infinity() : nodes_[0].key;
  }
  uint32_t top() const { return nodes_[0].id; }
  // The tie value of the top (the engine's h of the top in this queue's heuristic).
  double top_tie() const { return nodes_[0].tie; }
  bool contains(uint32_t id) const { return flag(id) != 0; }

  // Empties the heap for a new search (its memory kept: ZeroedArray::reset); the engine resets
  // the flags.
  void reset() {
    nodes_.reset();
    count_ = 0;
  }

  // Inserts `id` with this key, or (present) adds the entry of its lower key.
  void push_or_decrease(uint32_t id, double key, double tie) {
    uint8_t& present = flag(id);
    if (present == 0) {
      present = 1;
      ++count_;
    }
    nodes_.push_back(HeapEntry{key, tie, id});
    sift_up(uint32_t(nodes_.size() - 1));
  }

  uint32_t pop() {
    const uint32_t id = nodes_[0].id;
    flag(id) = 0;
    --count_;
    remove_top();
    // Older entries of popped states: the flag of the next top is one load, where IndexedHeap
    // stored a position at every level of both sifts.
    while (!nodes_.empty() && flag(nodes_[0].id) == 0) remove_top();
    return id;
  }

  size_t memory_bytes() const { return nodes_.capacity() * sizeof(HeapEntry); }

 private:
  uint8_t& flag(uint32_t id) const { return (*present_)[(size_t(id) << shift_) | lane_]; }
  void remove_top() {
    const HeapEntry last = nodes_.back();
    nodes_.pop_back();
    if (!nodes_.empty()) sift_down(last);
  }
  void sift_up(uint32_t at) {
    const HeapEntry moving = nodes_[at];
    while (at > 0) {
      const uint32_t parent = (at - 1) / 2;
      if (!entry_less(moving, nodes_[parent])) break;
      nodes_[at] = nodes_[parent];
      at = parent;
    }
    nodes_[at] = moving;
  }
  // Places `moving` from the root down.
  void sift_down(const HeapEntry& moving) {
    const uint32_t n = uint32_t(nodes_.size());
    uint32_t at = 0;
    while (true) {
      uint32_t child = 2 * at + 1;
      if (child >= n) break;
      if (child + 1 < n && entry_less(nodes_[child + 1], nodes_[child])) ++child;
      if (!entry_less(nodes_[child], moving)) break;
      nodes_[at] = nodes_[child];
      at = child;
    }
    nodes_[at] = moving;
  }

  ZeroedArray<HeapEntry> nodes_;
  size_t count_ = 0;  // valid entries: states present
  ZeroedArray<uint8_t>* present_ = nullptr;
  uint32_t shift_ = 0, lane_ = 0;
};

}  // namespace mra::search
