// MRA*'s variants (PlannerSpec::variant) and the engine's skipping of repeated actions, on real
// searches: grid2d compiled in, the round-robin plugin loaded for real.
#include <grid2d.hpp>
#include <support/domain_config.hpp>
#include <support/search.hpp>
#include <support/shared_data.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using mra::grid2d::Grid2D;
using mra::search::MraVariant;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using mra::test::random_problems;
using mra::test::RandomScheduler;
using mra::test::require_same_search;
using mra::test::round_robin;
using mra::test::solve_checked;
using mra::test::Weights;

namespace {

std::vector<std::string> test_maps() {
  std::vector<std::string> maps = {std::string(MRA_CONFIGS_DIR) + "/maps/quickstart.map",
                                   std::string(MRA_CONFIGS_DIR) + "/maps/narrow_passage.map"};
  const std::string aftershock = mra::test::shared_data_file("movingai/sc1", "Aftershock.map");
  if (fs::exists(aftershock)) maps.push_back(aftershock);
  return maps;
}

Grid2D make_grid(const std::string& map) {
  return mra::test::make_domain<Grid2D>(map, "resolutions: [1, 7, 21]");
}

SearchResult solve_on(Grid2D& grid, const mra::sdk::Problem& problem, const PlannerSpec& spec,
                      bool skip_repeats) {
  grid.set_problem(problem);
  MultiResolutionSearch<Grid2D> engine(grid);
  engine.set_skip_repeat_actions(skip_repeats);
  auto rr = round_robin();
  return engine.solve(spec, problem.start.data(), rr.get());
}

// Calls check(grid, problem, index) for `count` random problems (from `seed`) on each test map.
template <class Check>
void for_each_problem(int count, int seed, Check&& check) {
  for (const std::string& map : test_maps()) {
    Grid2D grid = make_grid(map);
    const auto problems = random_problems(grid, count, seed, "coarsest");
    for (size_t i = 0; i < problems.size(); ++i) {
      INFO(map << " problem " << i);
      check(grid, problems[i], i);
    }
  }
}

// The same search twice, on fresh engines that `configure(engine, on)` sets up with on false,
// then true, scheduled by round-robin or (adversarial) by a random scheduler of `seed`.
template <class Configure>
std::array<SearchResult, 2> solve_both_ways(Grid2D& grid, const mra::sdk::Problem& problem,
                                            const PlannerSpec& spec, bool adversarial,
                                            uint64_t seed, Configure&& configure) {
  std::array<SearchResult, 2> r;
  for (int on = 0; on < 2; ++on) {
    MultiResolutionSearch<Grid2D> engine(grid);
    configure(engine, on == 1);
    auto rr = round_robin();
    RandomScheduler random(seed);
    mra::search::Scheduler* scheduler =
        adversarial ? static_cast<mra::search::Scheduler*>(&random) : rr.get();
    r[on] = engine.solve(spec, problem.start.data(), scheduler);
  }
  return r;
}

}  // namespace

TEST_CASE("every MRA* variant keeps cost <= w2 x the A* optimum, round-robin and adversarial") {
  const std::vector<Weights> weights = {{3, 3}, {10, 2}, {1.5, 3}, {3, 1.2}};
  int compared = 0;
  for_each_problem(8, 23, [&](Grid2D& grid, const mra::sdk::Problem& problem, size_t i) {
    SearchResult optimal = solve_checked(grid, problem, PlannerSpec::weighted_a(0, 1.0));
    REQUIRE(optimal.status == SearchStatus::kSolved);
    for (MraVariant variant : {MraVariant::kSharedActions, MraVariant::kOptimistic})
      for (const Weights& w : weights) {
        INFO(to_string(variant) << " w1=" << w.w1 << " w2=" << w.w2);
        const PlannerSpec spec = PlannerSpec::mra({0, 1, 2}, w.w1, w.w2, 0, variant);
        auto rr = round_robin();
        SearchResult r = solve_checked(grid, problem, spec, rr.get());
        REQUIRE(r.status == SearchStatus::kSolved);
        REQUIRE(r.cost <= w.w2 * optimal.cost * (1 + 1e-12));
        REQUIRE(r.cost >= optimal.cost * (1 - 1e-12));
        RandomScheduler random(i * 13 + 5);
        SearchResult adversarial = solve_checked(grid, problem, spec, &random);
        REQUIRE(adversarial.status == SearchStatus::kSolved);
        REQUIRE(adversarial.cost <= w.w2 * optimal.cost * (1 + 1e-12));
        ++compared;
      }
  });
  REQUIRE(compared >= 2 * 4 * 16);
}

TEST_CASE("skipping actions applied at the same g leaves Alg. 1's search unchanged") {
  uint64_t repeats = 0;
  for_each_problem(6, 29, [&](Grid2D& grid, const mra::sdk::Problem& problem, size_t) {
    const PlannerSpec spec = PlannerSpec::mra({0, 1, 2}, 3.0, 3.0);
    SearchResult skipping = solve_on(grid, problem, spec, true);
    SearchResult full = solve_on(grid, problem, spec, false);
    REQUIRE(skipping.status == SearchStatus::kSolved);
    require_same_search(skipping, full);
    REQUIRE(full.repeat_expansions == 0);
    repeats += skipping.repeat_expansions;
  });
  // The anchor and the finest inadmissible queue apply the same actions: some states are popped
  // by both at one g, and the second pop calls no domain code.
  REQUIRE(repeats > 0);
}

TEST_CASE("shared_actions drops settled states instead of re-expanding them") {
  uint64_t dropped = 0, alg1_repeats = 0;
  for_each_problem(6, 31, [&](Grid2D& grid, const mra::sdk::Problem& problem, size_t) {
    SearchResult shared = solve_on(
        grid, problem, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kSharedActions), true);
    SearchResult alg1 = solve_on(grid, problem, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), true);
    REQUIRE(shared.status == SearchStatus::kSolved);
    // No queue ever pops a state whose actions for it were applied at its current g.
    REQUIRE(shared.repeat_expansions == 0);
    REQUIRE(alg1.dropped == 0);
    dropped += shared.dropped;
    alg1_repeats += alg1.repeat_expansions;
  });
  REQUIRE(alg1_repeats > 0);
  REQUIRE(dropped > 0);
}

TEST_CASE("shared_actions erasing at expansion searches exactly as dropping at the tops") {
  uint64_t erased = 0, dropped_at_top = 0;
  int compared = 0;
  const std::vector<Weights> weights = {{3, 3}, {10, 2}, {1.5, 3}};
  for_each_problem(6, 37, [&](Grid2D& grid, const mra::sdk::Problem& problem, size_t i) {
    grid.set_problem(problem);
    for (const Weights& w : weights)
      for (int adversarial = 0; adversarial < 2; ++adversarial) {
        INFO("w1=" << w.w1 << " w2=" << w.w2 << " adversarial " << adversarial);
        const PlannerSpec spec =
            PlannerSpec::mra({0, 1, 2}, w.w1, w.w2, 0, MraVariant::kSharedActions);
        const auto r = solve_both_ways(
            grid, problem, spec, adversarial, i * 7 + 3,
            [](MultiResolutionSearch<Grid2D>& engine, bool on) { engine.set_erase_applied(on); });
        const SearchResult &top = r[0], &erasing = r[1];
        REQUIRE(erasing.status == SearchStatus::kSolved);
        require_same_search(erasing, top);
        REQUIRE(erasing.repeat_expansions == 0);
        REQUIRE(top.repeat_expansions == 0);
        // Every entry dropped at a top went dead at an expansion, where erasing removed it.
        REQUIRE(erasing.dropped >= top.dropped);
        erased += erasing.dropped;
        dropped_at_top += top.dropped;
        ++compared;
      }
  });
  REQUIRE(compared >= 6 * 2 * 6);
  REQUIRE(dropped_at_top > 0);
  REQUIRE(erased > dropped_at_top);
}

TEST_CASE("queues in buckets search exactly as in one heap for every anchored planner") {
  const std::vector<PlannerSpec::Queue> queues = {{0, 0}, {1, 0}, {2, 0}};
  const std::vector<std::pair<std::string, PlannerSpec>> specs = {
      {"MRA*", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0)},
      {"MRA* w2 1.2", PlannerSpec::mra({0, 1, 2}, 3.0, 1.2)},
      {"MRA* w1 10", PlannerSpec::mra({0, 1, 2}, 10.0, 2.0)},
      {"shared", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kSharedActions)},
      {"optimistic", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kOptimistic)},
      {"AMRA*", PlannerSpec::amra(queues, {3, 2, 1}, {3, 2, 1})},
      {"AMRA* flat anchor", PlannerSpec::amra(queues, {3, 1}, {3, 1}, false)}};
  int compared = 0;
  for_each_problem(5, 41, [&](Grid2D& grid, const mra::sdk::Problem& problem, size_t i) {
    grid.set_problem(problem);
    for (const auto& [name, spec] : specs)
      for (int adversarial = 0; adversarial < 2; ++adversarial) {
        INFO(name << " adversarial " << adversarial);
        const auto r = solve_both_ways(
            grid, problem, spec, adversarial, i * 5 + 1,
            [](MultiResolutionSearch<Grid2D>& engine, bool on) { engine.set_bucket_queues(on); });
        require_same_search(r[1], r[0]);
        REQUIRE(r[1].solutions.size() == r[0].solutions.size());
        for (size_t k = 0; k < r[0].solutions.size(); ++k)
          REQUIRE(r[1].solutions[k].cost == r[0].solutions[k].cost);
        ++compared;
      }
  });
  REQUIRE(compared >= 2 * 5 * 7 * 2);
}

TEST_CASE("optimistic with w2 = 1 returns the optimum and the anchor certifies the goal") {
  int compared = 0, anchored = 0;
  for_each_problem(6, 43, [&](Grid2D& grid, const mra::sdk::Problem& problem, size_t) {
    SearchResult optimal = solve_checked(grid, problem, PlannerSpec::weighted_a(0, 1.0));
    auto rr = round_robin();
    SearchResult r = solve_checked(
        grid, problem, PlannerSpec::mra({0, 1, 2}, 5.0, 1.0, 0, MraVariant::kOptimistic), rr.get());
    REQUIRE(r.status == SearchStatus::kSolved);
    REQUIRE(std::abs(r.cost - optimal.cost) <= 1e-9 * optimal.cost);
    // Only the anchor's f reaching g(goal) ends it: unless h(start) is already the optimum
    // (a straight line), the anchor must have worked.
    grid.set_problem(problem);
    const double h_start = grid.heuristic(problem.start[0], problem.start[1]);
    if (optimal.cost > h_start * (1 + 1e-9)) {
      REQUIRE(r.expansions[0] > 0);
      ++anchored;
    }
    ++compared;
  });
  REQUIRE(compared >= 12);
  REQUIRE(anchored >= 6);
}

TEST_CASE("optimistic expands the anchor only once a goal is reached") {
  // Alg. 1 spends anchor expansions whenever a chosen queue fails the w2 test; the optimistic
  // variant spends none while the inadmissible queues search, so with a loose bound (w2 = 3,
  // the paper's) the anchor often does nothing at all, and with a tight one it works after the
  // first solution.
  uint64_t anchor_loose = 0, anchor_alg1 = 0, anchor_tight = 0;
  for_each_problem(6, 47, [&](Grid2D& grid, const mra::sdk::Problem& problem, size_t) {
    SearchResult loose = solve_on(
        grid, problem, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kOptimistic), true);
    SearchResult alg1 = solve_on(grid, problem, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), true);
    SearchResult tight = solve_on(
        grid, problem, PlannerSpec::mra({0, 1, 2}, 3.0, 1.05, 0, MraVariant::kOptimistic), true);
    REQUIRE(loose.status == SearchStatus::kSolved);
    REQUIRE(tight.status == SearchStatus::kSolved);
    anchor_loose += loose.expansions[0];
    anchor_alg1 += alg1.expansions[0];
    anchor_tight += tight.expansions[0];
  });
  REQUIRE(anchor_loose < anchor_alg1);
  REQUIRE(anchor_tight > anchor_loose);
}
