// The baseline tests' way of running an experiment inside the test process: written by the
// test, parsed and resolved as `mra run` does, trials run as a worker runs them (so every path
// passes the runner's path checks), or single solves with a chosen seed.
#pragma once

#include <catch2/catch.hpp>

#include "campaign.hpp"
#include "experiment.hpp"
#include "planners/continuous_space.hpp"
#include "planners/planner.hpp"

#include <support/temp_dir.hpp>

#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mra::test {

using mra::host::PlannerResult;

// An experiment file in `dir`: the domain section and the rest as given.
inline std::string write_experiment(const mra::test::TempDir& dir, const std::string& domain,
                                    const std::string& problems, const std::string& planners,
                                    double time_limit = 20) {
  std::ostringstream head;
  head << "name: t\nseed: 5\ntime_limit: " << time_limit << "\noutput: " << dir.file("out") << "\n";
  return dir.write("exp.yaml", head.str() + domain + problems + planners);
}

// An experiment resolved as `mra run` resolves it, trials run as a worker runs them.
struct Run {
  explicit Run(const std::string& yaml)
      : experiment(mra::host::load_experiment(yaml)),
        resolved(mra::host::resolve_experiment(experiment, log)) {}

  size_t index(const std::string& label) const {
    for (size_t i = 0; i < experiment.planners.size(); ++i)
      if (experiment.planners[i].label == label) return i;
    throw std::logic_error("test bug: no planner " + label);
  }
  mra::host::TrialOutcome trial(const std::string& label, uint32_t problem) {
    return mra::host::run_trial(resolved, index(label), problem, experiment.output_dir, log);
  }
  PlannerResult solve(const std::string& label, uint32_t problem, uint64_t seed,
                      double time_limit = 20) {
    resolved.domain->set_problem(problem);
    resolved.host->set_trial_seed(seed);
    mra::host::TrialContext context{*resolved.domain, *resolved.host, seed, false};
    mra::host::Termination termination;
    termination.time_limit_seconds = time_limit;
    return resolved.planners[index(label)]->solve(resolved.problems[problem].start.data(), context,
                                                  termination);
  }
  const mra::host::ContinuousSpace& space(const std::string& label) const {
    return *resolved.planners[index(label)]->continuous_space();
  }

  mra::host::Experiment experiment;
  std::ostringstream log;
  mra::host::ResolvedExperiment resolved;
};

// `label` (RRT-Connect) solves problem 0 with seed 42 twice, with solves between (`other` on
// problem 1, `label` with seed 43) that draw from OMPL's RNGs: the seeded ones must not notice.
// The same path, cost and counts; the other seed gives another path.
inline void check_seeded_repeat(Run& run, const std::string& label, const std::string& other) {
  const PlannerResult first = run.solve(label, 0, 42);
  REQUIRE(first.status == mra::host::TrialStatus::kSolved);
  REQUIRE(run.solve(other, 1, 7).status == mra::host::TrialStatus::kSolved);
  const PlannerResult other_seed = run.solve(label, 0, 43);
  REQUIRE(other_seed.status == mra::host::TrialStatus::kSolved);
  const PlannerResult again = run.solve(label, 0, 42);
  REQUIRE(again.status == mra::host::TrialStatus::kSolved);
  CHECK(again.points == first.points);
  CHECK(again.cost == first.cost);
  CHECK(again.total_expansions == first.total_expansions);
  CHECK(other_seed.points != first.points);
}

}  // namespace mra::test
