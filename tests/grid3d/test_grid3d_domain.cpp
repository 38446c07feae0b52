// Unit tests of the grid3d domain: the Grid3D class compiled in, and once through the plugin's C
// ABI. Maps are written into a fresh temporary directory per test case, so cases can run in
// parallel processes (catch_discover_tests + ctest -j).
#include "grid3d.hpp"

#include <mra/abi/plugin.h>
#include <catch2/catch.hpp>
#include <support/allocations.hpp>
#include <support/batch.hpp>
#include <support/domain_config.hpp>
#include <support/domain_plugin.hpp>
#include <support/files.hpp>
#include <support/host.hpp>
#include <support/maps.hpp>
#include <support/png_rgb.hpp>
#include <support/shared_data.hpp>
#include <support/temp_dir.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::Equals;
using mra::grid3d::Grid3D;
using mra::sdk::Problem;
using mra::test::load_problems;
using mra::test::problem_list;
using mra::test::random_problems;
using mra::test::scenario;
using mra::test::shared_data_dir;
using mra::test::YamlConfig;

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt3 = 1.73205080756887729353;

using Point = mra::test::Voxel;

class TempDir : public mra::test::TempDir {
 public:
  TempDir() : mra::test::TempDir("mra_grid3d_") {}
  // A well-formed .3dmap of the given size and blocked voxels.
  std::string write_map(const std::string& name, int sx, int sy, int sz,
                        const std::vector<Point>& blocked = {}) const {
    return write(name, mra::test::voxel_map(sx, sy, sz, blocked));
  }
};

// A grid on `map` with the further flow entries `more` ("resolutions: [1, 3], scale: 2").
Grid3D make_grid(const std::string& map, const std::string& more = "",
                 const mra::sdk::Host& host = mra::sdk::Host()) {
  return mra::test::make_domain<Grid3D>(map, more, host);
}

// The mra::sdk::Error `call` throws; fails the test when it throws none.
template <class Call>
mra::sdk::Error sdk_error(Call&& call) {
  try {
    call();
  } catch (const mra::sdk::Error& e) {
    return e;
  }
  FAIL("no mra::sdk::Error was thrown");
  return mra::sdk::Error("");
}

// A host-style batch with room for `capacity` successors.
struct Batch : mra::test::SuccessorBatch<3> {
  explicit Batch(uint32_t capacity = 26) : SuccessorBatch(capacity) {}
  std::set<Point> targets() const {
    std::set<Point> out;
    for (uint32_t i = 0; i < raw.count; ++i) out.insert(state(i));
    return out;
  }
  double cost_to(const Point& p) const {
    for (uint32_t i = 0; i < raw.count; ++i)
      if (state(i) == p) return costs[i];
    return -1;
  }
};

void expand(const Grid3D& grid, const Point& p, uint32_t resolution, Batch& batch) {
  grid.expand(p.data(), resolution, batch.reset());
}

// The 26 neighbours of p at step k whose offset d satisfies `keep`.
std::set<Point> neighbours(const Point& p, int k, const std::function<bool(int, int, int)>& keep) {
  std::set<Point> out;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx || dy || dz) && keep(dx, dy, dz))
          out.insert({p[0] + k * dx, p[1] + k * dy, p[2] + k * dz});
  return out;
}

// Plain Dijkstra/A* over expand(); the optimal cost within one resolution's space.
double astar_cost(Grid3D& grid, const Point& start, const Point& goal, uint32_t resolution = 0) {
  const size_t sx = static_cast<size_t>(grid.size_x()), sy = static_cast<size_t>(grid.size_y());
  auto index = [&](const Point& p) {
    return (static_cast<size_t>(p[2]) * sy + static_cast<size_t>(p[1])) * sx +
           static_cast<size_t>(p[0]);
  };
  return mra::test::astar_cost<3>(
      grid, start, goal, resolution, sx * sy * static_cast<size_t>(grid.size_z()), index,
      [&grid](const Point& p) { return grid.heuristic(p[0], p[1], p[2]); });
}

std::string movingai_3d(const std::string& name) {
  return mra::test::existing_shared_data_file("movingai/3d", name);
}

}  // namespace

// ---- Map parsing -------------------------------------------------------------------------------

TEST_CASE("a well-formed .3dmap loads its blocked voxels", "[map]") {
  TempDir dir;
  // CRLF, tabs, blank lines, a duplicate and trailing spaces are all tolerated.
  const std::string map =
      dir.write("a.3dmap", "voxel 4 3 2\r\n0 0 0\r\n\r\n3\t2 1 \r\n1 2 0\n1 2 0\n\n");
  Grid3D grid = make_grid(map);
  CHECK(grid.size_x() == 4);
  CHECK(grid.size_y() == 3);
  CHECK(grid.size_z() == 2);
  CHECK(grid.map_size_z() == 2);
  CHECK_FALSE(grid.upscaled());
  CHECK(grid.map_blocked_count() == 3);
  const std::set<Point> blocked = {{0, 0, 0}, {3, 2, 1}, {1, 2, 0}};
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) CHECK(grid.is_free(x, y, z) == (blocked.count({x, y, z}) == 0));
  CHECK_FALSE(grid.is_free(-1, 0, 0));
  CHECK_FALSE(grid.is_free(4, 0, 0));
  CHECK_FALSE(grid.is_free(0, 3, 0));
  CHECK_FALSE(grid.is_free(0, 0, 2));
  CHECK_FALSE(grid.is_free(0, 0, -1));
  // A header alone is an empty (all free) map.
  Grid3D empty = make_grid(dir.write("e.3dmap", "voxel 2 2 2"));
  CHECK(empty.map_blocked_count() == 0);
}

TEST_CASE("malformed .3dmap files are rejected naming the file and line", "[map]") {
  TempDir dir;
  auto load = [&](const std::string& name, const std::string& text) {
    return make_grid(dir.write(name, text));
  };

  SECTION("missing file") {
    REQUIRE_THROWS_WITH(make_grid(dir.file("nope.3dmap")),
                        Contains("key 'map'") && Contains("cannot open") && Contains("nope.3dmap"));
  }
  SECTION("a directory") {
    REQUIRE_THROWS_WITH(make_grid(dir.file("")),
                        Contains("key 'map'") && Contains("is not a regular file"));
  }
  SECTION("empty file") {
    REQUIRE_THROWS_WITH(load("e.3dmap", ""),
                        Contains("e.3dmap") && Contains("line 1") && Contains("got end of file"));
  }
  SECTION("bad header") {
    REQUIRE_THROWS_WITH(load("h.3dmap", "voxels 2 2 2\n0 0 0\n"),
                        Contains("h.3dmap") &&
                            Contains("line 1: expected 'voxel <X> <Y> <Z>', got 'voxels 2 2 2'"));
    REQUIRE_THROWS_WITH(load("s.3dmap", "voxel 2 2\n"),
                        Contains("line 1: expected 'voxel <X> <Y> <Z>', got 'voxel 2 2'"));
    REQUIRE_THROWS_WITH(load("t.3dmap", "type octile\nheight 2\n"),
                        Contains("line 1") && Contains("got 'type octile'"));
  }
  SECTION("non-numeric or zero size") {
    REQUIRE_THROWS_WITH(
        load("n.3dmap", "voxel 2 two 2\n"),
        Contains("n.3dmap") && Contains("line 1: Y must be a positive integer, got 'two'"));
    REQUIRE_THROWS_WITH(load("z.3dmap", "voxel 2 2 0\n"),
                        Contains("Z must be a positive integer, got '0'"));
    REQUIRE_THROWS_WITH(load("m.3dmap", "voxel -2 2 2\n"), Contains("X must be a positive"));
  }
  SECTION("too many voxels") {
    REQUIRE_THROWS_WITH(load("big.3dmap", "voxel 4096 4096 4096\n"),
                        Contains("big.3dmap") && Contains("4096x4096x4096 map has more than"));
  }
  SECTION("a header whose voxel count wraps to 0 in 64 bits") {
    // 2^20 * 2^20 * 2^24 = 2^64: 31 bytes that once skipped the size check and crashed.
    const std::string header = "voxel 1048576 1048576 16777216\n";
    REQUIRE(header.size() == 31);
    mra::test::reset_largest_allocation();
    REQUIRE_THROWS_WITH(load("wrap.3dmap", header),
                        Contains("line 1: a 1048576x1048576x16777216 map has more than 8589934592 "
                                 "voxels"));
    CHECK(mra::test::largest_allocation() < (1u << 20));
  }
  SECTION("non-numeric voxel line") {
    REQUIRE_THROWS_WITH(load("v.3dmap", "voxel 4 4 4\n0 0 0\n1 x 2\n"),
                        Contains("v.3dmap") && Contains("line 3") &&
                            Contains("expected a blocked voxel 'x y z' of three integers, got "
                                     "'1 x 2'"));
    REQUIRE_THROWS_WITH(load("f.3dmap", "voxel 4 4 4\n0 0 0.5\n"), Contains("line 2"));
  }
  SECTION("short or long voxel line") {
    REQUIRE_THROWS_WITH(load("s.3dmap", "voxel 4 4 4\n0 0 0\n\n1 2\n"),
                        Contains("line 4") && Contains("got '1 2'"));
    REQUIRE_THROWS_WITH(load("l.3dmap", "voxel 4 4 4\n1 2 3 4\n"),
                        Contains("line 2") && Contains("got '1 2 3 4'"));
  }
  SECTION("voxel out of bounds") {
    std::string text = "voxel 389 313 511\n";
    for (int i = 0; i < 15; ++i) text += std::to_string(i) + " 3 2\n";
    text += "400 3 2\n";  // line 17
    REQUIRE_THROWS_WITH(load("da.3dmap", text),
                        Contains("da.3dmap") &&
                            Contains("line 17: voxel (400, 3, 2) is outside the 389x313x511 map"));
    REQUIRE_THROWS_WITH(load("neg.3dmap", "voxel 4 4 4\n0 -1 0\n"),
                        Contains("line 2: voxel (0, -1, 0) is outside the 4x4x4 map"));
    REQUIRE_THROWS_WITH(load("z.3dmap", "voxel 4 4 4\n0 0 4\n"),
                        Contains("voxel (0, 0, 4) is outside"));
  }
}

// ---- Domain configuration ----------------------------------------------------------------------

TEST_CASE("domain config keys are validated", "[config]") {
  TempDir dir;
  const std::string map = dir.write_map("open.3dmap", 9, 9, 9);

  SECTION("unknown key") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolution: [1, 3]"), Contains("unknown key 'resolution'"));
    REQUIRE_THROWS_WITH(make_grid(map, "size: [18, 18, 18]"), Contains("unknown key 'size'"));
  }
  SECTION("missing map") {
    REQUIRE_THROWS_WITH(Grid3D(YamlConfig("resolutions: [1]")),
                        Contains("missing required key 'map'"));
  }
  SECTION("relative map path resolves against base_dir") {
    Grid3D grid(YamlConfig("map: open.3dmap", dir.file("")));
    CHECK(grid.size_x() == 9);
  }
  SECTION("bad resolutions") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 4]"),
                        Contains("resolutions") && Contains("4 is not a positive odd integer"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 0]"),
                        Contains("0 is not a positive odd integer"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, -3]"),
                        Contains("-3 is not a positive odd integer"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 9, 21]"),
                        Contains("resolutions") && Contains("9 does not divide 21"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [3, 9]"),
                        Contains("the first resolution must be 1, got 3"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 27, 9]"), Contains("strictly ascending"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 1]"), Contains("strictly ascending"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: []"), Contains("key 'resolutions'"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, x]"),
                        Contains("resolutions[1]") && Contains("expected an integer"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: '1,9'"), Contains("in brackets"));
    std::string list = "[1";
    for (int i = 0; i < 32; ++i) list += ", 1";
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: " + list + "]"), Contains("at most 32"));
  }
  SECTION("bad scale") {
    REQUIRE_THROWS_WITH(make_grid(map, "scale: 0"), Contains("key 'scale'"));
    REQUIRE_THROWS_WITH(make_grid(map, "scale: 2x"), Contains("key 'scale'"));
    REQUIRE_THROWS_WITH(make_grid(map, "scale: 1.5"), Contains("key 'scale'"));
    REQUIRE_THROWS_WITH(make_grid(map, "scale: 200000000"),
                        Contains("key 'scale'") && Contains("side longer than"));
  }
  SECTION("a level too large to hold is refused before anything is allocated") {
    const std::string tiny = dir.write_map("tiny.3dmap", 2, 2, 2);
    REQUIRE_THROWS_WITH(make_grid(tiny, "scale: 1048576, resolutions: [1, 3]"),
                        Contains("resolution 3 at scale 1048576") && Contains("cells"));
  }
  SECTION("bad heuristic") {
    REQUIRE_THROWS_WITH(make_grid(map, "heuristic: manhattan"),
                        Contains("key 'heuristic'") && Contains("'euclidean' or 'octile'") &&
                            Contains("'manhattan'"));
  }
  SECTION("bad png_max_size") {
    REQUIRE_THROWS_WITH(make_grid(map, "png_max_size: 0"), Contains("key 'png_max_size'"));
    REQUIRE_THROWS_WITH(make_grid(map, "png_max_size: big"), Contains("key 'png_max_size'"));
  }
  SECTION("defaults and names") {
    Grid3D grid = make_grid(map);
    CHECK(grid.resolution_names() == std::vector<std::string>{"1"});
    // The default is the tightest admissible heuristic of the 26-connected grid.
    CHECK(grid.heuristic_kind() == mra::grid3d::Heuristic::kOctile);
    CHECK(grid.scale() == 1);
    Grid3D multi = make_grid(map, "resolutions: [1, 3, 9], heuristic: octile");
    CHECK(multi.resolution_names() == std::vector<std::string>{"1", "3", "9"});
    CHECK(multi.resolutions() == std::vector<int32_t>{1, 3, 9});
    CHECK(multi.heuristic_kind() == mra::grid3d::Heuristic::kOctile);
    CHECK(multi.heuristic_names() == std::vector<std::string>{"octile"});
    CHECK(grid.heuristic_names() == std::vector<std::string>{"octile"});
    CHECK(multi.state_words() == 3);
    CHECK(multi.max_successors() == 26);
  }
}

// ---- Spaces ------------------------------------------------------------------------------------

TEST_CASE("space masks follow free, aligned, wholly free cells", "[space]") {
  TempDir dir;
  // 11 wide: the fourth 3-cell along x (x 9..11) sticks out of the grid, so (10, 1, 1) is no
  // 3-state. The blocked voxel (5, 0, 2) spoils the 3-cell centred on (4, 1, 1).
  Grid3D grid =
      make_grid(dir.write_map("m.3dmap", 11, 9, 9, {{5, 0, 2}, {7, 7, 7}}), "resolutions: [1, 3]");
  CHECK(grid.space_mask(1, 1, 1) == 0b11u);
  CHECK(grid.in_space(1, 1, 1, 1));
  CHECK(grid.space_mask(4, 1, 1) == 0b01u);
  CHECK(grid.space_mask(4, 4, 1) == 0b11u);
  CHECK(grid.space_mask(7, 7, 7) == 0u);     // blocked
  CHECK(grid.space_mask(7, 7, 4) == 0b11u);  // the cell below it
  CHECK(grid.space_mask(7, 4, 7) == 0b11u);
  CHECK(grid.space_mask(7, 7, 8) == 0b01u);  // not a centre
  CHECK(grid.space_mask(0, 0, 0) == 0b01u);
  CHECK(grid.space_mask(1, 1, 2) == 0b01u);
  CHECK(grid.space_mask(10, 1, 1) == 0b01u);  // its 3-cell leaves the grid
  CHECK(grid.space_mask(-1, 1, 1) == 0u);
  CHECK(grid.space_mask(1, 1, 9) == 0u);
  CHECK_FALSE(grid.in_space(1, 1, 1, 2));  // no such resolution

  double h;
  uint32_t mask, flags;
  const Point state = {4, 4, 4};
  grid.evaluate(state.data(), &h, &mask, &flags);
  CHECK(mask == 0b11u);
  CHECK(flags == 0u);
}

TEST_CASE("each space lies inside every finer one", "[space]") {
  TempDir dir;
  std::vector<Point> blocked;
  uint64_t lcg = 12345;
  for (int z = 0; z < 19; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 21; ++x) {
        lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
        if ((lcg >> 33) % 211 == 0) blocked.push_back({x, y, z});
      }
  Grid3D grid =
      make_grid(dir.write_map("r.3dmap", 21, 20, 19, blocked), "resolutions: [1, 3, 9], scale: 2");
  int coarse_states = 0, middle_states = 0;
  for (int z = 0; z < 38; ++z)
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 42; ++x) {
        uint32_t expected = 0;
        for (uint32_t j = 0; j < 3; ++j) expected |= grid.in_space(x, y, z, j) ? 1u << j : 0u;
        INFO("(" << x << ", " << y << ", " << z << ")");
        REQUIRE(grid.space_mask(x, y, z) == expected);
        REQUIRE((expected & (expected + 1)) == 0);  // a run of low bits
        coarse_states += grid.in_space(x, y, z, 2) ? 1 : 0;
        for (uint32_t j = 1; j < 3; ++j) {
          if (!grid.in_space(x, y, z, j)) continue;
          middle_states += j == 1;
          // Wholly free means exactly that, checked against the voxels themselves.
          const int r = grid.resolutions()[j] / 2;
          bool all_free = true;
          for (int dz = -r; dz <= r; ++dz)
            for (int dy = -r; dy <= r; ++dy)
              for (int dx = -r; dx <= r; ++dx)
                all_free = all_free && grid.is_free(x + dx, y + dy, z + dz);
          REQUIRE(all_free);
        }
      }
  CHECK(coarse_states > 0);
  CHECK(middle_states > coarse_states);
  // And conversely: every wholly free, aligned 3-cell is a 3-state.
  int missing = 0;
  for (int cz = 0; cz < 12; ++cz)
    for (int cy = 0; cy < 13; ++cy)
      for (int cx = 0; cx < 14; ++cx) {
        bool all_free = true;
        for (int dz = 0; dz < 3; ++dz)
          for (int dy = 0; dy < 3; ++dy)
            for (int dx = 0; dx < 3; ++dx)
              all_free = all_free && grid.is_free(3 * cx + dx, 3 * cy + dy, 3 * cz + dz);
        missing += all_free != grid.in_space(3 * cx + 1, 3 * cy + 1, 3 * cz + 1, 1);
      }
  CHECK(missing == 0);
}

// ---- Expansion ---------------------------------------------------------------------------------

TEST_CASE("expand on an open map gives 26 neighbours with 3D octile costs", "[expand]") {
  TempDir dir;
  Grid3D grid = make_grid(dir.write_map("open.3dmap", 5, 5, 5));
  const Point centre = {2, 2, 2}, goal = {3, 3, 4};
  mra::test::set_problem(grid, centre.data(), goal.data());
  Batch batch;
  expand(grid, centre, 0, batch);
  REQUIRE(batch.raw.count == 26);
  int by_axes[4] = {0, 0, 0, 0}, goals = 0;
  for (uint32_t i = 0; i < 26; ++i) {
    const Point s = batch.state(i);
    const int axes = (s[0] != 2) + (s[1] != 2) + (s[2] != 2);
    ++by_axes[axes];
    CHECK(batch.costs[i] == Approx(axes == 1 ? 1.0 : axes == 2 ? kSqrt2 : kSqrt3));
    CHECK(batch.heuristics[i] == Approx(Grid3D::octile_distance(s.data(), goal.data())));
    CHECK(batch.masks[i] == 1u);
    const bool is_goal = s == goal;
    CHECK(batch.flags[i] == (is_goal ? MRA_STATE_FLAG_GOAL : 0u));
    goals += is_goal;
  }
  CHECK(by_axes[1] == 6);
  CHECK(by_axes[2] == 12);
  CHECK(by_axes[3] == 8);
  CHECK(goals == 0);
  CHECK(batch.targets() == neighbours(centre, 1, [](int, int, int) { return true; }));

  expand(grid, {0, 0, 0}, 0, batch);  // a corner of the grid
  CHECK(batch.targets() == neighbours({0, 0, 0}, 1, [](int dx, int dy, int dz) {
          return dx >= 0 && dy >= 0 && dz >= 0;
        }));
  CHECK(batch.raw.count == 7);
  expand(grid, {2, 2, 4}, 0, batch);  // the middle of the top face
  CHECK(batch.raw.count == 17);
  expand(grid, {3, 3, 3}, 0, batch);
  int goal_flags = 0;
  for (uint32_t i = 0; i < batch.raw.count; ++i)
    goal_flags += batch.flags[i] == MRA_STATE_FLAG_GOAL;
  CHECK(goal_flags == 1);
}

TEST_CASE("expand never cuts corners in 3D: the whole box of a move must be free", "[expand]") {
  TempDir dir;
  const Point centre = {1, 1, 1};
  Batch batch;
  SECTION("a blocked face neighbour removes the 9 moves through it") {
    Grid3D grid = make_grid(dir.write_map("f.3dmap", 3, 3, 3, {{2, 1, 1}}));
    expand(grid, centre, 0, batch);
    CHECK(batch.raw.count == 17);
    CHECK(batch.targets() == neighbours(centre, 1, [](int dx, int, int) { return dx != 1; }));
  }
  SECTION("a blocked edge neighbour removes the 3 moves whose box holds it") {
    Grid3D grid = make_grid(dir.write_map("e.3dmap", 3, 3, 3, {{2, 2, 1}}));
    expand(grid, centre, 0, batch);
    CHECK(batch.raw.count == 23);
    CHECK(batch.targets() ==
          neighbours(centre, 1, [](int dx, int dy, int) { return !(dx == 1 && dy == 1); }));
  }
  SECTION("a blocked corner neighbour removes only the move to it") {
    Grid3D grid = make_grid(dir.write_map("c.3dmap", 3, 3, 3, {{0, 0, 2}}));
    expand(grid, centre, 0, batch);
    CHECK(batch.raw.count == 25);
    CHECK(batch.targets().count({0, 0, 2}) == 0);
    CHECK(batch.cost_to({2, 2, 2}) == Approx(kSqrt3));
  }
  SECTION("a corner move needs all three faces and all three edges of its box") {
    // From (0, 0, 0) to (1, 1, 1): the box is the whole 2x2x2 map. Each of its six other
    // voxels alone blocks that move; the target itself removes it too.
    const std::vector<Point> box = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0},
                                    {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    for (size_t i = 0; i < box.size(); ++i) {
      Grid3D grid = make_grid(dir.write_map("b" + std::to_string(i) + ".3dmap", 2, 2, 2, {box[i]}));
      expand(grid, {0, 0, 0}, 0, batch);
      INFO("blocked " << box[i][0] << box[i][1] << box[i][2]);
      CHECK(batch.targets().count({1, 1, 1}) == 0);
      const int axes = box[i][0] + box[i][1] + box[i][2];
      // A blocked face voxel kills 4 of the 7 moves, an edge voxel 2, the corner itself 1.
      CHECK(batch.raw.count == (axes == 1 ? 3u : axes == 2 ? 5u : 6u));
    }
  }
  SECTION("a blocked state has no successors") {
    Grid3D grid = make_grid(dir.write_map("s.3dmap", 3, 3, 3, {{1, 1, 1}}));
    expand(grid, centre, 0, batch);
    CHECK(batch.raw.count == 0);
    expand(grid, {-1, 0, 0}, 0, batch);
    CHECK(batch.raw.count == 0);
  }
}

TEST_CASE("coarse moves jump k voxels and need every cell of their box", "[expand]") {
  TempDir dir;
  // (4, 0, 2) spoils the 3-cell centred on (4, 1, 1).
  Grid3D grid = make_grid(dir.write_map("k.3dmap", 9, 9, 9, {{4, 0, 2}}), "resolutions: [1, 3]");
  Batch batch;

  // From the corner cell: 7 moves stay inside, the 4 with dx = +1 pass the spoilt cell.
  expand(grid, {1, 1, 1}, 1, batch);
  CHECK(batch.targets() == std::set<Point>{{1, 4, 1}, {1, 1, 4}, {1, 4, 4}});
  CHECK(batch.cost_to({1, 4, 1}) == Approx(3.0));
  CHECK(batch.cost_to({1, 4, 4}) == Approx(3 * kSqrt2));
  for (uint32_t i = 0; i < batch.raw.count; ++i) CHECK(batch.masks[i] == 0b11u);

  // From the centre: the spoilt cell is its (0, -1, -1) edge neighbour, in 3 moves' boxes.
  expand(grid, {4, 4, 4}, 1, batch);
  CHECK(batch.targets() ==
        neighbours({4, 4, 4}, 3, [](int, int dy, int dz) { return !(dy == -1 && dz == -1); }));
  CHECK(batch.cost_to({7, 7, 7}) == Approx(3 * kSqrt3));

  expand(grid, {0, 0, 0}, 1, batch);  // not a 3-state: no successors at k = 3, and no error
  CHECK(batch.raw.count == 0);
  expand(grid, {4, 1, 1}, 1, batch);
  CHECK(batch.raw.count == 0);
  expand(grid, {4, 1, 1}, 0, batch);  // but it moves at k = 1, around its edge neighbour
  CHECK(batch.raw.count == 23);
  expand(grid, {1, 1, 1}, 7, batch);  // no such resolution
  CHECK(batch.raw.count == 0);
}

TEST_CASE("expand reports a full batch instead of overrunning it", "[expand]") {
  TempDir dir;
  Grid3D grid = make_grid(dir.write_map("open.3dmap", 3, 3, 3));
  Batch small(10);
  const Point state = {1, 1, 1};
  CHECK_THROWS_AS(grid.expand(state.data(), 0, small.reset()), mra::sdk::BatchFull);
  CHECK(small.raw.count == 10);
}

TEST_CASE("the heuristic is consistent at every resolution", "[expand]") {
  TempDir dir;
  std::vector<Point> wall;
  for (int z = 0; z < 14; ++z)
    for (int y = 3; y < 20; ++y) wall.push_back({13, y, z});
  const std::string map = dir.write_map("h.3dmap", 27, 27, 18, wall);
  for (const char* kind : {"euclidean", "octile"}) {
    Grid3D grid = make_grid(map, std::string("resolutions: [1, 3, 9], heuristic: ") + kind);
    const Point start = {0, 0, 0}, goal = {25, 20, 16};
    mra::test::set_problem(grid, start.data(), goal.data());
    Batch batch;
    int edges = 0;
    for (uint32_t j = 0; j < 3; ++j)
      for (int z = 0; z < 18; ++z)
        for (int y = 0; y < 27; ++y)
          for (int x = 0; x < 27; ++x) {
            expand(grid, {x, y, z}, j, batch);
            for (uint32_t i = 0; i < batch.raw.count; ++i) {
              INFO(kind << " resolution " << j);
              REQUIRE(grid.heuristic(x, y, z) <= batch.costs[i] + batch.heuristics[i] + 1e-9);
              ++edges;
            }
          }
    CHECK(edges > 0);
    CHECK(grid.heuristic(goal[0], goal[1], goal[2]) == 0.0);
  }
}

TEST_CASE("the 3D octile distance is the obstacle-free optimum", "[expand]") {
  TempDir dir;
  Grid3D grid = make_grid(dir.write_map("o.3dmap", 8, 7, 6), "heuristic: octile");
  const Point a = {0, 0, 0};
  for (const Point& b : std::vector<Point>{{7, 6, 5}, {7, 0, 0}, {3, 3, 0}, {5, 2, 4}, {1, 6, 3}}) {
    // With h = 0 would be Dijkstra; with h = octile A* must still agree, since it is exact here.
    const double optimal = astar_cost(grid, a, b);
    CHECK(Grid3D::octile_distance(a.data(), b.data()) == Approx(optimal).epsilon(1e-12));
    CHECK(Grid3D::octile_distance(b.data(), a.data()) == Approx(optimal).epsilon(1e-12));
    CHECK(Grid3D::euclidean_distance(a.data(), b.data()) <= optimal + 1e-12);
  }
  const Point p = {7, 6, 5};
  CHECK(Grid3D::octile_distance(a.data(), p.data()) == Approx(5 * kSqrt3 + kSqrt2 + 1));
  CHECK(Grid3D::euclidean_distance(a.data(), p.data()) == Approx(std::sqrt(49.0 + 36 + 25)));
}

// ---- Upscaling ---------------------------------------------------------------------------------

TEST_CASE("scale = 3 blows each voxel up into a 3x3x3 block, never materialised", "[upscale]") {
  TempDir dir;
  const std::vector<Point> blocked = {{2, 0, 0}, {1, 1, 0}, {1, 1, 1}, {3, 2, 1}, {0, 2, 2}};
  const std::string map = dir.write_map("s.3dmap", 4, 3, 3, blocked);
  Grid3D original = make_grid(map);
  Grid3D scaled = make_grid(map, "scale: 3, resolutions: [1, 3]");
  REQUIRE(scaled.size_x() == 12);
  REQUIRE(scaled.size_y() == 9);
  REQUIRE(scaled.size_z() == 9);
  CHECK(scaled.map_size_x() == 4);
  CHECK(scaled.upscaled());
  for (int z = 0; z < 9; ++z)
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 12; ++x)
        REQUIRE(scaled.is_free(x, y, z) == original.is_free(x / 3, y / 3, z / 3));
  // At k = 3 the coarse grid is the original map again.
  for (int oz = 0; oz < 3; ++oz)
    for (int oy = 0; oy < 3; ++oy)
      for (int ox = 0; ox < 4; ++ox)
        CHECK(scaled.in_space(3 * ox + 1, 3 * oy + 1, 3 * oz + 1, 1) ==
              original.is_free(ox, oy, oz));
  // And so are its optimal costs, times 3; the finest grid is cheaper still.
  const double original_cost = astar_cost(original, {0, 0, 0}, {3, 1, 2});
  CHECK(original_cost > 0);
  CHECK(astar_cost(scaled, {1, 1, 1}, {10, 4, 7}, 1) == Approx(3 * original_cost));
  CHECK(astar_cost(scaled, {1, 1, 1}, {10, 4, 7}, 0) <= 3 * original_cost + 1e-9);

  // Memory follows the original voxel set, not the upscaled one: a 20^3 map at scale 9 is a
  // 180^3 = 5.8M voxel grid, but holds a few KB.
  Grid3D big =
      make_grid(dir.write_map("b.3dmap", 20, 20, 20, blocked), "scale: 9, resolutions: [1, 9]");
  CHECK(big.size_x() == 180);
  CHECK(big.map_memory_bytes() < 16 * 1024);
}

// ---- Problems ----------------------------------------------------------------------------------

TEST_CASE("set_problem rejects starts and goals off the grid or blocked", "[problem]") {
  TempDir dir;
  Grid3D grid = make_grid(dir.write_map("p.3dmap", 3, 3, 2, {{2, 0, 1}}));
  const Point ok = {0, 0, 0}, outside = {3, 1, 0}, negative = {0, -1, 0}, high = {0, 0, 2},
              blocked = {2, 0, 1};
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, outside.data(), ok.data()),
                      Equals("start (3, 1, 0) is outside the 3x3x2 grid"));
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, ok.data(), negative.data()),
                      Equals("goal (0, -1, 0) is outside the 3x3x2 grid"));
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, ok.data(), high.data()),
                      Equals("goal (0, 0, 2) is outside the 3x3x2 grid"));
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, ok.data(), blocked.data()),
                      Equals("goal (2, 0, 1) is blocked"));
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, blocked.data(), ok.data()),
                      Equals("start (2, 0, 1) is blocked"));
  const Point goal = {2, 2, 1};
  mra::test::set_problem(grid, ok.data(), goal.data());
  double h;
  uint32_t mask, flags;
  grid.evaluate(goal.data(), &h, &mask, &flags);
  CHECK(h == 0.0);
  CHECK(flags == MRA_STATE_FLAG_GOAL);
  grid.evaluate(ok.data(), &h, &mask, &flags);
  CHECK(h == Approx(std::sqrt(3.0) + std::sqrt(2.0)));  // octile: one 3D and one 2D diagonal
  CHECK(mask == 1u);
  CHECK(flags == 0u);
  CHECK(grid.state_to_text(goal.data()) == "(2, 2, 1)");
}

TEST_CASE("random problems are deterministic for a seed", "[random]") {
  TempDir dir;
  std::vector<Point> wall;
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 15; ++y) wall.push_back({10, y, z});
  const std::string map = dir.write_map("r.3dmap", 30, 20, 12, wall);
  Grid3D a = make_grid(map), b = make_grid(map);
  const auto first = random_problems(a, "count: 25, seed: 7");
  const auto again = random_problems(b, "count: 25, seed: 7");
  const auto other = random_problems(a, "count: 25, seed: 8");
  REQUIRE(first.size() == 25);
  bool all_same = true, any_different = false;
  for (size_t i = 0; i < 25; ++i) {
    all_same = all_same && first[i].start == again[i].start && first[i].goal == again[i].goal;
    any_different =
        any_different || first[i].start != other[i].start || first[i].goal != other[i].goal;
    REQUIRE(first[i].start.size() == 3);
    CHECK(a.is_free(first[i].start[0], first[i].start[1], first[i].start[2]));
    CHECK(a.is_free(first[i].goal[0], first[i].goal[1], first[i].goal[2]));
    CHECK(first[i].start != first[i].goal);
    CHECK(first[i].reference_cost < 0);
  }
  CHECK(all_same);
  CHECK(any_different);
  // The default seed is 1, and the own mapping fixes the very first draw for good.
  const auto defaulted = random_problems(a, "count: 3");
  const auto seeded = random_problems(a, "count: 3, seed: 1");
  for (size_t i = 0; i < 3; ++i) CHECK(defaulted[i].start == seeded[i].start);
  CHECK(a.component_memory_bytes() > 0);  // connected is the default
}

TEST_CASE("random problems honour min_distance", "[random]") {
  TempDir dir;
  Grid3D grid = make_grid(dir.write_map("o.3dmap", 20, 20, 20));
  for (const Problem& p : random_problems(grid, "count: 50, min_distance: 15"))
    CHECK(Grid3D::octile_distance(p.start.data(), p.goal.data()) >= 15.0);
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, min_distance: 100"),
                      Contains("gave up") && Contains("at least 100 apart"));
}

TEST_CASE("coarsest-lattice problems lie in the coarsest space", "[random]") {
  TempDir dir;
  Grid3D grid = make_grid(dir.write_map("l.3dmap", 27, 27, 18, {{5, 5, 5}, {14, 20, 3}}),
                          "resolutions: [1, 3, 9]");
  const auto problems = random_problems(grid, "count: 40, lattice: coarsest, seed: 3");
  REQUIRE(problems.size() == 40);
  for (const Problem& p : problems) {
    CHECK(grid.in_space(p.start[0], p.start[1], p.start[2], 2));
    CHECK(grid.in_space(p.goal[0], p.goal[1], p.goal[2], 2));
  }
  // Nothing 9x9x9 and free fits in this map: a clear error, not an endless loop.
  std::vector<Point> grid_of_posts;
  for (int x = 4; x < 27; x += 5)
    for (int y = 4; y < 27; y += 5)
      for (int z = 0; z < 18; ++z) grid_of_posts.push_back({x, y, z});
  Grid3D tight =
      make_grid(dir.write_map("t.3dmap", 27, 27, 18, grid_of_posts), "resolutions: [1, 3, 9]");
  REQUIRE_THROWS_WITH(random_problems(tight, "count: 1, lattice: coarsest"),
                      Contains("coarsest space (resolution 9)") && Contains("0 free states"));
}

TEST_CASE("connected random problems never pair disconnected rooms", "[random]") {
  TempDir dir;
  // Two rooms split by the wall x = 6. The gap voxel (6, 6, 6) opens to the right room only: its
  // left face neighbour is blocked, and every move from the left room that reaches it along an
  // edge or a corner has a wall voxel in its box, which without corner cutting is no link.
  std::vector<Point> blocked;
  for (int z = 0; z < 12; ++z)
    for (int y = 0; y < 12; ++y)
      if (!(y == 6 && z == 6)) blocked.push_back({6, y, z});
  blocked.push_back({5, 6, 6});  // the gap's face neighbour on the left
  Grid3D grid = make_grid(dir.write_map("rooms.3dmap", 12, 12, 12, blocked));
  auto side = [](const std::vector<int32_t>& s) { return s[0] < 6 ? 0 : 1; };
  CHECK(astar_cost(grid, {0, 0, 0}, {11, 11, 11}) < 0);  // really disconnected
  CHECK(astar_cost(grid, {6, 6, 6}, {11, 11, 11}) > 0);
  const auto connected = random_problems(grid, "count: 200, seed: 11");
  int left = 0;
  for (const Problem& p : connected) {
    REQUIRE(side(p.start) == side(p.goal));
    left += side(p.start) == 0;
  }
  CHECK(left > 0);
  CHECK(left < 200);
  CHECK(grid.component_memory_bytes() > 0);
  const auto loose = random_problems(grid, "count: 200, seed: 11, connected: false");
  int crossing = 0;
  for (const Problem& p : loose) crossing += side(p.start) != side(p.goal);
  CHECK(crossing > 0);
}

TEST_CASE("random problem config is validated", "[random]") {
  TempDir dir;
  Grid3D grid = make_grid(dir.write_map("o.3dmap", 5, 5, 5));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, sead: 2"), Contains("unknown key 'sead'"));
  REQUIRE_THROWS_WITH(random_problems(grid, {}), Contains("missing required key 'count'"));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 0"), Contains("key 'count'"));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, lattice: middle"),
                      Contains("key 'lattice'"));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, connected: maybe"),
                      Contains("key 'connected'"));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, min_distance: -1"),
                      Contains("key 'min_distance'"));
  REQUIRE_THROWS_WITH(load_problems(grid, "{kind: grid}"), Contains("key 'kind'"));
  REQUIRE_THROWS_WITH(load_problems(grid, "{}"), Contains("missing required key 'kind'"));
  // One free voxel: too few states...
  std::vector<Point> all_but_one;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        if (x + y + z < 3) all_but_one.push_back({x, y, z});
  const std::string one = dir.write_map("one.3dmap", 2, 2, 2, all_but_one);
  Grid3D single = make_grid(one);
  REQUIRE_THROWS_WITH(random_problems(single, "count: 1"), Contains("1 free states"));
  // ...but upscaled it is a 2x2x2 block of connected finest states.
  Grid3D scaled = make_grid(one, "scale: 2");
  for (const Problem& p : random_problems(scaled, "count: 10")) {
    for (int a = 0; a < 3; ++a) CHECK(p.start[a] >= 2);
    CHECK(p.start != p.goal);
  }
}

// ---- Scenarios ---------------------------------------------------------------------------------

TEST_CASE("scenario files load with first and count", "[scenario]") {
  TempDir dir;
  const std::string map = dir.write_map("s.3dmap", 6, 5, 4);
  const std::string scen = dir.write("s.3dmap.3dscen",
                                     "version 1\r\n"
                                     "s.3dmap\r\n"
                                     "0 0 0 5 4 3 7.61036599 1.000\r\n"
                                     "1 0 2 1 3 2 3.00000000 1.000\r\n"
                                     "\r\n"
                                     "2 1 0 4 1 1 2.41421356 1.000\r\n");
  Grid3D grid = make_grid(map);
  const auto all = scenario(grid, scen);
  REQUIRE(all.size() == 3);
  CHECK(all[0].start == std::vector<int32_t>{0, 0, 0});
  CHECK(all[0].goal == std::vector<int32_t>{5, 4, 3});
  CHECK(all[0].reference_cost == Approx(7.61036599));
  CHECK(all[2].reference_cost == Approx(2.41421356));
  const auto tail = scenario(grid, scen, "first: 1");
  REQUIRE(tail.size() == 2);
  CHECK(tail[0].start == std::vector<int32_t>{1, 0, 2});
  const auto one = scenario(grid, scen, "first: 2, count: 1");
  REQUIRE(one.size() == 1);
  CHECK(one[0].goal == std::vector<int32_t>{4, 1, 1});
  REQUIRE_THROWS_WITH(scenario(grid, scen, "first: 3"), Contains("key 'first'") &&
                                                            Contains("s.3dmap.3dscen") &&
                                                            Contains("3 problems"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "first: 1, count: 3"), Contains("key 'count'"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "count: 0"), Contains("key 'count'"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "lines: 2"), Contains("unknown key 'lines'"));
  // The optimum of an unscaled row is the optimum of this domain.
  CHECK(astar_cost(grid, {0, 0, 0}, {5, 4, 3}) == Approx(all[0].reference_cost));

  // Upscaled, coordinates move to the centre of their block and the optimum is unknown.
  Grid3D scaled = make_grid(map, "scale: 3");
  const auto up = scenario(scaled, scen);
  CHECK(up[0].start == std::vector<int32_t>{1, 1, 1});
  CHECK(up[0].goal == std::vector<int32_t>{16, 13, 10});
  CHECK(up[0].reference_cost < 0);
  Grid3D even = make_grid(map, "scale: 4");
  CHECK(scenario(even, scen)[1].start == std::vector<int32_t>{5, 1, 9});
}

TEST_CASE("malformed scenario files are rejected naming the file and line", "[scenario]") {
  TempDir dir;
  Grid3D grid = make_grid(dir.write_map("s.3dmap", 6, 5, 4, {{3, 2, 1}}));
  auto load = [&](const std::string& text) {
    return scenario(grid, dir.write("bad.3dscen", text));
  };
  const std::string head = "version 1\ns.3dmap\n";
  const std::string good = "0 0 0 5 4 3 7 1\n";

  REQUIRE_THROWS_WITH(scenario(grid, dir.file("none.3dscen")),
                      Contains("key 'file'") && Contains("cannot open") && Contains("none.3dscen"));
  REQUIRE_THROWS_WITH(load(""),
                      Contains("bad.3dscen") && Contains("line 1") && Contains("end of file"));
  REQUIRE_THROWS_WITH(load("version 2\ns.3dmap\n" + good),
                      Contains("bad.3dscen") && Contains("line 1") && Contains("version 1"));
  REQUIRE_THROWS_WITH(load("version 1\n"), Contains("line 2") && Contains("map name"));
  REQUIRE_THROWS_WITH(load(head + good + "0 0 0 5 4 3\n"),
                      Contains("bad.3dscen") && Contains("line 4") &&
                          Contains("expected 8 fields") && Contains("got 6"));
  REQUIRE_THROWS_WITH(load(head + "0 0 x 5 4 3 7 1\n"),
                      Contains("line 3") && Contains("field 'sz' is not an integer: 'x'"));
  REQUIRE_THROWS_WITH(load(head + "0 0 0 5 4 3 far 1\n"),
                      Contains("line 3") && Contains("'optimal_cost'"));
  REQUIRE_THROWS_WITH(load(head + "0 0 0 5 4 3 7 -1\n"), Contains("line 3") && Contains("'ratio'"));
  REQUIRE_THROWS_WITH(load(head + good + "0 0 0 6 4 3 7 1\n"),
                      Contains("line 4") && Contains("goal (6, 4, 3) is outside the 6x5x4 map"));
  REQUIRE_THROWS_WITH(load(head + "3 2 1 5 4 3 7 1\n"),
                      Contains("line 3") && Contains("start (3, 2, 1) is blocked"));
  REQUIRE_THROWS_WITH(load(head + "\n"), Contains("bad.3dscen") && Contains("no problems"));
}

TEST_CASE("the Moving AI 3D scenarios load", "[scenario]") {
  const std::string map = movingai_3d("Simple.3dmap");
  const std::string scen = movingai_3d("Simple.3dmap.3dscen");
  if (map.empty() || scen.empty()) {
    WARN("skipped: no Moving AI 3D data under " << shared_data_dir());
    return;
  }
  Grid3D grid = make_grid(map, "resolutions: [1, 3, 9]");
  CHECK(grid.size_x() == 105);
  CHECK(grid.size_y() == 132);
  CHECK(grid.size_z() == 105);
  CHECK(grid.map_blocked_count() == 512);
  const auto all = scenario(grid, scen);
  CHECK(all.size() == 10000);
  // Line 3 of the file is row 0: "56 76 52 48 85 45 15.31710829 1.054".
  CHECK(all[0].start == std::vector<int32_t>{56, 76, 52});
  CHECK(all[0].goal == std::vector<int32_t>{48, 85, 45});
  CHECK(all[0].reference_cost == Approx(15.31710829));
  for (size_t row : {0, 1, 2, 4, 5000, 9999}) {
    const Problem& p = all[row];
    INFO("row " << row);
    const Point s = {p.start[0], p.start[1], p.start[2]}, g = {p.goal[0], p.goal[1], p.goal[2]};
    CHECK(astar_cost(grid, s, g) == Approx(p.reference_cost).epsilon(1e-5));
  }
  // The map's one big component holds every scenario endpoint.
  const auto random = random_problems(grid, "count: 20, lattice: coarsest");
  CHECK(random.size() == 20);
}

// ---- Pictures ----------------------------------------------------------------------------------

TEST_CASE("render_png writes a top-down picture shaded by height", "[render]") {
  TempDir dir;
  // A low block at x = 5 (z = 0 only) and a tall column at x = 30 (z = 0..9).
  std::vector<Point> blocked;
  for (int y = 0; y < 5; ++y) blocked.push_back({5, y, 0});
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 5; ++y) blocked.push_back({30, y, z});
  const std::string map = dir.write_map("r.3dmap", 40, 20, 10, blocked);
  Grid3D grid = make_grid(map, "resolutions: [1, 3]");
  const Point start = {1, 18, 1}, goal = {38, 18, 8};
  mra::test::set_problem(grid, start.data(), goal.data());
  const std::vector<int32_t> expanded = {10, 10, 1, 11, 11, 2, 12, 12, 3, 13, 13, 4, 14, 14, 5};
  const std::vector<uint32_t> queues = {0, 1, 2, 1, 0};
  const std::vector<int32_t> path = {1, 18, 1, 20, 15, 4, 38, 18, 8};
  const std::string out = dir.file("search.png");
  mra_render_request request = mra::test::render_request(out, expanded, queues, 3, path, 3);
  grid.render_png(request);
  const std::optional<mra::test::RgbImage> image = mra::test::read_png_rgb(out);
  REQUIRE(image);
  CHECK(image->width == 40);
  CHECK(image->height == 20);
  auto pixel = [&](uint32_t x, uint32_t y) {
    const uint8_t* p = image->at(x, y);
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  CHECK(pixel(20, 2) == std::array<int, 3>{255, 255, 255});  // an empty column
  const auto low = pixel(5, 2), tall = pixel(30, 2);
  CHECK(low[0] == low[1]);  // grey
  CHECK(tall[0] == tall[2]);
  CHECK(low[0] < 255);
  CHECK(tall[0] < low[0]);                     // darker is taller
  CHECK(pixel(1, 18)[1] > pixel(1, 18)[0]);    // the start is green
  CHECK(pixel(38, 18)[0] > pixel(38, 18)[1]);  // the goal is red

  Grid3D small = make_grid(map, "png_max_size: 10, scale: 3");
  mra::test::set_problem(small, start.data(), goal.data());
  const std::string down = dir.file("down.png");
  request.path = down.c_str();
  request.path_count = 0;
  request.expanded_count = 0;
  small.render_png(request);
  const std::optional<mra::test::RgbImage> small_image = mra::test::read_png_rgb(down);
  REQUIRE(small_image);
  CHECK(small_image->width == 10);
  CHECK(small_image->height == 5);

  const std::string unwritable = dir.file("no/such/dir/x.png");
  request.path = unwritable.c_str();
  REQUIRE_THROWS_WITH(grid.render_png(request),
                      Contains("cannot write PNG file") && Contains("no/such/dir/x.png"));
  request.struct_size = 8;
  REQUIRE_THROWS_WITH(grid.render_png(request), Contains("struct_size"));
}

// ---- Problems a user names: kind list and scenarios beyond a block -----------------------------

TEST_CASE("kind list gives explicit 3D problems in finest coordinates", "[list]") {
  TempDir dir;
  const std::string map = dir.write_map("l.3dmap", 6, 5, 4, {{1, 1, 1}});
  Grid3D grid = make_grid(map);
  const auto problems = problem_list(grid,
                                     "[{start: [0, 0, 0], goal: [5, 4, 3], reference_cost: 7.61}, "
                                     "{start: [2, 1, 0], goal: [0, 3, 3]}]");
  REQUIRE(problems.size() == 2);
  CHECK(problems[0].start == std::vector<int32_t>{0, 0, 0});
  CHECK(problems[0].goal == std::vector<int32_t>{5, 4, 3});
  CHECK(problems[0].reference_cost == 7.61);
  CHECK(problems[1].reference_cost < 0);
  Grid3D scaled = make_grid(map, "scale: 4");
  CHECK(problem_list(scaled, "[{start: [23, 19, 15], goal: [0, 0, 0]}]")[0].start ==
        std::vector<int32_t>{23, 19, 15});

  const YamlConfig bad(
      "kind: list\n"
      "problems:\n"
      "  - {start: [0, 0, 0], goal: [5, 4, 3]}\n"
      "  - {start: [0, 0, 0], goal: [5, 4]}\n",
      "", "p.yaml");
  const mra::sdk::Error e = sdk_error([&] { grid.load_problems(bad); });
  CHECK_THAT(e.what(), Contains("key 'problems[1].goal'") &&
                           Contains("expected 3 finest coordinates, got 2"));
  REQUIRE(e.node() != nullptr);
  CHECK(e.node()->line == 4);
  REQUIRE_THROWS_WITH(problem_list(grid, "[{start: [1, 1, 1], goal: [0, 0, 0]}]"),
                      Contains("key 'problems[0].start'") && Contains("(1, 1, 1) is blocked"));
  REQUIRE_THROWS_WITH(problem_list(grid, "[{start: [0, 0, 4], goal: [0, 0, 0]}]"),
                      Contains("start (0, 0, 4) is outside the 6x5x4 grid"));
}

TEST_CASE("3D scenarios: finest coordinates, strides and samples by optimal cost", "[scenario]") {
  TempDir dir;
  const std::string map = dir.write_map("s.3dmap", 6, 5, 4, {{3, 2, 1}});
  // Costs 1.5 .. 39.5: buckets (cost / 4) 0 .. 9, four rows each, in file order.
  std::string text = "version 1\ns.3dmap\n";
  for (int r = 0; r < 40; ++r)
    text += std::to_string(r % 6) + " 0 0 5 4 3 " + std::to_string(r) + ".5 1\n";
  const std::string scen = dir.write("s.3dscen", text);
  Grid3D grid = make_grid(map);
  auto costs_of = [](const std::vector<Problem>& problems) {
    std::vector<double> out;
    for (const Problem& p : problems) out.push_back(p.reference_cost);
    return out;
  };
  CHECK(costs_of(scenario(grid, scen, "every: 13")) == std::vector<double>{0.5, 13.5, 26.5, 39.5});
  const auto sample = costs_of(scenario(grid, scen, "sample: 10, seed: 3"));
  REQUIRE(sample.size() == 10);
  std::set<int> buckets;
  for (double c : sample) buckets.insert(static_cast<int>(c / 4));
  CHECK(buckets.size() == 10);  // one per bucket
  CHECK(costs_of(scenario(grid, scen, "sample: 10, seed: 3")) == sample);

  // Finest coordinates of a 2x upscale: kept as given, with their cost.
  const std::string fine = dir.write("f.3dscen",
                                     "version 1\ns.3dmap\n"
                                     "0 0 0 11 9 7 14.2 1\n"
                                     "1 1 1 6 4 0 5 1\n");
  Grid3D scaled = make_grid(map, "scale: 2");
  const auto finest = scenario(scaled, fine, "coordinates: finest");
  REQUIRE(finest.size() == 2);
  CHECK(finest[0].goal == std::vector<int32_t>{11, 9, 7});
  CHECK(finest[0].reference_cost == Approx(14.2));
  // (7, 5, 3) is inside the blocked voxel (3, 2, 1) once upscaled.
  const std::string blocked = dir.write("b.3dscen", "version 1\ns.3dmap\n0 0 0 7 5 3 1 1\n");
  REQUIRE_THROWS_WITH(scenario(scaled, blocked, "coordinates: finest"),
                      Contains("line 3") && Contains("goal (7, 5, 3) is blocked"));
  REQUIRE_THROWS_WITH(scenario(scaled, fine, "coordinates: map"),
                      Contains("line 3") && Contains("goal (11, 9, 7) is outside the 6x5x4 map"));
  REQUIRE_THROWS_WITH(scenario(grid, fine, "coordinates: finest"),
                      Contains("goal (11, 9, 7) is outside the 6x5x4 finest grid"));
}

// ---- No file is trusted ------------------------------------------------------------------------

TEST_CASE("a device, a FIFO or a directory as 3D map or scenario is refused at once", "[files]") {
  TempDir dir;
  const std::string map = dir.write_map("m.3dmap", 4, 4, 4);
  const std::string fifo = mra::test::make_fifo(dir.file("pipe"));
  for (const std::string& path : {std::string("/dev/zero"), fifo, dir.file("")}) {
    INFO(path);
    const std::string as_map = mra::test::error_within(
        5, [&] { make_grid(path); }, fifo);
    CHECK_THAT(as_map, Contains("key 'map'") && Contains("is not a regular file"));
    Grid3D grid = make_grid(map);
    const std::string as_scenario = mra::test::error_within(
        5, [&] { scenario(grid, path); }, fifo);
    CHECK_THAT(as_scenario, Contains("key 'file'") && Contains("is not a regular file"));
  }
}

TEST_CASE("3D file bytes quoted in messages are escaped", "[files]") {
  TempDir dir;
  const std::string e =
      sdk_error([&] { make_grid(dir.write("e.3dmap", "voxel 4 4 4\n1 \x1b[31m 2\n")); }).what();
  CHECK_THAT(e, Contains("line 2") && Contains("got '1 \\x1b[31m 2'"));
  CHECK(e.find('\x1b') == std::string::npos);
  Grid3D grid = make_grid(dir.write_map("m.3dmap", 4, 4, 4));
  const std::string long_field(500, '7');
  const std::string s =
      sdk_error([&] {
        scenario(grid, dir.write("s.3dscen", "version 1\nm\n0 0 0 1 1 1 " + long_field + "x 1\n"));
      }).what();
  CHECK_THAT(s, Contains("'optimal_cost' is not a number >= 0: '" + std::string(64, '7') + "'..."));
}

TEST_CASE("3D maps and upscaling past the memory budget are refused before allocating",
          "[memory]") {
  TempDir dir;
  mra::test::TestHost host(64 << 20);
  // 31 bytes of header for 128 MiB of voxels: within the voxel bound, past the budget.
  const std::string big = dir.write_map("big.3dmap", 1024, 1024, 1024);
  mra::test::reset_largest_allocation();
  const mra::sdk::Error header = sdk_error([&] { make_grid(big, "", host); });
  CHECK(header.status() == MRA_ERROR_OUT_OF_MEMORY);
  CHECK_THAT(header.what(),
             Contains("key 'map'") && Contains("1024x1024x1024 map would need 128.0 MiB"));
  CHECK(mra::test::largest_allocation() < (1u << 20));

  // scale: 268435456 on a 4x1x1 map: 2^30 x 2^28 x 2^28 finest voxels, 8 GiB of tables.
  const std::string small = dir.write_map("s.3dmap", 4, 1, 1);
  const YamlConfig config("map: " + small + "\nscale: 268435456\n", "", "x.yaml");
  mra::test::reset_largest_allocation();
  const mra::sdk::Error scale = sdk_error([&] { Grid3D grid(config, host); });
  CHECK(scale.status() == MRA_ERROR_OUT_OF_MEMORY);
  CHECK_THAT(scale.what(), Contains("key 'scale'") &&
                               Contains("1073741824x268435456x268435456 finest grid") &&
                               Contains("would need 8.0 GiB"));
  REQUIRE(scale.node() != nullptr);
  CHECK(scale.node()->line == 2);
  CHECK(mra::test::largest_allocation() < (1u << 20));

  // The levels count as well; within the budget the same map builds.
  const mra::sdk::Error levels =
      sdk_error([&] { make_grid(small, "scale: 2400, resolutions: [1, 3]", host); });
  CHECK_THAT(levels.what(), Contains("key 'scale'") && Contains("coarse levels"));
  Grid3D fits = make_grid(small, "scale: 2400, resolutions: [1, 15]", host);
  CHECK(fits.size_x() == 9600);
}

TEST_CASE("3D component labels are checked against the budget first", "[memory]") {
  TempDir dir;
  // Every other voxel blocked along x: 64 * 64 * 32 = 131072 runs, 2 MiB of labels.
  std::vector<Point> blocked;
  for (int z = 0; z < 64; ++z)
    for (int y = 0; y < 64; ++y)
      for (int x = 1; x < 64; x += 2) blocked.push_back({x, y, z});
  mra::test::TestHost host(3 << 19);  // 1.5 MiB: the map file fits, the labels do not
  Grid3D grid = make_grid(dir.write_map("runs.3dmap", 64, 64, 64, blocked), "", host);
  const mra::sdk::Error e = sdk_error([&] { random_problems(grid, "count: 2"); });
  CHECK(e.status() == MRA_ERROR_OUT_OF_MEMORY);
  CHECK_THAT(e.what(), Contains("labelling the connected components of the 64x64x64 map") &&
                           Contains("would need 2.0 MiB"));
  CHECK(grid.component_memory_bytes() == 0);
  CHECK(random_problems(grid, "count: 2, connected: false").size() == 2);
}

// ---- The plugin through the C ABI --------------------------------------------------------------

#ifdef MRA_GRID3D_PLUGIN_PATH
TEST_CASE("the grid3d plugin works through the C ABI", "[plugin]") {
  const mra::test::PluginLibrary library(MRA_GRID3D_PLUGIN_PATH);
  const mra_plugin_entry& entry = mra::test::require_domain_entry(library, "grid3d");
  const mra_domain_factory& factory = mra::test::require_domain_factory(entry);
  CHECK(std::string(mra::test::only_descriptor(factory).version) == "0.1.0");

  TempDir dir;
  dir.write_map("p.3dmap", 9, 9, 9, {{4, 4, 4}});
  const std::string base = dir.file("");
  mra::test::check_create_refuses_misspelt_key(factory, "p.3dmap", base);
  mra::test::TestHost host(64 << 20);
  mra_domain* domain = mra::test::require_create(factory, host.raw(), "p.3dmap", "[1, 3]", base);
  const mra_domain_info info = mra::test::require_info(domain);
  CHECK(info.state_words == 3);
  CHECK(info.resolution_count == 2);
  CHECK(info.max_successors == 26);
  CHECK(std::string(info.resolution_names[1]) == "3");
  CHECK(info.heuristic_count == 1);
  CHECK(std::string(info.heuristic_names[0]) == "octile");

  const YamlConfig problems(
      "{kind: list, problems: [{start: [1, 1, 1], goal: [7, 7, 7]}, "
      "{start: [1, 1, 1], goal: [4, 4, 5]}]}");
  uint32_t count = 0;
  REQUIRE(mra::test::load_problems(domain, problems, count) == MRA_OK);
  REQUIRE(count == 2);
  mra::test::AbiProblem p;
  REQUIRE(mra::test::get_problem(domain, 1, 3, p) == MRA_OK);
  CHECK(p.start == std::vector<int32_t>{1, 1, 1});
  CHECK(p.goal_text == "(4, 4, 5)");
  REQUIRE(domain->set_problem(domain, 0) == MRA_OK);
  const int32_t start[3] = {1, 1, 1};
  Batch batch;
  REQUIRE(domain->expand(domain, start, 1, &batch.reset()) == MRA_OK);
  CHECK(batch.raw.count == 6);  // corner cell; the centre cell (4, 4, 4) is spoilt
  Batch tiny(2);
  CHECK(domain->expand(domain, start, 0, &tiny.reset()) == MRA_ERROR_BUFFER_TOO_SMALL);
  double h[2];
  uint32_t masks[2], flags[2];
  const int32_t two[6] = {1, 1, 1, 7, 7, 7};
  REQUIRE(domain->evaluate(domain, two, 2, h, masks, flags) == MRA_OK);
  CHECK(masks[0] == 0b11u);
  CHECK(flags[1] == MRA_STATE_FLAG_GOAL);
  CHECK(h[1] == 0.0);
  mra::test::check_bad_list_names_its_node(domain, "[1, 1, 1]", "[4, 4, 4]",
                                           "goal (4, 4, 4) is blocked");
  mra::test::check_random_problems(domain, base, 3);
  mra::test::check_text_and_extensions(domain, start, "(1, 1, 1)");
  domain->destroy(domain);
}
#endif
