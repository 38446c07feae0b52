// The engine on real searches: grid2d compiled in, the round-robin plugin loaded for real.
#include <grid2d.hpp>
#include <support/domain_config.hpp>
#include <support/maps.hpp>
#include <support/search.hpp>
#include <support/shared_data.hpp>
#include <support/temp_dir.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using mra::grid2d::Grid2D;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using mra::test::random_problems;
using mra::test::round_robin;
using mra::test::solve_checked;
using mra::test::Weights;

namespace {

// `resolutions` is a YAML list ("[1, 7, 21]").
Grid2D make_grid(const std::string& map, const std::string& resolutions) {
  return mra::test::make_domain<Grid2D>(map, "resolutions: " + resolutions);
}

std::string sc1(const std::string& name) {
  return mra::test::shared_data_file("movingai/sc1", name);
}
std::string config_map(const std::string& name) {
  return std::string(MRA_CONFIGS_DIR) + "/maps/" + name;
}

std::unique_ptr<mra::loader::AbiScheduler> passing_round_robin() {
  static mra::loader::Plugin plugin = mra::loader::Plugin::load(MRA_PASSING_ROUND_ROBIN_PLUGIN);
  static const mra::loader::ConfigTree empty;
  return std::make_unique<mra::loader::AbiScheduler>(plugin, empty, mra::test::host_services(), 1);
}

mra_queue_stats queue_stats(uint64_t size, double min_key, double anchor_bound) {
  mra_queue_stats s{};
  s.struct_size = sizeof(mra_queue_stats);
  s.size = size;
  s.min_key = min_key;
  s.anchor_bound = anchor_bound;
  return s;
}

}  // namespace

TEST_CASE("A* reproduces the Moving AI optimal lengths on sc1 scenarios") {
  const std::vector<std::string> maps = {"IceFloes.map", "FireWalker.map", "Aftershock.map",
                                         "Brushfire.map"};
  if (!fs::exists(sc1(maps[0]))) {
    WARN("shared benchmark data not found; skipping");
    return;
  }
  int checked = 0;
  for (const std::string& name : maps) {
    Grid2D grid = make_grid(sc1(name), "[1]");
    // Every bucket, short to long: a seeded sample spread over the buckets of the file.
    auto some = mra::test::scenario(grid, sc1(name) + ".scen", "sample: 55, seed: 2");
    REQUIRE(some.size() == 55);
    double longest = 0;
    for (size_t i = 0; i < some.size(); ++i) {
      const auto& p = some[i];
      SearchResult r = solve_checked(grid, p, PlannerSpec::weighted_a(0, 1.0));
      INFO(name << " problem " << i);
      longest = std::max(longest, p.reference_cost);
      REQUIRE(r.status == SearchStatus::kSolved);
      REQUIRE(p.reference_cost >= 0);
      REQUIRE(std::fabs(r.cost - p.reference_cost) <= 1e-5 * std::max(1.0, p.reference_cost));
      ++checked;
    }
    // The sample reaches the long end of the file, not only its first buckets.
    double file_longest = 0;
    for (const auto& p : mra::test::scenario(grid, sc1(name) + ".scen"))
      file_longest = std::max(file_longest, p.reference_cost);
    INFO(name << ": longest sampled " << longest << " of " << file_longest);
    REQUIRE(longest >= 0.8 * file_longest);
  }
  REQUIRE(checked >= 200);
}

TEST_CASE("MRA* cost stays within w2 of the optimum for many weights and resolution sets") {
  const std::vector<Weights> weights = {{2, 1.5}, {3, 3}, {10, 2}, {50, 5}};
  const std::vector<std::string> resolution_sets = {"[1, 3, 9]", "[1, 7, 21]", "[1, 5]"};
  std::vector<std::string> maps = {config_map("quickstart.map")};
  if (fs::exists(sc1("Aftershock.map"))) maps.push_back(sc1("Aftershock.map"));
  int compared = 0;
  for (const std::string& map : maps) {
    for (const std::string& resolutions : resolution_sets) {
      Grid2D grid = make_grid(map, resolutions);
      auto problems = random_problems(grid, 4, 11, compared % 2 ? "finest" : "coarsest");
      std::vector<uint32_t> all;
      for (uint32_t r = 0; r < grid.resolution_names().size(); ++r) all.push_back(r);
      for (size_t i = 0; i < problems.size(); ++i)
        compared += mra::test::check_mra_bounds(grid, problems[i], i, all, weights,
                                                map + " resolutions " + resolutions);
    }
  }
  REQUIRE(compared >= 90);
}

TEST_CASE("MRA* with w1 = w2 = 1 is optimal") {
  Grid2D grid = make_grid(config_map("quickstart.map"), "[1, 7, 21]");
  auto problems = random_problems(grid, 3, 3, "finest");
  for (const auto& p : problems) {
    SearchResult optimal = solve_checked(grid, p, PlannerSpec::weighted_a(0, 1.0));
    auto rr = round_robin();
    SearchResult mra = solve_checked(grid, p, PlannerSpec::mra({0, 1, 2}, 1.0, 1.0), rr.get());
    REQUIRE(mra.status == SearchStatus::kSolved);
    REQUIRE(mra.cost == Approx(optimal.cost).epsilon(1e-12));
  }
}

TEST_CASE("MRA* crosses a passage too narrow for coarse cells, where WA-Low fails") {
  Grid2D grid = make_grid(config_map("narrow_passage.map"), "[1, 7, 21]");
  auto problems = random_problems(grid, 20, 5, "coarsest");
  int crossing = 0;
  for (const auto& p : problems) {
    bool crosses = (p.start[0] < 128) != (p.goal[0] < 128);
    auto rr = round_robin();
    SearchResult mra = solve_checked(grid, p, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), rr.get());
    REQUIRE(mra.status == SearchStatus::kSolved);
    SearchResult low = solve_checked(grid, p, PlannerSpec::weighted_a(2, 3.0));
    if (crosses) {
      ++crossing;
      REQUIRE(low.status == SearchStatus::kNoPath);
      // The expansions that found the way through came from the finest queues.
      REQUIRE(mra.expansions[0] + mra.expansions[1] > 0);
    } else {
      REQUIRE(low.status == SearchStatus::kSolved);
    }
  }
  REQUIRE(crossing >= 3);
}

TEST_CASE("A search with a fixed seed repeats exactly") {
  Grid2D grid = make_grid(config_map("quickstart.map"), "[1, 7, 21]");
  auto problems = random_problems(grid, 8, 21, "coarsest");
  for (const auto& p : problems) {
    auto a_sched = round_robin();
    auto b_sched = round_robin();
    SearchResult a = solve_checked(grid, p, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), a_sched.get());
    SearchResult b = solve_checked(grid, p, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), b_sched.get());
    REQUIRE(a.status == b.status);
    REQUIRE(a.cost == b.cost);
    REQUIRE(a.expansions == b.expansions);
    REQUIRE(a.generated == b.generated);
    REQUIRE(a.path == b.path);
  }
}

TEST_CASE("A reused engine gives the same results as a fresh one") {
  Grid2D grid = make_grid(config_map("quickstart.map"), "[1, 7, 21]");
  auto problems = random_problems(grid, 6, 4, "finest");
  MultiResolutionSearch<Grid2D> reused(grid);
  for (const auto& p : problems) {
    grid.set_problem(p);
    auto s1 = round_robin();
    SearchResult first =
        reused.solve(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), p.start.data(), s1.get());
    auto s2 = round_robin();
    SearchResult fresh = solve_checked(grid, p, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), s2.get());
    REQUIRE(first.cost == fresh.cost);
    REQUIRE(first.expansions == fresh.expansions);
  }
}

TEST_CASE("Each MRA* queue expands a state at most once (Theorem 1)") {
  Grid2D grid = make_grid(config_map("quickstart.map"), "[1, 7, 21]");
  auto problems = random_problems(grid, 3, 9, "coarsest");
  for (const auto& p : problems) {
    grid.set_problem(p);
    MultiResolutionSearch<Grid2D> engine(grid);
    std::vector<std::pair<uint32_t, uint32_t>> log;
    mra::search::SearchObserver observer;
    observer.user = &log;
    observer.on_expand = [](void* user, uint32_t id, const int32_t*, uint32_t queue, double) {
      static_cast<std::vector<std::pair<uint32_t, uint32_t>>*>(user)->push_back({id, queue});
    };
    auto rr = round_robin();
    SearchResult r =
        engine.solve(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), p.start.data(), rr.get(), {}, observer);
    REQUIRE(r.status == SearchStatus::kSolved);
    std::set<std::pair<uint32_t, uint32_t>> seen;
    REQUIRE(log.size() == r.total_expansions);
    for (const auto& expansion : log) REQUIRE(seen.insert(expansion).second);
  }
}

TEST_CASE("Unreachable goals end in no_path and expansion limits in expansion_limit") {
  Grid2D grid = make_grid(config_map("narrow_passage.map"), "[1, 7, 21]");
  auto problems = random_problems(grid, 1, 1, "finest");
  const auto& p = problems[0];
  grid.set_problem(p);
  MultiResolutionSearch<Grid2D> engine(grid);
  mra::search::SearchLimits tight;
  tight.max_expansions = 10;
  SearchResult limited =
      engine.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr, tight);
  REQUIRE(limited.status == SearchStatus::kExpansionLimit);
  REQUIRE(limited.total_expansions == 10);
  // Two rooms with a full wall between them: every queue runs dry.
  mra::test::TempDir dir("mra_test_engine_");
  const std::vector<std::string> rows(9, std::string(10, '.') + '@' + std::string(9, '.'));
  Grid2D rooms = make_grid(dir.write("two_rooms.map", mra::test::octile_map(rows)), "[1, 3]");
  const mra::sdk::Problem apart = mra::test::problem_of({1, 4}, {16, 4});
  auto rr = round_robin();
  SearchResult none = solve_checked(rooms, apart, PlannerSpec::mra({0, 1}, 3.0, 3.0), rr.get());
  REQUIRE(none.status == SearchStatus::kNoPath);
  REQUIRE(none.generated == 90);  // every cell of the start's room, and nothing else
}

TEST_CASE("An external stop ends the search as stopped within 16 iterations of the request") {
  Grid2D grid = make_grid(config_map("quickstart.map"), "[1, 7, 21]");
  auto problems = random_problems(grid, 1, 21, "finest");
  const auto& p = problems[0];
  grid.set_problem(p);
  MultiResolutionSearch<Grid2D> engine(grid);
  SearchResult full = engine.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr);
  REQUIRE(full.status == SearchStatus::kSolved);
  REQUIRE(full.total_expansions > 100);
  // The stop turns true at its 3rd poll: the polls come at iterations 0, 16 and 32.
  int polls = 0;
  mra::search::SearchLimits limits;
  limits.should_stop = [&polls] { return ++polls >= 3; };
  SearchResult stopped =
      engine.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr, limits);
  REQUIRE(stopped.status == SearchStatus::kStopped);
  REQUIRE(std::string(mra::search::to_string(stopped.status)) == "stopped");
  REQUIRE(polls == 3);
  REQUIRE(stopped.total_expansions == 32);
  // MRA* polls the same way; a stop that never fires changes nothing.
  limits.should_stop = [] { return false; };
  auto rr1 = round_robin(), rr2 = round_robin();
  SearchResult a = engine.solve(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), p.start.data(), rr1.get());
  SearchResult b =
      engine.solve(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), p.start.data(), rr2.get(), limits);
  REQUIRE(a.status == SearchStatus::kSolved);
  REQUIRE(b.status == SearchStatus::kSolved);
  REQUIRE(a.expansions == b.expansions);
  limits.should_stop = [] { return true; };
  auto rr3 = round_robin();
  SearchResult c =
      engine.solve(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), p.start.data(), rr3.get(), limits);
  REQUIRE(c.status == SearchStatus::kStopped);
  REQUIRE(c.total_expansions == 0);
}

TEST_CASE("passing_round_robin picks only queues that pass the w2 test, in turn") {
  auto sched = passing_round_robin();
  sched->reset(mra::test::SearchInfoFor(4));
  // Queue 0 is empty, queue 2 fails (min_key > anchor_bound): 1 and 3 take turns.
  const std::vector<mra_queue_stats> stats = {queue_stats(0, 1.0, 10.0), queue_stats(5, 9.0, 10.0),
                                              queue_stats(5, 11.0, 10.0),
                                              queue_stats(5, 10.0, 10.0)};
  std::vector<uint32_t> picks;
  for (int i = 0; i < 4; ++i) picks.push_back(sched->choose(stats.data(), 4));
  REQUIRE(picks == std::vector<uint32_t>{1, 3, 1, 3});
  // None passes: a non-empty queue is named (the engine then expands the anchor).
  const std::vector<mra_queue_stats> failing = {queue_stats(0, 1.0, 1.0), queue_stats(3, 5.0, 1.0)};
  REQUIRE(sched->choose(failing.data(), 2) == 1);
}

TEST_CASE("MRA* with passing_round_robin keeps cost <= w2 x A* and expands the anchor less") {
  const std::vector<Weights> weights = {{3, 3}, {10, 2}, {2, 1.5}};
  std::vector<std::string> maps = {config_map("quickstart.map"), config_map("narrow_passage.map")};
  if (fs::exists(sc1("Aftershock.map"))) maps.push_back(sc1("Aftershock.map"));
  int compared = 0;
  uint64_t anchor_rr = 0, anchor_passing = 0;
  for (const std::string& map : maps) {
    Grid2D grid = make_grid(map, "[1, 7, 21]");
    auto problems = random_problems(grid, 10, 17, "coarsest");
    for (size_t i = 0; i < problems.size(); ++i) {
      SearchResult optimal = solve_checked(grid, problems[i], PlannerSpec::weighted_a(0, 1.0));
      REQUIRE(optimal.status == SearchStatus::kSolved);
      for (const Weights& w : weights) {
        INFO(map << " problem " << i << " w1=" << w.w1 << " w2=" << w.w2);
        const PlannerSpec spec = PlannerSpec::mra({0, 1, 2}, w.w1, w.w2);
        auto passing = passing_round_robin();
        SearchResult r = solve_checked(grid, problems[i], spec, passing.get());
        REQUIRE(r.status == SearchStatus::kSolved);
        REQUIRE(r.cost <= w.w2 * optimal.cost * (1 + 1e-12));
        REQUIRE(r.cost >= optimal.cost * (1 - 1e-12));
        auto rr = round_robin();
        SearchResult plain = solve_checked(grid, problems[i], spec, rr.get());
        anchor_rr += plain.expansions[0];
        anchor_passing += r.expansions[0];
        ++compared;
      }
    }
  }
  REQUIRE(compared >= 60);
  // The point of the variant: the anchor expands only when no queue passes.
  REQUIRE(anchor_passing < anchor_rr);
}
