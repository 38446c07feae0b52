// A binary min-heap of state indices with decrease-key, as each MRA* OPEN list needs.
//
// Positions are kept in an array indexed by state index, so membership and decrease-key are
// O(1) lookups plus a sift. The array stores position + 1, so that 0 (the value of fresh pages of
// a ZeroedArray) means absent and growing it writes nothing. Ties on key go to the smaller tie
// value (the engine passes h), which prefers deeper states and avoids re-expanding whole f-plateaus
// on grids.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <mra/search/zeroed_array.hpp>

namespace mra::search {

class IndexedHeap {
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
  bool contains(uint32_t id) const { return id < position_.size() && position_[id] != 0; }

  // Asks the cache for what push_or_decrease(id, ...) will read first.
  void prefetch(uint32_t id) const {
    if (id < position_.size()) __builtin_prefetch(&position_[id]);
  }

  // Empties the heap for a new search: its memory is kept (and zeroed where written), its
  // reported size starts again from nothing (ZeroedArray::reset).
  void reset() {
    nodes_.reset();
    position_.reset();
  }

  void clear() {
    for (size_t i = 0; i < nodes_.size(); ++i) position_[nodes_[i].id] = 0;
    nodes_.clear();
  }

  // Inserts `id`, or lowers its key if present. Keys never rise in A*-family searches (g only
  // improves), so a larger key for a present id is ignored.
  void push_or_decrease(uint32_t id, double key, double tie) {
    if (id >= position_.size()) position_.grow_to(grown_size(id));
    uint32_t at = position_[id] - 1;
    if (at == kAbsent) {
      at = uint32_t(nodes_.size());
      nodes_.push_back(Node{key, tie, id});
      position_[id] = at + 1;
    } else {
      if (!less(Node{key, tie, id}, nodes_[at])) return;
      nodes_[at].key = key;
      nodes_[at].tie = tie;
    }
    sift_up(at);
  }

  uint32_t pop() {
    uint32_t id = nodes_[0].id;
    position_[id] = 0;
    Node last = nodes_.back();
    nodes_.pop_back();
    if (!nodes_.empty()) {
      nodes_[0] = last;
      position_[last.id] = 1;
      sift_down(0);
    }
    return id;
  }

  size_t memory_bytes() const {
    return nodes_.capacity() * sizeof(Node) + position_.capacity() * sizeof(uint32_t);
  }

 private:
  struct Node {
    double key;
    double tie;
    uint32_t id;
  };
  static bool less(const Node& a, const Node& b) {
    return a.key < b.key || (a.key == b.key && a.tie < b.tie);
  }
  size_t grown_size(uint32_t id) const {
    size_t n = position_.size() < 1024 ? 1024 : position_.size();
    while (n <= id) n *= 2;
    return n;
  }
  void place(uint32_t at, const Node& n) {
    nodes_[at] = n;
    position_[n.id] = at + 1;
  }
  void sift_up(uint32_t at) {
    Node moving = nodes_[at];
    while (at > 0) {
      uint32_t parent = (at - 1) / 2;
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
      uint32_t child = 2 * at + 1;
      if (child >= n) break;
      if (child + 1 < n && less(nodes_[child + 1], nodes_[child])) ++child;
      if (!less(nodes_[child], moving)) break;
      place(at, nodes_[child]);
      at = child;
    }
    place(at, moving);
  }

  ZeroedArray<Node> nodes_;
  ZeroedArray<uint32_t> position_;  // per state index: position in nodes_ + 1, or 0
};

}  // namespace mra::search
