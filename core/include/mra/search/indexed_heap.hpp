// A 4-ary min-heap of state indices with decrease-key, as each MRA* OPEN list needs.
//
// Positions are kept in an array indexed by state index, so membership and decrease-key are
// O(1) lookups plus a sift. The array stores position + 1, so that 0 (the value of fresh pages of
// a ZeroedArray) means absent and growing it writes nothing. Ties on key go to the smaller tie
// value (the engine passes h), which prefers deeper states and avoids re-expanding whole f-plateaus
// on grids; ties on both go to the smaller state index. The order is then total: which state pops
// is a function of the entries alone, not of the heap's shape (push order, sift paths), so a heap
// of another shape pops the same states and a search is a property of the algorithm.
//
// Where the positions live is a policy. A heap on its own keeps one array (OwnedPositions). The
// engine's queues share one array with the positions of every queue side by side per state
// (LanePositions: queue q's position of state s at s * stride + q): a successor offered to up to
// four MRA* queues then reads and prefetches one cache line, where one array per queue cost a
// line each, far apart on a large search.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <mra/search/zeroed_array.hpp>

namespace mra::search {

// One position array of the heap's own, grown on push.
class OwnedPositions {
 public:
  bool has(uint32_t id) const { return id < array_.size() && array_[id] != 0; }
  uint32_t& at(uint32_t id) { return array_[id]; }
  void ensure(uint32_t id) {
    if (id < array_.size()) return;
    size_t n = array_.size() < 1024 ? 1024 : array_.size();
    while (n <= id) n *= 2;
    array_.grow_to(n);
  }
  void reset() { array_.reset(); }
  size_t memory_bytes() const { return array_.capacity() * sizeof(uint32_t); }

 private:
  ZeroedArray<uint32_t> array_;  // per state index: position in the heap + 1, or 0
};

// This heap's lane of an array shared by several heaps, with 2^shift lanes per state; the owner
// of the array grows it for every state it numbers (ensure does nothing), resets it and counts its
// memory.
class LanePositions {
 public:
  void bind(ZeroedArray<uint32_t>* array, uint32_t shift, uint32_t lane) {
    array_ = array;
    shift_ = shift;
    lane_ = lane;
  }
  bool has(uint32_t id) const {
    const size_t i = index(id);
    return i < array_->size() && (*array_)[i] != 0;
  }
  uint32_t& at(uint32_t id) { return (*array_)[index(id)]; }
  void ensure(uint32_t) {}
  void reset() {}
  size_t memory_bytes() const { return 0; }

 private:
  size_t index(uint32_t id) const { return (size_t(id) << shift_) | lane_; }
  ZeroedArray<uint32_t>* array_ = nullptr;
  uint32_t shift_ = 0, lane_ = 0;
};

template <class Positions>
class BasicIndexedHeap {
 public:
  static constexpr uint32_t kAbsent = 0xffffffffu;

  bool empty() const { return nodes_.empty(); }
  size_t size() const { return nodes_.size(); }
  double min_key() const {
    return nodes_.empty() ? std::numeric_limits<double>::infinity() : nodes_[0].key;
  }
  uint32_t top() const { return nodes_[0].id; }
  // The tie value of the top (the engine's h of the top in this queue's heuristic).
  double top_tie() const { return nodes_[0].tie; }
  bool contains(uint32_t id) const { return position_.has(id); }
  Positions& positions() { return position_; }

  // Empties the heap for a new search: its memory is kept (and zeroed where written), its
  // reported size starts again from nothing (ZeroedArray::reset).
  void reset() {
    nodes_.reset();
    position_.reset();
  }

  // Maps and touches the pages of `entries` entries ahead of use (ZeroedArray::prefault).
  void prefault(size_t entries) { nodes_.prefault(entries); }

  void clear() {
    for (size_t i = 0; i < nodes_.size(); ++i) position_.at(nodes_[i].id) = 0;
    nodes_.clear();
  }

  // Inserts `id`, or lowers its key if present. Keys never rise in A*-family searches (g only
  // improves), so a larger key for a present id is ignored.
  void push_or_decrease(uint32_t id, double key, double tie) {
    position_.ensure(id);
    uint32_t at = position_.at(id) - 1;
    if (at == kAbsent) {
      at = uint32_t(nodes_.size());
      nodes_.push_back(Node{key, tie, id});
      position_.at(id) = at + 1;
    } else {
      if (!less(Node{key, tie, id}, nodes_[at])) return;
      nodes_[at].key = key;
      nodes_[at].tie = tie;
    }
    sift_up(at);
  }

  uint32_t pop() {
    uint32_t id = nodes_[0].id;
    position_.at(id) = 0;
    Node last = nodes_.back();
    nodes_.pop_back();
    if (!nodes_.empty()) {
      nodes_[0] = last;
      position_.at(last.id) = 1;
      sift_down(0);
    }
    return id;
  }

  // Removes `id`, which must be present: the last entry fills its hole and moves up or down from
  // there. Entries near the leaves, most of them, move little, where a pop sifts from the root.
  void erase(uint32_t id) {
    const uint32_t at = position_.at(id) - 1;
    position_.at(id) = 0;
    const Node last = nodes_.back();
    nodes_.pop_back();
    if (at == nodes_.size()) return;  // it was the last entry
    nodes_[at] = last;
    position_.at(last.id) = at + 1;
    if (at > 0 && less(last, nodes_[(at - 1) / kArity]))
      sift_up(at);
    else
      sift_down(at);
  }

  // The state at position `i` (< size()), in no particular order: for a pass over the entries.
  uint32_t id_at(size_t i) const { return nodes_[i].id; }

  // Gives every entry the key `key_of(id)` and restores the heap order in O(size): an anytime
  // search's weights changed (ARA*'s reorder of OPEN), and the tie values (h) did not.
  template <class KeyOf>
  void rekey(KeyOf key_of) {
    for (size_t i = 0; i < nodes_.size(); ++i) nodes_[i].key = key_of(nodes_[i].id);
    const uint32_t n = uint32_t(nodes_.size());
    if (n < 2) return;
    for (uint32_t at = (n - 2) / kArity + 1; at-- > 0;) sift_down(at);
  }

  size_t memory_bytes() const {
    return nodes_.capacity() * sizeof(Node) + position_.memory_bytes();
  }

 private:
  struct Node {
    double key;
    double tie;
    uint32_t id;
  };
  static bool less(const Node& a, const Node& b) {
    if (a.key != b.key) return a.key < b.key;
    if (a.tie != b.tie) return a.tie < b.tie;
    return a.id < b.id;
  }
  void place(uint32_t at, const Node& n) {
    nodes_[at] = n;
    position_.at(n.id) = at + 1;
  }
  void sift_up(uint32_t at) {
    Node moving = nodes_[at];
    while (at > 0) {
      uint32_t parent = (at - 1) / kArity;
      if (!less(moving, nodes_[parent])) break;
      place(at, nodes_[parent]);
      at = parent;
    }
    place(at, moving);
  }
  void sift_down(uint32_t at) {
    Node moving = nodes_[at];
    uint32_t n = uint32_t(nodes_.size());
    while (true) {
      uint32_t first = kArity * at + 1;
      if (first >= n) break;
      uint32_t last = first + kArity < n ? first + kArity : n;
      uint32_t child = first;
      for (uint32_t c = first + 1; c < last; ++c)
        if (less(nodes_[c], nodes_[child])) child = c;
      if (!less(nodes_[child], moving)) break;
      place(at, nodes_[child]);
      at = child;
    }
    place(at, moving);
  }

  // Children per node. Four halve the levels of a binary heap, and with them the position stores
  // of every sift (each to the line of a different state); a level's four children lie side by
  // side.
  static constexpr uint32_t kArity = 4;
  ZeroedArray<Node> nodes_;
  Positions position_;  // per state index: position in nodes_ + 1, or 0
};

using IndexedHeap = BasicIndexedHeap<OwnedPositions>;

}  // namespace mra::search
