#include "grid_common/bitset.hpp"

namespace mra::grid_common {

Bitset::Bitset(size_t bit_count, bool value)
    : words_((bit_count + 63) / 64, value ? ~uint64_t{0} : 0), bit_count_(bit_count) {
  if (value && (bit_count & 63) != 0) words_.back() = (uint64_t{1} << (bit_count & 63)) - 1;
}

size_t Bitset::count() const {
  size_t n = 0;
  for (uint64_t w : words_) n += static_cast<size_t>(__builtin_popcountll(w));
  return n;
}

}  // namespace mra::grid_common
