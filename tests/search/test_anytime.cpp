// ARA* and AMRA* in the engine, against A*'s optimum on random small grid2d maps: the bound of
// every solution in the sequence, the first iteration (WA* for ARA*, MRA* for AMRA*), the last
// (A*'s cost at weights 1), and the sequence itself (times rising, costs never rising).
#include <grid2d.hpp>
#include <support/domain_config.hpp>
#include <support/maps.hpp>
#include <support/search.hpp>
#include <support/temp_dir.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

using mra::grid2d::Grid2D;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using mra::test::random_problems;
using mra::test::round_robin;
using mra::test::solve_checked;

namespace {

// A random `size` x `size` octile map: `walls` random rectangles of obstacles (large free areas
// remain, so every resolution has states).
std::string random_map(const mra::test::TempDir& dir, int size, int walls, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> at(0, size - 1), extent(1, size / 4);
  std::vector<std::string> rows(size, std::string(size, '.'));
  for (int w = 0; w < walls; ++w) {
    const int x = at(rng), y = at(rng), dx = extent(rng), dy = 1 + extent(rng) / 4;
    const bool across = w % 2 == 0;
    for (int i = 0; i < (across ? dx : dy); ++i)
      for (int j = 0; j < (across ? dy : dx); ++j)
        if (y + j < size && x + i < size) rows[y + j][x + i] = '@';
  }
  return dir.write("random" + std::to_string(seed) + ".map", mra::test::octile_map(rows));
}

// grid2d with a second, inadmissible heuristic (1.5 h0 plus a bias by column), so AMRA* has
// several queues per resolution as the paper's multi-heuristic form does.
class TwoHeuristics {
 public:
  explicit TwoHeuristics(Grid2D& grid) : grid_(grid) {}
  uint32_t state_words() const { return grid_.state_words(); }
  uint32_t max_successors() const { return grid_.max_successors(); }
  uint32_t heuristic_count() const { return 2; }
  void set_problem(const mra::sdk::Problem& p) { grid_.set_problem(p); }
  void evaluate(const int32_t* s, double* h, uint32_t* space, uint32_t* flags) const {
    grid_.evaluate(s, h, space, flags);
    h[1] = second(s, h[0]);
  }
  void expand(const int32_t* s, uint32_t r, mra_successor_batch& out) const {
    grid_.expand(s, r, out);  // writes one heuristic per successor
    for (uint32_t i = out.count; i-- > 0;) {
      const double h0 = out.heuristics[i];
      out.heuristics[2 * size_t(i)] = h0;
      out.heuristics[2 * size_t(i) + 1] = second(out.states + 2 * size_t(i), h0);
    }
  }

 private:
  static double second(const int32_t* s, double h0) {
    return h0 == 0.0 ? 0.0 : 1.5 * h0 + double(s[0] % 7);
  }
  Grid2D& grid_;
};

struct Map {
  Grid2D grid;
  std::vector<mra::sdk::Problem> problems;
};

// Random maps with resolutions 1, 3, 9 and a few random problems on each.
std::vector<Map> random_maps(const mra::test::TempDir& dir, int maps, int problems) {
  std::vector<Map> out;
  for (int m = 0; m < maps; ++m) {
    const std::string path = random_map(dir, 45 + 9 * m, 12 + 6 * m, 100u + m);
    Grid2D grid = mra::test::make_domain<Grid2D>(path, "resolutions: [1, 3, 9]");
    auto ps = random_problems(grid, problems, 7 + m, m % 2 ? "finest" : "coarsest");
    out.push_back({std::move(grid), std::move(ps)});
  }
  return out;
}

// Every solution of an anytime result within its bound of `optimum`, costs never rising, times
// never falling, bounds never rising, and the result's cost the last solution's.
void require_sequence(const SearchResult& r, double optimum) {
  REQUIRE(r.status == SearchStatus::kSolved);
  REQUIRE(!r.solutions.empty());
  REQUIRE(r.cost == r.solutions.back().cost);
  for (size_t i = 0; i < r.solutions.size(); ++i) {
    const SearchResult::Solution& s = r.solutions[i];
    INFO("solution " << i << ": cost " << s.cost << ", bound " << s.bound << ", optimum "
                     << optimum);
    REQUIRE(s.cost <= s.bound * optimum * (1 + 1e-12));
    REQUIRE(s.cost >= optimum * (1 - 1e-12));
    if (i > 0) {
      REQUIRE(s.cost <= r.solutions[i - 1].cost);
      REQUIRE(s.seconds >= r.solutions[i - 1].seconds);
      REQUIRE(s.bound <= r.solutions[i - 1].bound);
      REQUIRE(s.expansions >= r.solutions[i - 1].expansions);
    }
  }
}

}  // namespace

TEST_CASE("ARA* first solution is WA* at the same weight, expansion for expansion") {
  mra::test::TempDir dir("anytime");
  int compared = 0;
  for (Map& map : random_maps(dir, 4, 5)) {
    for (const mra::sdk::Problem& p : map.problems) {
      for (double epsilon : {1.5, 3.0, 10.0}) {
        SearchResult wa = solve_checked(map.grid, p, PlannerSpec::weighted_a(0, epsilon));
        if (wa.status != SearchStatus::kSolved) continue;
        // One iteration only: the schedule is [epsilon].
        SearchResult one = solve_checked(map.grid, p, PlannerSpec::ara(0, {epsilon}));
        REQUIRE(one.total_expansions == wa.total_expansions);
        REQUIRE(one.cost == wa.cost);
        // The first iteration of a longer schedule is the same search.
        SearchResult ara = solve_checked(map.grid, p, PlannerSpec::ara(0, {epsilon, 1.2, 1.0}));
        REQUIRE(ara.solutions.size() == 3);
        REQUIRE(ara.solutions[0].expansions == wa.total_expansions);
        // epsilon, or the tighter bound of ARA*'s solutions (the test below).
        REQUIRE(ara.solutions[0].bound <= epsilon);
        REQUIRE(ara.solutions[0].bound >= 1.0);
        ++compared;
      }
    }
  }
  REQUIRE(compared >= 30);
}

TEST_CASE("ARA* solutions stay within epsilon of A* and end at A*'s cost at epsilon 1") {
  mra::test::TempDir dir("anytime");
  int compared = 0;
  for (Map& map : random_maps(dir, 6, 5)) {
    for (const mra::sdk::Problem& p : map.problems) {
      SearchResult astar = solve_checked(map.grid, p, PlannerSpec::weighted_a(0, 1.0));
      if (astar.status != SearchStatus::kSolved) continue;
      for (const std::vector<double>& schedule :
           {std::vector<double>{5, 4, 3, 2, 1.5, 1.2, 1}, std::vector<double>{3, 1},
            std::vector<double>{50, 10, 2, 1}}) {
        SearchResult ara = solve_checked(map.grid, p, PlannerSpec::ara(0, schedule));
        require_sequence(ara, astar.cost);
        REQUIRE(ara.solutions.size() == schedule.size());
        REQUIRE(ara.optimal);
        REQUIRE(ara.ended_by == SearchStatus::kSolved);
        REQUIRE(ara.cost == Approx(astar.cost).epsilon(1e-12));
        // Reused effort: the whole schedule costs less than WA* at each weight from scratch.
        ++compared;
      }
    }
  }
  REQUIRE(compared >= 40);
}

TEST_CASE("ARA* bounds are min(epsilon, cost over the lowest g + h0 of OPEN and INCONS)") {
  // The tighter bound of ARA* (NIPS 2003): it must hold against A*'s optimum, never exceed the
  // iteration's epsilon, and be tighter than epsilon somewhere (else it is not computed).
  mra::test::TempDir dir("anytime");
  int solutions = 0, tighter = 0;
  for (Map& map : random_maps(dir, 6, 5)) {
    for (const mra::sdk::Problem& p : map.problems) {
      SearchResult astar = solve_checked(map.grid, p, PlannerSpec::weighted_a(0, 1.0));
      if (astar.status != SearchStatus::kSolved) continue;
      for (const std::vector<double>& schedule :
           {std::vector<double>{5, 3, 2, 1.5, 1.2, 1}, std::vector<double>{10, 3}}) {
        SearchResult ara = solve_checked(map.grid, p, PlannerSpec::ara(0, schedule));
        require_sequence(ara, astar.cost);
        for (size_t i = 0; i < ara.solutions.size(); ++i) {
          const SearchResult::Solution& s = ara.solutions[i];
          INFO("solution " << i << ": cost " << s.cost << ", bound " << s.bound << ", optimum "
                           << astar.cost);
          REQUIRE(s.bound <= schedule[i]);
          REQUIRE(s.bound >= 1.0);
          // Held against the optimum (require_sequence) and as tight as the cost allows: the
          // bound is at least the cost's true ratio.
          REQUIRE(s.bound * astar.cost >= s.cost * (1 - 1e-12));
          ++solutions;
          if (s.bound < schedule[i]) ++tighter;
        }
      }
    }
  }
  REQUIRE(solutions >= 100);
  REQUIRE(tighter * 2 >= solutions);  // mostly tighter, on these maps
}

TEST_CASE("AMRA* with one heuristic and one iteration is MRA*, expansion for expansion") {
  mra::test::TempDir dir("anytime");
  int compared = 0;
  for (Map& map : random_maps(dir, 4, 4)) {
    const std::vector<uint32_t> all = {0, 1, 2};
    std::vector<PlannerSpec::Queue> queues;
    for (uint32_t r : all) queues.push_back({r, 0});
    for (const mra::sdk::Problem& p : map.problems) {
      for (const mra::test::Weights& w :
           std::vector<mra::test::Weights>{{3, 3}, {10, 2}, {1.5, 5}, {1, 1}}) {
        auto rr = round_robin();
        SearchResult mra = solve_checked(map.grid, p, PlannerSpec::mra(all, w.w1, w.w2), rr.get());
        // The anchor unweighted, as MRA*'s: the same search.
        auto rr2 = round_robin();
        SearchResult amra =
            solve_checked(map.grid, p, PlannerSpec::amra(queues, {w.w1}, {w.w2}, false), rr2.get());
        REQUIRE(amra.status == mra.status);
        REQUIRE(amra.expansions == mra.expansions);
        REQUIRE(amra.cost == mra.cost);
        if (mra.status == SearchStatus::kSolved) REQUIRE(amra.solutions[0].bound == w.w2);
        // The paper's inflated anchor is MRA* too when w1 is 1.
        if (w.w1 == 1.0) {
          auto rr3 = round_robin();
          SearchResult paper =
              solve_checked(map.grid, p, PlannerSpec::amra(queues, {1}, {w.w2}), rr3.get());
          REQUIRE(paper.expansions == mra.expansions);
        }
        ++compared;
      }
    }
  }
  REQUIRE(compared >= 40);
}

TEST_CASE("AMRA* flat's first iteration is MRA*'s search with several heuristics and DTS") {
  // As configs/anytime/pr2arm_*.yaml run them: queues per (resolution, heuristic), a learning
  // scheduler seeded alike, and a schedule of several iterations (whose bookkeeping, INCONS
  // marks and all, must not change the first).
  mra::test::TempDir dir("anytime");
  int compared = 0;
  for (Map& map : random_maps(dir, 4, 4)) {
    TwoHeuristics two(map.grid);
    const std::vector<PlannerSpec::Queue> pairs{{0, 0}, {0, 1}, {1, 0}, {1, 1}, {2, 0}, {2, 1}};
    for (size_t i = 0; i < map.problems.size(); ++i) {
      const mra::sdk::Problem& p = map.problems[i];
      for (const mra::test::Weights& w :
           std::vector<mra::test::Weights>{{20, 25}, {3, 3}, {5, 1.5}}) {
        INFO("problem " << i << " w1=" << w.w1 << " w2=" << w.w2);
        const uint64_t seed = 1000 * compared + 7;
        auto d1 = mra::test::dts(seed);
        SearchResult mra =
            solve_checked(two, p, PlannerSpec::mra_queues(pairs, w.w1, w.w2), d1.get());
        auto d2 = mra::test::dts(seed);
        SearchResult amra = solve_checked(
            two, p, PlannerSpec::amra(pairs, {w.w1, 2, 1}, {w.w2, 1.2, 1}, false), d2.get());
        REQUIRE(amra.status == mra.status);
        if (mra.status != SearchStatus::kSolved) continue;
        REQUIRE(amra.solutions.size() == 3);
        REQUIRE(amra.solutions[0].expansions == mra.total_expansions);
        REQUIRE(amra.solutions[0].cost == mra.cost);
        REQUIRE(amra.solutions[0].bound == w.w2);
        ++compared;
      }
    }
  }
  REQUIRE(compared >= 30);
}

TEST_CASE("AMRA* solutions stay within w1 w2 of A* and end at A*'s cost at weights 1") {
  mra::test::TempDir dir("anytime");
  int compared = 0;
  for (Map& map : random_maps(dir, 6, 4)) {
    TwoHeuristics two(map.grid);
    for (const mra::sdk::Problem& p : map.problems) {
      SearchResult astar = solve_checked(map.grid, p, PlannerSpec::weighted_a(0, 1.0));
      if (astar.status != SearchStatus::kSolved) continue;
      struct Case {
        std::vector<double> w1, w2;
        bool inflate;
      };
      for (const Case& c :
           {Case{{5, 3, 2, 1}, {5, 3, 2, 1}, true}, Case{{10, 4, 1}, {2, 1.5, 1}, true},
            Case{{20, 8, 4, 2, 1}, {3, 1}, false},
            // configs/anytime's grid2d schedule: w1 at 1 while w2 still falls.
            Case{{3, 1}, {3, 2, 1.2, 1.1, 1}, true}, Case{{3, 1}, {3, 2, 1.2, 1.1, 1}, false}}) {
        std::vector<PlannerSpec::Queue> one{{0, 0}, {1, 0}, {2, 0}};
        auto rr = round_robin();
        SearchResult a =
            solve_checked(map.grid, p, PlannerSpec::amra(one, c.w1, c.w2, c.inflate), rr.get());
        require_sequence(a, astar.cost);
        REQUIRE(a.optimal);
        REQUIRE(a.cost == Approx(astar.cost).epsilon(1e-12));
        const double first_bound = (c.inflate ? c.w1[0] : 1.0) * c.w2[0];
        REQUIRE(a.solutions[0].bound == first_bound);
        // Two heuristics per resolution: one queue per (resolution, heuristic) pair.
        std::vector<PlannerSpec::Queue> pairs{{0, 0}, {0, 1}, {1, 0}, {1, 1}, {2, 1}};
        auto rr2 = round_robin();
        SearchResult m =
            solve_checked(two, p, PlannerSpec::amra(pairs, c.w1, c.w2, c.inflate), rr2.get());
        REQUIRE(m.expansions.size() == 6);
        require_sequence(m, astar.cost);
        REQUIRE(m.cost == Approx(astar.cost).epsilon(1e-12));
        // An adversarial scheduler cannot break the bound either.
        mra::test::RandomScheduler random(17);
        SearchResult adv =
            solve_checked(map.grid, p, PlannerSpec::amra(one, c.w1, c.w2, c.inflate), &random);
        require_sequence(adv, astar.cost);
        ++compared;
      }
    }
  }
  REQUIRE(compared >= 40);
}

TEST_CASE("An anytime search out of time returns its last solution, not proven optimal") {
  mra::test::TempDir dir("anytime");
  std::vector<Map> maps = random_maps(dir, 1, 3);
  Map& map = maps[0];
  for (const mra::sdk::Problem& p : map.problems) {
    map.grid.set_problem(p);
    mra::search::MultiResolutionSearch<Grid2D> engine(map.grid);
    // A first iteration, then an expansion budget that ends the second part-way.
    SearchResult first = engine.solve(PlannerSpec::ara(0, {10}), p.start.data(), nullptr);
    if (first.status != SearchStatus::kSolved) continue;
    SearchResult astar = engine.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr);
    if (astar.total_expansions <= first.total_expansions + 2) continue;
    mra::search::SearchLimits limits;
    limits.max_expansions = first.total_expansions + 1;
    SearchResult r = engine.solve(PlannerSpec::ara(0, {10, 1}), p.start.data(), nullptr, limits);
    REQUIRE(r.status == SearchStatus::kSolved);
    REQUIRE(r.ended_by == SearchStatus::kExpansionLimit);
    REQUIRE(!r.optimal);
    REQUIRE(r.solutions.size() == 1);
    REQUIRE(r.cost == first.cost);
    REQUIRE(r.path_length == first.path_length);
  }
}
