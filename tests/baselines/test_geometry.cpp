// The geometry under the baselines: the exact segment checks of the grid domains
// (grid_common/supercover.hpp) against a brute-force box intersection test and against the
// lattice's own moves, and QDTree's quadtree (cover, uniform leaves, quadcode neighbours against
// a brute-force adjacency test) on random maps.
#include <catch2/catch.hpp>

#include "grid2d.hpp"
#include "grid3d.hpp"
#include "grid_common/supercover.hpp"
#include "quadtree.hpp"

#include <support/batch.hpp>
#include <support/domain_config.hpp>
#include <support/maps.hpp>
#include <support/temp_dir.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace {

using mra::qdtree::Leaf;
using mra::qdtree::QuadTree;

// A random occupancy grid, row-major, 1 = free.
struct Occupancy {
  int sx = 0, sy = 0, sz = 1;
  std::vector<uint8_t> free;
  bool at(int64_t x, int64_t y, int64_t z = 0) const {
    if (x < 0 || y < 0 || z < 0 || x >= sx || y >= sy || z >= sz) return false;
    return free[size_t((z * sy + y) * sx + x)] != 0;
  }
};

Occupancy random_occupancy(std::mt19937_64& rng, int sx, int sy, int sz, double blocked) {
  Occupancy o;
  o.sx = sx, o.sy = sy, o.sz = sz;
  std::bernoulli_distribution wall(blocked);
  o.free.resize(size_t(sx) * sy * sz);
  for (auto& c : o.free) c = wall(rng) ? 0 : 1;
  return o;
}

// Whether segment a-b meets the closed box [c, c + 1]^N (slab clipping with closed intervals).
template <size_t N>
bool touches(const double* a, const double* b, const int64_t* c) {
  double lo = 0, hi = 1;
  for (size_t i = 0; i < N; ++i) {
    const double d = b[i] - a[i], c0 = double(c[i]), c1 = double(c[i]) + 1;
    if (d == 0) {
      if (a[i] < c0 || a[i] > c1) return false;
      continue;
    }
    double t0 = (c0 - a[i]) / d, t1 = (c1 - a[i]) / d;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return lo <= hi;
}

// Brute force: every cell of the grid and its border ring whose box the segment meets is free.
template <size_t N>
bool brute_segment_free(const Occupancy& o, const double* a, const double* b) {
  const int64_t size[3] = {o.sx, o.sy, o.sz};
  int64_t c[3] = {0, 0, 0};
  for (c[2] = N > 2 ? -1 : 0; c[2] <= (N > 2 ? size[2] : 0); ++c[2])
    for (c[1] = -1; c[1] <= size[1]; ++c[1])
      for (c[0] = -1; c[0] <= size[0]; ++c[0])
        if (touches<N>(a, b, c) && !o.at(c[0], c[1], N > 2 ? c[2] : 0)) return false;
  return true;
}

// A random point: a cell centre, a cell corner, a point on a cell edge, or anywhere.
double random_coordinate(std::mt19937_64& rng, int size) {
  std::uniform_int_distribution<int> cell(0, size - 1), kind(0, 3);
  std::uniform_real_distribution<double> any(0.0, double(size));
  switch (kind(rng)) {
    case 0: return cell(rng) + 0.5;
    case 1: return double(cell(rng));
    case 2: return cell(rng) + 0.25;
    default: return any(rng);
  }
}

template <size_t N>
void compare_with_brute_force(uint64_t seed, const int (&size)[3]) {
  std::mt19937_64 rng(seed);
  const Occupancy o = random_occupancy(rng, size[0], size[1], N > 2 ? size[2] : 1, 0.15);
  auto free = [&](const int64_t* c) { return o.at(c[0], c[1], N > 2 ? c[2] : 0); };
  int valid = 0, invalid = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    double a[N], b[N];
    for (size_t i = 0; i < N; ++i) {
      a[i] = random_coordinate(rng, size[i]);
      b[i] = random_coordinate(rng, size[i]);
    }
    const bool brute = brute_segment_free<N>(o, a, b);
    INFO("segment " << a[0] << "," << a[1] << (N > 2 ? "," + std::to_string(a[N - 1]) : "")
                    << " -> " << b[0] << "," << b[1]
                    << (N > 2 ? "," + std::to_string(b[N - 1]) : ""));
    REQUIRE(mra::grid_common::segment_free<N>(a, b, free) == brute);
    REQUIRE(mra::grid_common::segment_free<N>(b, a, free) == brute);
    (brute ? valid : invalid) += 1;
  }
  // Both answers occur, or the comparison proves little.
  CHECK(valid > 100);
  CHECK(invalid > 100);
}

}  // namespace

TEST_CASE("segment checks equal a brute-force box intersection test in 2D", "[supercover]") {
  for (uint64_t seed = 1; seed <= 4; ++seed) compare_with_brute_force<2>(seed, {12, 9, 1});
}

TEST_CASE("segment checks equal a brute-force box intersection test in 3D", "[supercover]") {
  for (uint64_t seed = 1; seed <= 2; ++seed) compare_with_brute_force<3>(seed, {7, 6, 5});
}

TEST_CASE("a point on a cell boundary needs every cell around it free", "[supercover]") {
  Occupancy o;
  o.sx = 2, o.sy = 2;
  o.free = {1, 1, 1, 0};  // (1, 1) blocked
  auto free = [&](const int64_t* c) { return o.at(c[0], c[1]); };
  const double centre[2] = {0.5, 0.5}, corner[2] = {1.0, 1.0}, edge[2] = {1.0, 0.5};
  CHECK(mra::grid_common::point_free<2>(centre, free));
  CHECK(!mra::grid_common::point_free<2>(corner, free));
  CHECK(mra::grid_common::point_free<2>(edge, free));
  const double outside[2] = {0.0, 0.5};  // on the map's border: touches the cell off the grid
  CHECK(!mra::grid_common::point_free<2>(outside, free));
}

TEST_CASE("grid2d motions between cell centres are valid exactly for the lattice's moves",
          "[supercover][grid2d]") {
  mra::test::TempDir dir("mra-baselines-");
  std::mt19937_64 rng(11);
  const Occupancy o = random_occupancy(rng, 17, 13, 1, 0.3);
  std::vector<std::string> rows;
  for (int y = 0; y < o.sy; ++y) {
    std::string row;
    for (int x = 0; x < o.sx; ++x) row += o.at(x, y) ? '.' : '@';
    rows.push_back(row);
  }
  const std::string map = dir.write("m.map", mra::test::octile_map(rows));
  auto grid = mra::test::make_domain<mra::grid2d::Grid2D>(map, "resolutions: [1]");
  mra::test::SuccessorBatch<2> batch(8);
  int moves = 0, refused = 0, corner_cuts = 0;
  for (int y = 0; y < o.sy; ++y)
    for (int x = 0; x < o.sx; ++x) {
      if (!o.at(x, y)) continue;
      const int32_t s[2] = {x, y};
      grid.expand(s, 0, batch.reset());
      std::set<std::pair<int, int>> successors;
      for (uint32_t i = 0; i < batch.raw.count; ++i)
        successors.insert({batch.state(i)[0], batch.state(i)[1]});
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const double a[2] = {x + 0.5, y + 0.5}, b[2] = {x + dx + 0.5, y + dy + 0.5};
          const bool lattice = successors.count({x + dx, y + dy}) > 0;
          INFO("(" << x << ", " << y << ") -> (" << x + dx << ", " << y + dy << ")");
          REQUIRE(grid.motion_valid(a, b) == lattice);
          (lattice ? moves : refused) += 1;
          if (!lattice && o.at(x + dx, y + dy)) ++corner_cuts;
          if (lattice) REQUIRE(grid.motion_cost(a, b) == Approx(std::hypot(dx, dy)));
        }
    }
  CHECK(moves > 100);
  CHECK(refused > 100);
  CHECK(corner_cuts > 10);  // free targets refused only for the corner
}

TEST_CASE("grid3d motions between voxel centres are valid exactly for the lattice's moves",
          "[supercover][grid3d]") {
  mra::test::TempDir dir("mra-baselines-");
  std::mt19937_64 rng(5);
  const Occupancy o = random_occupancy(rng, 8, 7, 6, 0.2);
  std::vector<mra::test::Voxel> blocked;
  for (int z = 0; z < o.sz; ++z)
    for (int y = 0; y < o.sy; ++y)
      for (int x = 0; x < o.sx; ++x)
        if (!o.at(x, y, z)) blocked.push_back({x, y, z});
  const std::string map = dir.write("m.3dmap", mra::test::voxel_map(o.sx, o.sy, o.sz, blocked));
  auto grid = mra::test::make_domain<mra::grid3d::Grid3D>(map, "resolutions: [1]");
  mra::test::SuccessorBatch<3> batch(26);
  int moves = 0, refused = 0;
  for (int z = 0; z < o.sz; ++z)
    for (int y = 0; y < o.sy; ++y)
      for (int x = 0; x < o.sx; ++x) {
        if (!o.at(x, y, z)) continue;
        const int32_t s[3] = {x, y, z};
        grid.expand(s, 0, batch.reset());
        std::set<std::array<int32_t, 3>> successors;
        for (uint32_t i = 0; i < batch.raw.count; ++i) successors.insert(batch.state(i));
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (dx == 0 && dy == 0 && dz == 0) continue;
              const double a[3] = {x + 0.5, y + 0.5, z + 0.5};
              const double b[3] = {x + dx + 0.5, y + dy + 0.5, z + dz + 0.5};
              const bool lattice = successors.count({x + dx, y + dy, z + dz}) > 0;
              REQUIRE(grid.motion_valid(a, b) == lattice);
              (lattice ? moves : refused) += 1;
            }
      }
  CHECK(moves > 500);
  CHECK(refused > 500);
}

// ---- QDTree's quadtree ------------------------------------------------------------------------

namespace {

QuadTree tree_of(const Occupancy& o) {
  return QuadTree(uint32_t(o.sx), uint32_t(o.sy), [&](uint32_t y, uint8_t* row) {
    for (int x = 0; x < o.sx; ++x) row[x] = o.at(x, y) ? 1 : 0;
  });
}

// Leaves sharing a side of positive length, by coordinates alone.
bool share_side(const Leaf& a, const Leaf& b) {
  const int64_t ax0 = a.x, ax1 = a.x + int64_t(a.side()), ay0 = a.y, ay1 = a.y + int64_t(a.side());
  const int64_t bx0 = b.x, bx1 = b.x + int64_t(b.side()), by0 = b.y, by1 = b.y + int64_t(b.side());
  const bool x_touch = ax1 == bx0 || bx1 == ax0, y_touch = ay1 == by0 || by1 == ay0;
  const bool x_overlap = std::min(ax1, bx1) > std::max(ax0, bx0);
  const bool y_overlap = std::min(ay1, by1) > std::max(ay0, by0);
  return (x_touch && y_overlap) || (y_touch && x_overlap);
}

}  // namespace

TEST_CASE("quadtree leaves cover the map exactly and each is uniform", "[qdtree]") {
  std::mt19937_64 rng(3);
  const std::vector<std::pair<int, int>> sizes = {{1, 1}, {5, 7}, {16, 16}, {33, 20}, {64, 64}};
  for (auto [w, h] : sizes) {
    for (double density : {0.0, 0.05, 0.3, 1.0}) {
      // Blocks of obstacles as well as scattered cells, so big leaves occur.
      Occupancy o = random_occupancy(rng, w, h, 1, density);
      const QuadTree tree = tree_of(o);
      const uint32_t side = 1u << tree.depth();
      REQUIRE(side >= uint32_t(std::max(w, h)));
      REQUIRE((side / 2 < uint32_t(std::max(w, h)) || side == 1));
      std::vector<int> covered(size_t(side) * side, 0);
      for (size_t i = 0; i < tree.leaves().size(); ++i) {
        const Leaf& leaf = tree.leaves()[i];
        if (i > 0) REQUIRE(tree.leaves()[i - 1].code < leaf.code);
        for (uint64_t y = leaf.y; y < leaf.y + leaf.side(); ++y)
          for (uint64_t x = leaf.x; x < leaf.x + leaf.side(); ++x) {
            REQUIRE(x < side);
            REQUIRE(y < side);
            ++covered[y * side + x];
            INFO("leaf at (" << leaf.x << ", " << leaf.y << ") side " << leaf.side());
            REQUIRE(o.at(int64_t(x), int64_t(y)) == leaf.free);
            REQUIRE(tree.leaf_of(uint32_t(x), uint32_t(y)) == i);
          }
      }
      for (int c : covered) REQUIRE(c == 1);
      if (density == 0.0 && w == h && (w & (w - 1)) == 0) CHECK(tree.leaves().size() == 1);
    }
  }
}

TEST_CASE("quadcode neighbours equal a brute-force neighbour test on random maps", "[qdtree]") {
  std::mt19937_64 rng(9);
  int checked = 0;
  for (auto [w, h] : std::vector<std::pair<int, int>>{{8, 8}, {13, 29}, {32, 32}, {50, 37}}) {
    for (double density : {0.02, 0.2, 0.5}) {
      Occupancy o = random_occupancy(rng, w, h, 1, density);
      // Clear a few random squares so leaves of many sizes sit side by side.
      std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1), ps(1, 12);
      for (int k = 0; k < 6; ++k) {
        const int x0 = px(rng), y0 = py(rng), s = ps(rng);
        for (int y = y0; y < std::min(h, y0 + s); ++y)
          for (int x = x0; x < std::min(w, x0 + s); ++x) o.free[size_t(y) * w + x] = 1;
      }
      const QuadTree tree = tree_of(o);
      const auto& leaves = tree.leaves();
      std::vector<uint32_t> found;
      for (uint32_t i = 0; i < leaves.size(); ++i) {
        found.clear();
        tree.neighbours(i, found);
        std::sort(found.begin(), found.end());
        REQUIRE(std::adjacent_find(found.begin(), found.end()) == found.end());
        std::vector<uint32_t> expected;
        for (uint32_t j = 0; j < leaves.size(); ++j)
          if (j != i && share_side(leaves[i], leaves[j])) expected.push_back(j);
        INFO("leaf " << i << " at (" << leaves[i].x << ", " << leaves[i].y << ") side "
                     << leaves[i].side());
        REQUIRE(found == expected);
        checked += int(expected.size());
      }
    }
  }
  CHECK(checked > 1000);
}
