// The state table for domains that put every state inside one box of integers (the
// mra.dense_index/1 extension, abi/ext/dense_index.h): the same interface as StateTable, with a
// direct lookup in place of hashing, probing and comparing state words.
//
// The box can be large (a 10000x10000 grid is 1e8 states), so nothing proportional to it is
// allocated per state of the box. The box is cut into tiles of 64 states (8x8 on a 2D grid,
// 4x4x4 in 3D); a directory holds, per tile, the block of 64 slots the search allocated for it on
// first touch, or none. A search therefore pays memory for the tiles it touches (a compact block
// keeps neighbouring states together in cache, where a row-major layout would put the rows above
// and below a state a whole map width away), plus the directory: 4 bytes per tile, bounded by
// kMaxTiles and reported. Releasing resets only the directory entries of the blocks in use, so
// it costs what the last search touched, not the box.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <mra/search/zeroed_array.hpp>

namespace mra::search {

class DenseTable {
 public:
  static constexpr uint32_t kNone = 0xffffffffu;
  // find_or_insert's answer for a state outside the box.
  static constexpr uint32_t kOutside = 0xfffffffeu;
  // Boxes of more words go to the hash table: no domain of ours needs them.
  static constexpr uint32_t kMaxWords = 8;
  // 64 MiB of directory; a box needing more goes to the hash table.
  static constexpr size_t kMaxTiles = size_t{1} << 24;
  static constexpr uint32_t kTileBits = 6;  // 64 slots per tile
  static constexpr uint32_t kTileSlots = 1u << kTileBits;

  // Makes the table hold states of the box word i in [lower[i], lower[i] + extent[i]), and forgets
  // every state. Keeps the directory when the box is the one already set. Returns false (and
  // holds no box) when the box is empty or too large, or has too many words.
  bool set_box(uint32_t words, const int32_t* lower, const uint32_t* extent) {
    release();
    if (words == 0 || words > kMaxWords) return unset();
    bool same = words == words_;
    for (uint32_t i = 0; i < words; ++i) {
      if (extent[i] == 0) return unset();
      same = same && lower[i] == lower_[i] && extent[i] == extent_[i];
    }
    if (same && !directory_.empty()) return true;
    // Tile bits go round-robin to the words whose extent still exceeds their tile side, so a
    // 2D grid gets 8x8 tiles and a 3D one 4x4x4.
    std::array<uint32_t, kMaxWords> bits{};
    for (uint32_t given = 0, progress = 1; given < kTileBits && progress;) {
      progress = 0;
      for (uint32_t i = 0; i < words && given < kTileBits; ++i)
        if ((uint64_t{1} << bits[i]) < extent[i]) ++bits[i], ++given, progress = 1;
    }
    size_t tiles = 1;
    uint32_t shift = 0;
    for (uint32_t i = 0; i < words; ++i) {
      const uint64_t side = uint64_t{1} << bits[i];
      const uint64_t across = (uint64_t(extent[i]) + side - 1) / side;
      lower_[i] = lower[i];
      extent_[i] = extent[i];
      bits_[i] = bits[i];
      mask_[i] = uint32_t(side - 1);
      shift_[i] = shift;
      shift += bits[i];
      tile_stride_[i] = tiles;
      if (across > kMaxTiles / tiles) return unset();
      tiles *= size_t(across);
    }
    words_ = words;
    std::vector<uint32_t>(tiles, kNone).swap(directory_);
    return true;
  }
  bool has_box() const { return !directory_.empty(); }

  uint32_t size() const { return size_; }
  const int32_t* words(uint32_t index) const { return data_.data() + size_t(index) * words_; }

  // Returns the index of `state`, inserting it if new (`inserted` tells which), or kOutside when
  // the state lies outside the box.
  uint32_t find_or_insert(const int32_t* state, bool& inserted) {
    size_t tile = 0;
    uint32_t offset = 0;
    for (uint32_t i = 0; i < words_; ++i) {
      // Unsigned: a word below lower wraps past every extent.
      const uint32_t c = uint32_t(state[i]) - uint32_t(lower_[i]);
      if (c >= extent_[i]) return kOutside;
      tile += size_t(c >> bits_[i]) * tile_stride_[i];
      offset |= (c & mask_[i]) << shift_[i];
    }
    uint32_t block = directory_[tile];
    if (block == kNone) block = new_block(tile);
    uint32_t& slot = slots_[size_t(block) * kTileSlots + offset];
    if (slot != 0) {
      inserted = false;
      return slot - 1;
    }
    slot = size_ + 1;
    data_.append(state, words_);
    inserted = true;
    return size_++;
  }

  // Forgets every state; keeps the box and its directory, and the pages of the slots and words
  // (zeroed where written: ZeroedArray::reset), whose reported size starts again from nothing.
  void release() {
    for (size_t block = 0; block < block_tile_.size(); ++block)
      directory_[block_tile_[block]] = kNone;
    size_ = 0;
    data_.reset();
    slots_.reset();
    block_tile_.reset();
  }

  // Maps and touches the pages of `states` states of `words` words in `blocks` blocks ahead of
  // use (ZeroedArray::prefault); the directory is the box's, allocated by set_box.
  void prefault(size_t states, uint32_t words, size_t blocks) {
    data_.prefault(states * words);
    slots_.prefault(blocks * kTileSlots);
    block_tile_.prefault(blocks);
  }

  size_t memory_bytes() const {
    return (directory_.capacity() + slots_.capacity() + block_tile_.capacity()) * sizeof(uint32_t) +
           data_.capacity() * sizeof(int32_t);
  }

 private:
  bool unset() {
    words_ = 0;
    std::vector<uint32_t>().swap(directory_);
    return false;
  }
  uint32_t new_block(size_t tile) {
    const uint32_t block = uint32_t(block_tile_.size());
    block_tile_.push_back(uint32_t(tile));
    slots_.grow_to(slots_.size() + kTileSlots);
    directory_[tile] = block;
    return block;
  }

  uint32_t words_ = 0;
  uint32_t size_ = 0;
  std::array<int32_t, kMaxWords> lower_{};
  std::array<uint32_t, kMaxWords> extent_{}, bits_{}, mask_{}, shift_{};
  std::array<size_t, kMaxWords> tile_stride_{};
  std::vector<uint32_t> directory_;  // per tile: its block in slots_, or kNone
  // kTileSlots per block: the state's index + 1, or 0 (fresh pages need no fill).
  ZeroedArray<uint32_t> slots_;
  // Per block: its tile, to reset the directory. A ZeroedArray, like the slots, so that a search
  // reuses the pages of the one before (a vector freed and grown again in every search faulted
  // in fresh heap pages in the first).
  ZeroedArray<uint32_t> block_tile_;
  ZeroedArray<int32_t> data_;  // words of each state, by index
};

}  // namespace mra::search
