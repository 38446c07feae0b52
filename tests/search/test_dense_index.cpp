// The dense-index state table (mra.dense_index/1): the table itself, the engine giving the same
// searches with it as with the hash table (grid2d compiled in and through its plugin), and
// domains whose box does not hold their states.
#include <grid2d.hpp>
#include <mra/search/dense_table.hpp>
#include <support/domain_config.hpp>
#include <support/search.hpp>

#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <vector>

using mra::grid2d::Grid2D;
using mra::search::DenseTable;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using mra::test::random_problems;
using mra::test::require_same_search;
using mra::test::round_robin;

namespace {

std::string config_map(const std::string& name) {
  return std::string(MRA_CONFIGS_DIR) + "/maps/" + name;
}
Grid2D quickstart_grid() {
  return mra::test::make_domain<Grid2D>(config_map("quickstart.map"), "resolutions: [1, 7, 21]");
}

std::vector<std::pair<std::string, PlannerSpec>> planners() {
  return {{"A*", PlannerSpec::weighted_a(0, 1.0)},
          {"WA-High", PlannerSpec::weighted_a(0, 3.0)},
          {"WA-Low", PlannerSpec::weighted_a(2, 3.0)},
          {"WA-MR", PlannerSpec::weighted_a_mr({0, 1, 2}, 3.0)},
          {"MRA*", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0)}};
}

// Grid2D with a dense-index box of its own choosing: the grid's box cut by `cut` cells on the
// right (a lying domain when cut > 0), or an absurdly large one.
class BoxedGrid {
 public:
  BoxedGrid(const Grid2D& grid, uint32_t cut, bool huge) : grid_(grid), cut_(cut), huge_(huge) {}
  uint32_t state_words() const { return grid_.state_words(); }
  uint32_t max_successors() const { return grid_.max_successors(); }
  void expand(const int32_t* s, uint32_t r, mra_successor_batch& out) const {
    grid_.expand(s, r, out);
  }
  void evaluate(const int32_t* s, double* h, uint32_t* mask, uint32_t* flags) const {
    grid_.evaluate(s, h, mask, flags);
  }
  bool dense_box(int32_t* lower, uint32_t* extent) const {
    grid_.dense_box(lower, extent);
    extent[0] -= cut_;
    if (huge_) extent[0] = extent[1] = 0x80000000u;
    return true;
  }

 private:
  const Grid2D& grid_;
  uint32_t cut_;
  bool huge_;
};

}  // namespace

TEST_CASE("The dense table numbers every state of its box once and refuses the others") {
  DenseTable table;
  const int32_t lower[2] = {-3, 5};
  const uint32_t extent[2] = {10, 7};
  REQUIRE(table.set_box(2, lower, extent));
  std::set<uint32_t> ids;
  for (int pass = 0; pass < 2; ++pass) {
    for (int32_t y = 5; y < 12; ++y)
      for (int32_t x = -3; x < 7; ++x) {
        const int32_t s[2] = {x, y};
        bool inserted = false;
        const uint32_t id = table.find_or_insert(s, inserted);
        REQUIRE(inserted == (pass == 0));
        REQUIRE(id < 70);
        REQUIRE(table.words(id)[0] == x);
        REQUIRE(table.words(id)[1] == y);
        if (pass == 0) REQUIRE(ids.insert(id).second);
      }
  }
  REQUIRE(table.size() == 70);
  for (auto [x, y] : std::vector<std::pair<int32_t, int32_t>>{
           {-4, 5}, {7, 5}, {0, 4}, {0, 12}, {INT32_MIN, 6}, {INT32_MAX, 6}}) {
    const int32_t s[2] = {x, y};
    bool inserted = true;
    REQUIRE(table.find_or_insert(s, inserted) == DenseTable::kOutside);
  }
  REQUIRE(table.size() == 70);

  // Releasing forgets every state and returns their memory; the directory stays.
  const size_t full = table.memory_bytes();
  table.release();
  REQUIRE(table.size() == 0);
  REQUIRE(table.memory_bytes() < full);
  const int32_t s[2] = {0, 6};
  bool inserted = false;
  REQUIRE(table.find_or_insert(s, inserted) == 0);
  REQUIRE(inserted);
}

TEST_CASE("The dense table's memory follows the tiles a search touches, not the box") {
  DenseTable table;
  const int32_t lower[3] = {0, 0, 0};
  const uint32_t extent[3] = {1000, 1000, 400};  // 4e8 states: the city scene's voxels
  REQUIRE(table.set_box(3, lower, extent));
  const size_t directory = table.memory_bytes();
  REQUIRE(directory == size_t(250) * 250 * 100 * sizeof(uint32_t));  // 4x4x4 tiles
  bool inserted;
  for (int32_t z = 0; z < 4; ++z)
    for (int32_t y = 0; y < 4; ++y)
      for (int32_t x = 0; x < 4; ++x) {
        const int32_t s[3] = {500 + x, 300 + y, 100 + z};
        table.find_or_insert(s, inserted);
      }
  // One tile of 64 slots, the states' words and the block's tile, each in one page (the tables
  // are page-granular mappings).
  REQUIRE(table.memory_bytes() - directory <= 3 * 4096);

  const uint32_t too_many[2] = {0x80000000u, 0x80000000u};
  REQUIRE_FALSE(table.set_box(2, lower, too_many));
  REQUIRE_FALSE(table.has_box());
  const uint32_t empty[2] = {5, 0};
  REQUIRE_FALSE(table.set_box(2, lower, empty));
}

TEST_CASE("The engine's searches are the same with the dense index and with the hash table") {
  Grid2D grid = quickstart_grid();
  for (const auto& problem : random_problems(grid, 4, 11, "finest")) {
    grid.set_problem(problem);
    for (const auto& [name, spec] : planners()) {
      INFO(name);
      MultiResolutionSearch<Grid2D> dense(grid), hash(grid);
      hash.set_use_dense_index(false);
      auto s1 = spec.anchored ? round_robin() : nullptr;
      auto s2 = spec.anchored ? round_robin() : nullptr;
      SearchResult a = dense.solve(spec, problem.start.data(), s1.get());
      SearchResult b = hash.solve(spec, problem.start.data(), s2.get());
      REQUIRE(dense.used_dense_index());
      REQUIRE_FALSE(hash.used_dense_index());
      require_same_search(a, b);
      if (a.status == SearchStatus::kSolved) mra::test::require_valid_path(grid, problem, spec, a);
    }
  }
}

TEST_CASE("The grid2d plugin offers its box through the ABI and the engine uses it") {
  mra::loader::Plugin plugin = mra::loader::Plugin::load(MRA_GRID2D_PLUGIN);
  mra::test::YamlConfig config("{map: \"" + config_map("quickstart.map") +
                               "\", resolutions: [1, 7, 21]}");
  mra::loader::AbiDomain domain(plugin, config.tree(), mra::test::host_services());
  mra::test::YamlConfig problems("{kind: random, count: 3, seed: 5, lattice: finest}");
  const uint32_t count = domain.load_problems(problems.tree());
  REQUIRE(count == 3);
  Grid2D native = quickstart_grid();
  int32_t lower[2];
  uint32_t extent[2];
  REQUIRE(domain.dense_box(lower, extent));
  REQUIRE(lower[0] == 0);
  REQUIRE(lower[1] == 0);
  REQUIRE(extent[0] == uint32_t(native.width()));
  REQUIRE(extent[1] == uint32_t(native.height()));
  MultiResolutionSearch<mra::loader::AbiDomain> dense(domain), hash(domain);
  hash.set_use_dense_index(false);
  for (uint32_t i = 0; i < count; ++i) {
    domain.set_problem(i);
    const auto problem = domain.problem(i);
    for (const auto& [name, spec] : planners()) {
      INFO(name);
      auto s1 = spec.anchored ? round_robin() : nullptr;
      auto s2 = spec.anchored ? round_robin() : nullptr;
      SearchResult a = dense.solve(spec, problem.start.data(), s1.get());
      SearchResult b = hash.solve(spec, problem.start.data(), s2.get());
      REQUIRE(dense.used_dense_index());
      require_same_search(a, b);
    }
  }
}

TEST_CASE("A domain whose box does not hold its states ends the search as an error") {
  Grid2D grid = quickstart_grid();
  // A start in the left half and a goal in the right half: A* must cross the cut.
  mra::sdk::Problem crossing;
  for (const auto& p : random_problems(grid, 40, 3, "finest"))
    if (p.start[0] < grid.width() / 2 && p.goal[0] >= grid.width() / 2) {
      crossing = p;
      break;
    }
  REQUIRE_FALSE(crossing.start.empty());
  grid.set_problem(crossing);
  BoxedGrid lying(grid, uint32_t(grid.width()) / 2, false);
  MultiResolutionSearch<BoxedGrid> engine(lying);
  // Single-queue searches ignore the scheduler; a real one keeps GCC from warning about a null one.
  auto unused = round_robin();
  SearchResult r =
      engine.solve(PlannerSpec::weighted_a(0, 1.0), crossing.start.data(), unused.get());
  REQUIRE(engine.used_dense_index());
  REQUIRE(r.status == SearchStatus::kError);
  REQUIRE_THAT(r.error, Catch::Contains("outside the box it declared"));

  // A box too large for the table: the hash table serves, and the search is the usual one.
  BoxedGrid huge(grid, 0, true);
  MultiResolutionSearch<BoxedGrid> fallback(huge);
  SearchResult f =
      fallback.solve(PlannerSpec::weighted_a(0, 1.0), crossing.start.data(), unused.get());
  REQUIRE_FALSE(fallback.used_dense_index());
  MultiResolutionSearch<Grid2D> reference(grid);
  require_same_search(
      f, reference.solve(PlannerSpec::weighted_a(0, 1.0), crossing.start.data(), nullptr));
  REQUIRE(f.status == SearchStatus::kSolved);
}

TEST_CASE("A plugin whose box does not hold its states ends the trial as an error") {
  // The loader's C fixture: a line of 64 cells, offering a box of `dense_box` cells.
  mra::loader::Plugin plugin = mra::loader::Plugin::load(MRA_LINE_DOMAIN_PLUGIN);
  mra::test::YamlConfig problems("{start: [5], goal: [50]}");
  auto solve = [&](const std::string& config, bool use_dense) {
    mra::test::YamlConfig domain_config(config);
    mra::loader::AbiDomain domain(plugin, domain_config.tree(), mra::test::host_services());
    REQUIRE(domain.load_problems(problems.tree()) == 1);
    domain.set_problem(0);
    MultiResolutionSearch<mra::loader::AbiDomain> engine(domain);
    engine.set_use_dense_index(use_dense);
    auto unused = round_robin();
    SearchResult r =
        engine.solve(PlannerSpec::weighted_a(0, 1.0), domain.problem(0).start.data(), unused.get());
    REQUIRE(engine.used_dense_index() ==
            (use_dense && config.find("dense_box") != std::string::npos));
    return r;
  };
  const SearchResult hash = solve("{length: 64}", true);
  REQUIRE(hash.status == SearchStatus::kSolved);
  REQUIRE(hash.cost == 45.0);
  require_same_search(solve("{length: 64, dense_box: 64}", true), hash);
  // A box of 20 cells: the search reaches x = 20 and stops there, as an error.
  const SearchResult lying = solve("{length: 64, dense_box: 20}", true);
  REQUIRE(lying.status == SearchStatus::kError);
  REQUIRE_THAT(lying.error, Catch::Contains("[20]") && Catch::Contains("outside the box"));
  // Told not to use the index, the engine never asks for the box.
  require_same_search(solve("{length: 64, dense_box: 20}", false), hash);
}
