// The built dts plugin through the real C ABI: its entry, its config errors, and MRA* searches on
// grid2d (compiled in) scheduled by it, as the host runs them.
#include <grid2d.hpp>
#include <mra/loader/plugin_loader.hpp>
#include <support/domain_config.hpp>
#include <support/search.hpp>

#include <catch2/catch.hpp>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
using mra::grid2d::Grid2D;
using mra::loader::AbiScheduler;
using mra::loader::Plugin;
using mra::loader::PluginError;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using mra::test::Weights;
using mra::test::YamlConfig;

namespace {

const Plugin& dts_plugin() {
  static Plugin plugin = Plugin::load(MRA_DTS_PLUGIN);
  return plugin;
}

// A dts instance on the scheduler_config `config` (YAML; "" for none).
std::unique_ptr<AbiScheduler> dts(uint64_t seed, const std::string& config = "") {
  const YamlConfig tree(config, "", "sched.yaml");
  return std::make_unique<AbiScheduler>(dts_plugin(), tree.tree(), mra::test::host_services(),
                                        seed);
}

// What creating dts on `config` throws: its message and the line of the node it names (0 for
// none).
struct CreateError {
  std::string message;
  uint32_t line = 0;
};
CreateError create_error(const std::string& config) {
  const YamlConfig tree(config, "", "sched.yaml");
  try {
    AbiScheduler scheduler(dts_plugin(), tree.tree(), mra::test::host_services(), 1);
  } catch (const PluginError& e) {
    return CreateError{e.what(), e.node() ? e.node()->line : 0};
  }
  return CreateError{};
}

Grid2D quickstart_grid() {
  return mra::test::make_domain<Grid2D>(std::string(MRA_CONFIGS_DIR) + "/maps/quickstart.map",
                                        "resolutions: [1, 7, 21]");
}

std::vector<mra::sdk::Problem> coarse_problems(Grid2D& grid, int count, int seed) {
  return mra::test::random_problems(grid, count, seed, "coarsest");
}

// Every search here must succeed, with a valid path.
SearchResult solve(Grid2D& grid, const mra::sdk::Problem& p, const PlannerSpec& spec,
                   mra::search::Scheduler* scheduler = nullptr) {
  SearchResult r = mra::test::run_search(grid, p, spec, scheduler);
  INFO(r.error);
  REQUIRE(r.status == SearchStatus::kSolved);
  mra::test::require_valid_path(grid, p, spec, r);
  return r;
}

}  // namespace

TEST_CASE("The dts plugin announces itself as scheduler 'dts' 0.1.0 that learns") {
  const mra_plugin_entry& entry = dts_plugin().entry();
  REQUIRE(dts_plugin().id() == "dts");
  REQUIRE(dts_plugin().kind() == mra::loader::PluginKind::kScheduler);
  REQUIRE(dts_plugin().version() == "0.1.0");
  REQUIRE(entry.abi_major == MRA_ABI_VERSION_MAJOR);
  auto scheduler = dts(1);
  REQUIRE(scheduler->wants_feedback());
  dts(1, "{C: 5}");
  dts(1, "{C: 0.25}");
}

TEST_CASE("A bad dts config fails create with one line naming the key and its node") {
  const CreateError not_a_number = create_error("# dts\nC: abc\n");
  REQUIRE_THAT(not_a_number.message, Contains("key 'C': expected a finite number, got 'abc'"));
  REQUIRE(not_a_number.line == 2);
  const CreateError negative = create_error("C: -1");
  REQUIRE_THAT(negative.message, Contains("key 'C': expected a finite number > 0, got '-1'"));
  REQUIRE(negative.line == 1);
  const CreateError unknown = create_error("C: 5\nwindow: 3\n");
  REQUIRE_THAT(unknown.message, Contains("unknown key 'window' (expected one of: C)"));
  REQUIRE(unknown.line == 2);
  for (const CreateError& e : {not_a_number, negative, unknown})
    REQUIRE(e.message.find('\n') == std::string::npos);
}

TEST_CASE("The plugin refuses a choose that breaks the contract instead of crashing") {
  auto scheduler = dts(1);
  scheduler->reset(mra::test::SearchInfoFor(2));
  mra_queue_stats none{};
  none.struct_size = sizeof(mra_queue_stats);  // size 0: neither queue can be chosen
  std::vector<mra_queue_stats> empty(2, none);
  REQUIRE_THROWS_AS(scheduler->choose(empty.data(), 2), PluginError);
}

TEST_CASE("MRA* with DTS: a seed repeats exactly, other seeds differ, w2 bounds the cost") {
  Grid2D grid = quickstart_grid();
  auto problems = coarse_problems(grid, 6, 21);
  REQUIRE(problems.size() == 6);
  int differing = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    const auto& p = problems[i];
    const double optimal = solve(grid, p, PlannerSpec::weighted_a(0, 1.0)).cost;
    for (Weights w : {Weights{3, 3}, Weights{10, 2}}) {
      INFO("problem " << i << " w1=" << w.w1 << " w2=" << w.w2);
      const PlannerSpec spec = PlannerSpec::mra({0, 1, 2}, w.w1, w.w2);
      auto first = dts(1000 + i);
      auto again = dts(1000 + i);
      auto other = dts(5000 + i);
      SearchResult a = solve(grid, p, spec, first.get());
      SearchResult b = solve(grid, p, spec, again.get());
      SearchResult c = solve(grid, p, spec, other.get());
      REQUIRE(a.expansions == b.expansions);
      REQUIRE(a.cost == b.cost);
      REQUIRE(a.path == b.path);
      REQUIRE(a.generated == b.generated);
      differing += a.expansions != c.expansions;
      for (const SearchResult* r : {&a, &c}) {
        REQUIRE(r->cost <= w.w2 * optimal * (1 + 1e-12));
        REQUIRE(r->cost >= optimal * (1 - 1e-12));
      }
    }
  }
  REQUIRE(differing > 0);
}

TEST_CASE("MRA* with DTS stays optimal with w1 = w2 = 1 and with a small C") {
  Grid2D grid = quickstart_grid();
  auto problems = coarse_problems(grid, 3, 8);
  for (const auto& p : problems) {
    const double optimal = solve(grid, p, PlannerSpec::weighted_a(0, 1.0)).cost;
    auto scheduler = dts(3, "{C: 2}");
    SearchResult r = solve(grid, p, PlannerSpec::mra({0, 1, 2}, 1.0, 1.0), scheduler.get());
    REQUIRE(r.cost == Approx(optimal).epsilon(1e-12));
  }
}
