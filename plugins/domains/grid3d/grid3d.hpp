// The grid3d domain: a 26-connected 3D voxel grid read from a Moving AI `.3dmap`, seen at several
// odd, nested resolutions (1, 9, 27, ...). The same class is bound to the C ABI by plugin.cpp and
// compiled directly into the search engine, so expand() and evaluate() live here, inline.
#pragma once

#include <mra/abi/domain.h>
#include <mra/sdk/config.hpp>
#include <mra/sdk/domain.hpp>
#include <mra/sdk/host.hpp>

#include "grid_common/bitset.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mra::grid3d {

using grid_common::Bitset;

enum class Heuristic { kEuclidean, kOctile };

// The 26 unit moves, faces first, then edges, then corners. `required[n]` has bit m set iff move
// m is a sub-move of move n (each component 0 or equal to n's; n itself included): with no corner
// cutting, move n is valid iff every one of those targets is, i.e. the whole box it spans is free.
struct MoveTable {
  int8_t d[26][3] = {};
  uint8_t axes[26] = {};  // nonzero components: 1, 2 or 3
  uint32_t required[26] = {};
};

constexpr MoveTable make_move_table() {
  MoveTable t{};
  int n = 0;
  for (int axes = 1; axes <= 3; ++axes)
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx != 0) + (dy != 0) + (dz != 0) != axes) continue;
          t.d[n][0] = static_cast<int8_t>(dx);
          t.d[n][1] = static_cast<int8_t>(dy);
          t.d[n][2] = static_cast<int8_t>(dz);
          t.axes[n] = static_cast<uint8_t>(axes);
          ++n;
        }
  for (int a = 0; a < 26; ++a)
    for (int b = 0; b < 26; ++b) {
      bool sub = true;
      for (int i = 0; i < 3; ++i) sub = sub && (t.d[b][i] == 0 || t.d[b][i] == t.d[a][i]);
      if (sub) t.required[a] |= 1u << b;
    }
  return t;
}

inline constexpr MoveTable kMoves = make_move_table();

class Grid3D {
 public:
  // The largest finest-grid side. It keeps c +/- k and c - goal_c inside int32 for every accepted
  // resolution k, so the hot path needs no 64-bit coordinates.
  static constexpr int64_t kMaxSide = int64_t{1} << 30;
  // The original map is held as one bit per voxel: 2^33 voxels are a 1 GiB bitset.
  static constexpr uint64_t kMaxMapVoxels = uint64_t{1} << 33;
  // The same bound for the bitset of one coarse level (a small k on a big upscale).
  static constexpr uint64_t kMaxLevelCells = uint64_t{1} << 33;

  // Throws mra::sdk::Error (one line naming the key or file) on any bad config or map, and
  // refuses, before allocating it, a map whose fixed memory exceeds the host's budget. `host`
  // must outlive the domain; the default one has no budget and never asks to stop.
  explicit Grid3D(const mra::sdk::Config& config, const mra::sdk::Host& host = mra::sdk::Host());

  // ---- The search engine's domain concept (hot path) ----------------------------------------
  uint32_t state_words() const { return 3; }
  uint32_t max_successors() const { return 26; }
  const std::vector<std::string>& resolution_names() const { return resolution_names_; }
  inline void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const;
  inline void evaluate(const int32_t* state, double* h, uint32_t* space_mask,
                       uint32_t* flags) const;
  // The dense-index box (mra.dense_index/1): every state is a finest voxel of the grid.
  bool dense_box(int32_t* lower, uint32_t* extent) const {
    lower[0] = lower[1] = lower[2] = 0;
    extent[0] = size_x_;
    extent[1] = size_y_;
    extent[2] = size_z_;
    return true;
  }

  // ---- Host-facing members -------------------------------------------------------------------
  // One heuristic, the configured one: "euclidean" or "octile".
  const std::vector<std::string>& heuristic_names() const { return heuristic_names_; }
  // Makes `problem` (start and goal states) current; throws when either is off the grid or
  // blocked.
  void set_problem(const mra::sdk::Problem& problem);
  std::vector<mra::sdk::Problem> load_problems(const mra::sdk::Config& problems);
  std::string state_to_text(const int32_t* state) const;
  void render_png(const mra_render_request& request) const;

  // ---- mra.continuous_space/1 (continuous.cpp) ------------------------------------------------
  // Finest voxel (x, y, z) is the unit cube [x, x + 1] x [y, y + 1] x [z, z + 1]; see
  // grid_common/supercover.hpp.
  const mra::sdk::ContinuousSpace& continuous_space() const { return continuous_; }
  void state_to_point(const int32_t* state, double* point) const;
  bool point_valid(const double* point) const;
  bool motion_valid(const double* from, const double* to) const;
  double motion_cost(const double* from, const double* to) const;
  mra::sdk::ContinuousGoal continuous_goal() const;
  double goal_distance(const double* point) const;
  bool sample_goal(uint64_t draw, double* point) const;

  // ---- mra.projection/1 (projection.cpp): (x, y, z) -> (x, y), for WA-AD ----------------------
  // The low space: columns holding a free voxel, 8-connected, a diagonal only when both side
  // columns hold one, Euclidean costs; so every 26-move projects onto a low move no dearer.
  mra::sdk::ProjectionInfo projection_info() const;
  void project(const int32_t* state, int32_t* low) const;
  uint32_t lift(const int32_t* low, uint32_t capacity, int32_t* states) const;
  uint32_t expand_low(const int32_t* low, uint32_t capacity, int32_t* states, double* costs) const;
  double low_heuristic(const int32_t* low) const;
  double low_distance(const int32_t* a, const int32_t* b) const;
  void goal_projection(int32_t* low) const;

  // ---- Queries (tests, tools) ----------------------------------------------------------------
  int32_t size_x() const { return static_cast<int32_t>(size_x_); }  // finest grid
  int32_t size_y() const { return static_cast<int32_t>(size_y_); }
  int32_t size_z() const { return static_cast<int32_t>(size_z_); }
  int32_t map_size_x() const { return static_cast<int32_t>(map_x_); }  // original map
  int32_t map_size_y() const { return static_cast<int32_t>(map_y_); }
  int32_t map_size_z() const { return static_cast<int32_t>(map_z_); }
  int32_t scale() const { return static_cast<int32_t>(scale_); }
  bool upscaled() const { return scale_ != 1; }
  Heuristic heuristic_kind() const { return heuristic_; }
  const std::vector<int32_t>& resolutions() const { return resolutions_; }
  // Blocked voxels of the original map.
  size_t map_blocked_count() const { return map_free_.size() - map_free_.count(); }
  // Bytes held for the map: the original bitset, the upscaling tables and the coarse levels.
  // None of it grows with the cube of the scale.
  size_t map_memory_bytes() const {
    size_t bytes = map_free_.memory_bytes() + x_of_.capacity() * sizeof(uint32_t) +
                   (y_base_.capacity() + z_base_.capacity()) * sizeof(size_t);
    for (const Level& level : levels_) bytes += level.free_cells.memory_bytes();
    return bytes;
  }
  // Bytes of the component labels, once random problems were drawn.
  size_t component_memory_bytes() const {
    return run_begin_.capacity() * sizeof(uint32_t) + run_x_.capacity() * sizeof(RunSpan) +
           run_label_.capacity() * sizeof(uint32_t);
  }
  // Whether finest voxel (x, y, z) is inside the grid and free.
  inline bool is_free(int32_t x, int32_t y, int32_t z) const;
  // Whether (x, y, z) lies in the space of resolution index `resolution` (see space_mask).
  inline bool in_space(int32_t x, int32_t y, int32_t z, uint32_t resolution) const;
  // Bit j set iff (x, y, z) lies in the space of resolution index j.
  inline uint32_t space_mask(int32_t x, int32_t y, int32_t z) const;
  // The configured distance from (x, y, z) to the current goal, in finest voxels.
  inline double heuristic(int32_t x, int32_t y, int32_t z) const;
  static inline double euclidean_distance(const int32_t* a, const int32_t* b);
  // The 26-connected obstacle-free shortest path length (costs 1, sqrt2, sqrt3).
  static inline double octile_distance(const int32_t* a, const int32_t* b);

 private:
  // One resolution: moves of `size` finest voxels between the centres of size^3 cells.
  struct Level {
    uint32_t size = 1;
    uint32_t half = 0;     // size / 2: a state's offset inside its cell
    uint32_t cells_x = 0;  // cells wholly inside the finest grid, per axis
    uint32_t cells_y = 0;
    uint32_t cells_z = 0;
    size_t plane = 0;          // cells_x * cells_y
    double cost[26] = {};      // size * |d| per move
    int32_t step[26][3] = {};  // size * d per move
    // size > 1 only: bit (cz * cells_y + cy) * cells_x + cx iff that cell is wholly free.
    Bitset free_cells;
  };
  // A run of free voxels of one original (y, z) row, [begin, end).
  struct RunSpan {
    uint32_t begin, end;
  };

  // Mask bits 0..j set: a state in resolution j's space lies in every finer space too.
  inline uint32_t space_mask_from(int32_t x, int32_t y, int32_t z, uint32_t known_level) const;
  // Bit n set iff the target of move n at this resolution lies in its space; 0 when the state
  // itself does not.
  inline uint32_t open_moves(int32_t x, int32_t y, int32_t z, uint32_t resolution) const;

  void read_map(const mra::sdk::Config& map_key);
  void parse_scale(const mra::sdk::Config& config);
  void check_fixed_memory(const mra::sdk::Config& config) const;
  void build_levels();
  void ensure_components(const mra::sdk::Config& problems);
  uint32_t component_of(int32_t x, int32_t y, int32_t z) const;
  std::vector<mra::sdk::Problem> load_random(const mra::sdk::Config& problems);
  std::vector<mra::sdk::Problem> load_scenario(const mra::sdk::Config& problems);
  std::vector<mra::sdk::Problem> load_list(const mra::sdk::Config& problems);
  // Throws `at`.fail(...) unless finest (x, y, z) is inside the grid and free.
  void check_point(const long long* c, const char* name, const mra::sdk::Config& at) const;

  mra::sdk::Host host_;
  std::string map_path_;
  uint32_t map_x_ = 0, map_y_ = 0, map_z_ = 0;
  // The original map, bit (oz * map_y_ + oy) * map_x_ + ox set iff free. The finest grid is never
  // materialised: Complex upscaled 4x is 984x616x820 = 497M voxels, half a gigabyte as bytes and
  // 62 MB even as bits, where the original needs 970 KB; the paper's 1000x1000x400 grid would be
  // 400 MB as bytes.
  Bitset map_free_;
  uint32_t scale_ = 1;
  uint32_t size_x_ = 0, size_y_ = 0, size_z_ = 0;  // finest grid
  // Integer upscaling as three small tables (one entry per finest coordinate) so a membership
  // test is three loads and no division: finest (x, y, z) is original bit
  // z_base_[z] + y_base_[y] + x_of_[x].
  std::vector<uint32_t> x_of_;
  std::vector<size_t> y_base_, z_base_;

  std::vector<int32_t> resolutions_;
  std::vector<std::string> resolution_names_;
  std::vector<Level> levels_;
  Heuristic heuristic_ = Heuristic::kEuclidean;
  std::vector<std::string> heuristic_names_;
  int64_t png_max_size_ = 1024;

  // 26-connected components of the original map, computed on first need, one label per run of
  // free voxels along x rather than per voxel (DA1: ~0.3M runs against 62M voxels). Without
  // corner cutting a 26-move is only valid when its whole box is free, so 26-connectivity is
  // face connectivity; integer upscaling preserves it, so these labels serve every scale.
  std::vector<uint32_t> run_begin_;  // per (y, z) row: its first run; one extra entry at the end
  std::vector<RunSpan> run_x_;
  std::vector<uint32_t> run_label_;

  mra::sdk::ContinuousSpace continuous_;  // [0, size] per axis, set with the grid
  // Bit y * size_x + x set iff column (x, y) holds a free voxel; built by the first
  // set_problem, so the timed search never pays for it.
  Bitset open_columns_;
  void build_open_columns();
  bool column_open(int32_t x, int32_t y) const;

  bool has_problem_ = false;
  int32_t start_[3] = {-1, -1, -1};
  // Off the grid until set_problem, so no state is flagged as the goal.
  int32_t goal_[3] = {-1, -1, -1};
};

// ---- Inline hot path ---------------------------------------------------------------------------

inline bool Grid3D::is_free(int32_t x, int32_t y, int32_t z) const {
  // The unsigned casts fold the "negative" test into the upper-bound test.
  const uint32_t ux = static_cast<uint32_t>(x), uy = static_cast<uint32_t>(y),
                 uz = static_cast<uint32_t>(z);
  if (ux >= size_x_ || uy >= size_y_ || uz >= size_z_) return false;
  return map_free_.test(z_base_[uz] + y_base_[uy] + x_of_[ux]);
}

inline bool Grid3D::in_space(int32_t x, int32_t y, int32_t z, uint32_t resolution) const {
  if (resolution == 0) return is_free(x, y, z);
  if (resolution >= levels_.size()) return false;
  const uint32_t ux = static_cast<uint32_t>(x), uy = static_cast<uint32_t>(y),
                 uz = static_cast<uint32_t>(z);
  if (ux >= size_x_ || uy >= size_y_ || uz >= size_z_) return false;
  const Level& level = levels_[resolution];
  const uint32_t cx = ux / level.size;
  if (ux - cx * level.size != level.half) return false;
  const uint32_t cy = uy / level.size;
  if (uy - cy * level.size != level.half) return false;
  const uint32_t cz = uz / level.size;
  if (uz - cz * level.size != level.half) return false;
  if (cx >= level.cells_x || cy >= level.cells_y || cz >= level.cells_z) return false;
  return level.free_cells.test(cz * level.plane + size_t{cy} * level.cells_x + cx);
}

inline uint32_t Grid3D::space_mask_from(int32_t x, int32_t y, int32_t z,
                                        uint32_t known_level) const {
  // Spaces nest (k | K, both odd: a K-cell centre is a k-cell centre and that k-cell lies inside
  // the K-cell), so the mask is a run of low bits and the first miss ends the scan.
  // Unsigned wrap-around makes known_level = 31 give all 32 bits.
  uint32_t mask = (2u << known_level) - 1u;
  const uint32_t count = static_cast<uint32_t>(levels_.size());
  for (uint32_t j = known_level + 1; j < count; ++j) {
    if (!in_space(x, y, z, j)) break;
    mask |= 1u << j;
  }
  return mask;
}

inline uint32_t Grid3D::space_mask(int32_t x, int32_t y, int32_t z) const {
  if (!is_free(x, y, z)) return 0;
  return space_mask_from(x, y, z, 0);
}

inline double Grid3D::euclidean_distance(const int32_t* a, const int32_t* b) {
  // Coordinates are within [-1, kMaxSide], so the differences fit; their squares need doubles.
  const double dx = static_cast<double>(a[0] - b[0]), dy = static_cast<double>(a[1] - b[1]),
               dz = static_cast<double>(a[2] - b[2]);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

inline double Grid3D::octile_distance(const int32_t* a, const int32_t* b) {
  constexpr double kSqrt3MinusSqrt2 = 0.31783724519578224473;
  constexpr double kSqrt2Minus1 = 0.41421356237309504880;
  int32_t d1 = a[0] > b[0] ? a[0] - b[0] : b[0] - a[0];
  int32_t d2 = a[1] > b[1] ? a[1] - b[1] : b[1] - a[1];
  int32_t d3 = a[2] > b[2] ? a[2] - b[2] : b[2] - a[2];
  // Sorted so that d1 >= d2 >= d3: d3 corner moves, d2 - d3 edge moves, d1 - d2 face moves.
  if (d1 < d2) std::swap(d1, d2);
  if (d2 < d3) std::swap(d2, d3);
  if (d1 < d2) std::swap(d1, d2);
  return kSqrt3MinusSqrt2 * d3 + kSqrt2Minus1 * d2 + d1;
}

inline double Grid3D::heuristic(int32_t x, int32_t y, int32_t z) const {
  const int32_t s[3] = {x, y, z};
  return heuristic_ == Heuristic::kOctile ? octile_distance(s, goal_)
                                          : euclidean_distance(s, goal_);
}

inline void Grid3D::evaluate(const int32_t* state, double* h, uint32_t* space_mask_out,
                             uint32_t* flags) const {
  const int32_t x = state[0], y = state[1], z = state[2];
  *h = heuristic(x, y, z);
  *space_mask_out = space_mask(x, y, z);
  *flags = (x == goal_[0] && y == goal_[1] && z == goal_[2]) ? MRA_STATE_FLAG_GOAL : 0u;
}

inline uint32_t Grid3D::open_moves(int32_t x, int32_t y, int32_t z, uint32_t resolution) const {
  // Per axis, the three neighbouring coordinates (-1, 0, +1) at this resolution: whether each is
  // inside, and its share of the bit index. The 26 targets then cost one add and one bit each.
  bool in_x[3], in_y[3], in_z[3];
  size_t at_x[3], at_y[3], at_z[3];
  const Bitset* bits;
  const uint32_t ux = static_cast<uint32_t>(x), uy = static_cast<uint32_t>(y),
                 uz = static_cast<uint32_t>(z);
  if (resolution == 0) {
    if (!is_free(x, y, z)) return 0;
    for (uint32_t i = 0; i < 3; ++i) {
      // Unsigned wrap-around turns -1 into a value that fails the bound.
      const uint32_t cx = ux + i - 1, cy = uy + i - 1, cz = uz + i - 1;
      in_x[i] = cx < size_x_;
      in_y[i] = cy < size_y_;
      in_z[i] = cz < size_z_;
      at_x[i] = in_x[i] ? x_of_[cx] : 0;
      at_y[i] = in_y[i] ? y_base_[cy] : 0;
      at_z[i] = in_z[i] ? z_base_[cz] : 0;
    }
    bits = &map_free_;
  } else {
    if (!in_space(x, y, z, resolution)) return 0;
    const Level& level = levels_[resolution];
    const uint32_t cx0 = ux / level.size, cy0 = uy / level.size, cz0 = uz / level.size;
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t cx = cx0 + i - 1, cy = cy0 + i - 1, cz = cz0 + i - 1;
      in_x[i] = cx < level.cells_x;
      in_y[i] = cy < level.cells_y;
      in_z[i] = cz < level.cells_z;
      at_x[i] = cx;
      at_y[i] = size_t{cy} * level.cells_x;
      at_z[i] = cz * level.plane;
    }
    bits = &level.free_cells;
  }
  uint32_t open = 0;
  for (uint32_t n = 0; n < 26; ++n) {
    const int a = kMoves.d[n][0] + 1, b = kMoves.d[n][1] + 1, c = kMoves.d[n][2] + 1;
    if (in_x[a] && in_y[b] && in_z[c] && bits->test(at_z[c] + at_y[b] + at_x[a])) open |= 1u << n;
  }
  return open;
}

inline void Grid3D::expand(const int32_t* state, uint32_t resolution,
                           mra_successor_batch& out) const {
  if (resolution >= levels_.size()) return;
  const int32_t x = state[0], y = state[1], z = state[2];
  const uint32_t open = open_moves(x, y, z, resolution);
  if (open == 0) return;
  const Level& level = levels_[resolution];
  for (uint32_t n = 0; n < 26; ++n) {
    if ((open & kMoves.required[n]) != kMoves.required[n]) continue;
    const int32_t nx = x + level.step[n][0], ny = y + level.step[n][1], nz = z + level.step[n][2];
    const uint32_t i = out.count;
    if (i >= out.capacity) throw mra::sdk::BatchFull();
    int32_t* s = out.states + 3 * static_cast<size_t>(i);
    s[0] = nx;
    s[1] = ny;
    s[2] = nz;
    out.costs[i] = level.cost[n];
    out.heuristics[i] = heuristic(nx, ny, nz);
    out.space_masks[i] = space_mask_from(nx, ny, nz, resolution);
    out.flags[i] = (nx == goal_[0] && ny == goal_[1] && nz == goal_[2]) ? MRA_STATE_FLAG_GOAL : 0u;
    out.count = i + 1;
  }
}

}  // namespace mra::grid3d
