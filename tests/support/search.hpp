// Searches in tests: the engine over a domain compiled in, every solved path checked with the
// project's independent checker, the bundled round-robin scheduler loaded for real, and an
// adversarial random scheduler. The consumer links mra::search, mra::loader and Catch2.
#pragma once

#include <support/search_info.hpp>

#include <mra/loader/plugin_loader.hpp>
#include <mra/sdk/domain.hpp>
#include <mra/search/path_check.hpp>
#include <mra/search/search.hpp>

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace mra::test {

// One search of `problem` with a fresh engine over `domain`, unchecked.
template <class Domain>
mra::search::SearchResult run_search(Domain& domain, const mra::sdk::Problem& problem,
                                     const mra::search::PlannerSpec& spec,
                                     mra::search::Scheduler* scheduler = nullptr) {
  domain.set_problem(problem);
  mra::search::MultiResolutionSearch<Domain> engine(domain);
  return engine.solve(spec, problem.start.data(), scheduler);
}

// The path of `result` is a real path of `domain` from the problem's start, of the cost
// reported, through actions that `spec`'s queues may take (mra::search::check_path).
template <class Domain>
void require_valid_path(const Domain& domain, const mra::sdk::Problem& problem,
                        const mra::search::PlannerSpec& spec,
                        const mra::search::SearchResult& result) {
  auto check =
      mra::search::check_path(domain, result.path, result.path_length, problem.start.data(),
                              result.cost, spec.action_resolutions());
  INFO(check.reason);
  REQUIRE(check.ok);
}

// Two searches that must be the same one: status, expansions per queue, states generated, cost,
// the goal's g and the path.
inline void require_same_search(const mra::search::SearchResult& a,
                                const mra::search::SearchResult& b) {
  REQUIRE(a.status == b.status);
  REQUIRE(a.expansions == b.expansions);
  REQUIRE(a.generated == b.generated);
  REQUIRE(a.cost == b.cost);
  REQUIRE(a.goal_g == b.goal_g);
  REQUIRE(a.path == b.path);
}

// run_search, and when it solves the problem, its path must be valid and its cost at most the
// goal's g-value.
template <class Domain>
mra::search::SearchResult solve_checked(Domain& domain, const mra::sdk::Problem& problem,
                                        const mra::search::PlannerSpec& spec,
                                        mra::search::Scheduler* scheduler = nullptr) {
  mra::search::SearchResult r = run_search(domain, problem, spec, scheduler);
  if (r.status == mra::search::SearchStatus::kSolved) {
    require_valid_path(domain, problem, spec, r);
    REQUIRE(r.cost <= r.goal_g + 1e-9);
  }
  return r;
}

// An adversarial scheduler: any non-empty queue, at random. MRA*'s w2 bound must hold whatever
// the schedule.
class RandomScheduler : public mra::search::Scheduler {
 public:
  explicit RandomScheduler(uint64_t seed) : rng_(seed) {}
  void reset(const mra_search_info&) override {}
  uint32_t choose(const mra_queue_stats* stats, uint32_t n) override {
    while (true) {
      uint32_t q = uint32_t(rng_() % n);
      if (stats[q].size > 0) return q;
    }
  }

 private:
  std::mt19937_64 rng_;
};

// MRA*'s two weights: w1 inflates the heuristic, w2 bounds the cost against the anchor.
struct Weights {
  double w1, w2;
};

// The host services of plugin instances in tests: no log, no budget. One per process, living
// longer than every instance.
inline const mra::loader::HostServices& host_services() {
  static const mra::loader::HostServices services;
  return services;
}

#ifdef MRA_ROUND_ROBIN_PLUGIN
// The bundled scheduler, through the real ABI and an empty config; the plugin is loaded once per
// process.
inline std::unique_ptr<mra::loader::AbiScheduler> round_robin() {
  static mra::loader::Plugin plugin = mra::loader::Plugin::load(MRA_ROUND_ROBIN_PLUGIN);
  static const mra::loader::ConfigTree empty;
  return std::make_unique<mra::loader::AbiScheduler>(plugin, empty, host_services(), 1);
}

#ifdef MRA_DTS_PLUGIN
// The bundled DTS scheduler with its default config, seeded `seed` (its every draw comes from it).
inline std::unique_ptr<mra::loader::AbiScheduler> dts(uint64_t seed) {
  static mra::loader::Plugin plugin = mra::loader::Plugin::load(MRA_DTS_PLUGIN);
  static const mra::loader::ConfigTree empty;
  return std::make_unique<mra::loader::AbiScheduler>(plugin, empty, host_services(), seed);
}
#endif

// The suboptimality bounds on `problem` (number `index` of its set): A* finds the optimum; MRA*
// over the resolutions `all` with each of `weights` stays within w2 of it, scheduled round-robin
// (and then never below it) as well as adversarially; the baselines WA* and WA-MR with w = 3 stay
// within 3 of it. `context` names the case in the messages. Returns the number of weight pairs
// compared.
template <class Domain>
int check_mra_bounds(Domain& domain, const mra::sdk::Problem& problem, size_t index,
                     const std::vector<uint32_t>& all, const std::vector<Weights>& weights,
                     const std::string& context) {
  using mra::search::PlannerSpec;
  using mra::search::SearchResult;
  using mra::search::SearchStatus;
  SearchResult optimal = solve_checked(domain, problem, PlannerSpec::weighted_a(0, 1.0));
  REQUIRE(optimal.status == SearchStatus::kSolved);
  int compared = 0;
  for (const Weights& w : weights) {
    INFO(context << " problem " << index << " w1=" << w.w1 << " w2=" << w.w2);
    auto rr = round_robin();
    SearchResult mra = solve_checked(domain, problem, PlannerSpec::mra(all, w.w1, w.w2), rr.get());
    REQUIRE(mra.status == SearchStatus::kSolved);
    REQUIRE(mra.cost <= w.w2 * optimal.cost * (1 + 1e-12));
    REQUIRE(mra.cost >= optimal.cost * (1 - 1e-12));
    RandomScheduler random(index * 31 + 7);
    SearchResult adversarial =
        solve_checked(domain, problem, PlannerSpec::mra(all, w.w1, w.w2), &random);
    REQUIRE(adversarial.status == SearchStatus::kSolved);
    REQUIRE(adversarial.cost <= w.w2 * optimal.cost * (1 + 1e-12));
    ++compared;
  }
  // The baselines keep their own bounds: WA* and WA-MR within w of the optimum.
  SearchResult high = solve_checked(domain, problem, PlannerSpec::weighted_a(0, 3.0));
  REQUIRE(high.status == SearchStatus::kSolved);
  REQUIRE(high.cost <= 3.0 * optimal.cost * (1 + 1e-12));
  SearchResult mr = solve_checked(domain, problem, PlannerSpec::weighted_a_mr(all, 3.0));
  REQUIRE(mr.status == SearchStatus::kSolved);
  REQUIRE(mr.cost <= 3.0 * optimal.cost * (1 + 1e-12));
  return compared;
}
#endif

}  // namespace mra::test
