// One OPEN list of the engine: a binary heap (IndexedHeap) or, for keys that are monotone in
// practice (MRA*'s anchor, g + h), a radix heap (MonotoneQueue). Both pop in (key, tie) order;
// the choice changes only the order of entries equal in both, and the speed.
#pragma once

#include <mra/search/indexed_heap.hpp>
#include <mra/search/monotone_queue.hpp>

namespace mra::search {

class OpenList {
 public:
  // Chooses the structure for the next search; the list must be empty (after reset()).
  void set_monotone(bool on) { monotone_ = on; }
  bool monotone() const { return monotone_; }

  bool empty() const { return monotone_ ? radix_.empty() : heap_.empty(); }
  size_t size() const { return monotone_ ? radix_.size() : heap_.size(); }
  double min_key() const { return monotone_ ? radix_.min_key() : heap_.min_key(); }
  uint32_t top() const { return monotone_ ? radix_.top() : heap_.top(); }
  double top_tie() const { return monotone_ ? radix_.top_tie() : heap_.top_tie(); }
  void prefetch(uint32_t id) const {
    if (monotone_)
      radix_.prefetch(id);
    else
      heap_.prefetch(id);
  }
  void push_or_decrease(uint32_t id, double key, double tie) {
    if (monotone_)
      radix_.push_or_decrease(id, key, tie);
    else
      heap_.push_or_decrease(id, key, tie);
  }
  uint32_t pop() { return monotone_ ? radix_.pop() : heap_.pop(); }
  // Keys that went below the radix heap's last minimum this search (0 for a binary heap).
  uint64_t side_pushes() const { return monotone_ ? radix_.side_pushes() : 0; }
  void reset() {
    heap_.reset();
    radix_.reset();
  }
  size_t memory_bytes() const { return heap_.memory_bytes() + radix_.memory_bytes(); }

 private:
  bool monotone_ = false;
  IndexedHeap heap_;
  MonotoneQueue radix_;
};

}  // namespace mra::search
