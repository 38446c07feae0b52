// The host-side plugin loader (core/src/loader/plugin_loader.cpp) against real shared objects:
// the plain-C fixture domain (tests/loader/fixtures/line_domain.c) built in several broken and
// unbroken variants, and the bundled round_robin scheduler plugin.
#include <mra/loader/plugin_loader.hpp>
#include <mra/search/path_check.hpp>
#include <mra/search/search.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using Catch::Contains;
using mra::loader::AbiDomain;
using mra::loader::AbiScheduler;
using mra::loader::ConfigEntries;
using mra::loader::Plugin;
using mra::loader::PluginError;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;

static_assert(mra::search::is_domain<AbiDomain>::value, "AbiDomain models the domain concept");

namespace {

const std::string kFixtureDir = MRA_TEST_FIXTURE_DIR;
const std::string kBundledDir = MRA_TEST_BUNDLED_DIR;

// What the loader reports as a file's path: absolute and lexically normal.
std::string reported(const std::string& path) {
  return fs::absolute(fs::path(path)).lexically_normal().string();
}

ConfigEntries config(std::vector<std::pair<std::string, std::string>> entries = {}) {
  return ConfigEntries(std::move(entries), "");
}

std::string abi(unsigned major, unsigned minor) {
  return std::to_string(major) + "." + std::to_string(minor);
}
const std::string kHostAbi = abi(MRA_ABI_VERSION_MAJOR, MRA_ABI_VERSION_MINOR);

// Sets or unsets MRA_PLUGIN_PATH for one scope and restores what was there before.
class ScopedPluginPath {
 public:
  explicit ScopedPluginPath(const char* value) {
    if (const char* old = std::getenv("MRA_PLUGIN_PATH")) old_ = std::string(old);
    if (value)
      ::setenv("MRA_PLUGIN_PATH", value, 1);
    else
      ::unsetenv("MRA_PLUGIN_PATH");
  }
  ~ScopedPluginPath() {
    if (old_)
      ::setenv("MRA_PLUGIN_PATH", old_->c_str(), 1);
    else
      ::unsetenv("MRA_PLUGIN_PATH");
  }
  ScopedPluginPath(const ScopedPluginPath&) = delete;
  ScopedPluginPath& operator=(const ScopedPluginPath&) = delete;

 private:
  std::optional<std::string> old_;
};

// A fresh, empty directory, removed at the end of the scope.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("mra_test_loader_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// A host-owned successor batch of the capacity a domain asks for (or another one).
struct Batch {
  explicit Batch(uint32_t capacity)
      : states(capacity), costs(capacity), h(capacity), masks(capacity), flags(capacity) {
    batch = mra_successor_batch{sizeof(mra_successor_batch),
                                capacity,
                                0,
                                states.data(),
                                costs.data(),
                                h.data(),
                                masks.data(),
                                flags.data()};
  }
  mra_successor_batch& fresh() {
    batch.count = 0;
    return batch;
  }
  std::vector<int32_t> states;
  std::vector<double> costs, h;
  std::vector<uint32_t> masks, flags;
  mra_successor_batch batch{};
};

// Checks that `result.path` runs from `start` to `goal` through real edges of `domain` that
// some queue of `spec` may take (a resolution's actions only from states in its space, as the
// engine applies them), and that their costs add up to `result.cost`. Then also runs the
// project's own independent checker, mra::search::check_path.
void check_path(const AbiDomain& domain, const PlannerSpec& spec, const SearchResult& result,
                int32_t start, int32_t goal) {
  REQUIRE(result.status == SearchStatus::kSolved);
  CHECK(result.goal_g >= result.cost - 1e-9);
  REQUIRE(result.path_length >= 1);
  REQUIRE(result.path.size() == result.path_length * size_t(domain.state_words()));
  CHECK(result.path.front() == start);
  CHECK(result.path.back() == goal);
  Batch batch(domain.max_successors());
  double total = 0.0;
  for (uint32_t i = 0; i + 1 < result.path_length; ++i) {
    const int32_t* from = &result.path[i];
    const int32_t to = result.path[i + 1];
    double h;
    uint32_t space, flags;
    domain.evaluate(from, &h, &space, &flags);
    double best = std::numeric_limits<double>::infinity();
    for (uint32_t r = 0; r < domain.resolution_count(); ++r) {
      if ((((spec.action_resolutions() & space) >> r) & 1u) == 0) continue;
      mra_successor_batch& out = batch.fresh();
      domain.expand(from, r, out);
      for (uint32_t k = 0; k < out.count; ++k)
        if (out.states[k] == to) best = std::min(best, out.costs[k]);
    }
    INFO("edge " << domain.state_to_text(from) << " -> x=" << to);
    REQUIRE(std::isfinite(best));
    total += best;
  }
  CHECK(total == Approx(result.cost));

  mra::search::PathCheck check = mra::search::check_path(
      domain, result.path, result.path_length, &start, result.cost, spec.action_resolutions());
  INFO(check.reason);
  CHECK(check.ok);
}

// The fixture's test-only instance counters (see FIXTURE_COUNTERS_ID in line_domain.c).
struct FixtureCounters {
  uint32_t struct_size;
  int32_t live;
  uint32_t created;
  uint32_t out_of_space_expansions;
};
int32_t live_instances(const Plugin& plugin) {
  auto* c = static_cast<const FixtureCounters*>(
      plugin.entry().get_factory("mra.test.fixture_counters/1"));
  REQUIRE(c != nullptr);
  REQUIRE(c->struct_size == sizeof(FixtureCounters));
  return __atomic_load_n(&c->live, __ATOMIC_SEQ_CST);
}
uint32_t created_instances(const Plugin& plugin) {
  auto* c = static_cast<const FixtureCounters*>(
      plugin.entry().get_factory("mra.test.fixture_counters/1"));
  REQUIRE(c != nullptr);
  return __atomic_load_n(&c->created, __ATOMIC_SEQ_CST);
}
uint32_t out_of_space_expansions(const Plugin& plugin) {
  auto* c = static_cast<const FixtureCounters*>(
      plugin.entry().get_factory("mra.test.fixture_counters/1"));
  REQUIRE(c != nullptr);
  return __atomic_load_n(&c->out_of_space_expansions, __ATOMIC_SEQ_CST);
}

std::vector<std::string> ids_of(const std::vector<Plugin>& plugins) {
  std::vector<std::string> ids;
  for (const Plugin& p : plugins) ids.push_back(p.id());
  return ids;
}

}  // namespace

// ---- loading a good plugin ---------------------------------------------------------------

TEST_CASE("the plain-C domain plugin loads and reports its entry", "[loader]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  CHECK(plugin.id() == "mra.test.c_domain");
  CHECK(plugin.kind_name() == "domain");
  CHECK(plugin.entry().kind == MRA_PLUGIN_KIND_DOMAIN);
  CHECK(std::string(plugin.entry().version) == "0.3.1");
  CHECK(std::string(plugin.entry().description).find("plain C") != std::string::npos);
  CHECK(plugin.entry().abi_major == MRA_ABI_VERSION_MAJOR);
  CHECK(plugin.entry().abi_minor == MRA_ABI_VERSION_MINOR);
  CHECK(plugin.entry().struct_size == sizeof(mra_plugin_entry));
  CHECK(plugin.path() == reported(MRA_TEST_C_DOMAIN));
  CHECK(plugin.domain_factory().struct_size == sizeof(mra_domain_factory));
  CHECK(plugin.entry().get_factory("mra.no_such_factory/1") == nullptr);
  CHECK_THROWS_WITH(plugin.scheduler_factory(), Contains(plugin.path()) &&
                                                    Contains("'mra.test.c_domain'") &&
                                                    Contains("is not a scheduler plugin") &&
                                                    Contains(MRA_SCHEDULER_FACTORY_ID));
}

TEST_CASE("a relative plugin path is made absolute", "[loader]") {
  fs::path relative = fs::relative(fs::path(MRA_TEST_C_DOMAIN), fs::current_path());
  REQUIRE(relative.is_relative());
  Plugin plugin = Plugin::load(relative.string());
  CHECK(fs::path(plugin.path()).is_absolute());
  CHECK(plugin.path() == reported(MRA_TEST_C_DOMAIN));
}

TEST_CASE("copies of a plugin share one loaded library that outlives them", "[loader]") {
  Plugin a = Plugin::load(MRA_TEST_C_DOMAIN);
  Plugin b = Plugin::load(MRA_TEST_C_DOMAIN);
  Plugin c = a;
  CHECK(&a.entry() == &b.entry());  // dlopen of the same file: one image
  CHECK(&a.entry() == &c.entry());

  // The domain keeps the library loaded after every Plugin object is gone.
  std::optional<AbiDomain> domain;
  {
    Plugin temporary = Plugin::load(MRA_TEST_C_DOMAIN);
    domain.emplace(temporary, config({{"length", "8"}}));
  }
  a = Plugin();
  b = Plugin();
  c = Plugin();
  int32_t x = 5;
  CHECK(domain->state_to_text(&x) == "x=5");
  CHECK(domain->plugin().id() == "mra.test.c_domain");
}

// ---- AbiDomain -------------------------------------------------------------------------------

TEST_CASE("AbiDomain destroys the instance it created", "[loader][domain]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  const int32_t live = live_instances(plugin);
  const uint32_t created = created_instances(plugin);
  {
    AbiDomain a(plugin, config());
    AbiDomain b(plugin, config({{"length", "3"}}));
    CHECK(live_instances(plugin) == live + 2);
    CHECK(created_instances(plugin) == created + 2);
  }
  CHECK(live_instances(plugin) == live);
  // A refused configuration creates nothing.
  CHECK_THROWS_AS(AbiDomain(plugin, config({{"colour", "red"}})), PluginError);
  CHECK(created_instances(plugin) == created + 2);
  CHECK(live_instances(plugin) == live);
}

TEST_CASE("AbiDomain: create, info and problems of the C domain", "[loader][domain]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  AbiDomain domain(plugin, config({{"length", "20"}}));
  CHECK(domain.state_words() == 1);
  CHECK(domain.max_successors() == 2);
  CHECK(domain.resolution_count() == 2);
  CHECK(domain.resolution_names() == (std::vector<std::string>{"1", "2"}));
  CHECK(domain.raw() != nullptr);
  CHECK(domain.raw()->struct_size == sizeof(mra_domain));
  CHECK(domain.render_extension() == nullptr);
  CHECK_THROWS_WITH(domain.render_png(mra_render_request{}),
                    Contains("'mra.test.c_domain'") && Contains("cannot render"));

  REQUIRE(domain.load_problems(
              config({{"kind", "fixed"}, {"start", "3, 0,19"}, {"goal", "17,19,2"}})) == 3);
  AbiDomain::Problem p0 = domain.problem(0);
  CHECK(p0.start == std::vector<int32_t>{3});
  CHECK(p0.goal == std::vector<int32_t>{17});
  CHECK(p0.reference_cost == 14.0);
  AbiDomain::Problem p2 = domain.problem(2);
  CHECK(p2.start == std::vector<int32_t>{19});
  CHECK(p2.goal == std::vector<int32_t>{2});
  CHECK(p2.reference_cost == 17.0);
  CHECK_THROWS_AS(domain.problem(3), PluginError);
  CHECK_THROWS_WITH(domain.problem(3), Contains("problem_get failed"));

  // A new load replaces the list.
  REQUIRE(domain.load_problems(config({{"kind", "fixed"}, {"start", "1"}, {"goal", "4"}})) == 1);
  CHECK(domain.problem(0).goal == std::vector<int32_t>{4});
  CHECK_THROWS_AS(domain.problem(1), PluginError);

  domain.set_problem(p0.start.data(), p0.goal.data());
  int32_t x = 5;
  CHECK(domain.state_to_text(&x) == "x=5");
  x = -3;
  CHECK(domain.state_to_text(&x) == "x=-3");
}

TEST_CASE("AbiDomain: plugin error messages come through", "[loader][domain]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);

  SECTION("unknown config key") {
    CHECK_THROWS_AS(AbiDomain(plugin, config({{"width", "3"}})), PluginError);
    CHECK_THROWS_WITH(AbiDomain(plugin, config({{"length", "9"}, {"width", "3"}})),
                      Contains("unknown key 'width'"));
  }
  SECTION("bad config value") {
    CHECK_THROWS_WITH(AbiDomain(plugin, config({{"length", "zero"}})),
                      Contains("key 'length'") && Contains("'zero'"));
    CHECK_THROWS_WITH(AbiDomain(plugin, config({{"length", "0"}})), Contains("key 'length'"));
  }
  SECTION("bad problems") {
    AbiDomain domain(plugin, config({{"length", "10"}}));
    CHECK_THROWS_WITH(domain.load_problems(config({{"kind", "fixed"}, {"seed", "1"}})),
                      Contains("loading problems failed") && Contains("unknown key 'seed'"));
    CHECK_THROWS_WITH(
        domain.load_problems(config({{"kind", "random"}, {"start", "1"}, {"goal", "2"}})),
        Contains("key 'kind'") && Contains("'random'"));
    CHECK_THROWS_WITH(domain.load_problems(config({{"kind", "fixed"}, {"start", "1"}})),
                      Contains("missing required key 'goal'"));
    CHECK_THROWS_WITH(
        domain.load_problems(config({{"kind", "fixed"}, {"start", "1,2"}, {"goal", "3"}})),
        Contains("equally many"));
    CHECK_THROWS_WITH(
        domain.load_problems(config({{"kind", "fixed"}, {"start", "1"}, {"goal", "10"}})),
        Contains("outside the line"));
  }
  SECTION("bad problem") {
    AbiDomain domain(plugin, config({{"length", "10"}}));
    int32_t start = 2, goal = 10;
    CHECK_THROWS_WITH(domain.set_problem(&start, &goal),
                      Contains("set_problem failed") && Contains("goal 10 is outside the line"));
    start = -1;
    goal = 3;
    CHECK_THROWS_WITH(domain.set_problem(&start, &goal), Contains("start -1"));
  }
}

TEST_CASE("AbiDomain: expand and evaluate through the domain concept", "[loader][domain]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  AbiDomain domain(plugin, config({{"length", "10"}}));
  int32_t start = 4, goal = 7;
  domain.set_problem(&start, &goal);
  Batch batch(domain.max_successors());

  SECTION("resolution 0 moves by 1") {
    mra_successor_batch& out = batch.fresh();
    domain.expand(&start, 0, out);
    REQUIRE(out.count == 2);
    CHECK(out.states[0] == 3);
    CHECK(out.states[1] == 5);
    CHECK(out.costs[0] == 1.0);
    CHECK(out.costs[1] == 1.0);
    CHECK(out.heuristics[0] == 4.0);
    CHECK(out.heuristics[1] == 2.0);
    CHECK(out.space_masks[0] == 1u);  // odd: resolution 0 only
    CHECK(out.space_masks[1] == 1u);
    CHECK(out.flags[0] == 0u);
  }
  SECTION("resolution 1 moves by 2 and stays in its space") {
    mra_successor_batch& out = batch.fresh();
    domain.expand(&start, 1, out);
    REQUIRE(out.count == 2);
    CHECK(out.states[0] == 2);
    CHECK(out.states[1] == 6);
    CHECK(out.costs[0] == 2.0);
    CHECK(out.space_masks[0] == 3u);
    CHECK(out.space_masks[1] == 3u);
    CHECK(out.heuristics[1] == 1.0);
  }
  SECTION("the goal is flagged") {
    int32_t six = 6;
    mra_successor_batch& out = batch.fresh();
    domain.expand(&six, 0, out);
    REQUIRE(out.count == 2);
    CHECK(out.states[1] == 7);
    CHECK(out.flags[1] == MRA_STATE_FLAG_GOAL);
    CHECK(out.heuristics[1] == 0.0);
  }
  SECTION("the line ends") {
    int32_t zero = 0, nine = 9;
    domain.expand(&zero, 0, batch.fresh());
    REQUIRE(batch.batch.count == 1);
    CHECK(batch.states[0] == 1);
    domain.expand(&nine, 0, batch.fresh());
    REQUIRE(batch.batch.count == 1);
    CHECK(batch.states[0] == 8);
  }
  SECTION("evaluate") {
    double h;
    uint32_t space, flags;
    domain.evaluate(&start, &h, &space, &flags);
    CHECK(h == 3.0);
    CHECK(space == 3u);
    CHECK(flags == 0u);
    domain.evaluate(&goal, &h, &space, &flags);
    CHECK(h == 0.0);
    CHECK(space == 1u);
    CHECK(flags == MRA_STATE_FLAG_GOAL);
  }
  SECTION("a resolution's actions apply outside its space too") {
    // The ABI allows it (a path check does it); the fixture counts it so that the searches
    // below can show that the engine itself never does.
    int32_t odd = 5;
    const uint32_t before = out_of_space_expansions(plugin);
    mra_successor_batch& out = batch.fresh();
    domain.expand(&odd, 1, out);
    REQUIRE(out.count == 2);
    CHECK(out.states[0] == 3);
    CHECK(out.states[1] == 7);
    CHECK(out.costs[1] == 2.0);
    CHECK(out.space_masks[1] == 1u);
    CHECK(out.flags[1] == MRA_STATE_FLAG_GOAL);
    CHECK(out_of_space_expansions(plugin) == before + 1);
  }
  SECTION("failed statuses become exceptions") {
    CHECK_THROWS_WITH(domain.expand(&start, 2, batch.fresh()),
                      Contains("expand failed") && Contains("invalid argument"));
    int32_t outside = 10;  // the line is 0..9
    CHECK_THROWS_WITH(domain.expand(&outside, 0, batch.fresh()), Contains("invalid argument"));
    Batch small(1);
    CHECK_THROWS_WITH(domain.expand(&start, 0, small.fresh()), Contains("buffer too small"));
    CHECK(small.batch.count <= small.batch.capacity);
  }
}

// ---- searches through the ABI ----------------------------------------------------------------

TEST_CASE("A* over the C domain finds the optimal path", "[loader][search]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  AbiDomain domain(plugin, config({{"length", "40"}}));
  REQUIRE(domain.load_problems(config(
              {{"kind", "fixed"}, {"start", "3,30,11,0,7"}, {"goal", "17,2,11,39,8"}})) == 5);
  MultiResolutionSearch<AbiDomain> search(domain);
  const PlannerSpec spec = PlannerSpec::weighted_a(0, 1.0);
  for (uint32_t i = 0; i < 5; ++i) {
    AbiDomain::Problem p = domain.problem(i);
    domain.set_problem(p.start.data(), p.goal.data());
    const uint32_t out_of_space = out_of_space_expansions(plugin);
    SearchResult result = search.solve(spec, p.start.data(), nullptr);
    CHECK(out_of_space_expansions(plugin) == out_of_space);
    INFO("problem " << i << ": " << p.start[0] << " -> " << p.goal[0] << ": " << result.error);
    REQUIRE(result.status == SearchStatus::kSolved);
    CHECK(result.cost == Approx(std::abs(p.goal[0] - p.start[0])));
    CHECK(result.cost == Approx(p.reference_cost));
    CHECK(result.path_length == uint32_t(std::abs(p.goal[0] - p.start[0])) + 1);
    check_path(domain, spec, result, p.start[0], p.goal[0]);
  }
}

TEST_CASE("MRA* over the C domain with the round_robin scheduler plugin", "[loader][search]") {
  Plugin domain_plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  Plugin scheduler_plugin = Plugin::load(MRA_TEST_ROUND_ROBIN);
  REQUIRE(scheduler_plugin.id() == "round_robin");
  REQUIRE(scheduler_plugin.kind_name() == "scheduler");
  AbiDomain domain(domain_plugin, config({{"length", "64"}}));
  AbiScheduler scheduler(scheduler_plugin, config(), 7);
  CHECK_FALSE(scheduler.wants_feedback());

  MultiResolutionSearch<AbiDomain> search(domain);
  const PlannerSpec spec = PlannerSpec::mra({0, 1}, 2.0, 2.0);
  const std::vector<std::pair<int32_t, int32_t>> problems = {{0, 63},  {2, 40}, {41, 3},
                                                             {10, 11}, {5, 5},  {62, 1}};
  for (const auto& [start, goal] : problems) {
    domain.set_problem(&start, &goal);
    const uint32_t out_of_space = out_of_space_expansions(domain_plugin);
    SearchResult result = search.solve(spec, &start, &scheduler);
    CHECK(out_of_space_expansions(domain_plugin) == out_of_space);  // queues respect spaces
    INFO(start << " -> " << goal << ": " << result.error);
    REQUIRE(result.status == SearchStatus::kSolved);
    const double optimal = std::abs(goal - start);
    CHECK(result.cost <= 2.0 * optimal + 1e-9);
    CHECK(result.cost >= optimal - 1e-9);
    REQUIRE(result.expansions.size() == 3);
    check_path(domain, spec, result, start, goal);
  }
}

TEST_CASE("AbiScheduler drives the round_robin plugin", "[loader][scheduler]") {
  Plugin plugin = Plugin::load(MRA_TEST_ROUND_ROBIN);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<mra_queue_stats> stats(3,
                                     mra_queue_stats{sizeof(mra_queue_stats), 0, 1, 0, 1.0, 1.0});
  AbiScheduler scheduler(plugin, config(), 1);
  scheduler.reset(3);
  CHECK(scheduler.choose(stats.data(), 3) == 0);
  CHECK(scheduler.choose(stats.data(), 3) == 1);
  stats[2].size = 0;
  stats[2].min_key = stats[2].min_h = inf;
  CHECK(scheduler.choose(stats.data(), 3) == 0);  // skips the empty queue 2
  scheduler.reset(3);
  CHECK(scheduler.choose(stats.data(), 3) == 0);
  for (auto& s : stats) s.size = 0;
  CHECK_THROWS_WITH(scheduler.choose(stats.data(), 3),
                    Contains("scheduler 'round_robin' choose failed"));

  CHECK_THROWS_WITH(AbiScheduler(plugin, config({{"mode", "fast"}}), 1),
                    Contains("unknown key 'mode'"));
  CHECK_THROWS_WITH(plugin.domain_factory(), Contains("is not a domain plugin"));
  CHECK_THROWS_WITH(AbiDomain(plugin, config()),
                    Contains(reported(MRA_TEST_ROUND_ROBIN)) && Contains("is not a domain plugin"));
  Plugin domain_plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  CHECK_THROWS_WITH(AbiScheduler(domain_plugin, config(), 1),
                    Contains("is not a scheduler plugin"));
}

TEST_CASE("instances of one plugin search concurrently on different threads", "[loader][search]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  std::atomic<int> solved{0};
  auto work = [&](int32_t offset) {
    AbiDomain domain(plugin, config({{"length", "200"}}));
    MultiResolutionSearch<AbiDomain> search(domain);
    for (int32_t goal = 100; goal < 200; goal += 10) {
      int32_t start = offset;
      domain.set_problem(&start, &goal);
      SearchResult r = search.solve(PlannerSpec::weighted_a(0, 1.0), &start, nullptr);
      if (r.status == SearchStatus::kSolved && r.cost == double(goal - start)) ++solved;
    }
  };
  std::thread t1(work, 0), t2(work, 7);
  t1.join();
  t2.join();
  CHECK(solved == 20);
}

// ---- refusals ------------------------------------------------------------------------------

TEST_CASE("a plugin of another ABI major is refused, naming both versions", "[loader][refuse]") {
  const std::string path = reported(MRA_TEST_WRONG_MAJOR);
  CHECK_THROWS_AS(Plugin::load(MRA_TEST_WRONG_MAJOR), PluginError);
  CHECK_THROWS_WITH(
      Plugin::load(MRA_TEST_WRONG_MAJOR),
      Contains(path) && Contains("incompatible ABI major version") &&
          Contains("plugin ABI " + abi(MRA_ABI_VERSION_MAJOR + 1, MRA_ABI_VERSION_MINOR)) &&
          Contains("host ABI " + kHostAbi));
}

TEST_CASE("a plugin of a newer ABI minor is refused, naming both versions", "[loader][refuse]") {
  const std::string path = reported(MRA_TEST_NEWER_MINOR);
  CHECK_THROWS_AS(Plugin::load(MRA_TEST_NEWER_MINOR), PluginError);
  CHECK_THROWS_WITH(
      Plugin::load(MRA_TEST_NEWER_MINOR),
      Contains(path) && Contains("newer host") &&
          Contains("plugin ABI " + abi(MRA_ABI_VERSION_MAJOR, MRA_ABI_VERSION_MINOR + 1)) &&
          Contains("host ABI " + kHostAbi));
}

TEST_CASE("a shared object without the entry symbol is refused", "[loader][refuse]") {
  CHECK_THROWS_AS(Plugin::load(MRA_TEST_NO_ENTRY), PluginError);
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_NO_ENTRY), Contains(reported(MRA_TEST_NO_ENTRY)) &&
                                                         Contains("not an mra plugin") &&
                                                         Contains("'" MRA_PLUGIN_ENTRY_SYMBOL "'"));
}

TEST_CASE("a failing create becomes a PluginError carrying the plugin's message",
          "[loader][refuse]") {
  Plugin plugin = Plugin::load(MRA_TEST_FAILING_CREATE);  // loading itself is fine
  CHECK(plugin.id() == "mra.test.failing_create");
  CHECK_THROWS_AS(AbiDomain(plugin, config()), PluginError);
  CHECK_THROWS_WITH(AbiDomain(plugin, config({{"length", "4"}})),
                    Contains("fixture: create refused on purpose"));
}

TEST_CASE("a plugin of an unknown kind is refused", "[loader][refuse]") {
  CHECK_THROWS_AS(Plugin::load(MRA_TEST_UNKNOWN_KIND), PluginError);
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_UNKNOWN_KIND),
                    Contains(reported(MRA_TEST_UNKNOWN_KIND)) && Contains("unknown plugin kind 7"));
}

TEST_CASE("an entry whose struct_size stops before get_factory is refused", "[loader][refuse]") {
  CHECK_THROWS_AS(Plugin::load(MRA_TEST_TRUNCATED_ENTRY), PluginError);
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_TRUNCATED_ENTRY),
                    Contains(reported(MRA_TEST_TRUNCATED_ENTRY)) && Contains("malformed entry"));
}

TEST_CASE("a domain whose get_info is unusable is refused", "[loader][refuse]") {
  Plugin bad = Plugin::load(MRA_TEST_BAD_INFO);
  CHECK_THROWS_AS(AbiDomain(bad, config()), PluginError);
  CHECK_THROWS_WITH(AbiDomain(bad, config()), Contains(reported(MRA_TEST_BAD_INFO)) &&
                                                  Contains("invalid domain description"));
  Plugin failing = Plugin::load(MRA_TEST_FAILING_INFO);
  CHECK_THROWS_WITH(AbiDomain(failing, config()),
                    Contains("get_info failed") && Contains("internal error"));
}

// When get_info fails or describes an invalid domain, the AbiDomain constructor throws after
// create succeeded; it must destroy the instance itself, since no destructor runs.
TEST_CASE("a domain refused after create is destroyed", "[loader][refuse]") {
  for (const char* path : {MRA_TEST_BAD_INFO, MRA_TEST_FAILING_INFO}) {
    Plugin plugin = Plugin::load(path);
    const int32_t live = live_instances(plugin);
    CHECK_THROWS_AS(AbiDomain(plugin, config()), PluginError);
    INFO(path);
    CHECK(live_instances(plugin) == live);
  }
}

TEST_CASE("a missing plugin file is refused with its path", "[loader][refuse]") {
  CHECK_THROWS_AS(Plugin::load("/nonexistent/mra/nothing.so"), PluginError);
  CHECK_THROWS_WITH(Plugin::load("/nonexistent/mra/nothing.so"),
                    Contains("/nonexistent/mra/nothing.so") && Contains("no such plugin file"));
  // A relative path is reported as the absolute path that was tried.
  CHECK_THROWS_WITH(Plugin::load("no_such_dir/nothing.so"),
                    Contains((fs::current_path() / "no_such_dir" / "nothing.so").string()));
}

TEST_CASE("a file that is not a shared object is refused with its path", "[loader][refuse]") {
  TempDir dir;
  const fs::path fake = dir.path() / "fake.so";
  std::ofstream(fake) << "not an ELF file\n";
  CHECK_THROWS_WITH(Plugin::load(fake.string()),
                    Contains(fake.string()) && Contains("cannot load shared object"));
}

// ---- find_plugin ---------------------------------------------------------------------------

TEST_CASE("find_plugin resolves ids and paths", "[loader][find]") {
  const std::vector<std::string> dirs = {kFixtureDir, kBundledDir};
  SECTION("by id") {
    Plugin p = mra::loader::find_plugin("mra.test.c_domain", "", dirs, MRA_PLUGIN_KIND_DOMAIN);
    CHECK(p.path() == reported(MRA_TEST_C_DOMAIN));
    Plugin s = mra::loader::find_plugin("round_robin", "", dirs, MRA_PLUGIN_KIND_SCHEDULER);
    CHECK(s.path() == reported(MRA_TEST_ROUND_ROBIN));
  }
  SECTION("by a path relative to the experiment directory") {
    Plugin p =
        mra::loader::find_plugin("fixture_c_domain.so", kFixtureDir, {}, MRA_PLUGIN_KIND_DOMAIN);
    CHECK(p.id() == "mra.test.c_domain");
    const std::string parent = fs::path(kFixtureDir).parent_path().string();
    Plugin q = mra::loader::find_plugin("fixtures/fixture_c_domain.so", parent, {},
                                        MRA_PLUGIN_KIND_DOMAIN);
    CHECK(q.path() == reported(MRA_TEST_C_DOMAIN));
  }
  SECTION("by an absolute path") {
    Plugin p =
        mra::loader::find_plugin(MRA_TEST_C_DOMAIN, "/somewhere/else", {}, MRA_PLUGIN_KIND_DOMAIN);
    CHECK(p.path() == reported(MRA_TEST_C_DOMAIN));
  }
}

TEST_CASE("find_plugin with an unknown id names the id and where it looked", "[loader][find]") {
  CHECK_THROWS_AS(
      mra::loader::find_plugin("com.example.nope", "", {kFixtureDir}, MRA_PLUGIN_KIND_DOMAIN),
      PluginError);
  CHECK_THROWS_WITH(
      mra::loader::find_plugin("com.example.nope", "", {kFixtureDir}, MRA_PLUGIN_KIND_DOMAIN),
      Contains("'com.example.nope'") && Contains("no domain plugin") && Contains(kFixtureDir));
  CHECK_THROWS_WITH(mra::loader::find_plugin("com.example.nope", "", {}, MRA_PLUGIN_KIND_SCHEDULER),
                    Contains("'com.example.nope'") && Contains("no scheduler plugin"));
  // A plugin that failed to load does not count as found, even by its id.
  CHECK_THROWS_WITH(
      mra::loader::find_plugin("mra.test.wrong_major", "", {kFixtureDir}, MRA_PLUGIN_KIND_DOMAIN),
      Contains("'mra.test.wrong_major'"));
  CHECK_THROWS_WITH(mra::loader::find_plugin("missing.so", kFixtureDir, {}, MRA_PLUGIN_KIND_DOMAIN),
                    Contains(kFixtureDir + "/missing.so") && Contains("no such plugin file"));
}

TEST_CASE("find_plugin refuses a plugin of the wrong kind", "[loader][find]") {
  const std::vector<std::string> dirs = {kFixtureDir, kBundledDir};
  const std::string domain_path = reported(MRA_TEST_C_DOMAIN);
  CHECK_THROWS_AS(
      mra::loader::find_plugin("mra.test.c_domain", "", dirs, MRA_PLUGIN_KIND_SCHEDULER),
      PluginError);
  CHECK_THROWS_WITH(
      mra::loader::find_plugin("mra.test.c_domain", "", dirs, MRA_PLUGIN_KIND_SCHEDULER),
      Contains(domain_path) && Contains("is a domain plugin, expected a scheduler plugin"));
  CHECK_THROWS_WITH(mra::loader::find_plugin(MRA_TEST_C_DOMAIN, "", {}, MRA_PLUGIN_KIND_SCHEDULER),
                    Contains("is a domain plugin, expected a scheduler plugin"));
  CHECK_THROWS_WITH(mra::loader::find_plugin("round_robin", "", dirs, MRA_PLUGIN_KIND_DOMAIN),
                    Contains("'round_robin' is a scheduler plugin, expected a domain plugin"));
}

// ---- discovery -------------------------------------------------------------------------------

TEST_CASE("discover_plugins finds the good fixtures and reports the bad ones",
          "[loader][discover]") {
  std::vector<std::string> problems;
  std::vector<Plugin> plugins = mra::loader::discover_plugins({kFixtureDir}, &problems);
  // Loading checks only the entry, so the fixtures that fail later still load. Sorted by file
  // name: fixture_bad_info, fixture_c_domain, fixture_failing_create, fixture_failing_info.
  CHECK(ids_of(plugins) ==
        (std::vector<std::string>{"mra.test.bad_info", "mra.test.c_domain",
                                  "mra.test.failing_create", "mra.test.failing_info"}));
  REQUIRE(problems.size() == 5);
  // Also sorted by file name.
  CHECK_THAT(problems[0], Contains(reported(MRA_TEST_NEWER_MINOR)) && Contains("newer host"));
  CHECK_THAT(problems[1], Contains(reported(MRA_TEST_NO_ENTRY)) && Contains("'mra_entry'"));
  CHECK_THAT(problems[2], Contains(reported(MRA_TEST_TRUNCATED_ENTRY)) && Contains("malformed"));
  CHECK_THAT(problems[3],
             Contains(reported(MRA_TEST_UNKNOWN_KIND)) && Contains("unknown plugin kind"));
  CHECK_THAT(problems[4], Contains(reported(MRA_TEST_WRONG_MAJOR)) && Contains("ABI major"));

  // Without a problems list the bad files are skipped silently.
  CHECK(mra::loader::discover_plugins({kFixtureDir}).size() == 4);
}

TEST_CASE("discover_plugins walks several directories and skips what is not a plugin",
          "[loader][discover]") {
  TempDir dir;
  fs::copy_file(MRA_TEST_C_DOMAIN, dir.path() / "copy_of_c_domain.so");
  std::ofstream(dir.path() / "broken.so") << "garbage";
  std::ofstream(dir.path() / "README.txt") << "not a plugin, not even looked at";
  fs::create_directory(dir.path() / "subdir.d");

  std::vector<std::string> problems;
  std::vector<Plugin> plugins = mra::loader::discover_plugins(
      {dir.path().string(), "/nonexistent/mra/plugins", kBundledDir}, &problems);
  std::vector<std::string> ids = ids_of(plugins);
  REQUIRE(ids.size() >= 2);
  CHECK(ids[0] == "mra.test.c_domain");  // the temporary directory first, as listed
  CHECK(std::find(ids.begin(), ids.end(), "round_robin") != ids.end());
  REQUIRE(problems.size() >= 1);
  CHECK_THAT(problems[0], Contains((dir.path() / "broken.so").string()) &&
                              Contains("cannot load shared object"));
  CHECK(mra::loader::discover_plugins({}).empty());
}

// ---- plugin_search_dirs and MRA_PLUGIN_PATH --------------------------------------------------

TEST_CASE("plugin_search_dirs honours MRA_PLUGIN_PATH before the bundled directory",
          "[loader][env]") {
  const std::string bundled = fs::path(kBundledDir).lexically_normal().string();
  SECTION("unset") {
    ScopedPluginPath env(nullptr);
    CHECK(mra::loader::plugin_search_dirs() == std::vector<std::string>{bundled});
  }
  SECTION("empty") {
    ScopedPluginPath env("");
    CHECK(mra::loader::plugin_search_dirs() == std::vector<std::string>{bundled});
  }
  SECTION("several entries, in order, made absolute and normal, empty ones skipped") {
    ScopedPluginPath env("/opt/a::/opt/b/../c:relative/dir:");
    std::vector<std::string> expected = {
        "/opt/a", "/opt/c", (fs::current_path() / "relative" / "dir").lexically_normal().string(),
        bundled};
    CHECK(mra::loader::plugin_search_dirs() == expected);
  }
  SECTION("find_plugin finds a plugin through it") {
    ScopedPluginPath env(kFixtureDir.c_str());
    std::vector<std::string> dirs = mra::loader::plugin_search_dirs();
    REQUIRE(dirs.front() == reported(kFixtureDir));
    Plugin p = mra::loader::find_plugin("mra.test.c_domain", "", dirs, MRA_PLUGIN_KIND_DOMAIN);
    CHECK(p.path() == reported(MRA_TEST_C_DOMAIN));
    // The bundled directory still follows.
    Plugin s = mra::loader::find_plugin("round_robin", "", dirs, MRA_PLUGIN_KIND_SCHEDULER);
    CHECK(s.path() == reported(MRA_TEST_ROUND_ROBIN));
  }
  SECTION("without it, the fixture is not found by id") {
    ScopedPluginPath env(nullptr);
    CHECK_THROWS_WITH(
        mra::loader::find_plugin("mra.test.c_domain", "", mra::loader::plugin_search_dirs(),
                                 MRA_PLUGIN_KIND_DOMAIN),
        Contains("'mra.test.c_domain'") && Contains(bundled));
  }
}

// ---- small pieces ------------------------------------------------------------------------------

TEST_CASE("ConfigEntries::view is the C view of the owned strings", "[loader][config]") {
  ConfigEntries entries({{"length", "12"}, {"upscale.factor", "1,7,21"}}, "/data/experiments");
  mra_config view = entries.view();
  CHECK(view.struct_size == sizeof(mra_config));
  REQUIRE(view.count == 2);
  CHECK(std::string(view.entries[0].key) == "length");
  CHECK(std::string(view.entries[0].value) == "12");
  CHECK(std::string(view.entries[1].key) == "upscale.factor");
  CHECK(std::string(view.entries[1].value) == "1,7,21");
  CHECK(std::string(view.base_dir) == "/data/experiments");
  const ConfigEntries none;  // the view points into it: keep it alive while the view is used
  mra_config empty = none.view();
  CHECK(empty.count == 0);
  REQUIRE(empty.base_dir != nullptr);
  CHECK(std::string(empty.base_dir).empty());
}

TEST_CASE("status_name names every status", "[loader]") {
  CHECK(std::string(mra::loader::status_name(MRA_OK)) == "ok");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_INVALID_ARGUMENT)) == "invalid argument");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_NOT_FOUND)) == "not found");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_IO)) == "I/O error");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_BUFFER_TOO_SMALL)) == "buffer too small");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_UNSUPPORTED)) == "unsupported");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_INTERNAL)) == "internal error");
  CHECK(std::string(mra::loader::status_name(42)) == "unknown status");
}
