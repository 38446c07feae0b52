// One entry of an OPEN list's heap, and the order every OPEN list pops in (IndexedHeap and
// LazyHeap share it).
//
// Ties on key go to the smaller tie value (the engine passes h), which prefers deeper states and
// avoids re-expanding whole f-plateaus on grids; ties on both go to the smaller state index. The
// order is then total: which state pops is a function of the entries alone, not of the heap's
// shape (push order, sift paths), so heaps of another shape pop the same states and a search is a
// property of the algorithm.
#pragma once

#include <cstdint>

namespace mra::search {

struct HeapEntry {
  double key;
  double tie;
  uint32_t id;
};

inline bool entry_less(const HeapEntry& a, const HeapEntry& b) {
  if (a.key != b.key) return a.key < b.key;
  if (a.tie != b.tie) return a.tie < b.tie;
  return a.id < b.id;
}

}  // namespace mra::search
