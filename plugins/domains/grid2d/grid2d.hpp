// The grid2d domain: an 8-connected 2D grid read from a Moving AI `.map`, seen at several odd,
// nested resolutions (1, 7, 21, ...). The same class is bound to the C ABI by plugin.cpp and
// compiled directly into the search engine, so expand() and evaluate() live here, inline.
#pragma once

#include <mra/abi/domain.h>
#include <mra/sdk/config.hpp>
#include <mra/sdk/domain.hpp>
#include <mra/sdk/host.hpp>

#include "grid_common/bitset.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mra::grid2d {

using grid_common::Bitset;

class Grid2D {
 public:
  // The largest finest-grid side. It keeps x +/- k and x - goal_x inside int32 for every
  // accepted resolution k, so the hot path needs no 64-bit arithmetic.
  static constexpr int64_t kMaxSide = int64_t{1} << 30;

  // The prefix sums that build the coarse levels count blocked cells in uint32.
  static constexpr uint64_t kMaxMapCells = 0xffffffffu;
  // The most cells one coarse level may hold (one bit each: 1 GiB), whatever the budget.
  static constexpr uint64_t kMaxLevelCells = uint64_t{1} << 33;

  // Throws mra::sdk::Error (one line naming the key or file) on any bad config or map, and
  // refuses, before allocating it, a map whose fixed memory exceeds the host's budget. `host`
  // must outlive the domain; the default one has no budget and never asks to stop.
  explicit Grid2D(const mra::sdk::Config& config, const mra::sdk::Host& host = mra::sdk::Host());

  // ---- The search engine's domain concept (hot path) ----------------------------------------
  uint32_t state_words() const { return 2; }
  uint32_t max_successors() const { return 8; }
  const std::vector<std::string>& resolution_names() const { return resolution_names_; }
  inline void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const;
  inline void evaluate(const int32_t* state, double* h, uint32_t* space_mask,
                       uint32_t* flags) const;
  // The dense-index box (mra.dense_index/1): every state is a finest cell of the grid.
  bool dense_box(int32_t* lower, uint32_t* extent) const {
    lower[0] = lower[1] = 0;
    extent[0] = width_;
    extent[1] = height_;
    return true;
  }

  // ---- Host-facing members -------------------------------------------------------------------
  // One heuristic, the octile distance: admissible and consistent.
  const std::vector<std::string>& heuristic_names() const;
  // Makes `problem` (start and goal states) current; throws when either is off the grid or
  // blocked.
  void set_problem(const mra::sdk::Problem& problem);
  std::vector<mra::sdk::Problem> load_problems(const mra::sdk::Config& problems);
  std::string state_to_text(const int32_t* state) const;
  void render_png(const mra_render_request& request) const;

  // ---- mra.continuous_space/1 and mra.grid_occupancy/1 (continuous.cpp) -----------------------
  // Finest cell (x, y) is the unit square [x, x + 1] x [y, y + 1]; see grid_common/supercover.hpp.
  const mra::sdk::ContinuousSpace& continuous_space() const { return continuous_; }
  void state_to_point(const int32_t* state, double* point) const;
  bool point_valid(const double* point) const;
  bool motion_valid(const double* from, const double* to) const;
  double motion_cost(const double* from, const double* to) const;
  mra::sdk::ContinuousGoal continuous_goal() const;
  double goal_distance(const double* point) const;
  bool sample_goal(uint64_t draw, double* point) const;
  uint32_t occupancy_width() const { return width_; }
  uint32_t occupancy_height() const { return height_; }
  void read_occupancy_row(uint32_t y, uint32_t x0, uint32_t count, uint8_t* free_cells) const;
  void state_to_cell(const int32_t* state, uint32_t* x, uint32_t* y) const;

  // ---- Queries (tests, tools) ----------------------------------------------------------------
  int32_t width() const { return static_cast<int32_t>(width_); }            // finest grid
  int32_t height() const { return static_cast<int32_t>(height_); }          // finest grid
  int32_t map_width() const { return static_cast<int32_t>(map_width_); }    // original map
  int32_t map_height() const { return static_cast<int32_t>(map_height_); }  // original map
  const std::vector<int32_t>& resolutions() const { return resolutions_; }
  bool upscaled() const { return width_ != map_width_ || height_ != map_height_; }
  // Bytes held for the map: the original bitset, the upscaling tables, the coarse levels and,
  // once random problems were drawn, the component labels of the original map.
  size_t map_memory_bytes() const {
    size_t bytes = map_free_.memory_bytes() + col_of_.capacity() * sizeof(uint32_t) +
                   row_base_.capacity() * sizeof(size_t);
    for (const Level& level : levels_) bytes += level.free_cells.memory_bytes();
    return bytes;
  }
  size_t component_memory_bytes() const { return components_.capacity() * sizeof(uint32_t); }
  // Whether finest cell (x, y) is inside the grid and free.
  inline bool is_free(int32_t x, int32_t y) const;
  // Whether (x, y) lies in the space of resolution index `resolution` (see space_mask).
  inline bool in_space(int32_t x, int32_t y, uint32_t resolution) const;
  // Bit j set iff (x, y) lies in the space of resolution index j.
  inline uint32_t space_mask(int32_t x, int32_t y) const;
  // Octile distance from (x, y) to the current goal, in finest cells.
  inline double heuristic(int32_t x, int32_t y) const;
  static inline double octile_distance(int32_t x0, int32_t y0, int32_t x1, int32_t y1);

 private:
  // One resolution: moves of `size` finest cells between the centres of size x size cells.
  struct Level {
    uint32_t size = 1;
    uint32_t half = 0;     // size / 2: a state's offset inside its cell
    uint32_t cells_x = 0;  // cells wholly inside the finest grid, per row
    uint32_t cells_y = 0;
    double straight_cost = 1.0;
    double diagonal_cost = 1.0;
    Bitset free_cells;  // size > 1 only: bit cy * cells_x + cx iff that cell is wholly free
  };

  // Mask bits 0..j set: a state in resolution j's space lies in every finer space too.
  inline uint32_t space_mask_from(int32_t x, int32_t y, uint32_t known_level) const;

  void read_map(const mra::sdk::Config& map_key);
  void parse_upscaling(const mra::sdk::Config& config);
  void check_fixed_memory(const mra::sdk::Config& config) const;
  void build_levels();
  void ensure_components(const mra::sdk::Config& problems);
  uint32_t component_of(int32_t x, int32_t y) const {
    return components_[row_base_[static_cast<uint32_t>(y)] + col_of_[static_cast<uint32_t>(x)]];
  }
  std::vector<mra::sdk::Problem> load_random(const mra::sdk::Config& problems);
  std::vector<mra::sdk::Problem> load_scenario(const mra::sdk::Config& problems);
  std::vector<mra::sdk::Problem> load_list(const mra::sdk::Config& problems);
  // Throws `at`.fail(...) unless finest (x, y) is inside the grid and free.
  void check_point(const long long* c, const char* name, const mra::sdk::Config& at) const;

  mra::sdk::Host host_;
  std::string map_path_;
  uint32_t map_width_ = 0;
  uint32_t map_height_ = 0;
  // The original map, bit oy * map_width_ + ox set iff free. The finest grid is never
  // materialised: a 10000x10000 upscale at one byte per cell would be 100 MB, and even a bitset
  // of it 12.5 MB, where the original 1024x1024 map needs 128 KB.
  Bitset map_free_;
  uint32_t width_ = 0;  // finest grid
  uint32_t height_ = 0;
  // Nearest-neighbour upscaling as two small tables (one entry per finest row or column) so a
  // membership test is two loads and no division: finest (x, y) is original bit
  // row_base_[y] + col_of_[x].
  std::vector<uint32_t> col_of_;
  std::vector<size_t> row_base_;

  std::vector<int32_t> resolutions_;
  std::vector<std::string> resolution_names_;
  std::vector<Level> levels_;
  int64_t png_max_size_ = 2048;

  // 8-connected components of the original map (0 = blocked), computed on first need. Nearest-
  // neighbour upscaling preserves connectivity, so the original map's labels serve every grid.
  std::vector<uint32_t> components_;

  mra::sdk::ContinuousSpace continuous_;  // [0, width] x [0, height], set with the grid

  bool has_problem_ = false;
  int32_t start_x_ = -1, start_y_ = -1;
  // Off the grid until set_problem, so no state is flagged as the goal.
  int32_t goal_x_ = -1, goal_y_ = -1;
};

// ---- Inline hot path ---------------------------------------------------------------------------

inline bool Grid2D::is_free(int32_t x, int32_t y) const {
  // The unsigned casts fold the "negative" test into the upper-bound test.
  const uint32_t ux = static_cast<uint32_t>(x), uy = static_cast<uint32_t>(y);
  if (ux >= width_ || uy >= height_) return false;
  return map_free_.test(row_base_[uy] + col_of_[ux]);
}

inline bool Grid2D::in_space(int32_t x, int32_t y, uint32_t resolution) const {
  if (resolution == 0) return is_free(x, y);
  const uint32_t ux = static_cast<uint32_t>(x), uy = static_cast<uint32_t>(y);
  if (ux >= width_ || uy >= height_) return false;
  const Level& level = levels_[resolution];
  const uint32_t cx = ux / level.size, cy = uy / level.size;
  if (ux - cx * level.size != level.half || uy - cy * level.size != level.half) return false;
  if (cx >= level.cells_x || cy >= level.cells_y) return false;
  return level.free_cells.test(static_cast<size_t>(cy) * level.cells_x + cx);
}

inline uint32_t Grid2D::space_mask_from(int32_t x, int32_t y, uint32_t known_level) const {
  // Spaces nest (k | K, both odd: a K-cell centre is a k-cell centre and that k-cell lies inside
  // the K-cell), so the mask is a run of low bits and the first miss ends the scan.
  // Unsigned wrap-around makes known_level = 31 give all 32 bits.
  uint32_t mask = (2u << known_level) - 1u;
  const uint32_t count = static_cast<uint32_t>(levels_.size());
  for (uint32_t j = known_level + 1; j < count; ++j) {
    if (!in_space(x, y, j)) break;
    mask |= 1u << j;
  }
  return mask;
}

inline uint32_t Grid2D::space_mask(int32_t x, int32_t y) const {
  if (!is_free(x, y)) return 0;
  return space_mask_from(x, y, 0);
}

inline double Grid2D::octile_distance(int32_t x0, int32_t y0, int32_t x1, int32_t y1) {
  constexpr double kSqrt2Minus1 = 0.41421356237309504880;
  // Coordinates are within [-1, kMaxSide], so these differences cannot overflow.
  const int32_t dx = x0 > x1 ? x0 - x1 : x1 - x0;
  const int32_t dy = y0 > y1 ? y0 - y1 : y1 - y0;
  const int32_t lo = dx < dy ? dx : dy, hi = dx < dy ? dy : dx;
  return hi + kSqrt2Minus1 * lo;
}

inline double Grid2D::heuristic(int32_t x, int32_t y) const {
  return octile_distance(x, y, goal_x_, goal_y_);
}

inline void Grid2D::evaluate(const int32_t* state, double* h, uint32_t* space_mask_out,
                             uint32_t* flags) const {
  const int32_t x = state[0], y = state[1];
  *h = heuristic(x, y);
  *space_mask_out = space_mask(x, y);
  *flags = (x == goal_x_ && y == goal_y_) ? MRA_STATE_FLAG_GOAL : 0u;
}

inline void Grid2D::expand(const int32_t* state, uint32_t resolution,
                           mra_successor_batch& out) const {
  if (resolution >= levels_.size()) return;
  const int32_t x = state[0], y = state[1];
  if (!in_space(x, y, resolution)) return;
  const Level& level = levels_[resolution];
  const int32_t k = static_cast<int32_t>(level.size);

  auto push = [&](int32_t nx, int32_t ny, double cost) {
    const uint32_t i = out.count;
    if (i >= out.capacity) throw mra::sdk::BatchFull();
    out.states[2 * static_cast<size_t>(i)] = nx;
    out.states[2 * static_cast<size_t>(i) + 1] = ny;
    out.costs[i] = cost;
    out.heuristics[i] = heuristic(nx, ny);
    out.space_masks[i] = space_mask_from(nx, ny, resolution);
    out.flags[i] = (nx == goal_x_ && ny == goal_y_) ? MRA_STATE_FLAG_GOAL : 0u;
    out.count = i + 1;
  };

  // The straight targets are also the diagonals' side cells, so each is tested once.
  const bool west = in_space(x - k, y, resolution);
  const bool east = in_space(x + k, y, resolution);
  const bool north = in_space(x, y - k, resolution);
  const bool south = in_space(x, y + k, resolution);
  if (west) push(x - k, y, level.straight_cost);
  if (east) push(x + k, y, level.straight_cost);
  if (north) push(x, y - k, level.straight_cost);
  if (south) push(x, y + k, level.straight_cost);
  if (north && west && in_space(x - k, y - k, resolution)) push(x - k, y - k, level.diagonal_cost);
  if (north && east && in_space(x + k, y - k, resolution)) push(x + k, y - k, level.diagonal_cost);
  if (south && west && in_space(x - k, y + k, resolution)) push(x - k, y + k, level.diagonal_cost);
  if (south && east && in_space(x + k, y + k, resolution)) push(x + k, y + k, level.diagonal_cost);
}

}  // namespace mra::grid2d
