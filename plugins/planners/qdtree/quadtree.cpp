#include "quadtree.hpp"

#include <algorithm>

namespace mra::qdtree {

namespace {

constexpr uint64_t kXBits = 0x5555555555555555ull;  // the dilated x coordinate
constexpr uint64_t kYBits = 0xaaaaaaaaaaaaaaaaull;  // the dilated y coordinate

uint64_t dilate(uint32_t v) {
  uint64_t x = v;
  x = (x | (x << 16)) & 0x0000ffff0000ffffull;
  x = (x | (x << 8)) & 0x00ff00ff00ff00ffull;
  x = (x | (x << 4)) & 0x0f0f0f0f0f0f0f0full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  x = (x | (x << 1)) & 0x5555555555555555ull;
  return x;
}

}  // namespace

uint64_t morton(uint32_t x, uint32_t y) { return dilate(x) | (dilate(y) << 1); }

QuadTree::QuadTree(uint32_t width, uint32_t height,
                   const std::function<void(uint32_t, uint8_t*)>& read_row,
                   const std::function<bool()>& should_stop)
    : width_(width), height_(height) {
  while ((uint64_t{1} << depth_) < std::max(width, height)) ++depth_;
  words_per_row_ = (size_t{width} + 63) / 64;
  bits_.assign(words_per_row_ * height, 0);
  std::vector<uint8_t> row(width);
  for (uint32_t y = 0; y < height; ++y) {
    if ((y & 63) == 0 && should_stop && should_stop()) throw Cancelled();
    read_row(y, row.data());
    uint64_t* words = bits_.data() + size_t{y} * words_per_row_;
    for (uint32_t x = 0; x < width; ++x)
      if (row[x]) words[x >> 6] |= uint64_t{1} << (x & 63);
  }
  build(0, 0, depth_, should_stop);
  codes_.reserve(leaves_.size());
  for (const Leaf& leaf : leaves_) codes_.push_back(leaf.code);
}

uint64_t QuadTree::free_count(uint64_t x0, uint64_t y0, uint64_t side) const {
  const uint64_t x1 = std::min<uint64_t>(x0 + side, width_);
  const uint64_t y1 = std::min<uint64_t>(y0 + side, height_);
  if (x0 >= x1 || y0 >= y1) return 0;
  uint64_t count = 0;
  for (uint64_t y = y0; y < y1; ++y) {
    const uint64_t* words = bits_.data() + y * words_per_row_;
    for (uint64_t x = x0; x < x1;) {
      const uint64_t word = x >> 6, bit = x & 63;
      const uint64_t take = std::min<uint64_t>(64 - bit, x1 - x);
      const uint64_t mask = (take == 64 ? ~uint64_t{0} : ((uint64_t{1} << take) - 1)) << bit;
      count += static_cast<uint64_t>(__builtin_popcountll(words[word] & mask));
      x += take;
    }
  }
  return count;
}

void QuadTree::build(uint32_t x, uint32_t y, uint32_t level,
                     const std::function<bool()>& should_stop) {
  const uint64_t side = uint64_t{1} << level;
  const uint64_t free = free_count(x, y, side);
  const bool inside = x + side <= width_ && y + side <= height_;
  // A block partly off the grid holds blocked cells (the padding), so it is free only inside.
  if (free == 0 || (inside && free == side * side)) {
    leaves_.push_back(Leaf{morton(x, y), x, y, uint8_t(level), free != 0});
    return;
  }
  if (should_stop && level >= 8 && should_stop()) throw Cancelled();
  const uint32_t half = uint32_t(side / 2);
  // Children in Morton order, so the leaves come out sorted by code.
  build(x, y, level - 1, should_stop);
  build(x + half, y, level - 1, should_stop);
  build(x, y + half, level - 1, should_stop);
  build(x + half, y + half, level - 1, should_stop);
}

uint32_t QuadTree::leaf_of_code(uint64_t code) const {
  // The leaves partition the codes [0, 4^depth) in order: the last leaf starting at or before.
  return uint32_t(std::upper_bound(codes_.begin(), codes_.end(), code) - codes_.begin() - 1);
}

void QuadTree::edge_leaves(uint64_t code, uint32_t level, int side,
                           std::vector<uint32_t>& out) const {
  const uint32_t j = leaf_of_code(code);
  if (leaves_[j].level >= level) {
    out.push_back(j);
    return;
  }
  // The two children (quadrants q = x bit + 2 * y bit) along the side.
  static const int kChildren[4][2] = {{0, 2}, {1, 3}, {0, 1}, {2, 3}};
  const uint64_t quarter = uint64_t{1} << (2 * (level - 1));
  for (int q : kChildren[side]) edge_leaves(code + uint64_t(q) * quarter, level - 1, side, out);
}

void QuadTree::neighbours(uint32_t i, std::vector<uint32_t>& out) const {
  const Leaf& leaf = leaves_[i];
  const uint64_t step_x = dilate(uint32_t(leaf.side())), step_y = step_x << 1;
  const uint64_t limit = uint64_t{1} << (2 * depth_);
  const uint64_t xs = leaf.code & kXBits, ys = leaf.code & kYBits;
  // Equal-size neighbours by dilated addition (Li & Loew): carries cross the other coordinate's
  // bits because they are set to ones first; a code past 4^depth or a borrow is off the square.
  const uint64_t east = (((xs | kYBits) + step_x) & kXBits) | ys;
  if (leaf.x + leaf.side() < (uint64_t{1} << depth_) && east < limit)
    edge_leaves(east, leaf.level, 0, out);
  if (leaf.x >= leaf.side()) edge_leaves(((xs - step_x) & kXBits) | ys, leaf.level, 1, out);
  const uint64_t north = (((ys | kXBits) + step_y) & kYBits) | xs;
  if (leaf.y + leaf.side() < (uint64_t{1} << depth_) && north < limit)
    edge_leaves(north, leaf.level, 2, out);
  if (leaf.y >= leaf.side()) edge_leaves(((ys - step_y) & kYBits) | xs, leaf.level, 3, out);
}

uint64_t QuadTree::memory_bytes() const {
  return leaves_.capacity() * sizeof(Leaf) + codes_.capacity() * sizeof(uint64_t) +
         bits_.capacity() * sizeof(uint64_t);
}

}  // namespace mra::qdtree
