// The engine on real searches: grid2d compiled in, the round-robin plugin loaded for real.
#include <grid2d.hpp>
#include <mra/loader/plugin_loader.hpp>
#include <mra/search/path_check.hpp>
#include <mra/search/search.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using mra::grid2d::Grid2D;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using Entries = std::vector<std::pair<std::string, std::string>>;

namespace {

Grid2D make_grid(const std::string& map, const std::string& resolutions) {
  return Grid2D(mra::sdk::Config(Entries{{"map", map}, {"resolutions", resolutions}}, ""));
}

std::vector<mra::sdk::Problem> random_problems(Grid2D& grid, int count, int seed,
                                               const std::string& lattice) {
  return grid.load_problems(mra::sdk::Config(
      Entries{{"kind", "random"}, {"count", std::to_string(count)}, {"seed", std::to_string(seed)},
              {"lattice", lattice}},
      ""));
}

// The bundled scheduler, through the real ABI.
std::unique_ptr<mra::loader::AbiScheduler> round_robin() {
  static mra::loader::Plugin plugin = mra::loader::Plugin::load(MRA_ROUND_ROBIN_PLUGIN);
  return std::make_unique<mra::loader::AbiScheduler>(plugin, mra::loader::ConfigEntries(), 1);
}

// An adversarial scheduler: the w2 bound must hold whatever the schedule.
class RandomScheduler : public mra::search::Scheduler {
 public:
  explicit RandomScheduler(uint64_t seed) : rng_(seed) {}
  void reset(uint32_t) override {}
  uint32_t choose(const mra_queue_stats* stats, uint32_t n) override {
    while (true) {
      uint32_t q = uint32_t(rng_() % n);
      if (stats[q].size > 0) return q;
    }
  }

 private:
  std::mt19937_64 rng_;
};

SearchResult solve(Grid2D& grid, const mra::sdk::Problem& p, const PlannerSpec& spec,
                   mra::search::Scheduler* scheduler = nullptr) {
  grid.set_problem(p.start.data(), p.goal.data());
  MultiResolutionSearch<Grid2D> engine(grid);
  SearchResult r = engine.solve(spec, p.start.data(), scheduler);
  if (r.status == SearchStatus::kSolved) {
    auto check = mra::search::check_path(grid, r.path, r.path_length, p.start.data(), r.cost,
                                         spec.action_resolutions());
    INFO(check.reason);
    REQUIRE(check.ok);
    REQUIRE(r.cost <= r.goal_g + 1e-9);
  }
  return r;
}

std::string sc1(const std::string& name) {
  return std::string(MRA_SHARED_DATA_DIR) + "/movingai/sc1/" + name;
}
std::string config_map(const std::string& name) {
  return std::string(MRA_CONFIGS_DIR) + "/maps/" + name;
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
    Grid2D grid = make_grid(sc1(name), "1");
    auto all = grid.load_problems(
        mra::sdk::Config(Entries{{"kind", "scenario"}, {"file", sc1(name) + ".scen"}}, ""));
    // Every bucket, short to long: a stride over the file, which is sorted by length.
    size_t stride = all.size() / 55;
    for (size_t i = 0; i < all.size(); i += stride) {
      const auto& p = all[i];
      SearchResult r = solve(grid, p, PlannerSpec::weighted_a(0, 1.0));
      INFO(name << " problem " << i);
      REQUIRE(r.status == SearchStatus::kSolved);
      REQUIRE(p.reference_cost >= 0);
      REQUIRE(std::fabs(r.cost - p.reference_cost) <= 1e-5 * std::max(1.0, p.reference_cost));
      ++checked;
    }
  }
  REQUIRE(checked >= 200);
}

TEST_CASE("MRA* cost stays within w2 of the optimum for many weights and resolution sets") {
  struct Weights {
    double w1, w2;
  };
  const std::vector<Weights> weights = {{2, 1.5}, {3, 3}, {10, 2}, {50, 5}};
  const std::vector<std::string> resolution_sets = {"1,3,9", "1,7,21", "1,5"};
  std::vector<std::string> maps = {config_map("quickstart.map")};
  if (fs::exists(sc1("Aftershock.map"))) maps.push_back(sc1("Aftershock.map"));
  int compared = 0;
  for (const std::string& map : maps) {
    for (const std::string& resolutions : resolution_sets) {
      Grid2D grid = make_grid(map, resolutions);
      auto problems = random_problems(grid, 4, 11, compared % 2 ? "finest" : "coarsest");
      std::vector<uint32_t> all;
      for (uint32_t r = 0; r < grid.resolution_names().size(); ++r) all.push_back(r);
      for (size_t i = 0; i < problems.size(); ++i) {
        SearchResult optimal = solve(grid, problems[i], PlannerSpec::weighted_a(0, 1.0));
        REQUIRE(optimal.status == SearchStatus::kSolved);
        for (const Weights& w : weights) {
          INFO(map << " resolutions " << resolutions << " problem " << i << " w1=" << w.w1
                   << " w2=" << w.w2);
          auto rr = round_robin();
          SearchResult mra = solve(grid, problems[i], PlannerSpec::mra(all, w.w1, w.w2), rr.get());
          REQUIRE(mra.status == SearchStatus::kSolved);
          REQUIRE(mra.cost <= w.w2 * optimal.cost * (1 + 1e-12));
          REQUIRE(mra.cost >= optimal.cost * (1 - 1e-12));
          RandomScheduler random(i * 31 + 7);
          SearchResult adversarial =
              solve(grid, problems[i], PlannerSpec::mra(all, w.w1, w.w2), &random);
          REQUIRE(adversarial.status == SearchStatus::kSolved);
          REQUIRE(adversarial.cost <= w.w2 * optimal.cost * (1 + 1e-12));
          ++compared;
        }
        // The baselines keep their own bounds: WA* and WA-MR within w of the optimum.
        SearchResult high = solve(grid, problems[i], PlannerSpec::weighted_a(0, 3.0));
        REQUIRE(high.status == SearchStatus::kSolved);
        REQUIRE(high.cost <= 3.0 * optimal.cost * (1 + 1e-12));
        SearchResult mr = solve(grid, problems[i], PlannerSpec::weighted_a_mr(all, 3.0));
        REQUIRE(mr.status == SearchStatus::kSolved);
        REQUIRE(mr.cost <= 3.0 * optimal.cost * (1 + 1e-12));
      }
    }
  }
  REQUIRE(compared >= 90);
}

TEST_CASE("MRA* with w1 = w2 = 1 is optimal") {
  Grid2D grid = make_grid(config_map("quickstart.map"), "1,7,21");
  auto problems = random_problems(grid, 3, 3, "finest");
  for (const auto& p : problems) {
    SearchResult optimal = solve(grid, p, PlannerSpec::weighted_a(0, 1.0));
    auto rr = round_robin();
    SearchResult mra = solve(grid, p, PlannerSpec::mra({0, 1, 2}, 1.0, 1.0), rr.get());
    REQUIRE(mra.status == SearchStatus::kSolved);
    REQUIRE(mra.cost == Approx(optimal.cost).epsilon(1e-12));
  }
}

TEST_CASE("MRA* crosses a passage too narrow for coarse cells, where WA-Low fails") {
  Grid2D grid = make_grid(config_map("narrow_passage.map"), "1,7,21");
  auto problems = random_problems(grid, 20, 5, "coarsest");
  int crossing = 0;
  for (const auto& p : problems) {
    bool crosses = (p.start[0] < 128) != (p.goal[0] < 128);
    auto rr = round_robin();
    SearchResult mra = solve(grid, p, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), rr.get());
    REQUIRE(mra.status == SearchStatus::kSolved);
    SearchResult low = solve(grid, p, PlannerSpec::weighted_a(2, 3.0));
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
  Grid2D grid = make_grid(config_map("quickstart.map"), "1,7,21");
  auto problems = random_problems(grid, 8, 21, "coarsest");
  for (const auto& p : problems) {
    auto a_sched = round_robin();
    auto b_sched = round_robin();
    SearchResult a = solve(grid, p, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), a_sched.get());
    SearchResult b = solve(grid, p, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), b_sched.get());
    REQUIRE(a.status == b.status);
    REQUIRE(a.cost == b.cost);
    REQUIRE(a.expansions == b.expansions);
    REQUIRE(a.generated == b.generated);
    REQUIRE(a.path == b.path);
  }
}

TEST_CASE("A reused engine gives the same results as a fresh one") {
  Grid2D grid = make_grid(config_map("quickstart.map"), "1,7,21");
  auto problems = random_problems(grid, 6, 4, "finest");
  MultiResolutionSearch<Grid2D> reused(grid);
  for (const auto& p : problems) {
    grid.set_problem(p.start.data(), p.goal.data());
    auto s1 = round_robin();
    SearchResult first = reused.solve(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), p.start.data(), s1.get());
    auto s2 = round_robin();
    SearchResult fresh = solve(grid, p, PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), s2.get());
    REQUIRE(first.cost == fresh.cost);
    REQUIRE(first.expansions == fresh.expansions);
  }
}

TEST_CASE("Each MRA* queue expands a state at most once (Theorem 1)") {
  Grid2D grid = make_grid(config_map("quickstart.map"), "1,7,21");
  auto problems = random_problems(grid, 3, 9, "coarsest");
  for (const auto& p : problems) {
    grid.set_problem(p.start.data(), p.goal.data());
    MultiResolutionSearch<Grid2D> engine(grid);
    engine.set_record_expansions(true);
    auto rr = round_robin();
    SearchResult r = engine.solve(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), p.start.data(), rr.get());
    REQUIRE(r.status == SearchStatus::kSolved);
    std::set<std::pair<uint32_t, uint32_t>> seen;
    const auto& states = engine.expansion_log_states();
    const auto& queues = engine.expansion_log_queues();
    REQUIRE(states.size() == r.total_expansions);
    for (size_t i = 0; i < states.size(); ++i)
      REQUIRE(seen.insert({states[i], queues[i]}).second);
  }
}

TEST_CASE("Unreachable goals end in no_path and time limits in timeout") {
  Grid2D grid = make_grid(config_map("narrow_passage.map"), "1,7,21");
  auto problems = random_problems(grid, 1, 1, "finest");
  const auto& p = problems[0];
  grid.set_problem(p.start.data(), p.goal.data());
  MultiResolutionSearch<Grid2D> engine(grid);
  mra::search::SearchLimits tight;
  tight.max_expansions = 10;
  SearchResult limited = engine.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr, tight);
  REQUIRE(limited.status == SearchStatus::kTimeout);
  REQUIRE(limited.total_expansions == 10);
  // Two rooms with a full wall between them: every queue runs dry.
  fs::path map = fs::temp_directory_path() / "mra_test_two_rooms.map";
  {
    std::ofstream out(map);
    out << "type octile\nheight 9\nwidth 20\nmap\n";
    for (int y = 0; y < 9; ++y) out << std::string(10, '.') << '@' << std::string(9, '.') << "\n";
  }
  Grid2D rooms = make_grid(map.string(), "1,3");
  mra::sdk::Problem apart{{1, 4}, {16, 4}, -1};
  auto rr = round_robin();
  SearchResult none = solve(rooms, apart, PlannerSpec::mra({0, 1}, 3.0, 3.0), rr.get());
  REQUIRE(none.status == SearchStatus::kNoPath);
  REQUIRE(none.generated == 90);  // every cell of the start's room, and nothing else
  fs::remove(map);
}
