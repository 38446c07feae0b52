// QDTree (Garcia, Kapadia & Badler, ICRA 2014): a region quadtree of a 2D occupancy grid, free
// and blocked leaves, stored as a linear quadtree (leaves sorted by the quadcode, i.e. the Morton
// code, of their first cell), with neighbours found by quadcode arithmetic (Li & Loew, CACM
// 1987): the equal-size neighbour's code by dilated-integer addition, then a descent into that
// block along the shared edge. The planner (qdtree.cpp) runs weighted A* over the free leaves.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace mra::qdtree {

struct Leaf {
  uint64_t code = 0;  // Morton code of its first cell (x bits even, y bits odd)
  uint32_t x = 0, y = 0;
  uint8_t level = 0;  // side 2^level cells
  bool free = false;
  uint64_t side() const { return uint64_t{1} << level; }
};

uint64_t morton(uint32_t x, uint32_t y);

class QuadTree {
 public:
  // `read_row(y, row)` fills `width` bytes (1 free, 0 blocked) for row y. The tree covers the
  // smallest power-of-two square holding the grid; cells past the grid are blocked. `should_stop`
  // is polled between rows and blocks (a cancelled build throws Cancelled).
  struct Cancelled {};
  QuadTree(uint32_t width, uint32_t height,
           const std::function<void(uint32_t y, uint8_t* row)>& read_row,
           const std::function<bool()>& should_stop = nullptr);

  const std::vector<Leaf>& leaves() const { return leaves_; }
  uint32_t depth() const { return depth_; }  // the square's side is 2^depth
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  // The index of the leaf holding cell (x, y) of the square.
  uint32_t leaf_of(uint32_t x, uint32_t y) const { return leaf_of_code(morton(x, y)); }
  // Appends the leaves that share an edge of positive length with leaf `i`.
  void neighbours(uint32_t i, std::vector<uint32_t>& out) const;
  // Bytes held: the leaves and the occupancy bits read to build them.
  uint64_t memory_bytes() const;

 private:
  uint32_t leaf_of_code(uint64_t code) const;
  // Free cells among [x0, x1) x [y0, y1) of the grid (clipped to it).
  uint64_t free_count(uint64_t x0, uint64_t y0, uint64_t side) const;
  void build(uint32_t x, uint32_t y, uint32_t level, const std::function<bool()>& should_stop);
  // Leaves of the block (code, level) that touch its side `side` (0: x low, 1: x high, 2: y low,
  // 3: y high).
  void edge_leaves(uint64_t code, uint32_t level, int side, std::vector<uint32_t>& out) const;

  uint32_t width_, height_, depth_ = 0;
  size_t words_per_row_ = 0;
  std::vector<uint64_t> bits_;  // row-major free bits of the grid, rows padded to words
  std::vector<Leaf> leaves_;
  std::vector<uint64_t> codes_;  // leaves_[i].code, for the binary search
};

}  // namespace mra::qdtree
