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
// A far entry's position lane holds kFarBit and where the entry lies, so a lowered key or an
// erase takes it out at once (the last entry of its bucket fills the hole): the buckets hold
// exactly the live far entries. A key that falls into the current bucket or below (keys need
// not rise: offers of other queues' expansions, an inconsistent h) goes to the heap, so the
// order stays exact whatever the keys do.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mra/search/indexed_heap.hpp>
#include <mra/search/zeroed_array.hpp>

namespace mra::search {

template <class Positions>
class BasicBucketHeap {
 public:
  // Buckets of `width` (> 0) key units; 0 keeps every entry in the heap (one plain heap). Set
  // while the list is empty: an entry is found again by its key's bucket.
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
    free_chunk_ = 0;
    far_live_ = 0;
    current_ = 0;
    highest_ = 0;
  }

  void prefault(size_t entries) {
    near_.prefault(entries);
    chunks_.prefault(entries / kChunkEntries + 1);
  }

  void push_or_decrease(uint32_t id, double key, double tie) {
    const uint32_t slot = near_.positions().has(id) ? near_.positions().at(id) : 0;
    if (slot & kFarBit) {
      if (!(key < far_entry(slot).key)) return;  // h is the same for a state: the key decides
      remove_far(id, slot);
      // Far entries exist only beside a non-empty heap, so the heap stays non-empty.
      if (!goes_far(key)) return near_.push_or_decrease(id, key, tie);
    } else if (slot != 0 || !goes_far(key)) {
      return near_.push_or_decrease(id, key, tie);
    } else if (near_.empty()) {  // then no entry is far: the key's bucket becomes the current one
      current_ = bucket_of(key);
      return near_.push_or_decrease(id, key, tie);
    }
    append_far(id, key, tie);
  }

  uint32_t pop() {
    const uint32_t id = near_.pop();
    if (near_.empty() && far_live_ > 0) refill();
    return id;
  }

  void erase(uint32_t id) {
    const uint32_t slot = near_.positions().at(id);
    if (slot & kFarBit) return remove_far(id, slot);
    near_.erase(id);
    if (near_.empty() && far_live_ > 0) refill();
  }

  // The entries in no particular order, for a pass over them; gather() first moves every far
  // entry to the heap (the pass reads positions 0 .. size() - 1 of the heap).
  uint32_t id_at(size_t i) const { return near_.id_at(i); }
  void gather() { flush_far(); }

  template <class KeyOf>
  void rekey(KeyOf key_of) {
    flush_far();
    near_.rekey(key_of);
  }

  size_t memory_bytes() const {
    return near_.memory_bytes() + chunks_.capacity() * sizeof(Chunk) +
           heads_.capacity() * sizeof(uint32_t);
  }

 private:
  // A far entry's position lane: kFarBit | chunk index * kChunkEntries + place in the chunk (a
  // heap position + 1 stays below it).
  static constexpr uint32_t kFarBit = 0x80000000u;
  static constexpr uint32_t kChunkEntries = 40;
  static constexpr size_t kMaxBuckets = size_t{1} << 22;
  struct Entry {
    double key;
    double tie;
    uint32_t id;
  };
  // Part of one bucket's entries. A bucket is a list of chunks, all full but the first, which is
  // the one being filled.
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
  Entry& far_entry(uint32_t slot) {
    const uint32_t at = slot & ~kFarBit;
    return chunks_[at / kChunkEntries].entries[at % kChunkEntries];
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
    const uint32_t at = (head - 1) * kChunkEntries + chunk.count;
    chunk.entries[chunk.count++] = Entry{key, tie, id};
    near_.positions().ensure(id);
    near_.positions().at(id) = kFarBit | at;
    ++far_live_;
    if (bucket > highest_) highest_ = bucket;
  }

  // Takes the far entry of `id` (at `slot`) out of its bucket: the bucket's last entry, in its
  // first chunk, fills the hole, and a first chunk left empty is freed.
  void remove_far(uint32_t id, uint32_t slot) {
    Entry& hole = far_entry(slot);
    const size_t bucket = bucket_of(hole.key);
    const uint32_t head = heads_[bucket];
    Chunk& first = chunks_[head - 1];
    const Entry& last = first.entries[--first.count];
    if (&last != &hole) {
      hole = last;
      near_.positions().at(hole.id) = slot;
    }
    near_.positions().at(id) = 0;
    --far_live_;
    if (first.count == 0) {
      heads_[bucket] = first.next;
      first.next = free_chunk_;
      free_chunk_ = head;
    }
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

  // Moves the entries of `bucket` to the heap and frees its chunks.
  void move_bucket(size_t bucket) {
    uint32_t chunk = heads_[bucket];
    heads_[bucket] = 0;
    while (chunk != 0) {
      Chunk& c = chunks_[chunk - 1];
      for (uint32_t i = 0; i < c.count; ++i) {
        const Entry& e = c.entries[i];
        near_.positions().at(e.id) = 0;
        near_.push_or_decrease(e.id, e.key, e.tie);
      }
      far_live_ -= c.count;
      const uint32_t next = c.next;
      c.next = free_chunk_;
      free_chunk_ = chunk;
      chunk = next;
    }
  }

  // The heap ran empty: the next non-empty bucket becomes the current one.
  void refill() {
    while (current_ < highest_)
      if (heads_[++current_] != 0) return move_bucket(current_);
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
  uint32_t free_chunk_ = 0;      // index + 1 of the first free chunk, chained through next
  size_t far_live_ = 0;
  size_t current_ = 0;  // the heap holds the entries of buckets up to this one
  size_t highest_ = 0;  // no far entry lies beyond this bucket
  double width_ = 0.0, inverse_width_ = 0.0;
};

}  // namespace mra::search
