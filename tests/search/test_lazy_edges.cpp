// Lazy edge evaluation (search.hpp, "Lazy edges"): a grid compiled into the test whose walls lie
// between cells, so a move between two free cells can still be invalid. Eagerly the domain drops
// such moves from expand; lazily it returns every move to a free cell and edge_valid rejects the
// ones through a wall. Lazy searches must never return a move through a wall, and must find the
// same optimal cost (A*) and stay within the same bounds as the eager ones.
#include <support/round_robin.hpp>

#include <mra/search/search.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;

namespace {

// Cells (x, y) of an n x n grid, 4-connected. Resolution 0 moves one cell, resolution 1 three
// cells from a cell whose coordinates are multiples of 3 (its space). A move is valid when every
// cell it passes is free and it crosses no wall; walls lie on the unit edges between neighbours.
// Costs are the cells moved, heuristic 0 the Manhattan distance to the goal (consistent),
// heuristic 1 twice it.
class WalledGrid {
 public:
  WalledGrid(int32_t n, uint32_t seed, double wall_fraction, double block_fraction)
      : n_(n),
        blocked_(size_t(n) * n, false),
        wall_x_(size_t(n) * n, false),
        wall_y_(size_t(n) * n, false) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (size_t i = 0; i < blocked_.size(); ++i) {
      blocked_[i] = u(rng) < block_fraction;
      wall_x_[i] = u(rng) < wall_fraction;
      wall_y_[i] = u(rng) < wall_fraction;
    }
    blocked_[index(0, 0)] = blocked_[index(goal_x(), goal_y())] = false;
  }
  // A wall between (x, y) and (x + 1, y).
  void set_wall_x(int32_t x, int32_t y) { wall_x_[index(x, y)] = true; }
  void set_lazy(bool lazy) { lazy_ = lazy; }
  int32_t goal_x() const { return n_ - 1; }
  int32_t goal_y() const { return n_ - 1; }

  uint32_t state_words() const { return 2; }
  uint32_t max_successors() const { return 4; }
  uint32_t heuristic_count() const { return 2; }
  bool lazy_edges() const { return lazy_; }
  bool edge_valid(const int32_t* from, const int32_t* to) const {
    ++edge_checks_;
    return move_valid(from[0], from[1], to[0], to[1]);
  }

  void expand(const int32_t* s, uint32_t resolution, mra_successor_batch& out) const {
    const int32_t step = resolution == 0 ? 1 : 3;
    if (resolution == 1 && !coarse(s[0], s[1])) return;
    const int32_t moves[4][2] = {{step, 0}, {-step, 0}, {0, step}, {0, -step}};
    for (const auto& m : moves) {
      const int32_t x = s[0] + m[0], y = s[1] + m[1];
      if (!free(x, y)) continue;
      if (!lazy_ && !move_valid(s[0], s[1], x, y)) continue;
      const uint32_t i = out.count++;
      out.states[2 * i] = x;
      out.states[2 * i + 1] = y;
      out.costs[i] = step;
      heuristics(x, y, out.heuristics + size_t(i) * out.heuristic_count);
      out.space_masks[i] = mask(x, y);
      out.flags[i] = is_goal(x, y) ? MRA_STATE_FLAG_GOAL : 0u;
    }
  }
  void evaluate(const int32_t* s, double* h, uint32_t* space, uint32_t* flags) const {
    heuristics(s[0], s[1], h);
    *space = mask(s[0], s[1]);
    *flags = is_goal(s[0], s[1]) ? MRA_STATE_FLAG_GOAL : 0u;
  }

  // Whether the straight move between two cells of one row or column is valid.
  bool move_valid(int32_t x0, int32_t y0, int32_t x1, int32_t y1) const {
    if (!free(x0, y0) || !free(x1, y1)) return false;
    const int32_t dx = x1 > x0 ? 1 : x1 < x0 ? -1 : 0, dy = y1 > y0 ? 1 : y1 < y0 ? -1 : 0;
    for (int32_t x = x0, y = y0; x != x1 || y != y1; x += dx, y += dy) {
      const int32_t nx = x + dx, ny = y + dy;
      if (!free(nx, ny)) return false;
      if (dx != 0 && wall_x_[index(dx > 0 ? x : nx, y)]) return false;
      if (dy != 0 && wall_y_[index(x, dy > 0 ? y : ny)]) return false;
    }
    return true;
  }
  uint64_t edge_checks() const { return edge_checks_; }

 private:
  size_t index(int32_t x, int32_t y) const { return size_t(y) * n_ + x; }
  bool free(int32_t x, int32_t y) const {
    return x >= 0 && y >= 0 && x < n_ && y < n_ && !blocked_[index(x, y)];
  }
  bool coarse(int32_t x, int32_t y) const { return x % 3 == 0 && y % 3 == 0; }
  bool is_goal(int32_t x, int32_t y) const { return x == goal_x() && y == goal_y(); }
  uint32_t mask(int32_t x, int32_t y) const { return 1u | (coarse(x, y) ? 2u : 0u); }
  void heuristics(int32_t x, int32_t y, double* h) const {
    h[0] = std::abs(goal_x() - x) + std::abs(goal_y() - y);
    h[1] = 2.0 * h[0];
  }

  int32_t n_;
  std::vector<bool> blocked_, wall_x_, wall_y_;
  bool lazy_ = false;
  mutable uint64_t edge_checks_ = 0;
};

using mra::test::RoundRobin;

struct Planner {
  const char* name;
  PlannerSpec spec;
};

std::vector<Planner> planners() {
  return {{"A*", PlannerSpec::weighted_a(0, 1.0)},
          {"WA*", PlannerSpec::weighted_a(0, 2.0)},
          {"WA-MR", PlannerSpec::weighted_a_mr({0, 1}, 2.0)},
          {"MRA*", PlannerSpec::mra({0, 1}, 2.0, 1.5)},
          {"MRA* inadmissible queues", PlannerSpec::mra({0, 1}, 1.5, 2.0, 1)}};
}

SearchResult solve(const WalledGrid& grid, const PlannerSpec& spec) {
  MultiResolutionSearch<WalledGrid> engine(grid);
  RoundRobin scheduler;
  const int32_t start[2] = {0, 0};
  return engine.solve(spec, start, spec.anchored ? &scheduler : nullptr);
}

// Every move of the path is valid, and the path runs from the start to the goal.
void check_path(const WalledGrid& grid, const SearchResult& r) {
  REQUIRE(r.path_length >= 1);
  CHECK(r.path[0] == 0);
  CHECK(r.path[1] == 0);
  CHECK(r.path[2 * (r.path_length - 1)] == grid.goal_x());
  CHECK(r.path[2 * (r.path_length - 1) + 1] == grid.goal_y());
  double cost = 0;
  for (uint32_t i = 0; i + 1 < r.path_length; ++i) {
    const int32_t* a = r.path.data() + 2 * i;
    const int32_t* b = a + 2;
    INFO("move " << i << ": (" << a[0] << ", " << a[1] << ") -> (" << b[0] << ", " << b[1] << ")");
    CHECK(grid.move_valid(a[0], a[1], b[0], b[1]));
    cost += std::abs(b[0] - a[0]) + std::abs(b[1] - a[1]);
  }
  CHECK(cost == Approx(r.cost));
}

}  // namespace

TEST_CASE("a lazy search never returns the invalid edge that the cheapest moves cross", "[lazy]") {
  // An open 12 x 12 grid with a wall between columns 5 and 6: in `grid` over every row, in `gap`
  // over all but the top one. The cheapest paths of `gap` (cost 22) pass that gap, and many moves
  // of equal key cross the wall, which the lazy searches meet only when they verify an edge.
  WalledGrid grid(12, 1, 0.0, 0.0), gap(12, 1, 0.0, 0.0);
  for (int32_t y = 0; y < 12; ++y) grid.set_wall_x(5, y);
  for (int32_t y = 0; y < 11; ++y) gap.set_wall_x(5, y);
  gap.set_lazy(true);
  for (const Planner& p : planners()) {
    INFO(p.name);
    const SearchResult r = solve(gap, p.spec);
    REQUIRE(r.status == SearchStatus::kSolved);
    check_path(gap, r);
    CHECK(r.edges_invalid > 0);
    CHECK(r.cost <= p.spec.bound() * 22.0 + 1e-9);
  }
  // A* finds the optimum (22: the gap lies on a cheapest path) through the gap.
  const SearchResult a = solve(gap, PlannerSpec::weighted_a(0, 1.0));
  CHECK(a.cost == 22.0);
  // No crossing at all: the lazy searches find no path, as the eager ones.
  grid.set_lazy(true);
  for (const Planner& p : planners()) {
    INFO(p.name);
    CHECK(solve(grid, p.spec).status == SearchStatus::kNoPath);
  }
}

TEST_CASE("lazy and eager searches agree on random walled grids", "[lazy]") {
  int solved = 0, invalid_seen = 0;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    WalledGrid eager(24, seed, 0.25, 0.15), lazy(24, seed, 0.25, 0.15);
    lazy.set_lazy(true);
    const SearchResult optimum = solve(eager, PlannerSpec::weighted_a(0, 1.0));
    for (const Planner& p : planners()) {
      INFO("seed " << seed << ", " << p.name);
      const SearchResult e = solve(eager, p.spec), l = solve(lazy, p.spec);
      REQUIRE(e.status == optimum.status);
      REQUIRE(l.status == optimum.status);
      CHECK(l.error.empty());
      if (optimum.status != SearchStatus::kSolved) continue;
      ++solved;
      invalid_seen += l.edges_invalid > 0;
      check_path(lazy, l);
      CHECK(l.cost <= p.spec.bound() * optimum.cost + 1e-9);
      CHECK(l.goal_g >= l.cost - 1e-9);
      if (p.spec.bound() == 1.0) CHECK(l.cost == optimum.cost);
      // Eagerly no edge is verified; lazily each verification is one edge_valid call.
      CHECK(e.edges_verified == 0);
      CHECK(l.edges_verified > 0);
    }
  }
  CHECK(solved > 50);
  CHECK(invalid_seen > 50);
}

TEST_CASE("a lazy search checks fewer edges than an eager one generates", "[lazy]") {
  // What lazy evaluation is for: an eager expand checks every move it generates, a lazy search
  // only the edges of the states it expands (about one per expansion).
  WalledGrid eager(40, 7, 0.1, 0.1), lazy(40, 7, 0.1, 0.1);
  lazy.set_lazy(true);
  const PlannerSpec spec = PlannerSpec::weighted_a(0, 2.0);
  const SearchResult e = solve(eager, spec), l = solve(lazy, spec);
  REQUIRE(e.status == SearchStatus::kSolved);
  REQUIRE(l.status == SearchStatus::kSolved);
  CHECK(l.edges_verified <= l.total_expansions + l.edges_invalid + l.path_length);
  CHECK(l.edges_verified < 4 * e.total_expansions);
}
