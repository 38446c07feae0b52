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

using mra::grid2d::Grid2D;
using mra::loader::AbiScheduler;
using mra::loader::ConfigEntries;
using mra::loader::Plugin;
using mra::loader::PluginError;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using mra::test::Weights;
using Entries = mra::test::Keys;

namespace {

const Plugin& dts_plugin() {
  static Plugin plugin = Plugin::load(MRA_DTS_PLUGIN);
  return plugin;
}

std::unique_ptr<AbiScheduler> dts(uint64_t seed, const Entries& config = {}) {
  return std::make_unique<AbiScheduler>(dts_plugin(), ConfigEntries(config, ""), seed);
}

std::string create_error(const Entries& config) {
  try {
    dts(1, config);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

Grid2D quickstart_grid() {
  return Grid2D(
      mra::sdk::Config(Entries{{"map", std::string(MRA_CONFIGS_DIR) + "/maps/quickstart.map"},
                               {"resolutions", "1,7,21"}},
                       ""));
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
  REQUIRE(entry.kind == MRA_PLUGIN_KIND_SCHEDULER);
  REQUIRE(std::strcmp(entry.version, "0.1.0") == 0);
  REQUIRE(entry.abi_major == MRA_ABI_VERSION_MAJOR);
  auto scheduler = dts(1);
  REQUIRE(scheduler->wants_feedback());
  dts(1, {{"C", "5"}});
  dts(1, {{"C", "0.25"}});
}

TEST_CASE("A bad dts config fails create with one line naming the key") {
  const std::string not_a_number = create_error({{"C", "abc"}});
  REQUIRE(not_a_number == "key 'C': expected a number, got 'abc'");
  const std::string negative = create_error({{"C", "-1"}});
  REQUIRE(negative == "key 'C': expected a finite number > 0, got '-1'");
  const std::string unknown = create_error({{"C", "5"}, {"window", "3"}});
  REQUIRE(unknown == "unknown key 'window'");
  for (const std::string& message : {not_a_number, negative, unknown})
    REQUIRE(message.find('\n') == std::string::npos);
}

TEST_CASE("The plugin refuses a choose that breaks the contract instead of crashing") {
  auto scheduler = dts(1);
  scheduler->reset(2);
  std::vector<mra_queue_stats> empty(2, mra_queue_stats{sizeof(mra_queue_stats), 0, 0, 0, 0, 0});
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
    auto scheduler = dts(3, {{"C", "2"}});
    SearchResult r = solve(grid, p, PlannerSpec::mra({0, 1, 2}, 1.0, 1.0), scheduler.get());
    REQUIRE(r.cost == Approx(optimal).epsilon(1e-12));
  }
}
