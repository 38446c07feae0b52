// An OPEN list in two levels, with the interface and the exact order (key, tie, state) of
// BasicIndexedHeap, for queues whose popped keys mostly rise and whose entries wait long before
// they pop (MRA*'s: each receives the states the other queues generate).
//
// Keys fall into buckets of a fixed width. The entries of every bucket up to the current one are
// in a small 4-ary heap (near); those of later buckets are appended unsorted to their bucket (far)
// and enter the heap only when the heap runs empty and their bucket becomes the current one. An
// offer to a later bucket is an append, and a pop sifts through a heap of one bucket's entries,
// not of the whole OPEN list. Every near key is below every far key, so the heap's top is the
// minimum of the whole list: the same state pops as from one heap.
//
// A lowered key of a far entry is appended again; the old entry goes stale and is skipped when
// its bucket is moved (the entry is live only while the state's far key is its key). A key that
// falls into the current bucket or below (keys need not rise: offers of other queues' expansions,
// an inconsistent h) goes to the heap, so the order stays exact whatever the keys do.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <mra/search/indexed_heap.hpp>
#include <mra/search/zeroed_array.hpp>

namespace mra::search {

template <class Positions>
class BasicBucketHeap {
 public:
  // Buckets of `width` (> 0) key units; 0 keeps every entry in the heap (one plain heap).
  void set_bucket_width(double width) {
    width_ = width;
    inverse_width_ = width > 0 ? 1.0 / width : 0.0;
  }

  bool empty() const { return near_.empty(); }  // the heap is empty only with no far entry
  size_t size() const { return near_.size() + far_live_; }
  double min_key() const { return near_.min_key(); }
  uint32_t top() const { return near_.top(); }
  double top_tie() const { return near_.top_tie(); }
  bool contains(uint32_t id) const { return near_.contains(id); }
  Positions& positions() { return near_.positions(); }

  void reset() {
    near_.reset();
    chunks_.reset();
    heads_.reset();
    far_key_.reset();
    free_chunk_ = 0;
    far_live_ = 0;
    current_ = 0;
    highest_ = 0;
  }

  void prefault(size_t entries) {
    near_.prefault(entries);
    chunks_.prefault(entries / kChunkEntries + 1);
    far_key_.prefault(entries);
  }

  void clear() {
    flush_far();
    near_.clear();
  }

  void push_or_decrease(uint32_t id, double key, double tie) {
    const uint32_t slot = near_.positions().has(id) ? near_.positions().at(id) : 0;
    if (slot != kFar) {
      if (slot != 0 || !goes_far(key)) return near_.push_or_decrease(id, key, tie);
      if (near_.empty()) {  // then no entry is far: the key's bucket becomes the current one
        drop_stale_chunks();
        current_ = bucket_of(key);
        return near_.push_or_decrease(id, key, tie);
      }
    } else {
      if (!(key < far_key_[id])) return;  // h is the same for a state: the key decides
      --far_live_;
      if (!goes_far(key)) {
        near_.positions().at(id) = 0;  // the far entry goes stale
        return near_.push_or_decrease(id, key, tie);
      }
    }
    append_far(id, key, tie);
  }

  uint32_t pop() {
    const uint32_t id = near_.pop();
    if (near_.empty() && far_live_ > 0) refill();
    return id;
  }

  void erase(uint32_t id) {
    if (near_.positions().at(id) == kFar) {
      near_.positions().at(id) = 0;
      --far_live_;
      return;
    }
    near_.erase(id);
    if (near_.empty() && far_live_ > 0) refill();
  }

  // The entries in no particular order, for a pass over them; every far entry is moved to the
  // heap first (the pass reads positions 0 .. size() - 1 of the heap).
  uint32_t id_at(size_t i) const { return near_.id_at(i); }
  void gather() { flush_far(); }

  template <class KeyOf>
  void rekey(KeyOf key_of) {
    flush_far();
    near_.rekey(key_of);
  }

  size_t memory_bytes() const {
    return near_.memory_bytes() + chunks_.capacity() * sizeof(Chunk) +
           heads_.capacity() * sizeof(uint32_t) + far_key_.capacity() * sizeof(double);
  }

 private:
  static constexpr uint32_t kFar = 0xffffffffu;  // the position lane's mark of a far entry
  static constexpr uint32_t kChunkEntries = 40;
  static constexpr size_t kMaxBuckets = size_t{1} << 22;
  struct Entry {
    double key;
    double tie;
    uint32_t id;
  };
  // Part of one bucket's entries; a bucket is a list of chunks, the one being filled first.
  struct Chunk {
    uint32_t next;  // chunk index + 1, or 0
    uint32_t count;
    Entry entries[kChunkEntries];
  };

  size_t bucket_of(double key) const { return size_t(key * inverse_width_); }
  bool goes_far(double key) const {
    if (width_ <= 0 || !(key >= 0) || !(key * inverse_width_ < double(kMaxBuckets))) return false;
    return bucket_of(key) > current_;
  }

  void append_far(uint32_t id, double key, double tie) {
    const size_t bucket = bucket_of(key);
    if (heads_.size() <= bucket) heads_.grow_to(bucket + 1);
    uint32_t head = heads_[bucket];
    if (head == 0 || chunks_[head - 1].count == kChunkEntries) {
      const uint32_t fresh = take_chunk();
      chunks_[fresh - 1].next = head;
      chunks_[fresh - 1].count = 0;
      heads_[bucket] = head = fresh;
    }
    Chunk& chunk = chunks_[head - 1];
    chunk.entries[chunk.count++] = Entry{key, tie, id};
    if (far_key_.size() <= id) far_key_.grow_to(size_t(id) + 1);
    far_key_[id] = key;
    near_.positions().ensure(id);
    near_.positions().at(id) = kFar;
    ++far_live_;
    if (bucket > highest_) highest_ = bucket;
  }

  uint32_t take_chunk() {
    if (free_chunk_ != 0) {
      const uint32_t chunk = free_chunk_;
      free_chunk_ = chunks_[chunk - 1].next;
      return chunk;
    }
    chunks_.grow_to(chunks_.size() + 1);
    return uint32_t(chunks_.size());
  }

  // Moves the live entries of `bucket` to the heap and frees its chunks; the count moved.
  size_t move_bucket(size_t bucket) {
    size_t moved = 0;
    uint32_t chunk = heads_[bucket];
    heads_[bucket] = 0;
    while (chunk != 0) {
      Chunk& c = chunks_[chunk - 1];
      for (uint32_t i = 0; i < c.count; ++i) {
        const Entry& e = c.entries[i];
        uint32_t& slot = near_.positions().at(e.id);
        if (slot != kFar || far_key_[e.id] != e.key) continue;  // stale
        slot = 0;
        near_.push_or_decrease(e.id, e.key, e.tie);
        ++moved;
      }
      const uint32_t next = c.next;
      c.next = free_chunk_;
      free_chunk_ = chunk;
      chunk = next;
    }
    far_live_ -= moved;
    return moved;
  }

  // The heap ran empty: the next bucket with a live entry becomes the current one.
  void refill() {
    while (current_ < highest_) {
      ++current_;
      if (heads_[current_] != 0 && move_bucket(current_) > 0) return;
    }
  }

  // With no live far entry, frees the chunks of the stale ones: the buckets past the current one
  // (those up to it were freed when they became current, or here).
  void drop_stale_chunks() {
    for (size_t b = current_ + 1; b <= highest_ && b < heads_.size(); ++b) heads_[b] = 0;
    chunks_.clear();
    free_chunk_ = 0;
    highest_ = current_;
  }

  // Every far entry to the heap; the current bucket becomes the last (later keys go to the heap).
  void flush_far() {
    for (size_t b = current_ + 1; far_live_ > 0 && b <= highest_; ++b)
      if (heads_[b] != 0) move_bucket(b);
    current_ = kMaxBuckets;
  }

  BasicIndexedHeap<Positions> near_;
  ZeroedArray<Chunk> chunks_;
  ZeroedArray<uint32_t> heads_;  // per bucket: its first chunk's index + 1, or 0
  ZeroedArray<double> far_key_;  // per state: the key of its live far entry
  uint32_t free_chunk_ = 0;      // index + 1 of the first free chunk, chained through next
  size_t far_live_ = 0;
  size_t current_ = 0;  // the heap holds the entries of buckets up to this one
  size_t highest_ = 0;  // no far entry lies beyond this bucket
  double width_ = 0.0, inverse_width_ = 0.0;
};

}  // namespace mra::search
