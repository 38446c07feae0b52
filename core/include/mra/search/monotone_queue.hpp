// A min-queue of state indices for keys that rarely fall below the last minimum, as MRA*'s anchor
// (key g + h) has them: with a consistent h, no successor's g + h is below its parent's.
//
// Why not the binary heap (indexed_heap.hpp): the anchor is an A* whose OPEN spans a band of a
// large map, and every pop of a heap of millions of nodes sifts through levels that miss the
// cache (the profile of MRA* on the 10000x10000 paper problems: most of its excess over WA-High).
// This is a radix heap (Ahuja, Mehlhorn, Orlin & Tarjan 1990) over the bit pattern of the key,
// which for non-negative doubles orders exactly as the values do, cut by its lowest kShift bits
// (the "band" of a key: about a millionth of a cost unit for keys near 5000): bucket b > 0 holds
// the entries whose band's highest bit differing from the last minimum's (`last_`) is bit b - 1,
// bucket 0 those in the same band. Pushes append to a bucket; a pop takes bucket 0's top, or
// first moves the lowest non-empty bucket's entries down to the buckets of its new minimum.
// Every access but bucket 0's is sequential.
//
// Why bands: g + h of a successor that keeps f (octile moves towards the goal) equals its
// parent's in real numbers, but its rounding falls one ulp below it about half the time. Exact
// bits would send all those keys beside the buckets (about 1.6 per anchor expansion on the
// test maps); in the band they stay in bucket 0.
//
// Order: bucket 0 is a binary heap by (key, tie) (the engine's tie is h, smaller first), so pops
// come out in (key, tie) order exactly as from IndexedHeap; entries equal in both may come out
// in another order than there.
//
// Decrease-key is lazy: a lower key for a present id adds a new entry and the old one becomes
// stale; `key_of_` holds each id's current key (bits + 1, 0 when absent), and an entry whose key
// differs from it, or whose id was popped, is dropped when met. A key below `last_` (a
// heuristic that is not consistent, or a rounding that crosses into the band below), a
// negative key, or NaN goes to a small binary heap beside the buckets (`side_`), and pop takes
// the smaller of the two tops: the queue is correct for any keys, and fast when they are
// monotone. Memory is one entry per push (live or stale) plus 8 bytes per id.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mra/search/zeroed_array.hpp>

namespace mra::search {

class MonotoneQueue {
 public:
  bool empty() const { return live_ == 0; }
  size_t size() const { return live_; }
  double min_key() const {
    return live_ == 0 ? std::numeric_limits<double>::infinity() : value_of(top_entry().bits);
  }
  uint32_t top() const { return top_entry().id; }
  double top_tie() const { return top_entry().tie; }
  bool contains(uint32_t id) const { return id < key_of_.size() && key_of_[id] != 0; }
  // Pushes that went beside the buckets since the last reset (keys below the last minimum).
  uint64_t side_pushes() const { return side_pushes_; }

  void prefetch(uint32_t id) const {
    if (id < key_of_.size()) __builtin_prefetch(&key_of_[id]);
  }

  // Empties the queue for a new search, keeping its pages (ZeroedArray::reset).
  void reset() {
    for (ZeroedArray<Entry>& bucket : buckets_) bucket.reset();
    side_.reset();
    key_of_.reset();
    live_ = 0;
    last_ = 0;
    nonempty_ = 0;
    side_pushes_ = 0;
    settled_ = true;
  }

  void clear() {
    for (ZeroedArray<Entry>& bucket : buckets_) forget(bucket);
    forget(side_);
    live_ = 0;
    last_ = 0;
    nonempty_ = 0;
    settled_ = true;
  }

  // Inserts `id`, or lowers its key if present. A key not below the present one is ignored,
  // whatever its tie value (the engine's tie for a state in one queue never changes).
  void push_or_decrease(uint32_t id, double key, double tie) {
    if (id >= key_of_.size()) key_of_.grow_to(grown_size(id));
    uint64_t bits;
    std::memcpy(&bits, &key, sizeof bits);
    uint64_t& current = key_of_[id];
    if (current == 0) {
      ++live_;
    } else if (!(key < value_of(current - 1))) {
      return;
    }
    current = bits + 1;
    const Entry entry{bits, tie, id};
    // Non-negative doubles (sign bit clear, not NaN) order as their bits do.
    if (key >= 0.0 && (bits >> 63) == 0 && band_of(bits) >= band_of(last_)) {
      const uint32_t b = bucket_of(bits);
      if (b == 0) {
        heap_push(buckets_[0], entry, key_less);
      } else {
        buckets_[b].push_back(entry);
        nonempty_ |= uint64_t{1} << (b - 1);
      }
    } else {
      heap_push(side_, entry, key_less);
      ++side_pushes_;
    }
    settled_ = false;  // the entry this one replaces may be the top
  }

  uint32_t pop() {
    settle();
    ZeroedArray<Entry>& from = from_side() ? side_ : buckets_[0];
    const uint32_t id = from[0].id;
    if (&from == &side_)
      heap_pop(side_, key_less);
    else
      heap_pop(buckets_[0], key_less);
    key_of_[id] = 0;
    --live_;
    settled_ = false;
    return id;
  }

  size_t memory_bytes() const {
    size_t bytes = side_.capacity() * sizeof(Entry) + key_of_.capacity() * sizeof(uint64_t);
    for (const ZeroedArray<Entry>& bucket : buckets_) bytes += bucket.capacity() * sizeof(Entry);
    return bytes;
  }

 private:
  struct Entry {
    uint64_t bits;  // the key's bit pattern
    double tie;
    uint32_t id;
  };
  // Bits of the key below its band. 20: a band is 2^-20 of a cost unit for keys in [4096, 8192),
  // wider than the rounding of a sum of 10^4 edge costs (about 10^-8) and narrower than the gap
  // between distinct octile path costs there (about 10^-5).
  static constexpr uint32_t kShift = 20;
  static constexpr uint32_t kBuckets = 64 - kShift + 1;

  // Centred on keys whose low bits are zero (integers, halves, ...): their roundings one ulp
  // below stay in the band too. Adding a constant keeps the order (no carry out of bit 63 for
  // a non-negative double).
  static uint64_t band_of(uint64_t bits) {
    return (bits + (uint64_t{1} << (kShift - 1))) >> kShift;
  }
  static double value_of(uint64_t bits) {
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  static bool key_less(const Entry& a, const Entry& b) {
    const double ka = value_of(a.bits), kb = value_of(b.bits);
    return ka < kb || (ka == kb && a.tie < b.tie);
  }
  bool stale(const Entry& e) const { return key_of_[e.id] != e.bits + 1; }
  uint32_t bucket_of(uint64_t bits) const {
    const uint64_t band = band_of(bits), last_band = band_of(last_);
    return band == last_band ? 0 : 64 - uint32_t(__builtin_clzll(band ^ last_band));
  }
  size_t grown_size(uint32_t id) const {
    size_t n = key_of_.size() < 1024 ? 1024 : key_of_.size();
    while (n <= id) n *= 2;
    return n;
  }
  void forget(ZeroedArray<Entry>& entries) {
    for (size_t i = 0; i < entries.size(); ++i) key_of_[entries[i].id] = 0;
    entries.clear();
  }

  // Whether the top is the side heap's (called settled, with live_ > 0).
  bool from_side() const {
    if (side_.empty()) return false;
    if (buckets_[0].empty()) return true;
    return key_less(side_[0], buckets_[0][0]);
  }
  const Entry& top_entry() const {
    settle();
    return from_side() ? side_[0] : buckets_[0][0];
  }

  // Makes both tops live and bucket 0 non-empty unless every bucket is: drops stale tops, and
  // when bucket 0 runs empty, moves the lowest non-empty bucket to the buckets of its minimum.
  // Lazily, at the next read of the top, so that `last_` stays at the key just popped while the
  // expansion pushes its successors (a consistent h puts none of them below it).
  void settle() const {
    if (settled_) return;
    while (!side_.empty() && stale(side_[0])) heap_pop(side_, key_less);
    while (true) {
      ZeroedArray<Entry>& zero = buckets_[0];
      while (!zero.empty() && stale(zero[0])) heap_pop(zero, key_less);
      if (!zero.empty() || nonempty_ == 0) break;
      const uint32_t b = uint32_t(__builtin_ctzll(nonempty_)) + 1;
      ZeroedArray<Entry>& bucket = buckets_[b];
      uint64_t least = std::numeric_limits<uint64_t>::max();
      size_t kept = 0;
      for (size_t i = 0; i < bucket.size(); ++i) {
        if (stale(bucket[i])) continue;
        bucket[kept++] = bucket[i];
        if (bucket[i].bits < least) least = bucket[i].bits;
      }
      if (kept > 0) {
        last_ = least;
        // Every entry lands in a bucket below b: their bands all agree with the new minimum's on
        // bits from b - 1 up.
        for (size_t i = 0; i < kept; ++i) {
          const Entry& e = bucket[i];
          const uint32_t to = bucket_of(e.bits);
          if (to == 0) {
            heap_push(zero, e, key_less);
          } else {
            buckets_[to].push_back(e);
            nonempty_ |= uint64_t{1} << (to - 1);
          }
        }
      }
      bucket.clear();
      nonempty_ &= ~(uint64_t{1} << (b - 1));
    }
    settled_ = true;
  }

  template <class Less>
  static void heap_push(ZeroedArray<Entry>& heap, const Entry& entry, Less less) {
    heap.push_back(entry);
    size_t at = heap.size() - 1;
    while (at > 0) {
      const size_t parent = (at - 1) / 2;
      if (!less(entry, heap[parent])) break;
      heap[at] = heap[parent];
      at = parent;
    }
    heap[at] = entry;
  }
  template <class Less>
  static void heap_pop(ZeroedArray<Entry>& heap, Less less) {
    const Entry moving = heap.back();
    heap.pop_back();
    const size_t n = heap.size();
    if (n == 0) return;
    size_t at = 0;
    while (true) {
      size_t child = 2 * at + 1;
      if (child >= n) break;
      if (child + 1 < n && less(heap[child + 1], heap[child])) ++child;
      if (!less(heap[child], moving)) break;
      heap[at] = heap[child];
      at = child;
    }
    heap[at] = moving;
  }

  // Mutable: reading the top settles the buckets, which changes no key or order.
  mutable ZeroedArray<Entry> buckets_[kBuckets];
  mutable ZeroedArray<Entry> side_;
  ZeroedArray<uint64_t> key_of_;  // per id: the current key's bits + 1, or 0 when absent
  size_t live_ = 0;
  mutable uint64_t last_ = 0;      // every bucket entry's band is >= this key's band
  mutable uint64_t nonempty_ = 0;  // bit b - 1: bucket b > 0 holds entries
  uint64_t side_pushes_ = 0;
  mutable bool settled_ = true;
};

}  // namespace mra::search
