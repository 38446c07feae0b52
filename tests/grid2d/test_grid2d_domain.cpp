// Unit tests of the grid2d domain: the Grid2D class compiled in, and once through the plugin's C
// ABI. Maps are written into a fresh temporary directory per test case, so cases can run in
// parallel processes (catch_discover_tests + ctest -j).
#include "grid2d.hpp"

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
#include <support/png_text.hpp>
#include <support/shared_data.hpp>
#include <support/temp_dir.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using mra::grid2d::Grid2D;
using mra::sdk::Problem;
using mra::test::load_problems;
using mra::test::problem_list;
using mra::test::random_problems;
using mra::test::scenario;
using mra::test::shared_data_dir;
using mra::test::YamlConfig;

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

class TempDir : public mra::test::TempDir {
 public:
  TempDir() : mra::test::TempDir("mra_grid2d_") {}
  // A well-formed map from rows of equal length.
  std::string write_map(const std::string& name, const std::vector<std::string>& rows,
                        const std::string& eol = "\n") const {
    return write(name, mra::test::octile_map(rows, eol));
  }
};

std::vector<std::string> open_rows(int width, int height) {
  return std::vector<std::string>(static_cast<size_t>(height), std::string(width, '.'));
}

// A grid on `map` with the further flow entries `more` ("resolutions: [1, 3], scale: 2").
Grid2D make_grid(const std::string& map, const std::string& more = "",
                 const mra::sdk::Host& host = mra::sdk::Host()) {
  return mra::test::make_domain<Grid2D>(map, more, host);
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
struct Batch : mra::test::SuccessorBatch<2> {
  explicit Batch(uint32_t capacity = 8) : SuccessorBatch(capacity) {}
  std::set<std::pair<int32_t, int32_t>> targets() const {
    std::set<std::pair<int32_t, int32_t>> out;
    for (uint32_t i = 0; i < raw.count; ++i) out.emplace(states[2 * i], states[2 * i + 1]);
    return out;
  }
  double cost_to(int32_t x, int32_t y) const {
    for (uint32_t i = 0; i < raw.count; ++i)
      if (states[2 * i] == x && states[2 * i + 1] == y) return costs[i];
    return -1;
  }
};

void expand(const Grid2D& grid, int32_t x, int32_t y, uint32_t resolution, Batch& batch) {
  const int32_t state[2] = {x, y};
  grid.expand(state, resolution, batch.reset());
}

// Plain A* over expand(); the optimal cost within one resolution's space.
double astar_cost(Grid2D& grid, int32_t sx, int32_t sy, int32_t gx, int32_t gy,
                  uint32_t resolution = 0) {
  using State = std::array<int32_t, 2>;
  const size_t w = static_cast<size_t>(grid.width());
  return mra::test::astar_cost<2>(
      grid, {sx, sy}, {gx, gy}, resolution, w * static_cast<size_t>(grid.height()),
      [w](const State& s) { return static_cast<size_t>(s[1]) * w + static_cast<size_t>(s[0]); },
      [&grid](const State& s) { return grid.heuristic(s[0], s[1]); });
}

std::string sc1_file(const std::string& name) {
  return mra::test::existing_shared_data_file("movingai/sc1", name);
}

bool png_header(const std::string& path, uint32_t& width, uint32_t& height) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 33 || !std::equal(kSignature, kSignature + 8, bytes.begin())) return false;
  auto be32 = [&](size_t at) {
    return uint32_t{bytes[at]} << 24 | uint32_t{bytes[at + 1]} << 16 |
           uint32_t{bytes[at + 2]} << 8 | uint32_t{bytes[at + 3]};
  };
  width = be32(16);  // IHDR follows the signature, its length and its type
  height = be32(20);
  return true;
}

}  // namespace

// ---- Map parsing -------------------------------------------------------------------------------

TEST_CASE("a well-formed map loads with every passable and blocked character", "[map]") {
  TempDir dir;
  const std::string map = dir.write_map("chars.map", {".GS@", "OTW."});
  Grid2D grid = make_grid(map);
  CHECK(grid.width() == 4);
  CHECK(grid.height() == 2);
  CHECK_FALSE(grid.upscaled());
  const bool expected[2][4] = {{true, true, true, false}, {false, false, false, true}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) CHECK(grid.is_free(x, y) == expected[y][x]);
  CHECK_FALSE(grid.is_free(-1, 0));
  CHECK_FALSE(grid.is_free(4, 0));
  CHECK_FALSE(grid.is_free(0, 2));
}

TEST_CASE("CRLF line ends and a trailing blank line are tolerated", "[map]") {
  TempDir dir;
  const std::string map = dir.write_map("crlf.map", {"..@", "@.."}, "\r\n");
  {
    std::ofstream append(map, std::ios::app | std::ios::binary);
    append << "\r\n";
  }
  Grid2D grid = make_grid(map);
  CHECK(grid.width() == 3);
  CHECK(grid.is_free(1, 0));
  CHECK_FALSE(grid.is_free(2, 0));
  CHECK_FALSE(grid.is_free(0, 1));
}

TEST_CASE("malformed maps are rejected naming the file and line", "[map]") {
  TempDir dir;
  auto load = [&](const std::string& name, const std::string& text) {
    return make_grid(dir.write(name, text));
  };
  const std::string body = "map\n...\n...\n";

  SECTION("missing file") {
    const std::string missing = dir.file("nope.map");
    REQUIRE_THROWS_WITH(make_grid(missing),
                        Contains("key 'map'") && Contains("cannot open") && Contains("nope.map"));
  }
  SECTION("a directory") {
    REQUIRE_THROWS_WITH(make_grid(dir.file("")),
                        Contains("key 'map'") && Contains("is not a regular file"));
  }
  SECTION("bad type line") {
    REQUIRE_THROWS_WITH(load("t.map", "type tile\nheight 2\nwidth 3\n" + body),
                        Contains("t.map") && Contains("line 1") &&
                            Contains("expected 'type octile', got 'type tile'"));
  }
  SECTION("misspelt height") {
    REQUIRE_THROWS_WITH(
        load("h.map", "type octile\nheigth 2\nwidth 3\n" + body),
        Contains("h.map") && Contains("line 2: expected 'height <H>', got 'heigth 2'"));
  }
  SECTION("non-numeric height") {
    REQUIRE_THROWS_WITH(load("n.map", "type octile\nheight two\nwidth 3\n" + body),
                        Contains("n.map") && Contains("line 2") &&
                            Contains("height must be a positive integer, got 'two'"));
  }
  SECTION("zero width") {
    REQUIRE_THROWS_WITH(load("z.map", "type octile\nheight 2\nwidth 0\n" + body),
                        Contains("z.map") && Contains("line 3") &&
                            Contains("width must be a positive integer, got '0'"));
  }
  SECTION("negative width") {
    REQUIRE_THROWS_WITH(load("neg.map", "type octile\nheight 2\nwidth -3\n" + body),
                        Contains("line 3") && Contains("positive integer"));
  }
  SECTION("missing map line") {
    REQUIRE_THROWS_WITH(load("m.map", "type octile\nheight 2\nwidth 3\nmop\n...\n...\n"),
                        Contains("m.map") && Contains("line 4: expected 'map', got 'mop'"));
  }
  SECTION("header cut short") {
    REQUIRE_THROWS_WITH(load("s.map", "type octile\nheight 2\n"),
                        Contains("s.map") && Contains("line 3") && Contains("end of file"));
  }
  SECTION("row of the wrong length") {
    REQUIRE_THROWS_WITH(
        load("r.map", "type octile\nheight 3\nwidth 3\nmap\n...\n..\n...\n"),
        Contains("r.map") && Contains("line 6: row 2 has 2 characters, expected 3"));
  }
  SECTION("blank line inside the rows") {
    REQUIRE_THROWS_WITH(load("b.map", "type octile\nheight 3\nwidth 3\nmap\n...\n\n...\n"),
                        Contains("line 6: row 2 has 0 characters, expected 3"));
  }
  SECTION("unknown character") {
    REQUIRE_THROWS_WITH(
        load("c.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n"),
        Contains("c.map") && Contains("line 6, column 2") && Contains("unknown character 'x'"));
  }
  SECTION("too few rows") {
    REQUIRE_THROWS_WITH(
        load("f.map", "type octile\nheight 4\nwidth 3\nmap\n...\n...\n"),
        Contains("f.map") && Contains("line 7") && Contains("expected 4 rows, found 2"));
  }
  SECTION("too many rows") {
    REQUIRE_THROWS_WITH(
        load("x.map", "type octile\nheight 1\nwidth 3\nmap\n...\n...\n...\n"),
        Contains("x.map") && Contains("line 6") && Contains("expected 1 rows, found 3"));
  }
}

// ---- Domain configuration ----------------------------------------------------------------------

TEST_CASE("domain config keys are validated", "[config]") {
  TempDir dir;
  const std::string map = dir.write_map("open.map", open_rows(9, 9));

  SECTION("unknown key") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolution: [1, 3]"),
                        Contains("unknown key 'resolution'") && Contains("expected one of"));
  }
  SECTION("missing map") {
    REQUIRE_THROWS_WITH(Grid2D(YamlConfig("resolutions: [1]")),
                        Contains("missing required key 'map'"));
  }
  SECTION("relative map path resolves against base_dir") {
    Grid2D grid(YamlConfig("map: open.map", dir.file("")));
    CHECK(grid.width() == 9);
  }
  SECTION("an error names the node at fault, with its line") {
    const YamlConfig config("map: " + map + "\nresolutions: [1, 3, 8]\n", "", "exp.yaml");
    const mra::sdk::Error e = sdk_error([&] { Grid2D grid(config); });
    CHECK_THAT(e.what(), Contains("key 'resolutions[2]'") && Contains("8 is not"));
    REQUIRE(e.node() != nullptr);
    CHECK(e.node()->line == 2);
    CHECK(std::string(e.node()->scalar) == "8");
    CHECK(e.status() == MRA_ERROR_INVALID_ARGUMENT);
  }
  SECTION("even resolution") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 4]"),
                        Contains("resolutions") && Contains("4 is not a positive odd integer"));
  }
  SECTION("zero resolution") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 0]"),
                        Contains("0 is not a positive odd integer"));
  }
  SECTION("not nesting") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 3, 7]"),
                        Contains("resolutions") && Contains("3 does not divide 7"));
  }
  SECTION("not starting at 1") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [3, 9]"),
                        Contains("the first resolution must be 1, got 3"));
  }
  SECTION("not ascending") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 9, 3]"), Contains("strictly ascending"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, 1]"), Contains("strictly ascending"));
  }
  SECTION("empty or non-numeric list") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: []"),
                        Contains("key 'resolutions'") && Contains("got nothing"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: [1, x]"),
                        Contains("resolutions[1]") && Contains("expected an integer"));
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: {a: 1}"),
                        Contains("key 'resolutions'") && Contains("expected a list"));
  }
  SECTION("a comma list of ABI 1.0 says to write brackets") {
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: '1,3'"),
                        Contains("key 'resolutions'") && Contains("in brackets"));
  }
  SECTION("more than 32 resolutions") {
    std::string list = "[1";
    for (int i = 0; i < 32; ++i) list += ", 1";
    REQUIRE_THROWS_WITH(make_grid(map, "resolutions: " + list + "]"), Contains("at most 32"));
  }
  SECTION("scale and size together") {
    REQUIRE_THROWS_WITH(make_grid(map, "scale: 2, size: [20, 20]"),
                        Contains("'scale'") && Contains("'size'"));
  }
  SECTION("bad scale") {
    REQUIRE_THROWS_WITH(make_grid(map, "scale: 0"), Contains("key 'scale'"));
    REQUIRE_THROWS_WITH(make_grid(map, "scale: 2x"), Contains("key 'scale'"));
  }
  SECTION("bad size") {
    REQUIRE_THROWS_WITH(make_grid(map, "size: [8, 20]"),
                        Contains("key 'size'") && Contains("smaller"));
    REQUIRE_THROWS_WITH(make_grid(map, "size: [20]"), Contains("key 'size': expected [W, H]"));
    REQUIRE_THROWS_WITH(make_grid(map, "size: '20,20'"), Contains("key 'size': expected [W, H]"));
    REQUIRE_THROWS_WITH(make_grid(map, "size: [20, a]"),
                        Contains("key 'size[1]'") && Contains("expected an integer"));
  }
  SECTION("bad png_max_size") {
    REQUIRE_THROWS_WITH(make_grid(map, "png_max_size: 0"), Contains("key 'png_max_size'"));
  }
  SECTION("defaults and names") {
    Grid2D grid = make_grid(map);
    CHECK(grid.resolution_names() == std::vector<std::string>{"1"});
    Grid2D multi = make_grid(map, "resolutions: [1, 3, 9]");
    CHECK(multi.resolution_names() == std::vector<std::string>{"1", "3", "9"});
    CHECK(multi.resolutions() == std::vector<int32_t>{1, 3, 9});
    CHECK(multi.state_words() == 2);
    CHECK(multi.max_successors() == 8);
  }
}

// ---- Spaces ------------------------------------------------------------------------------------

TEST_CASE("space masks follow free, aligned, wholly free cells", "[space]") {
  TempDir dir;
  // 11 wide: the fourth 3-cell (x 9..11) sticks out of the grid, so (10, 1) is no 3-state.
  std::vector<std::string> rows = open_rows(11, 9);
  rows[0][5] = '@';  // inside the 3-cell centred on (4, 1)
  Grid2D grid = make_grid(dir.write_map("m.map", rows), "resolutions: [1, 3]");

  CHECK(grid.space_mask(1, 1) == 0b11u);  // centre of a free 3x3
  CHECK(grid.in_space(1, 1, 1));
  CHECK(grid.space_mask(4, 1) == 0b01u);  // one blocked cell in its 3x3
  CHECK(grid.space_mask(7, 4) == 0b11u);
  CHECK(grid.space_mask(0, 0) == 0b01u);  // free but not a centre
  CHECK(grid.space_mask(2, 1) == 0b01u);
  CHECK(grid.space_mask(5, 0) == 0u);      // blocked
  CHECK(grid.space_mask(10, 1) == 0b01u);  // its 3-cell leaves the grid
  CHECK(grid.space_mask(-1, 1) == 0u);
  CHECK(grid.space_mask(1, 9) == 0u);

  double h;
  uint32_t mask, flags;
  const int32_t state[2] = {7, 7};
  grid.evaluate(state, &h, &mask, &flags);
  CHECK(mask == 0b11u);
  CHECK(flags == 0u);
}

TEST_CASE("each space lies inside every finer one", "[space]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(40, 31);
  uint64_t lcg = 12345;
  for (auto& row : rows)
    for (char& c : row) {
      lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
      if ((lcg >> 33) % 53 == 0) c = '@';
    }
  Grid2D grid = make_grid(dir.write_map("r.map", rows), "resolutions: [1, 3, 9]");
  int coarse_states = 0;
  for (int y = 0; y < 31; ++y)
    for (int x = 0; x < 40; ++x) {
      uint32_t expected = 0;
      for (uint32_t j = 0; j < 3; ++j) expected |= grid.in_space(x, y, j) ? 1u << j : 0u;
      INFO("(" << x << ", " << y << ")");
      REQUIRE(grid.space_mask(x, y) == expected);
      REQUIRE((expected & (expected + 1)) == 0);  // a run of low bits
      coarse_states += grid.in_space(x, y, 2) ? 1 : 0;
      if (grid.in_space(x, y, 1)) {
        // Wholly free means exactly that, checked against the cells themselves.
        bool all_free = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) all_free = all_free && grid.is_free(x + dx, y + dy);
        REQUIRE(all_free);
      }
    }
  CHECK(coarse_states > 0);
}

// ---- Expansion ---------------------------------------------------------------------------------

TEST_CASE("expand on an open map gives 8 neighbours with octile costs", "[expand]") {
  TempDir dir;
  Grid2D grid = make_grid(dir.write_map("open.map", open_rows(5, 5)));
  const int32_t start[2] = {2, 2}, goal[2] = {3, 3};
  mra::test::set_problem(grid, start, goal);
  Batch batch;
  expand(grid, 2, 2, 0, batch);
  REQUIRE(batch.raw.count == 8);
  int straight = 0, diagonal = 0, goals = 0;
  for (uint32_t i = 0; i < 8; ++i) {
    const int32_t x = batch.states[2 * i], y = batch.states[2 * i + 1];
    const bool is_diagonal = x != 2 && y != 2;
    CHECK(batch.costs[i] == Approx(is_diagonal ? kSqrt2 : 1.0));
    (is_diagonal ? diagonal : straight)++;
    CHECK(batch.heuristics[i] == Approx(Grid2D::octile_distance(x, y, 3, 3)));
    CHECK(batch.masks[i] == 1u);
    const bool is_goal = x == 3 && y == 3;
    CHECK(batch.flags[i] == (is_goal ? MRA_STATE_FLAG_GOAL : 0u));
    goals += is_goal;
  }
  CHECK(straight == 4);
  CHECK(diagonal == 4);
  CHECK(goals == 1);

  expand(grid, 0, 0, 0, batch);  // a corner
  CHECK(batch.targets() == std::set<std::pair<int32_t, int32_t>>{{1, 0}, {0, 1}, {1, 1}});
  expand(grid, 4, 4, 0, batch);
  CHECK(batch.raw.count == 3);
}

TEST_CASE("expand on a cluttered map never cuts corners", "[expand]") {
  TempDir dir;
  // .@..
  // ...@
  // .@..
  Grid2D grid = make_grid(dir.write_map("c.map", {".@..", "...@", ".@.."}));
  Batch batch;
  expand(grid, 0, 0, 0, batch);  // (1, 1) is free but (1, 0) is blocked
  CHECK(batch.targets() == std::set<std::pair<int32_t, int32_t>>{{0, 1}});
  expand(grid, 2, 1, 0, batch);
  CHECK(batch.targets() == std::set<std::pair<int32_t, int32_t>>{{1, 1}, {2, 0}, {2, 2}});
  expand(grid, 1, 1, 0, batch);
  CHECK(batch.targets() == std::set<std::pair<int32_t, int32_t>>{{0, 1}, {2, 1}});
  CHECK(batch.cost_to(2, 1) == Approx(1.0));
  expand(grid, 1, 0, 0, batch);  // a blocked state has no successors
  CHECK(batch.raw.count == 0);
}

TEST_CASE("coarse moves jump k cells and need their side cells", "[expand]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(9, 9);
  rows[0][4] = '@';  // spoils the 3-cell centred on (4, 1)
  Grid2D grid = make_grid(dir.write_map("k.map", rows), "resolutions: [1, 3]");
  Batch batch;

  expand(grid, 1, 1, 1, batch);  // SE (4, 4) is free at k = 3, but its side (4, 1) is not
  CHECK(batch.targets() == std::set<std::pair<int32_t, int32_t>>{{1, 4}});
  CHECK(batch.cost_to(1, 4) == Approx(3.0));
  CHECK(batch.masks[0] == 0b11u);

  expand(grid, 4, 4, 1, batch);
  CHECK(batch.targets() ==
        std::set<std::pair<int32_t, int32_t>>{{1, 4}, {7, 4}, {4, 7}, {1, 7}, {7, 7}});
  CHECK(batch.cost_to(7, 7) == Approx(3 * kSqrt2));
  CHECK(batch.cost_to(4, 7) == Approx(3.0));

  expand(grid, 0, 0, 1, batch);  // not a 3-state: no successors at k = 3, and no error
  CHECK(batch.raw.count == 0);
  expand(grid, 4, 1, 1, batch);
  CHECK(batch.raw.count == 0);
  expand(grid, 4, 1, 0, batch);  // but it moves at k = 1
  CHECK(batch.raw.count == 5);
  expand(grid, 1, 1, 7, batch);  // no such resolution
  CHECK(batch.raw.count == 0);
}

TEST_CASE("expand reports a full batch instead of overrunning it", "[expand]") {
  TempDir dir;
  Grid2D grid = make_grid(dir.write_map("open.map", open_rows(5, 5)));
  Batch small(3);
  const int32_t state[2] = {2, 2};
  CHECK_THROWS_AS(grid.expand(state, 0, small.reset()), mra::sdk::BatchFull);
  CHECK(small.raw.count == 3);
}

TEST_CASE("the heuristic is consistent at every resolution", "[expand]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(27, 27);
  for (int y = 3; y < 20; ++y) rows[static_cast<size_t>(y)][13] = '@';
  Grid2D grid = make_grid(dir.write_map("h.map", rows), "resolutions: [1, 3, 9]");
  const int32_t start[2] = {0, 0}, goal[2] = {25, 20};
  mra::test::set_problem(grid, start, goal);
  Batch batch;
  int edges = 0;
  for (uint32_t j = 0; j < 3; ++j)
    for (int y = 0; y < 27; ++y)
      for (int x = 0; x < 27; ++x) {
        expand(grid, x, y, j, batch);
        for (uint32_t i = 0; i < batch.raw.count; ++i) {
          REQUIRE(grid.heuristic(x, y) <= batch.costs[i] + batch.heuristics[i] + 1e-9);
          ++edges;
        }
      }
  CHECK(edges > 0);
}

// ---- Upscaling ---------------------------------------------------------------------------------

TEST_CASE("scale = 3 blows each original cell up into a 3x3 block", "[upscale]") {
  TempDir dir;
  const std::vector<std::string> rows = {"..@.", ".@..", "...@"};
  const std::string map = dir.write_map("s.map", rows);
  Grid2D original = make_grid(map);
  Grid2D scaled = make_grid(map, "scale: 3, resolutions: [1, 3]");
  REQUIRE(scaled.width() == 12);
  REQUIRE(scaled.height() == 9);
  CHECK(scaled.map_width() == 4);
  CHECK(scaled.upscaled());
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 12; ++x) REQUIRE(scaled.is_free(x, y) == original.is_free(x / 3, y / 3));
  // At k = 3 the coarse grid is the original map again.
  for (int oy = 0; oy < 3; ++oy)
    for (int ox = 0; ox < 4; ++ox)
      CHECK(scaled.in_space(3 * ox + 1, 3 * oy + 1, 1) == original.is_free(ox, oy));
  // And so are its optimal costs, times 3.
  const double original_cost = astar_cost(original, 0, 0, 3, 1);
  CHECK(original_cost == Approx(6.0));
  CHECK(astar_cost(scaled, 1, 1, 10, 4, 1) == Approx(3 * original_cost));
}

TEST_CASE("size upscales by nearest neighbour to an arbitrary size", "[upscale]") {
  TempDir dir;
  const std::string map = dir.write_map("z.map", {".@..", "..@.", "@..."});
  Grid2D original = make_grid(map);
  Grid2D sized = make_grid(map, "size: [10, 7]");
  REQUIRE(sized.width() == 10);
  REQUIRE(sized.height() == 7);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 10; ++x)
      REQUIRE(sized.is_free(x, y) == original.is_free(x * 4 / 10, y * 3 / 7));
  Grid2D same = make_grid(map, "size: [4, 3]");
  CHECK_FALSE(same.upscaled());
}

// ---- Problems ----------------------------------------------------------------------------------

TEST_CASE("set_problem rejects starts and goals off the grid or blocked", "[problem]") {
  TempDir dir;
  Grid2D grid = make_grid(dir.write_map("p.map", {"..@", "...", "..."}));
  const int32_t ok[2] = {0, 0}, outside[2] = {3, 1}, negative[2] = {0, -1}, blocked[2] = {2, 0};
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, outside, ok),
                      Contains("start (3, 1) is outside the 3x3 grid"));
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, ok, negative),
                      Contains("goal (0, -1) is outside the 3x3 grid"));
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, ok, blocked),
                      Contains("goal (2, 0) is blocked"));
  REQUIRE_THROWS_WITH(mra::test::set_problem(grid, blocked, ok),
                      Contains("start (2, 0) is blocked"));
  const int32_t goal[2] = {2, 2};
  mra::test::set_problem(grid, ok, goal);
  double h;
  uint32_t mask, flags;
  grid.evaluate(goal, &h, &mask, &flags);
  CHECK(h == 0.0);
  CHECK(flags == MRA_STATE_FLAG_GOAL);
  grid.evaluate(ok, &h, &mask, &flags);
  CHECK(h == Approx(2 * kSqrt2));
  CHECK(flags == 0u);
  CHECK(grid.state_to_text(goal) == "(2, 2)");
}

TEST_CASE("random problems are deterministic for a seed", "[random]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(30, 20);
  for (int y = 0; y < 15; ++y) rows[static_cast<size_t>(y)][10] = '@';
  const std::string map = dir.write_map("r.map", rows);
  Grid2D a = make_grid(map), b = make_grid(map);
  const auto first = random_problems(a, "count: 25, seed: 7");
  const auto again = random_problems(b, "count: 25, seed: 7");
  const auto other = random_problems(a, "count: 25, seed: 8");
  REQUIRE(first.size() == 25);
  bool all_same = true, any_different = false;
  for (size_t i = 0; i < 25; ++i) {
    all_same = all_same && first[i].start == again[i].start && first[i].goal == again[i].goal;
    any_different =
        any_different || first[i].start != other[i].start || first[i].goal != other[i].goal;
    CHECK(a.is_free(first[i].start[0], first[i].start[1]));
    CHECK(a.is_free(first[i].goal[0], first[i].goal[1]));
    CHECK(first[i].start != first[i].goal);
    CHECK(first[i].reference_cost < 0);
  }
  CHECK(all_same);
  CHECK(any_different);
  // The default seed is 1.
  const auto defaulted = random_problems(a, "count: 3");
  const auto seeded = random_problems(a, "count: 3, seed: 1");
  for (size_t i = 0; i < 3; ++i) CHECK(defaulted[i].start == seeded[i].start);
}

TEST_CASE("random problems honour min_distance", "[random]") {
  TempDir dir;
  Grid2D grid = make_grid(dir.write_map("o.map", open_rows(40, 40)));
  for (const Problem& p : random_problems(grid, "count: 50, min_distance: 30"))
    CHECK(Grid2D::octile_distance(p.start[0], p.start[1], p.goal[0], p.goal[1]) >= 30.0);
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, min_distance: 100"),
                      Contains("gave up") && Contains("at least 100 apart"));
}

TEST_CASE("coarsest-lattice problems lie in the coarsest space", "[random]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(27, 27);
  rows[5][5] = rows[14][20] = rows[22][3] = '@';
  Grid2D grid = make_grid(dir.write_map("l.map", rows), "resolutions: [1, 3, 9]");
  const auto problems = random_problems(grid, "count: 40, lattice: coarsest, seed: 3");
  REQUIRE(problems.size() == 40);
  for (const Problem& p : problems) {
    CHECK(grid.in_space(p.start[0], p.start[1], 2));
    CHECK(grid.in_space(p.goal[0], p.goal[1], 2));
  }
  // Nothing 9x9 and free fits in this map: a clear error, not an endless loop.
  std::vector<std::string> tight = open_rows(27, 27);
  for (int i = 4; i < 27; i += 5)
    for (auto& row : tight) row[static_cast<size_t>(i)] = '@';
  Grid2D tight_grid = make_grid(dir.write_map("t.map", tight), "resolutions: [1, 3, 9]");
  REQUIRE_THROWS_WITH(random_problems(tight_grid, "count: 1, lattice: coarsest"),
                      Contains("coarsest space (resolution 9)") && Contains("0 free states"));
}

TEST_CASE("connected random problems never pair disconnected rooms", "[random]") {
  TempDir dir;
  // Left and right rooms split by the wall x = 6. The gap cell (6, 6) opens to the right room
  // only; it touches the left room's (5, 5) diagonally, which without corner cutting is no link.
  std::vector<std::string> rows = open_rows(12, 12);
  for (int y = 0; y < 12; ++y) rows[static_cast<size_t>(y)][6] = '@';
  rows[6][6] = '.';
  rows[6][5] = '@';
  rows[5][6] = '@';
  rows[5][7] = '@';
  Grid2D grid = make_grid(dir.write_map("rooms.map", rows));
  auto side = [](const std::vector<int32_t>& s) { return s[0] < 6 ? 0 : 1; };
  CHECK(astar_cost(grid, 0, 0, 11, 11) < 0);  // really disconnected
  const auto connected = random_problems(grid, "count: 200, seed: 11");
  int left = 0;
  for (const Problem& p : connected) {
    REQUIRE(side(p.start) == side(p.goal));
    left += side(p.start) == 0;
  }
  CHECK(left > 0);
  CHECK(left < 200);
  const auto loose = random_problems(grid, "count: 200, seed: 11, connected: false");
  int crossing = 0;
  for (const Problem& p : loose) crossing += side(p.start) != side(p.goal);
  CHECK(crossing > 0);
}

TEST_CASE("random problem config is validated", "[random]") {
  TempDir dir;
  Grid2D grid = make_grid(dir.write_map("o.map", open_rows(5, 5)));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, sead: 2"), Contains("unknown key 'sead'"));
  REQUIRE_THROWS_WITH(random_problems(grid, {}), Contains("missing required key 'count'"));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 0"), Contains("key 'count'"));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: [3]"),
                      Contains("key 'count'") && Contains("expected a scalar"));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, lattice: middle"),
                      Contains("key 'lattice'"));
  REQUIRE_THROWS_WITH(random_problems(grid, "count: 1, min_distance: -1"),
                      Contains("key 'min_distance'"));
  REQUIRE_THROWS_WITH(load_problems(grid, "{kind: grid}"),
                      Contains("key 'kind'") && Contains("'list'"));
  REQUIRE_THROWS_WITH(load_problems(grid, "{}"), Contains("missing required key 'kind'"));
  REQUIRE_THROWS_WITH(load_problems(grid, ""), Contains("missing required key 'kind'"));
  const std::string one = dir.write_map("one.map", {"@@", "@."});
  Grid2D single = make_grid(one);
  REQUIRE_THROWS_WITH(random_problems(single, "count: 1"), Contains("1 free states"));
  // Upscaled, that one cell is a 2x2 block of connected finest states.
  Grid2D scaled = make_grid(one, "scale: 2");
  for (const Problem& p : random_problems(scaled, "count: 10")) {
    CHECK(p.start[0] >= 2);
    CHECK(p.goal[1] >= 2);
    CHECK(p.start != p.goal);
  }
}

// ---- Scenarios ---------------------------------------------------------------------------------

TEST_CASE("scenario files load with first and count", "[scenario]") {
  TempDir dir;
  const std::string map = dir.write_map("s.map", open_rows(6, 4));
  const std::string scen = dir.write("s.map.scen",
                                     "version 1\r\n"
                                     "0\ts.map\t6\t4\t0\t0\t5\t3\t5.82842712\r\n"
                                     "0\ts.map\t6\t4\t1\t0\t1\t3\t3\r\n"
                                     "1\ts.map\t6\t4\t2\t1\t4\t1\t2\r\n");
  Grid2D grid = make_grid(map);
  const auto all = scenario(grid, scen);
  REQUIRE(all.size() == 3);
  CHECK(all[0].start == std::vector<int32_t>{0, 0});
  CHECK(all[0].goal == std::vector<int32_t>{5, 3});
  CHECK(all[0].reference_cost == Approx(5.82842712));
  const auto tail = scenario(grid, scen, "first: 1");
  REQUIRE(tail.size() == 2);
  CHECK(tail[0].start == std::vector<int32_t>{1, 0});
  const auto one = scenario(grid, scen, "first: 2, count: 1");
  REQUIRE(one.size() == 1);
  CHECK(one[0].goal == std::vector<int32_t>{4, 1});
  REQUIRE_THROWS_WITH(scenario(grid, scen, "first: 3"),
                      Contains("key 'first'") && Contains("s.map.scen") && Contains("3 problems"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "first: 1, count: 3"), Contains("key 'count'"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "count: 0"), Contains("key 'count'"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "lines: 2"), Contains("unknown key 'lines'"));

  // Upscaled, coordinates move to the centre of their block and the optimum is unknown.
  Grid2D scaled = make_grid(map, "scale: 3");
  const auto up = scenario(scaled, scen);
  CHECK(up[0].start == std::vector<int32_t>{1, 1});
  CHECK(up[0].goal == std::vector<int32_t>{16, 10});
  CHECK(up[0].reference_cost < 0);
  Grid2D sized = make_grid(map, "size: [12, 9]");
  const auto sized_up = scenario(sized, scen);
  REQUIRE(sized_up.size() == all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    CHECK(sized_up[i].reference_cost < 0);
    CHECK(sized_up[i].start[0] * 6 / 12 == all[i].start[0]);
    CHECK(sized_up[i].start[1] * 4 / 9 == all[i].start[1]);
    CHECK(sized.is_free(sized_up[i].goal[0], sized_up[i].goal[1]));
  }
}

TEST_CASE("malformed scenario files are rejected naming the file and line", "[scenario]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(6, 4);
  rows[2][3] = '@';
  Grid2D grid = make_grid(dir.write_map("s.map", rows));
  auto load = [&](const std::string& text) { return scenario(grid, dir.write("bad.scen", text)); };
  const std::string good = "0\ts.map\t6\t4\t0\t0\t5\t3\t5.8\n";

  REQUIRE_THROWS_WITH(scenario(grid, dir.file("none.scen")),
                      Contains("key 'file'") && Contains("cannot open") && Contains("none.scen"));
  REQUIRE_THROWS_WITH(load("version 2\n" + good),
                      Contains("bad.scen") && Contains("line 1") && Contains("version 1"));
  REQUIRE_THROWS_WITH(load("version 1\n" + good + "0\ts.map\t6\t4\t0\t0\t5\n"),
                      Contains("bad.scen") && Contains("line 3") &&
                          Contains("expected 9 tab-separated fields, got 7"));
  REQUIRE_THROWS_WITH(load("version 1\n0\ts.map\t6\t4\tx\t0\t5\t3\t5.8\n"),
                      Contains("line 2") && Contains("'start_x' is not an integer"));
  REQUIRE_THROWS_WITH(load("version 1\n0\ts.map\t6\t4\t0\t0\t5\t3\tfar\n"),
                      Contains("line 2") && Contains("optimal_length"));
  REQUIRE_THROWS_WITH(load("version 1\n" + good + "0\ts.map\t8\t4\t0\t0\t5\t3\t5.8\n"),
                      Contains("line 3") && Contains("8x4 map") && Contains("6x4"));
  REQUIRE_THROWS_WITH(load("version 1\n0\ts.map\t6\t4\t0\t0\t6\t3\t5.8\n"),
                      Contains("line 2") && Contains("goal (6, 3) is outside"));
  REQUIRE_THROWS_WITH(load("version 1\n0\ts.map\t6\t4\t3\t2\t5\t3\t5.8\n"),
                      Contains("line 2") && Contains("start (3, 2) is blocked"));
  REQUIRE_THROWS_WITH(load("version 1\n\n"), Contains("bad.scen") && Contains("no problems"));
}

TEST_CASE("a sc1 scenario loads and A* at resolution 1 reproduces its optima", "[scenario]") {
  const std::string map = sc1_file("AcrosstheCape.map");
  const std::string scen = sc1_file("AcrosstheCape.map.scen");
  if (map.empty() || scen.empty()) {
    WARN("skipped: no Moving AI sc1 data under " << shared_data_dir());
    return;
  }
  Grid2D grid = make_grid(map, "resolutions: [1, 3, 9]");
  REQUIRE(grid.width() == 768);
  const auto all = scenario(grid, scen);
  CHECK(all.size() == 2940);
  const auto some = scenario(grid, scen, "first: 10, count: 5");
  REQUIRE(some.size() == 5);
  // Line 12 of the file is row 10: "2 ... 396 671 400 664 8.65685".
  CHECK(some[0].start == std::vector<int32_t>{396, 671});
  CHECK(some[0].goal == std::vector<int32_t>{400, 664});
  CHECK(some[0].reference_cost == Approx(8.65685));
  for (size_t i = 0; i < 5; ++i) CHECK(some[i].start == all[10 + i].start);
  REQUIRE_THROWS_WITH(scenario(grid, scen, "first: 2940"), Contains("key 'first'"));

  for (size_t row : {0, 1, 2, 10, 11, 500, 1000, 2000, 2939}) {
    const Problem& p = all[row];
    const double cost = astar_cost(grid, p.start[0], p.start[1], p.goal[0], p.goal[1]);
    INFO("row " << row);
    CHECK(cost == Approx(p.reference_cost).epsilon(1e-5));
  }

  Grid2D scaled = make_grid(map, "scale: 2");
  const auto up = scenario(scaled, scen, "count: 2");
  CHECK(up[0].start == std::vector<int32_t>{2 * all[0].start[0], 2 * all[0].start[1]});
  CHECK(up[0].reference_cost < 0);
}

// ---- Pictures ----------------------------------------------------------------------------------

TEST_CASE("render_png gives a wide picture a title and a legend below the map", "[render]") {
  TempDir dir;
  const std::string map = dir.write_map("wide.map", open_rows(300, 100));
  Grid2D grid = make_grid(map, "resolutions: [1, 3]");
  const int32_t start[2] = {1, 1}, goal[2] = {298, 98};
  mra::test::set_problem(grid, start, goal);
  const std::vector<int32_t> expanded = {1, 1, 2, 2, 4, 4};
  const std::vector<uint32_t> queues = {0, 1, 2};
  const std::vector<int32_t> path = {1, 1, 298, 98};
  const std::string out = dir.file("MRA-problem7.png");
  mra_render_request request = mra::test::render_request(out, expanded, queues, 3, path, 2);
  grid.render_png(request);
  const std::optional<mra::test::RgbImage> image = mra::test::read_png_rgb(out);
  REQUIRE(image);
  const uint32_t w = image->width, h = image->height;
  CHECK(w == 300);
  REQUIRE(h >= 100 + 40);  // the map, then a strip of at least a title line and a legend line
  // Pixels of each colour in the strip below the map: the legend's swatches and the text.
  auto count = [&](auto&& wanted) {
    long n = 0;
    for (uint32_t y = 100; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        const uint8_t* p = image->at(x, y);
        n += wanted(p[0], p[1], p[2]);
      }
    return n;
  };
  auto exactly = [&](int r, int g, int b) {
    return count([&](int pr, int pg, int pb) { return pr == r && pg == g && pb == b; });
  };
  CHECK(exactly(250, 200, 90) >= 50);   // queue 0, the anchor
  CHECK(exactly(120, 200, 250) >= 50);  // queue 1
  CHECK(exactly(170, 230, 130) >= 50);  // queue 2
  CHECK(exactly(235, 150, 235) == 0);   // no queue 3 in this search
  CHECK(exactly(0, 170, 0) >= 50);      // start
  CHECK(exactly(220, 0, 0) >= 50);      // goal
  CHECK(exactly(20, 60, 230) >= 15);    // path
  // The title and the entries' names: dark text pixels.
  CHECK(count([](int r, int g, int b) { return r < 80 && g < 80 && b < 80; }) >= 300);
}

// The host names the file after a file-safe form of the label (every character but a letter or
// a digit becomes '_'); since ABI 3.2 the request carries the label itself, which the title uses.
TEST_CASE("render_png titles a picture with the request's label, else with the file's name",
          "[render][title]") {
  TempDir dir;
  const std::string map = dir.write_map("t.map", open_rows(300, 40));
  Grid2D grid = make_grid(map);
  const int32_t start[2] = {1, 1}, goal[2] = {200, 30};
  mra::test::set_problem(grid, start, goal);
  const std::vector<int32_t> expanded = {1, 1, 2, 2};
  const std::vector<uint32_t> queues = {0, 1};
  const std::vector<int32_t> path = {1, 1, 2, 2, 200, 30};
  struct Case {
    const char* label;  // the request's label (nullptr: none)
    uint32_t struct_size;
    const char* title;
  };
  const uint32_t full = sizeof(mra_render_request);
  const uint32_t before_label = offsetof(mra_render_request, label);
  const std::string rest = ", problem 3: 2 expansions, path of 3 states";
  const Case cases[] = {
      {"WA* (w=2.5)", full, "WA* (w=2.5)"},
      {"WA* (w=2.5) / \xce\xb5", full, "WA* (w=2.5) / \xce\xb5"},
      // No label, or a host older than 3.2 (its request ends before the label): the file's
      // stem, file-safe.
      {nullptr, full, "WA___w_2_5_"},
      {"", full, "WA___w_2_5_"},
      {"WA* (w=2.5)", before_label, "WA___w_2_5_"},
  };
  const std::string out = dir.file("WA___w_2_5_-problem3.png");
  for (const Case& c : cases) {
    INFO((c.label ? c.label : "(no label)") << ", struct_size " << c.struct_size);
    mra_render_request request = mra::test::render_request(out, expanded, queues, 2, path, 2);
    request.struct_size = c.struct_size;
    request.label = c.label;
    grid.render_png(request);
    CHECK(mra::test::png_text(out, "Title") == std::optional<std::string>(c.title + rest));
  }
}

TEST_CASE("render_png writes a valid PNG of the search", "[render]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(40, 20);
  for (int y = 0; y < 15; ++y) rows[static_cast<size_t>(y)][20] = '@';
  const std::string map = dir.write_map("r.map", rows);
  Grid2D grid = make_grid(map, "resolutions: [1, 3]");
  const int32_t start[2] = {1, 1}, goal[2] = {38, 1};
  mra::test::set_problem(grid, start, goal);
  const std::vector<int32_t> expanded = {1, 1, 2, 2, 4, 4, 7, 7, 10, 10};
  const std::vector<uint32_t> queues = {0, 1, 2, 1, 0};
  const std::vector<int32_t> path = {1, 1, 19, 16, 21, 16, 38, 1};
  const std::string out = dir.file("search.png");
  mra_render_request request = mra::test::render_request(out, expanded, queues, 3, path, 2);
  grid.render_png(request);
  uint32_t w = 0, h = 0;
  REQUIRE(fs::file_size(out) > 0);
  REQUIRE(png_header(out, w, h));
  CHECK(w == 40);
  CHECK(h == 20);

  Grid2D small = make_grid(map, "png_max_size: 10, scale: 3");
  mra::test::set_problem(small, start, goal);
  const std::string down = dir.file("down.png");
  request.path = down.c_str();
  request.path_count = 0;
  request.expanded_count = 0;
  small.render_png(request);
  REQUIRE(png_header(down, w, h));
  CHECK(w == 10);
  CHECK(h == 5);

  const std::string unwritable = dir.file("no/such/dir/x.png");
  request.path = unwritable.c_str();
  REQUIRE_THROWS_WITH(grid.render_png(request),
                      Contains("cannot write PNG file") && Contains("no/such/dir/x.png"));
}

// ---- Problems a user names: kind list ---------------------------------------------------------

TEST_CASE("kind list gives explicit problems in finest coordinates", "[list]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(6, 4);
  rows[1][1] = '@';
  const std::string map = dir.write_map("l.map", rows);
  Grid2D grid = make_grid(map);
  const auto problems = problem_list(grid,
                                     "[{start: [0, 0], goal: [5, 3], reference_cost: 5.8}, "
                                     "{start: [2, 1], goal: [0, 3]}]");
  REQUIRE(problems.size() == 2);
  CHECK(problems[0].start == std::vector<int32_t>{0, 0});
  CHECK(problems[0].goal == std::vector<int32_t>{5, 3});
  CHECK(problems[0].reference_cost == 5.8);
  CHECK(problems[0].goal_text.empty());  // the SDK writes state_to_text(goal)
  CHECK(problems[1].start == std::vector<int32_t>{2, 1});
  CHECK(problems[1].reference_cost < 0);
  mra::test::set_problem(grid, problems[1].start.data(), problems[1].goal.data());
  // The wall at (1, 1) costs nothing: (0, 0) to (5, 3) is still the octile distance.
  CHECK(astar_cost(grid, 0, 0, 5, 3) == Approx(2 + 3 * kSqrt2));
  CHECK(astar_cost(grid, 0, 0, 2, 2) == Approx(4.0));  // but here it does: no corner cutting

  // Upscaled, coordinates are those of the finest grid, and the cost given is kept.
  Grid2D scaled = make_grid(map, "scale: 3");
  const auto fine = problem_list(scaled, "[{start: [17, 11], goal: [2, 2], reference_cost: 9}]");
  CHECK(fine[0].start == std::vector<int32_t>{17, 11});
  CHECK(fine[0].reference_cost == 9.0);
  REQUIRE_THROWS_WITH(problem_list(scaled, "[{start: [3, 3], goal: [0, 0]}]"),
                      Contains("start (3, 3) is blocked"));
  // Twenty long problems on a 10000 x 10000 upscale: what scenario rows of the 6x4 map could not
  // say.
  Grid2D big = make_grid(map, "size: [10000, 10000]");
  std::string list = "[";
  for (int i = 0; i < 20; ++i)
    list += (i ? ", " : "") + std::string("{start: [") + std::to_string(10 + i) + ", 20], goal: [" +
            std::to_string(9990 - i) + ", 9970]}";
  const auto long_ones = problem_list(big, list + "]");
  REQUIRE(long_ones.size() == 20);
  CHECK(long_ones[19].goal == std::vector<int32_t>{9971, 9970});
}

TEST_CASE("each bad item of a problem list names its own node", "[list]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(6, 4);
  rows[1][1] = '@';
  Grid2D grid = make_grid(dir.write_map("l.map", rows));
  // The error's node points into the tree, which must outlive every look at it.
  std::vector<std::unique_ptr<YamlConfig>> trees;
  auto error_of = [&](const std::string& items) {
    const std::string yaml = "kind: list\nproblems:\n  - {start: [0, 0], goal: [5, 3]}\n" + items;
    trees.push_back(std::make_unique<YamlConfig>(yaml, "", "p.yaml"));
    return sdk_error([&] { grid.load_problems(*trees.back()); });
  };
  struct Case {
    std::string items, key, message;
    uint32_t line;
  };
  const std::vector<Case> cases = {
      {"  - {start: [0, 0], goal: [6, 3]}\n", "problems[1].goal",
       "goal (6, 3) is outside the 6x4 grid", 4},
      {"  - {start: [0, 0], goal: [5, 3]}\n  - {start: [1, 1], goal: [5, 3]}\n",
       "problems[2].start", "start (1, 1) is blocked", 5},
      {"  - {start: [0, 0, 0], goal: [5, 3]}\n", "problems[1].start",
       "expected 2 finest coordinates, got 3", 4},
      {"  - {start: [0, -1], goal: [5, 3]}\n", "problems[1].start", "outside", 4},
      {"  - {start: [0, x], goal: [5, 3]}\n", "problems[1].start[1]", "expected an integer", 4},
      {"  - {start: [0, 0]}\n", "problems[1]", "missing required key 'problems[1].goal'", 4},
      {"  - {start: [0, 0], goal: [5, 3], cost: 2}\n", "problems[1].cost",
       "unknown key 'problems[1].cost'", 4},
      {"  - {start: [0, 0], goal: [5, 3], reference_cost: -2}\n", "problems[1].reference_cost",
       "expected a number >= 0", 4},
      {"  - [0, 0]\n", "problems[1]", "expected a problem such as", 4},
      {"  - {start: 0, goal: [5, 3]}\n", "problems[1].start", "expected a list", 4},
  };
  for (const Case& c : cases) {
    INFO(c.items);
    const mra::sdk::Error e = error_of(c.items);
    CHECK_THAT(e.what(), Contains(c.message));
    if (c.message.find("missing") == std::string::npos &&
        c.message.find("unknown") == std::string::npos)
      CHECK_THAT(e.what(), Contains("key '" + c.key + "'"));
    REQUIRE(e.node() != nullptr);
    CHECK(e.node()->line == c.line);
    CHECK(std::string(e.node()->file) == "p.yaml");
  }
  REQUIRE_THROWS_WITH(problem_list(grid, "[]"), Contains("key 'problems'") && Contains("got none"));
  REQUIRE_THROWS_WITH(load_problems(grid, "{kind: list}"),
                      Contains("missing required key 'problems'"));
  REQUIRE_THROWS_WITH(load_problems(grid, "{kind: list, problems: [], count: 3}"),
                      Contains("unknown key 'count'"));
}

// ---- Scenarios beyond a block: coordinates, every, sample ---------------------------------------

namespace {

// A scenario for the open 20x10 map `name`: `rows_per_bucket` rows in each of `buckets` buckets,
// row r going from (r % 20, 0) to (19 - r % 20, 9), in file order.
std::string write_bucket_scenario(const TempDir& dir, const std::string& name, int buckets,
                                  int rows_per_bucket) {
  std::string text = "version 1\n";
  int r = 0;
  for (int b = 0; b < buckets; ++b)
    for (int i = 0; i < rows_per_bucket; ++i, ++r)
      text += std::to_string(b) + "\tm.map\t20\t10\t" + std::to_string(r % 20) + "\t0\t" +
              std::to_string(19 - r % 20) + "\t9\t" + std::to_string(4 * b + 1) + "\n";
  return dir.write(name, text);
}

// The row of each problem: rows differ in (start x, bucket), so the index is recovered from
// start x and the reference cost.
int row_of(const Problem& p, int rows_per_bucket) {
  const int bucket = static_cast<int>(p.reference_cost - 1) / 4;
  for (int i = 0; i < rows_per_bucket; ++i) {
    const int r = bucket * rows_per_bucket + i;
    if (r % 20 == p.start[0]) return r;
  }
  return -1;
}

}  // namespace

TEST_CASE("scenario coordinates: map rows become block centres, finest rows stay", "[scenario]") {
  TempDir dir;
  std::vector<std::string> rows = open_rows(6, 4);
  rows[1][1] = '@';
  const std::string map = dir.write_map("s.map", rows);
  const std::string original = dir.write("map.scen",
                                         "version 1\n"
                                         "0\ts.map\t6\t4\t0\t0\t5\t3\t5.8\n");
  const std::string finest = dir.write("finest.scen",
                                       "version 1\n"
                                       "0\ts.map\t18\t12\t0\t0\t17\t11\t20.5\n"
                                       "0\ts.map\t18\t12\t2\t2\t5\t2\t3\n");
  Grid2D scaled = make_grid(map, "scale: 3");
  const auto by_map = scenario(scaled, original, "coordinates: map");
  CHECK(by_map[0].start == std::vector<int32_t>{1, 1});
  CHECK(by_map[0].goal == std::vector<int32_t>{16, 10});
  CHECK(by_map[0].reference_cost < 0);
  CHECK(scenario(scaled, original)[0].goal == by_map[0].goal);  // map is the default

  const auto by_finest = scenario(scaled, finest, "coordinates: finest");
  REQUIRE(by_finest.size() == 2);
  CHECK(by_finest[0].start == std::vector<int32_t>{0, 0});
  CHECK(by_finest[0].goal == std::vector<int32_t>{17, 11});
  CHECK(by_finest[0].reference_cost == 20.5);  // written for this grid: kept
  CHECK(by_finest[1].goal == std::vector<int32_t>{5, 2});
  // Rows must be for the grid their coordinates are cells of.
  REQUIRE_THROWS_WITH(scenario(scaled, original, "coordinates: finest"),
                      Contains("line 2") && Contains("6x4 grid") && Contains("18x12 finest grid"));
  REQUIRE_THROWS_WITH(scenario(scaled, finest),
                      Contains("line 2") && Contains("18x12 map") && Contains("is 6x4"));
  // (3, 3) of the finest grid is inside the blocked original cell (1, 1).
  const std::string blocked = dir.write("b.scen", "version 1\n0\ts.map\t18\t12\t3\t3\t0\t0\t1\n");
  REQUIRE_THROWS_WITH(scenario(scaled, blocked, "coordinates: finest"),
                      Contains("start (3, 3) is blocked"));
  const std::string off = dir.write("o.scen", "version 1\n0\ts.map\t18\t12\t0\t0\t18\t0\t1\n");
  REQUIRE_THROWS_WITH(scenario(scaled, off, "coordinates: finest"),
                      Contains("goal (18, 0) is outside the 18x12 finest grid"));
  REQUIRE_THROWS_WITH(scenario(scaled, finest, "coordinates: upscaled"),
                      Contains("key 'coordinates'") && Contains("'map' or 'finest'"));
  // Unscaled, both systems are the same grid.
  Grid2D plain = make_grid(map);
  CHECK(scenario(plain, original, "coordinates: finest")[0].reference_cost == 5.8);
}

TEST_CASE("scenario rows by stride: every N from first, count of them", "[scenario]") {
  TempDir dir;
  const std::string map = dir.write_map("m.map", open_rows(20, 10));
  const std::string scen = write_bucket_scenario(dir, "m.scen", 5, 10);  // rows 0..49
  Grid2D grid = make_grid(map);
  auto rows_of = [](const std::vector<Problem>& problems) {
    std::vector<int> out;
    for (const Problem& p : problems) out.push_back(row_of(p, 10));
    return out;
  };
  CHECK(rows_of(scenario(grid, scen, "every: 10")) == std::vector<int>{0, 10, 20, 30, 40});
  CHECK(rows_of(scenario(grid, scen, "every: 7, first: 3")) ==
        std::vector<int>{3, 10, 17, 24, 31, 38, 45});
  CHECK(rows_of(scenario(grid, scen, "every: 7, first: 3, count: 2")) == std::vector<int>{3, 10});
  CHECK(rows_of(scenario(grid, scen, "every: 49")) == std::vector<int>{0, 49});
  CHECK(scenario(grid, scen, "every: 1").size() == 50);
  REQUIRE_THROWS_WITH(scenario(grid, scen, "every: 10, count: 6"),
                      Contains("key 'count'") && Contains("at most 5"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "every: 0"), Contains("key 'every'"));
}

TEST_CASE("a seeded scenario sample spreads over the buckets", "[scenario]") {
  TempDir dir;
  const std::string map = dir.write_map("m.map", open_rows(20, 10));
  // 8 buckets of 12 rows, sorted by bucket as Moving AI files are: a block of the first 16 rows
  // would hold only buckets 0 and 1.
  const std::string scen = write_bucket_scenario(dir, "m.scen", 8, 12);
  Grid2D grid = make_grid(map);
  auto buckets_of = [](const std::vector<Problem>& problems) {
    std::vector<int> count(8, 0);
    for (const Problem& p : problems) ++count[static_cast<size_t>((p.reference_cost - 1) / 4)];
    return count;
  };
  const auto a = scenario(grid, scen, "sample: 16, seed: 5");
  REQUIRE(a.size() == 16);
  CHECK(buckets_of(a) == std::vector<int>(8, 2));
  std::vector<int> rows;
  for (const Problem& p : a) rows.push_back(row_of(p, 12));
  CHECK(std::is_sorted(rows.begin(), rows.end()));  // file order
  CHECK(std::adjacent_find(rows.begin(), rows.end()) == rows.end());
  CHECK(buckets_of(scenario(grid, scen, "count: 16")) == std::vector<int>{12, 4, 0, 0, 0, 0, 0, 0});

  // The same seed gives the same rows; another seed other rows; the default seed is 1.
  auto starts = [](const std::vector<Problem>& problems) {
    std::vector<std::vector<int32_t>> out;
    for (const Problem& p : problems) out.push_back(p.start);
    return out;
  };
  CHECK(starts(scenario(grid, scen, "sample: 16, seed: 5")) == starts(a));
  CHECK(starts(scenario(grid, scen, "sample: 16, seed: 6")) != starts(a));
  CHECK(starts(scenario(grid, scen, "sample: 16")) ==
        starts(scenario(grid, scen, "sample: 16, seed: 1")));

  // Fewer than one per bucket: no bucket twice. More than the buckets: the shares differ by at
  // most one. A sample from `first` on.
  const auto few = buckets_of(scenario(grid, scen, "sample: 5, seed: 2"));
  CHECK(*std::max_element(few.begin(), few.end()) == 1);
  const auto some = buckets_of(scenario(grid, scen, "sample: 20, seed: 2"));
  CHECK(*std::max_element(some.begin(), some.end()) - *std::min_element(some.begin(), some.end()) <=
        1);
  const auto late = buckets_of(scenario(grid, scen, "sample: 12, first: 48"));
  CHECK(late == std::vector<int>{0, 0, 0, 0, 3, 3, 3, 3});
  CHECK(scenario(grid, scen, "sample: 96").size() == 96);

  REQUIRE_THROWS_WITH(scenario(grid, scen, "sample: 97"),
                      Contains("key 'sample'") && Contains("96 problems"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "sample: 4, count: 4"),
                      Contains("key 'sample'") && Contains("drop 'count'"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "sample: 4, every: 2"),
                      Contains("key 'sample'") && Contains("mutually exclusive"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "seed: 4"),
                      Contains("key 'seed'") && Contains("only chooses a 'sample'"));
  REQUIRE_THROWS_WITH(scenario(grid, scen, "sample: 0"), Contains("key 'sample'"));
}

// ---- No file is trusted ------------------------------------------------------------------------

TEST_CASE("a device, a FIFO or a directory as map or scenario is refused at once", "[files]") {
  TempDir dir;
  const std::string map = dir.write_map("m.map", open_rows(6, 4));
  const std::string fifo = mra::test::make_fifo(dir.file("pipe"));
  for (const std::string& path : {std::string("/dev/zero"), fifo, dir.file("")}) {
    INFO(path);
    const std::string as_map = mra::test::error_within(
        5, [&] { make_grid(path); }, fifo);
    CHECK_THAT(as_map, Contains("key 'map'") && Contains("is not a regular file"));
    Grid2D grid = make_grid(map);
    const std::string as_scenario = mra::test::error_within(
        5, [&] { scenario(grid, path); }, fifo);
    CHECK_THAT(as_scenario, Contains("key 'file'") && Contains("is not a regular file"));
  }
}

TEST_CASE("a map file larger than the memory budget is not read", "[files]") {
  TempDir dir;
  const std::string map = dir.write_map("m.map", open_rows(100, 100));
  mra::test::TestHost host(4096);
  const YamlConfig config("map: " + map);
  mra::test::reset_largest_allocation();
  const mra::sdk::Error e = sdk_error([&] { Grid2D grid(config, host); });
  CHECK_THAT(e.what(), Contains("key 'map'") && Contains("over the limit"));
  CHECK(mra::test::largest_allocation() < 4096);
}

TEST_CASE("file bytes quoted in messages are escaped and cut short", "[files]") {
  TempDir dir;
  const std::string escape = "type \x1b[2J\x1b]0;owned\x07\xff";
  const std::string e1 = sdk_error([&] {
                           make_grid(dir.write("e.map", escape + "\nheight 1\nwidth 1\nmap\n.\n"));
                         }).what();
  CHECK_THAT(e1, Contains("got 'type \\x1b[2J\\x1b]0;owned\\x07\\xff'"));
  CHECK(e1.find('\x1b') == std::string::npos);
  CHECK(e1.find('\x07') == std::string::npos);
  // A line of a megabyte is quoted by its first 64 bytes.
  const std::string huge(1 << 20, 'y');
  const std::string e2 = sdk_error([&] {
                           make_grid(dir.write("h.map", "type octile\nheight " + huge + "\n"));
                         }).what();
  CHECK_THAT(e2,
             Contains("height must be a positive integer, got '" + std::string(64, 'y') + "'..."));
  CHECK(e2.size() < 400);
  // Scenario fields too, and a backslash stays readable.
  Grid2D grid = make_grid(dir.write_map("m.map", open_rows(6, 4)));
  const std::string e3 = sdk_error([&] {
                           scenario(grid, dir.write("s.scen",
                                                    "version 1\n0\tm\t6\t4\t\x1b[0m\\"
                                                    "\t0\t5\t3\t5.8\n"));
                         }).what();
  CHECK_THAT(e3, Contains("'start_x' is not an integer: '\\x1b[0m\\\\'"));
  CHECK(e3.find('\x1b') == std::string::npos);
}

TEST_CASE("a bad map header allocates nothing before its first row is rejected", "[memory]") {
  TempDir dir;
  // The header promises almost 2^32 cells, 512 MiB as bits; the one row is wrong at once.
  const std::string map = dir.write("big.map", "type octile\nheight 65535\nwidth 65536\nmap\n@\n");
  mra::test::reset_largest_allocation();
  REQUIRE_THROWS_WITH(make_grid(map), Contains("line 5: row 1 has 1 characters, expected 65536"));
  CHECK(mra::test::largest_allocation() < (1u << 20));
  // Within a budget the header is refused before any row.
  mra::test::TestHost host(64 << 20);
  const mra::sdk::Error e = sdk_error([&] { make_grid(map, "", host); });
  CHECK(e.status() == MRA_ERROR_OUT_OF_MEMORY);
  CHECK_THAT(e.what(), Contains("key 'map'") && Contains("65536x65535 map would need 512.0 MiB"));
}

TEST_CASE("upscaling past the memory budget is refused naming the key and the size", "[memory]") {
  TempDir dir;
  const std::string map = dir.write_map("m.map", open_rows(8, 8));
  mra::test::TestHost host(256 << 20);
  const YamlConfig config("map: " + map + "\nsize: [1073741824, 1073741824]\n", "", "x.yaml");
  mra::test::reset_largest_allocation();
  const mra::sdk::Error e = sdk_error([&] { Grid2D grid(config, host); });
  CHECK(e.status() == MRA_ERROR_OUT_OF_MEMORY);
  // 2^30 columns of 4 bytes and 2^30 rows of 12 (table and build index): 16 GiB.
  CHECK_THAT(e.what(), Contains("key 'size'") && Contains("1073741824x1073741824 finest grid") &&
                           Contains("would need 16.0 GiB") &&
                           Contains("memory budget of 256.0 MiB"));
  REQUIRE(e.node() != nullptr);
  CHECK(e.node()->line == 2);
  CHECK(mra::test::largest_allocation() < (1u << 20));  // refused before allocating

  // scale and the coarse levels count too; within the budget the same map builds.
  const mra::sdk::Error scaled = sdk_error([&] { make_grid(map, "scale: 10000000", host); });
  CHECK_THAT(scaled.what(), Contains("key 'scale'") && Contains("80000000x80000000 finest grid"));
  const mra::sdk::Error levels =
      sdk_error([&] { make_grid(map, "size: [150000, 150000], resolutions: [1, 3]", host); });
  CHECK_THAT(levels.what(), Contains("key 'size'") && Contains("coarse levels 298.0 MiB"));
  Grid2D fits = make_grid(map, "size: [80000, 80000]", host);
  CHECK(fits.width() == 80000);
  CHECK(fits.map_memory_bytes() < (2u << 20));
}

TEST_CASE("component labels are checked against the budget before they are made", "[memory]") {
  TempDir dir;
  const std::string map = dir.write_map("m.map", open_rows(512, 512));
  mra::test::TestHost host(512 << 10);  // the map and its tables fit; 1 MiB of labels do not
  Grid2D grid = make_grid(map, "", host);
  const mra::sdk::Error e = sdk_error([&] { random_problems(grid, "count: 2"); });
  CHECK(e.status() == MRA_ERROR_OUT_OF_MEMORY);
  CHECK_THAT(e.what(), Contains("labelling the connected components of the 512x512 map") &&
                           Contains("would need 1.0 MiB"));
  CHECK(grid.component_memory_bytes() == 0);
  CHECK_THAT(sdk_error([&] { random_problems(grid, "count: 2, connected: true"); }).what(),
             Contains("key 'connected'"));
  CHECK(random_problems(grid, "count: 2, connected: false").size() == 2);
  CHECK_THAT(sdk_error([&] { random_problems(grid, "count: 100000, connected: false"); }).what(),
             Contains("key 'count'") && Contains("100000 problems"));
}

TEST_CASE("long problem loads stop when the host asks", "[host]") {
  TempDir dir;
  mra::test::TestHost host;
  Grid2D grid = make_grid(dir.write_map("m.map", open_rows(30, 30)), "", host);
  CHECK(random_problems(grid, "count: 50").size() == 50);
  CHECK(host.stop_polls() >= 50);
  host.request_stop(true);
  const mra::sdk::Error e = sdk_error([&] { random_problems(grid, "count: 50"); });
  CHECK(e.status() == MRA_ERROR_CANCELLED);
}

// ---- The plugin through the C ABI --------------------------------------------------------------

#ifdef MRA_GRID2D_PLUGIN_PATH
TEST_CASE("the grid2d plugin works through the C ABI", "[plugin]") {
  const mra::test::PluginLibrary library(MRA_GRID2D_PLUGIN_PATH);
  const mra_plugin_entry& entry = mra::test::require_domain_entry(library, "grid2d");
  const mra_domain_factory& factory = mra::test::require_domain_factory(entry);

  TempDir dir;
  dir.write_map("p.map", open_rows(9, 9));
  const std::string base = dir.file("");
  mra::test::check_create_refuses_misspelt_key(factory, "p.map", base);
  // A NULL host is accepted: no budget, no log, never a stop.
  mra_domain* domain = mra::test::require_create(factory, nullptr, "p.map", "[1, 3]", base);
  const mra_domain_info info = mra::test::require_info(domain);
  CHECK(info.state_words == 2);
  CHECK(info.resolution_count == 2);
  CHECK(std::string(info.resolution_names[1]) == "3");
  CHECK(info.heuristic_count == 1);
  CHECK(std::string(info.heuristic_names[0]) == "octile");

  // Problems belong to the domain: set_problem takes an index into the list it loaded.
  const YamlConfig problems(
      "{kind: list, problems: [{start: [1, 1], goal: [7, 7], reference_cost: 8.5}, "
      "{start: [1, 1], goal: [4, 4]}]}");
  uint32_t count = 0;
  REQUIRE(mra::test::load_problems(domain, problems, count) == MRA_OK);
  REQUIRE(count == 2);
  mra::test::AbiProblem p;
  REQUIRE(mra::test::get_problem(domain, 0, 2, p) == MRA_OK);
  CHECK(p.start == std::vector<int32_t>{1, 1});
  CHECK(p.goal_text == "(7, 7)");
  CHECK(p.reference_cost == 8.5);
  REQUIRE(domain->set_problem(domain, 0) == MRA_OK);
  const int32_t start[2] = {1, 1}, goal[2] = {7, 7};
  Batch batch;
  REQUIRE(domain->expand(domain, start, 1, &batch.reset()) == MRA_OK);
  CHECK(batch.raw.count == 3);
  CHECK(batch.heuristics[0] ==
        Approx(Grid2D::octile_distance(batch.states[0], batch.states[1], 7, 7)));
  Batch tiny(2);
  CHECK(domain->expand(domain, start, 1, &tiny.reset()) == MRA_ERROR_BUFFER_TOO_SMALL);
  CHECK_THAT(mra::test::last_error(domain), Contains("batch is full"));
  double h[2];
  uint32_t masks[2], flags[2];
  const int32_t two[4] = {1, 1, 7, 7};
  REQUIRE(domain->evaluate(domain, two, 2, h, masks, flags) == MRA_OK);
  CHECK(flags[0] == 0u);
  CHECK(flags[1] == MRA_STATE_FLAG_GOAL);
  CHECK(h[1] == 0.0);
  REQUIRE(domain->set_problem(domain, 1) == MRA_OK);
  REQUIRE(domain->evaluate(domain, goal, 1, h, masks, flags) == MRA_OK);
  CHECK(flags[0] == 0u);  // (7, 7) is no longer the goal

  // A bad item names itself and its node; the list before stays loaded.
  mra::test::check_bad_list_names_its_node(domain, "[1, 1]", "[9, 0]",
                                           "goal (9, 0) is outside the 9x9 grid");
  CHECK(domain->set_problem(domain, 1) == MRA_OK);
  mra::test::check_random_problems(domain, base, 2);
  mra::test::check_text_and_extensions(domain, start, "(1, 1)");
  domain->destroy(domain);
}

TEST_CASE("the grid2d plugin refuses past the host's memory budget", "[plugin]") {
  const mra::test::PluginLibrary library(MRA_GRID2D_PLUGIN_PATH);
  const mra_domain_factory& factory =
      mra::test::require_domain_factory(mra::test::require_domain_entry(library, "grid2d"));
  TempDir dir;
  dir.write_map("p.map", open_rows(8, 8));
  mra::test::TestHost host(1 << 20);
  const YamlConfig config("map: p.map\nsize: [1073741824, 1073741824]\n", dir.file(""));
  const mra_config view = config.view();
  mra_domain* domain = nullptr;
  mra::test::ErrorText error;
  CHECK(mra::test::create_domain(factory, host.raw(), &view, &domain, &error.raw) ==
        MRA_ERROR_OUT_OF_MEMORY);
  CHECK(domain == nullptr);
  CHECK_THAT(error.message(), Contains("key 'size'") && Contains("16.0 GiB"));
  REQUIRE(error.raw.node != nullptr);
  CHECK(error.raw.node->line == 2);
}
#endif
