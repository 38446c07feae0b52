// The steppable engine (begin, step, status, result) and its observer, on real searches: grid2d
// compiled in, the round-robin plugin loaded for real.
#include <grid2d.hpp>
#include <support/domain_config.hpp>
#include <support/maps.hpp>
#include <support/search.hpp>
#include <support/temp_dir.hpp>

#include <catch2/catch.hpp>

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using mra::grid2d::Grid2D;
using mra::search::MraVariant;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::Scheduler;
using mra::search::SearchLimits;
using mra::search::SearchObserver;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using mra::test::random_problems;
using mra::test::RandomScheduler;
using mra::test::round_robin;

namespace {

Grid2D make_grid(const std::string& map, const std::string& resolutions = "[1, 7, 21]") {
  return mra::test::make_domain<Grid2D>(map, "resolutions: " + resolutions);
}
std::string config_map(const std::string& name) {
  return std::string(MRA_CONFIGS_DIR) + "/maps/" + name;
}

// Round-robin that asks for feedback, so the feedback branch of the loop runs too.
class LearningRoundRobin : public Scheduler {
 public:
  void reset(const mra_search_info&) override { next_ = 0; }
  uint32_t choose(const mra_queue_stats* stats, uint32_t n) override {
    for (uint32_t k = 0; k < n; ++k) {
      const uint32_t q = (next_ + k) % n;
      if (stats[q].size > 0) {
        next_ = q + 1;
        return q;
      }
    }
    return 0;
  }
  bool wants_feedback() const override { return true; }
  void feedback(uint32_t, const mra_queue_stats*, uint32_t) override { ++feedbacks; }
  uint64_t feedbacks = 0;

 private:
  uint32_t next_ = 0;
};

// One planner of the comparison, and a fresh scheduler for each of its runs.
struct Case {
  std::string name;
  PlannerSpec spec;
  int scheduler;  // 0: none, 1: round-robin plugin, 2: random, 3: learning round-robin
};

std::vector<Case> cases() {
  PlannerSpec shared = PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kSharedActions);
  PlannerSpec optimistic = PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kOptimistic);
  return {{"A*", PlannerSpec::weighted_a(0, 1.0), 0},
          {"WA-Low", PlannerSpec::weighted_a(0, 3.0), 0},
          {"WA-High", PlannerSpec::weighted_a(2, 3.0), 0},
          {"WA-MR", PlannerSpec::weighted_a_mr({0, 1, 2}, 3.0), 0},
          {"MRA* round-robin", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), 1},
          {"MRA* random", PlannerSpec::mra({0, 1, 2}, 10.0, 2.0), 2},
          {"MRA* learning", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), 3},
          {"MRA* shared_actions", shared, 1},
          {"MRA* optimistic", optimistic, 1}};
}

struct Schedulers {
  std::unique_ptr<mra::loader::AbiScheduler> plugin;
  std::unique_ptr<RandomScheduler> random;
  std::unique_ptr<LearningRoundRobin> learning;
  Scheduler* make(int kind) {
    switch (kind) {
      case 1: plugin = round_robin(); return plugin.get();
      case 2: random = std::make_unique<RandomScheduler>(17); return random.get();
      case 3: learning = std::make_unique<LearningRoundRobin>(); return learning.get();
    }
    return nullptr;
  }
};

// What the observer saw: one entry per on_expand, and each on_solution.
struct Expansion {
  uint32_t id;
  std::vector<int32_t> state;
  uint32_t queue;
  double g;
  bool operator==(const Expansion& o) const {
    return id == o.id && state == o.state && queue == o.queue && g == o.g;
  }
};
struct Solution {
  double cost;
  uint32_t path_length;
  uint64_t expansions;
};
struct Seen {
  uint32_t words = 2;
  std::vector<Expansion> expansions;
  std::vector<Solution> solutions;
};
SearchObserver observer_of(Seen& seen) {
  SearchObserver o;
  o.user = &seen;
  o.on_expand = [](void* user, uint32_t id, const int32_t* state, uint32_t queue, double g) {
    Seen& s = *static_cast<Seen*>(user);
    s.expansions.push_back({id, std::vector<int32_t>(state, state + s.words), queue, g});
  };
  o.on_solution = [](void* user, double cost, uint32_t path_length, uint64_t expansions) {
    static_cast<Seen*>(user)->solutions.push_back({cost, path_length, expansions});
  };
  return o;
}

// The same search, and the same counters and memory besides.
void require_same(const SearchResult& a, const SearchResult& b) {
  mra::test::require_same_search(a, b);
  REQUIRE(a.total_expansions == b.total_expansions);
  REQUIRE(a.repeat_expansions == b.repeat_expansions);
  REQUIRE(a.dropped == b.dropped);
  REQUIRE(a.path_length == b.path_length);
  REQUIRE(a.memory_bytes == b.memory_bytes);
}

}  // namespace

TEST_CASE("Stepping a search to its end gives the result of solve") {
  Grid2D grid = make_grid(config_map("quickstart.map"));
  const auto problems = random_problems(grid, 4, 5, "coarsest");
  for (const Case& c : cases()) {
    for (size_t i = 0; i < problems.size(); ++i) {
      INFO(c.name << " problem " << i);
      const auto& p = problems[i];
      grid.set_problem(p);
      Schedulers s1, s2;
      MultiResolutionSearch<Grid2D> solver(grid), stepper(grid);
      const SearchResult solved = solver.solve(c.spec, p.start.data(), s1.make(c.scheduler));
      REQUIRE(solved.status == SearchStatus::kSolved);
      stepper.begin(c.spec, p.start.data(), s2.make(c.scheduler));
      uint64_t steps = 0;
      while (stepper.step()) {
        ++steps;
        // The counters so far are readable between steps, one expansion per step.
        REQUIRE(stepper.running());
        REQUIRE(stepper.result().total_expansions == steps);
      }
      REQUIRE_FALSE(stepper.running());
      REQUIRE_FALSE(stepper.step());  // an ended search stays ended
      REQUIRE(stepper.status() == solved.status);
      REQUIRE(steps == solved.total_expansions);
      require_same(stepper.result(), solved);
      if (c.scheduler == 3) REQUIRE(s1.learning->feedbacks == s2.learning->feedbacks);
    }
  }
}

TEST_CASE("The observer sees every expansion in order, one per step, with its queue") {
  Grid2D grid = make_grid(config_map("quickstart.map"));
  const auto problems = random_problems(grid, 3, 9, "coarsest");
  for (const Case& c : cases()) {
    for (size_t i = 0; i < problems.size(); ++i) {
      INFO(c.name << " problem " << i);
      const auto& p = problems[i];
      grid.set_problem(p);
      Schedulers s1, s2;
      Seen by_solve, by_step;
      MultiResolutionSearch<Grid2D> engine(grid);
      const SearchResult r =
          engine.solve(c.spec, p.start.data(), s1.make(c.scheduler), {}, observer_of(by_solve));
      REQUIRE(r.status == SearchStatus::kSolved);
      REQUIRE(by_solve.expansions.size() == r.total_expansions);
      std::vector<uint64_t> per_queue(r.expansions.size(), 0);
      std::set<std::pair<uint32_t, uint32_t>> pairs;
      for (const Expansion& e : by_solve.expansions) {
        REQUIRE(e.queue < per_queue.size());
        ++per_queue[e.queue];
        // Each queue expands a state at most once (Theorem 1 of the paper; closed per queue).
        REQUIRE(pairs.insert({e.id, e.queue}).second);
      }
      REQUIRE(per_queue == r.expansions);

      // Stepping: each step that goes on is one on_expand, of the queue whose count it raised.
      engine.begin(c.spec, p.start.data(), s2.make(c.scheduler), {}, observer_of(by_step));
      std::vector<uint64_t> before = engine.result().expansions;
      while (engine.step()) {
        REQUIRE(by_step.expansions.size() == engine.result().total_expansions);
        const uint32_t q = by_step.expansions.back().queue;
        ++before[q];
        REQUIRE(engine.result().expansions == before);
        // The words handed to the hook are the engine's state.
        const int32_t* words = engine.state_words(by_step.expansions.back().id);
        REQUIRE(std::vector<int32_t>(words, words + 2) == by_step.expansions.back().state);
      }
      REQUIRE(by_step.expansions == by_solve.expansions);
    }
  }
}

TEST_CASE("A* expands states in order of f as the observer reports them") {
  Grid2D grid = make_grid(config_map("quickstart.map"));
  const auto problems = random_problems(grid, 3, 11, "finest");
  for (size_t i = 0; i < problems.size(); ++i) {
    INFO("problem " << i);
    const auto& p = problems[i];
    grid.set_problem(p);
    Seen seen;
    MultiResolutionSearch<Grid2D> engine(grid);
    const SearchResult r = engine.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr,
                                        {}, observer_of(seen));
    REQUIRE(r.status == SearchStatus::kSolved);
    REQUIRE(seen.expansions.size() == r.total_expansions);
    REQUIRE(seen.expansions.front().g == 0.0);
    REQUIRE(seen.expansions.front().state == p.start);
    // A consistent heuristic: f never drops along the expansions, and none exceeds the optimum.
    double f_before = 0.0;
    for (const Expansion& e : seen.expansions) {
      const double f = e.g + grid.heuristic(e.state[0], e.state[1]);
      REQUIRE(f >= f_before - 1e-9);
      REQUIRE(f <= r.cost + 1e-9);
      f_before = f;
    }
  }
}

TEST_CASE("on_solution fires once for a solved search and never without a path") {
  Grid2D grid = make_grid(config_map("quickstart.map"));
  const auto problems = random_problems(grid, 2, 3, "coarsest");
  for (const Case& c : cases()) {
    for (size_t i = 0; i < problems.size(); ++i) {
      INFO(c.name << " problem " << i);
      const auto& p = problems[i];
      grid.set_problem(p);
      Schedulers s;
      Seen seen;
      MultiResolutionSearch<Grid2D> engine(grid);
      const SearchResult r =
          engine.solve(c.spec, p.start.data(), s.make(c.scheduler), {}, observer_of(seen));
      REQUIRE(r.status == SearchStatus::kSolved);
      REQUIRE(seen.solutions.size() == 1);
      REQUIRE(seen.solutions[0].cost == r.cost);
      REQUIRE(seen.solutions[0].path_length == r.path_length);
      REQUIRE(seen.solutions[0].expansions == r.total_expansions);
    }
  }
  // Two rooms with a full wall between them: every queue runs dry.
  mra::test::TempDir dir("mra_test_engine_step_");
  const std::vector<std::string> rows(9, std::string(10, '.') + '@' + std::string(9, '.'));
  Grid2D rooms = make_grid(dir.write("two_rooms.map", mra::test::octile_map(rows)), "[1, 3]");
  const mra::sdk::Problem apart = mra::test::problem_of({1, 4}, {16, 4});
  rooms.set_problem(apart);
  const std::vector<Case> dry = {
      {"A*", PlannerSpec::weighted_a(0, 1.0), 0},
      {"WA-MR", PlannerSpec::weighted_a_mr({0, 1}, 3.0), 0},
      {"MRA* round-robin", PlannerSpec::mra({0, 1}, 3.0, 3.0), 1},
      {"MRA* optimistic", PlannerSpec::mra({0, 1}, 3.0, 3.0, 0, MraVariant::kOptimistic), 1}};
  for (const Case& c : dry) {
    INFO(c.name);
    Schedulers s;
    Seen seen;
    MultiResolutionSearch<Grid2D> engine(rooms);
    const SearchResult r =
        engine.solve(c.spec, apart.start.data(), s.make(c.scheduler), {}, observer_of(seen));
    REQUIRE(r.status == SearchStatus::kNoPath);
    REQUIRE(r.total_expansions > 0);
    REQUIRE(seen.expansions.size() == r.total_expansions);
    REQUIRE(seen.solutions.empty());
  }
}

TEST_CASE("Stepping stops at a termination and stays stopped") {
  Grid2D grid = make_grid(config_map("quickstart.map"));
  const auto problems = random_problems(grid, 1, 21, "finest");
  const auto& p = problems[0];
  grid.set_problem(p);
  MultiResolutionSearch<Grid2D> engine(grid);
  REQUIRE_FALSE(engine.step());  // nothing begun
  REQUIRE_FALSE(engine.running());

  SECTION("expansion limit") {
    SearchLimits limits;
    limits.max_expansions = 10;
    Seen seen;
    engine.begin(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr, limits,
                 observer_of(seen));
    REQUIRE(engine.running());
    int steps = 0;
    while (engine.step()) REQUIRE(++steps <= 10);  // bounded: a step that expands nothing fails
    REQUIRE(steps == 10);
    REQUIRE_FALSE(engine.running());
    REQUIRE_FALSE(engine.step());
    REQUIRE(engine.status() == SearchStatus::kExpansionLimit);
    REQUIRE(engine.result().total_expansions == 10);
    REQUIRE(seen.expansions.size() == 10);
    REQUIRE(seen.solutions.empty());
    REQUIRE(engine.result().path.empty());
  }
  SECTION("external stop") {
    SearchLimits limits;
    int polls = 0;
    limits.should_stop = [&polls] { return ++polls == 2; };  // polled at iterations 0 and 16
    // The cadence counts from each begin, whatever a search left unfinished before it.
    engine.begin(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr);
    for (int k = 0; k < 5; ++k) REQUIRE(engine.step());
    engine.begin(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr, limits);
    int steps = 0;
    while (engine.step()) REQUIRE(++steps <= 16);
    REQUIRE(steps == 16);
    REQUIRE(engine.status() == SearchStatus::kStopped);
    REQUIRE(polls == 2);
  }
  SECTION("a search the engine cannot run ends in begin") {
    Seen seen;
    engine.begin(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), p.start.data(), nullptr, {},
                 observer_of(seen));
    REQUIRE_FALSE(engine.running());
    REQUIRE_FALSE(engine.step());
    REQUIRE(engine.status() == SearchStatus::kError);
    REQUIRE(engine.result().error == "MRA* needs a scheduler");
    REQUIRE(seen.expansions.empty());
  }
  SECTION("a hook that throws ends the search as an error") {
    SearchObserver throwing;
    throwing.on_expand = [](void*, uint32_t, const int32_t*, uint32_t, double) {
      throw std::runtime_error("picture full");
    };
    const SearchResult r =
        engine.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr, {}, throwing);
    REQUIRE(r.status == SearchStatus::kError);
    REQUIRE(r.error == "picture full");
    REQUIRE(r.total_expansions == 0);
  }
  SECTION("a new begin replaces a search not stepped to its end") {
    engine.begin(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr);
    for (int k = 0; k < 5; ++k) REQUIRE(engine.step());
    engine.begin(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr);
    uint64_t steps = 0;
    while (engine.step()) REQUIRE(++steps == engine.result().total_expansions);
    MultiResolutionSearch<Grid2D> fresh(grid);
    require_same(engine.result(),
                 fresh.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr));
  }
}
