// The engine with several heuristics per state and with goals that are not states: a domain
// compiled into the test whose goal is a region, reached by a "snap" successor that lies in no
// resolution space (space mask 0), and whose heuristic 1 is inadmissible.
#include <support/round_robin.hpp>

#include <mra/search/path_check.hpp>
#include <mra/search/search.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;

namespace {

// A 4-connected grid of side n with random obstacles, at resolutions 1 and 3 (the coarse
// lattice is the centres of 3x3 blocks that are wholly free). The goal is the rectangle
// [gx0, gx1] x [gy0, gy1]: from any free cell inside it, a snap successor of cost 0.5 reaches
// the goal state (kSnapX, 0), which is on no lattice. Heuristic 0 is the Manhattan distance to
// the rectangle plus the snap (admissible, consistent); heuristic 1 is three times that plus
// per-cell noise (inadmissible).
class RegionGrid {
 public:
  static constexpr int32_t kSnapX = -1000;
  static constexpr double kSnapCost = 0.5;

  RegionGrid(int n, double density, uint32_t seed) : n_(n), blocked_(size_t(n) * n) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution wall(density);
    for (auto&& b : blocked_) b = wall(rng);
    std::uniform_real_distribution<double> noise(0.0, 4.0);
    noise_.resize(blocked_.size());
    for (double& v : noise_) v = noise(rng);
  }
  void set_goal(int x0, int x1, int y0, int y1) { gx0_ = x0, gx1_ = x1, gy0_ = y0, gy1_ = y1; }
  void unblock(int x, int y) { blocked_[size_t(y) * n_ + x] = false; }
  void block(int x, int y) { blocked_[size_t(y) * n_ + x] = true; }
  // Multiplies both heuristics (a domain may use huge finite values for dead ends).
  void scale_heuristics(double factor) { h_scale_ = factor; }

  uint32_t state_words() const { return 2; }
  uint32_t max_successors() const { return 5; }
  uint32_t heuristic_count() const { return 2; }

  void expand(const int32_t* s, uint32_t resolution, mra_successor_batch& out) const {
    if (!((space(s[0], s[1]) >> resolution) & 1u)) return;
    const int32_t k = resolution == 0 ? 1 : 3;
    const int32_t dx[4] = {k, -k, 0, 0}, dy[4] = {0, 0, k, -k};
    for (int d = 0; d < 4; ++d) {
      const int32_t x = s[0] + dx[d], y = s[1] + dy[d];
      if (!((space(x, y) >> resolution) & 1u)) continue;
      // A coarse move passes the cells between: all must be free (they are, inside free blocks).
      push(out, x, y, double(k));
    }
    if (in_goal(s[0], s[1])) push(out, kSnapX, 0, kSnapCost);
  }
  void evaluate(const int32_t* s, double* h, uint32_t* mask, uint32_t* flags) const {
    heuristics(s[0], s[1], h);
    *mask = space(s[0], s[1]);
    *flags = s[0] == kSnapX ? MRA_STATE_FLAG_GOAL : 0u;
  }

 private:
  bool free_cell(int32_t x, int32_t y) const {
    return x >= 0 && y >= 0 && x < n_ && y < n_ && !blocked_[size_t(y) * n_ + x];
  }
  uint32_t space(int32_t x, int32_t y) const {
    if (x == kSnapX) return 0;
    if (!free_cell(x, y)) return 0;
    uint32_t mask = 1;
    if (x % 3 == 1 && y % 3 == 1) {
      bool all = true;
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) all = all && free_cell(x + i, y + j);
      if (all) mask |= 2;
    }
    return mask;
  }
  bool in_goal(int32_t x, int32_t y) const {
    return x >= gx0_ && x <= gx1_ && y >= gy0_ && y <= gy1_;
  }
  void heuristics(int32_t x, int32_t y, double* h) const {
    if (x == kSnapX) {
      h[0] = h[1] = 0.0;
      return;
    }
    const int32_t dx = x < gx0_ ? gx0_ - x : x > gx1_ ? x - gx1_ : 0;
    const int32_t dy = y < gy0_ ? gy0_ - y : y > gy1_ ? y - gy1_ : 0;
    h[0] = (dx + dy + kSnapCost) * h_scale_;
    h[1] = 3.0 * h[0] + noise_[size_t(y) * n_ + x];
  }
  void push(mra_successor_batch& out, int32_t x, int32_t y, double cost) const {
    const uint32_t i = out.count++;
    out.states[2 * i] = x;
    out.states[2 * i + 1] = y;
    out.costs[i] = cost;
    heuristics(x, y, out.heuristics + size_t(i) * out.heuristic_count);
    out.space_masks[i] = space(x, y);
    out.flags[i] = x == kSnapX ? MRA_STATE_FLAG_GOAL : 0u;
  }

  int n_;
  std::vector<bool> blocked_;
  std::vector<double> noise_;
  int gx0_ = 0, gx1_ = 0, gy0_ = 0, gy1_ = 0;
  double h_scale_ = 1.0;
};

using mra::test::RoundRobin;

SearchResult solve_and_check(const RegionGrid& grid, const PlannerSpec& spec, const int32_t* start,
                             mra::search::Scheduler* scheduler) {
  MultiResolutionSearch<RegionGrid> engine(grid);
  SearchResult r = engine.solve(spec, start, scheduler);
  if (r.status == SearchStatus::kSolved) {
    auto check = mra::search::check_path(grid, r.path, r.path_length, start, r.cost,
                                         spec.action_resolutions());
    INFO(check.reason);
    REQUIRE(check.ok);
    // The last state is the snap goal, on no lattice; every other state is on one.
    REQUIRE(r.path[size_t(r.path_length - 1) * 2] == RegionGrid::kSnapX);
  }
  return r;
}

}  // namespace

TEST_CASE("a region goal reached by a mask-0 snap successor is solved and path-checked") {
  RegionGrid grid(60, 0.0, 1);
  grid.set_goal(40, 45, 40, 45);
  const int32_t start[2] = {4, 4};
  RoundRobin rr;
  SearchResult astar = solve_and_check(grid, PlannerSpec::weighted_a(0, 1.0), start, nullptr);
  REQUIRE(astar.status == SearchStatus::kSolved);
  // Open grid: Manhattan distance to the rectangle's corner (40, 40), plus the snap.
  REQUIRE(astar.cost == Approx(36 + 36 + RegionGrid::kSnapCost));
  SearchResult mra = solve_and_check(grid, PlannerSpec::mra({0, 1}, 3.0, 3.0, 1), start, &rr);
  REQUIRE(mra.status == SearchStatus::kSolved);
  REQUIRE(mra.cost <= 3.0 * astar.cost + 1e-9);
  // The snap goal was generated but never expanded: no queue holds a mask-0 state.
  REQUIRE(mra.total_expansions < astar.total_expansions);
}

TEST_CASE("MRA* with queues on an inadmissible heuristic keeps cost <= w2 x the optimum") {
  RoundRobin rr;
  int solved = 0;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    RegionGrid grid(90, 0.25, seed);
    std::mt19937 rng(seed * 7919u);
    std::uniform_int_distribution<int> at(0, 80);
    const int gx = at(rng), gy = at(rng);
    grid.set_goal(gx, gx + 4, gy, gy + 4);
    const int32_t start[2] = {int32_t(at(rng)), int32_t(at(rng))};
    grid.unblock(start[0], start[1]);
    grid.unblock(gx, gy);
    SearchResult optimum = solve_and_check(grid, PlannerSpec::weighted_a(0, 1.0), start, nullptr);
    for (double w2 : {1.0, 1.5, 3.0}) {
      const std::vector<PlannerSpec> specs = {
          PlannerSpec::mra({0, 1}, 5.0, w2, 1),
          PlannerSpec::mra_queues({{0, 0}, {0, 1}, {1, 0}, {1, 1}}, 5.0, w2)};
      for (const PlannerSpec& spec : specs) {
        SearchResult r = solve_and_check(grid, spec, start, &rr);
        INFO("seed " << seed << " w2 " << w2);
        // MRA* is complete in the union space, which holds the anchor's: same verdict.
        REQUIRE(r.status == optimum.status);
        if (r.status != SearchStatus::kSolved) continue;
        REQUIRE(r.cost <= w2 * optimum.cost + 1e-9);
        if (w2 == 1.0) REQUIRE(r.cost == Approx(optimum.cost));
      }
    }
    solved += optimum.status == SearchStatus::kSolved;
  }
  // The maps are random: most must be solvable for the bound to have been tested at all.
  REQUIRE(solved >= 25);
}

TEST_CASE("the inadmissible heuristic alone is not bounded, which is why the anchor exists") {
  // Weighted A* on heuristic 1 with weight 1 is not optimal on some instance: the bound above
  // comes from the anchor, not from heuristic 1 being harmless.
  bool worse = false;
  for (uint32_t seed = 1; seed <= 40 && !worse; ++seed) {
    RegionGrid grid(90, 0.25, seed);
    grid.set_goal(70, 74, 70, 74);
    const int32_t start[2] = {2, 2};
    grid.unblock(2, 2);
    grid.unblock(70, 70);
    SearchResult optimum = solve_and_check(grid, PlannerSpec::weighted_a(0, 1.0), start, nullptr);
    SearchResult greedy = solve_and_check(grid, PlannerSpec::weighted_a(0, 1.0, 1), start, nullptr);
    if (optimum.status == SearchStatus::kSolved && greedy.status == SearchStatus::kSolved)
      worse = greedy.cost > optimum.cost + 1e-9;
  }
  REQUIRE(worse);
}

TEST_CASE("a queue on a heuristic the domain does not offer is an error") {
  RegionGrid grid(10, 0.0, 1);
  grid.set_goal(5, 5, 5, 5);
  const int32_t start[2] = {1, 1};
  MultiResolutionSearch<RegionGrid> engine(grid);
  SearchResult r = engine.solve(PlannerSpec::weighted_a(0, 2.0, 2), start, nullptr);
  REQUIRE(r.status == SearchStatus::kError);
  REQUIRE(r.error.find("heuristic 2") != std::string::npos);
}

TEST_CASE("keys that overflow to infinity before any goal is reached do not end the search") {
  // With no goal yet g(goal) is infinite, and a weighted key of a huge finite heuristic (the ABI
  // accepts any finite h) is infinite too: infinity <= infinity must not count as a goal within
  // the bound. The goal region is walled off, so the search must exhaust and fail.
  RegionGrid grid(12, 0.0, 1);
  grid.set_goal(9, 10, 9, 10);
  for (int i = 7; i < 12; ++i) {
    grid.block(i, 7);
    grid.block(7, i);
  }
  grid.scale_heuristics(1e308);
  const int32_t start[2] = {1, 1};
  RoundRobin rr;
  for (const PlannerSpec& spec :
       {PlannerSpec::weighted_a(0, 3.0), PlannerSpec::mra({0, 1}, 3.0, 3.0, 1)}) {
    MultiResolutionSearch<RegionGrid> engine(grid);
    SearchResult r = engine.solve(spec, start, spec.queues.size() > 1 ? &rr : nullptr);
    CHECK(r.status == SearchStatus::kNoPath);
    CHECK(r.total_expansions > 20);
  }
}

TEST_CASE("hitting max_expansions has its own status") {
  RegionGrid grid(60, 0.0, 1);
  grid.set_goal(50, 55, 50, 55);
  const int32_t start[2] = {1, 1};
  MultiResolutionSearch<RegionGrid> engine(grid);
  mra::search::SearchLimits limits;
  limits.max_expansions = 10;
  SearchResult r = engine.solve(PlannerSpec::weighted_a(0, 1.0), start, nullptr, limits);
  REQUIRE(r.status == SearchStatus::kExpansionLimit);
  REQUIRE(r.total_expansions == 10);
}

TEST_CASE("a trial after a much larger one expands and allocates as if run alone") {
  // The small problem: a short hop in one corner. The large one: A* across a 400x400 grid with
  // random walls, which grows every table to over ten thousand states.
  RegionGrid small_grid(400, 0.2, 3);
  small_grid.set_goal(12, 13, 12, 13);
  const int32_t small_start[2] = {2, 2};
  RegionGrid large_grid(400, 0.2, 3);
  for (RegionGrid* grid : {&small_grid, &large_grid}) {
    grid->unblock(2, 2);
    grid->unblock(12, 12);
    grid->unblock(0, 0);
    grid->unblock(398, 398);
  }
  large_grid.set_goal(398, 399, 398, 399);
  const int32_t large_start[2] = {0, 0};
  const PlannerSpec small_spec = PlannerSpec::mra({0, 1}, 3.0, 3.0, 1);

  RoundRobin rr;
  MultiResolutionSearch<RegionGrid> alone_engine(small_grid);
  const SearchResult alone = alone_engine.solve(small_spec, small_start, &rr);

  // One engine per domain object is the engine's contract; the large search runs on an engine
  // over an identical grid whose goal differs, then the small one on that same engine.
  MultiResolutionSearch<RegionGrid> engine(large_grid);
  const SearchResult large = engine.solve(PlannerSpec::weighted_a(0, 1.0), large_start, nullptr);
  REQUIRE(large.status == SearchStatus::kSolved);
  REQUIRE(large.generated > 10000);
  large_grid.set_goal(12, 13, 12, 13);
  const SearchResult after = engine.solve(small_spec, small_start, &rr);

  REQUIRE(alone.status == SearchStatus::kSolved);
  REQUIRE(after.status == SearchStatus::kSolved);
  REQUIRE(after.expansions == alone.expansions);
  REQUIRE(after.generated == alone.generated);
  REQUIRE(after.cost == alone.cost);
  // The tables hold what this search touched, not what the large one left behind.
  REQUIRE(after.memory_bytes == alone.memory_bytes);
  INFO("after " << after.memory_bytes << " large " << large.memory_bytes);
  REQUIRE(after.memory_bytes * 10 < large.memory_bytes);
}
