// RRT-Connect and RRT* through OMPL (Debian libompl-dev 1.5) as planner plugins, on any domain
// that offers mra.continuous_space/1: OMPL samples and grows its trees, and every check it makes
// (a point, a motion, the cost of a motion) is the domain's own, through the host's checked
// adapter, so times and costs compare like with like with the lattice planners.
//
// Seeds: OMPL's RNG::setSeed is process-global and ignored once any RNG exists, and a worker
// solves many trials, so it is never used. Instead every random number a solve draws comes from
// RNGs seeded here from the trial's seed: the planner's own (goal bias), the state sampler's (our
// sampler, seeded per allocation) and the goal region's draws. The nearest-neighbour structure's
// pivots still come from OMPL's global seed, but its queries are exact, so they change only how
// fast a query is answered, never its answer.
#include <mra/sdk/ext/continuous_space_view.hpp>
#include <mra/sdk/planner.hpp>
#include <mra/sdk/plugin.hpp>

#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace {

using ContinuousSpace = mra::sdk::ContinuousSpaceView;
namespace ob = ompl::base;
namespace og = ompl::geometric;

// A 32-bit seed for one of OMPL's RNGs, distinct per `stream`.
uint32_t sub_seed(uint64_t seed, uint64_t stream) {
  uint64_t x = seed + 0x9e3779b97f4a7c15ull * (stream + 1);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return uint32_t(x ^ (x >> 32));
}

// OMPL's console: nothing reaches stdout or stderr (they belong to the progress display and the
// worker protocol); the last warning or error is kept for the trial's error text.
class QuietOutput : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    if (level >= ompl::msg::LOG_WARN) last_ = text;
  }
  std::string take() { return std::move(last_); }

 private:
  std::string last_;
};

QuietOutput& quiet_output() {
  static QuietOutput handler;
  static const bool installed = [] {
    ompl::msg::useOutputHandler(&handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return true;
  }();
  (void)installed;
  return handler;
}

const double* values(const ob::State* s) {
  return s->as<ob::RealVectorStateSpace::StateType>()->values;
}
double* values(ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }

// What a solve counts, for the record and for max_expansions.
struct Counters {
  uint64_t motions = 0;  // motion checks: each is one attempt to extend a tree
  uint64_t points = 0;   // point checks
};

// The domain's space: a box whose wrapping dimensions are periodic (distance, interpolation and
// bounds along the shorter arc), sampled by seeded samplers.
class DomainStateSpace : public ob::RealVectorStateSpace {
 public:
  DomainStateSpace(const ContinuousSpace& space, uint32_t seed)
      : ob::RealVectorStateSpace(space.dimension()), space_(space), seed_(seed) {
    ob::RealVectorBounds bounds(space.dimension());
    for (uint32_t i = 0; i < space.dimension(); ++i) {
      bounds.setLow(i, space.lower()[i]);
      bounds.setHigh(i, space.upper()[i]);
    }
    setBounds(bounds);
  }

  // The difference b - a along dimension i, the shorter way round when it wraps.
  double difference(uint32_t i, double a, double b) const {
    double d = b - a;
    if (!space_.wraps(i)) return d;
    const double period = space_.upper()[i] - space_.lower()[i];
    d = std::remainder(d, period);
    return d;
  }
  double distance(const ob::State* a, const ob::State* b) const override {
    const double *x = values(a), *y = values(b);
    double sum = 0;
    for (uint32_t i = 0; i < dimension_; ++i) {
      const double d = difference(i, x[i], y[i]);
      sum += d * d;
    }
    return std::sqrt(sum);
  }
  void interpolate(const ob::State* from, const ob::State* to, double t,
                   ob::State* state) const override {
    const double *x = values(from), *y = values(to);
    double* out = values(state);
    for (uint32_t i = 0; i < dimension_; ++i) out[i] = x[i] + t * difference(i, x[i], y[i]);
    enforceBounds(state);
  }
  void enforceBounds(ob::State* state) const override {
    double* v = values(state);
    for (uint32_t i = 0; i < dimension_; ++i) {
      const double lo = space_.lower()[i], hi = space_.upper()[i];
      if (space_.wraps(i)) {
        v[i] = lo + std::fmod(std::fmod(v[i] - lo, hi - lo) + (hi - lo), hi - lo);
      } else {
        v[i] = std::min(std::max(v[i], lo), hi);
      }
    }
  }
  double getMaximumExtent() const override {
    double sum = 0;
    for (uint32_t i = 0; i < dimension_; ++i) {
      const double side = (space_.upper()[i] - space_.lower()[i]) * (space_.wraps(i) ? 0.5 : 1.0);
      sum += side * side;
    }
    return std::sqrt(sum);
  }
  ob::StateSamplerPtr allocDefaultStateSampler() const override;

  const ContinuousSpace& space() const { return space_; }
  uint32_t next_seed() const { return sub_seed(seed_, samplers_++); }

 private:
  const ContinuousSpace& space_;
  uint32_t seed_;
  mutable uint64_t samplers_ = 0;
};

class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const DomainStateSpace* space, uint32_t seed)
      : ob::StateSampler(space), space_(space) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    double* v = values(state);
    const ContinuousSpace& s = space_->space();
    for (uint32_t i = 0; i < s.dimension(); ++i)
      v[i] = rng_.uniformReal(s.lower()[i], s.upper()[i]);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    double* v = values(state);
    const double* c = values(near);
    for (uint32_t i = 0; i < space_->space().dimension(); ++i)
      v[i] = rng_.uniformReal(c[i] - distance, c[i] + distance);
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    double* v = values(state);
    const double* c = values(mean);
    for (uint32_t i = 0; i < space_->space().dimension(); ++i) v[i] = rng_.gaussian(c[i], stddev);
    space_->enforceBounds(state);
  }

 private:
  const DomainStateSpace* space_;
};

ob::StateSamplerPtr DomainStateSpace::allocDefaultStateSampler() const {
  return std::make_shared<SeededSampler>(this, next_seed());
}

class DomainValidity : public ob::StateValidityChecker {
 public:
  DomainValidity(const ob::SpaceInformationPtr& si, const ContinuousSpace& space, Counters& c)
      : ob::StateValidityChecker(si), space_(space), counters_(c) {}
  bool isValid(const ob::State* state) const override {
    ++counters_.points;
    return space_.valid(values(state));
  }

 private:
  const ContinuousSpace& space_;
  Counters& counters_;
};

class DomainMotions : public ob::MotionValidator {
 public:
  DomainMotions(const ob::SpaceInformationPtr& si, const ContinuousSpace& space, Counters& c)
      : ob::MotionValidator(si), space_(space), counters_(c) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    ++counters_.motions;
    const bool ok = space_.motion_valid(values(a), values(b));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  // The domain answers for the whole motion only, so the last valid state is the first one.
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last_valid) const override {
    const bool ok = checkMotion(a, b);
    if (!ok) {
      if (last_valid.first) si_->copyState(last_valid.first, a);
      last_valid.second = 0.0;
    }
    return ok;
  }

 private:
  const ContinuousSpace& space_;
  Counters& counters_;
};

// A goal region of the domain, sampled through its sample_goal with seeded draws.
class DomainGoalRegion : public ob::GoalSampleableRegion {
 public:
  static constexpr unsigned kMaxGoalSamples = 16;  // goal states the goal tree starts from
  DomainGoalRegion(const ob::SpaceInformationPtr& si, const ContinuousSpace& space,
                   ContinuousSpace::Goal goal, uint64_t seed)
      : ob::GoalSampleableRegion(si), space_(space), goal_(std::move(goal)), seed_(seed) {
    setThreshold(goal_.tolerance);
  }
  double distanceGoal(const ob::State* state) const override {
    return space_.goal_distance(values(state));
  }
  void sampleGoal(ob::State* state) const override {
    for (int attempt = 0; attempt < 64; ++attempt)
      if (space_.sample_goal(seed_ + draws_++, values(state))) return;
    // The region's own point, valid by the extension's contract.
    std::copy(goal_.point.begin(), goal_.point.end(), values(state));
  }
  unsigned int maxSampleCount() const override { return kMaxGoalSamples; }

 private:
  const ContinuousSpace& space_;
  ContinuousSpace::Goal goal_;
  uint64_t seed_;
  mutable uint64_t draws_ = 0;
};

// Path cost in the domain's metric: what RRT* minimises and what every record reports.
class DomainCost : public ob::PathLengthOptimizationObjective {
 public:
  DomainCost(const ob::SpaceInformationPtr& si, const ContinuousSpace& space)
      : ob::PathLengthOptimizationObjective(si), space_(space) {}
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(space_.motion_cost(values(a), values(b)));
  }
  // A straight motion is the cheapest way between its ends (the extension's contract).
  ob::Cost motionCostHeuristic(const ob::State* a, const ob::State* b) const override {
    return motionCost(a, b);
  }

 private:
  const ContinuousSpace& space_;
};

// The planners with their own RNG (RRT*'s goal bias) seeded per solve.
class SeededRRTConnect : public og::RRTConnect {
 public:
  using og::RRTConnect::RRTConnect;
  void seed(uint32_t s) { rng_.setLocalSeed(s); }
};
class SeededRRTstar : public og::RRTstar {
 public:
  using og::RRTstar::RRTstar;
  void seed(uint32_t s) { rng_.setLocalSeed(s); }
};

enum class Algorithm { kRrtConnect, kRrtStar };

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// One sampling planner; rrt_connect takes `range`, rrt_star also `goal_bias` and `refine`.
class SamplingPlanner {
 public:
  SamplingPlanner(Algorithm algorithm, const mra::sdk::Config& config,
                  const mra::sdk::DomainView& domain, const mra::sdk::Host& host)
      : algorithm_(algorithm),
        host_(host),
        space_(domain, std::string("algorithm '") +
                           (algorithm == Algorithm::kRrtConnect ? "rrt_connect" : "rrt_star") +
                           "'") {
    quiet_output();  // before any OMPL object can log
    if (algorithm == Algorithm::kRrtConnect)
      config.reject_unknown_keys({"range"});
    else
      config.reject_unknown_keys({"range", "goal_bias", "refine"});
    const mra::sdk::Config range = config.get("range");
    if (!range.is_null()) {
      range_ = range.as_double();
      if (!(range_ > 0)) range.fail("must be > 0, got " + range.as_string());
    }
    if (algorithm == Algorithm::kRrtStar) {
      const mra::sdk::Config bias = config.get("goal_bias");
      if (!bias.is_null()) {
        goal_bias_ = bias.as_double();
        if (goal_bias_ < 0 || goal_bias_ > 1)
          bias.fail("must be in [0, 1], got " + bias.as_string());
      }
      refine_ = config.get_bool("refine", false);
    }
  }

  mra_planner_info info() const { return {sizeof(mra_planner_info), MRA_PATH_POINTS, 0, 1}; }

  void solve(const int32_t* start, const mra::sdk::Termination& termination,
             mra::sdk::Output& output) {
    QuietOutput& console = quiet_output();
    console.take();
    const auto t0 = std::chrono::steady_clock::now();
    const uint64_t seed = host_.trial_seed();
    Counters counters;
    const ContinuousSpace& cs = space_;
    auto state_space = std::make_shared<DomainStateSpace>(cs, sub_seed(seed, 0));
    auto si = std::make_shared<ob::SpaceInformation>(state_space);
    si->setStateValidityChecker(std::make_shared<DomainValidity>(si, cs, counters));
    si->setMotionValidator(std::make_shared<DomainMotions>(si, cs, counters));
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start_state(state_space);
    const std::vector<double> start_point = cs.point_of(start);
    std::copy(start_point.begin(), start_point.end(), values(start_state.get()));
    pdef->addStartState(start_state);
    const ContinuousSpace::Goal goal = cs.goal();
    if (goal.kind == MRA_CONTINUOUS_GOAL_STATE) {
      auto goal_state = std::make_shared<ob::GoalState>(si);
      ob::ScopedState<> g(state_space);
      std::copy(goal.point.begin(), goal.point.end(), values(g.get()));
      goal_state->setState(g);
      // OMPL's goal test is distance < threshold: only the goal state itself (copied in by the
      // goal bias or the goal tree, at distance 0) passes, so the path ends exactly there.
      goal_state->setThreshold(std::numeric_limits<double>::min());
      pdef->setGoal(goal_state);
    } else {
      pdef->setGoal(std::make_shared<DomainGoalRegion>(si, cs, goal, sub_seed(seed, 1)));
    }
    // A start that is a goal is the one-point path every planner returns; OMPL's trees would
    // grow out to a sample and back.
    if (cs.satisfies(goal, start_point.data()) && cs.valid(start_point.data())) {
      report(output, counters, 0);
      output.set_outcome(MRA_SOLVE_SOLVED);
      output.set_points(start_point.data(), 1, 0.0);
      output.set_seconds(seconds_since(t0), 0, 0);
      return;
    }
    auto objective = std::make_shared<DomainCost>(si, cs);
    // The paper's RRT* stops at its first solution: every cost satisfies an infinite threshold.
    objective->setCostThreshold(ob::Cost(refine_ ? 0.0 : std::numeric_limits<double>::infinity()));
    pdef->setOptimizationObjective(objective);

    ob::PlannerPtr planner;
    if (algorithm_ == Algorithm::kRrtConnect) {
      auto p = std::make_shared<SeededRRTConnect>(si);
      p->seed(sub_seed(seed, 2));
      if (range_ > 0) p->setRange(range_);
      planner = p;
    } else {
      auto p = std::make_shared<SeededRRTstar>(si);
      p->seed(sub_seed(seed, 2));
      if (range_ > 0) p->setRange(range_);
      p->setGoalBias(goal_bias_);
      planner = p;
    }
    planner->setProblemDefinition(pdef);
    planner->setup();
    const double setup = seconds_since(t0);

    const auto t1 = std::chrono::steady_clock::now();
    bool out_of_checks = false;
    ob::PlannerTerminationCondition ptc([&] {
      if (termination.over_budget(counters.motions)) out_of_checks = true;
      return out_of_checks || termination.expired();
    });
    const ob::PlannerStatus status = planner->solve(ptc);
    const double search = seconds_since(t1);

    const auto t2 = std::chrono::steady_clock::now();
    // The trees' states: OMPL's own structures are not measured, the states they hold are.
    ob::PlannerData trees(si);
    planner->getPlannerData(trees);
    report(output, counters, trees.numVertices());
    output.set_memory_bytes(
        uint64_t(trees.numVertices()) *
        (sizeof(ob::RealVectorStateSpace::StateType) + cs.dimension() * sizeof(double)));
    if (status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution()) {
      const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
      const uint32_t n = cs.dimension();
      std::vector<double> points;
      points.reserve(path.getStateCount() * n);
      for (std::size_t i = 0; i < path.getStateCount(); ++i) {
        const double* v = values(path.getState(i));
        points.insert(points.end(), v, v + n);
      }
      const uint32_t count = uint32_t(path.getStateCount());
      output.set_outcome(MRA_SOLVE_SOLVED);
      output.set_points(points.data(), count, cs.path_cost(points.data(), count));
    } else if (status == ob::PlannerStatus::INVALID_START ||
               status == ob::PlannerStatus::INVALID_GOAL ||
               status == ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE ||
               status == ob::PlannerStatus::CRASH || status == ob::PlannerStatus::ABORT) {
      const std::string said = console.take();
      throw mra::sdk::Error("OMPL: " + status.asString() + (said.empty() ? "" : ": " + said),
                            nullptr, MRA_ERROR_INTERNAL);
    } else if (out_of_checks) {
      output.set_outcome(MRA_SOLVE_EXPANSION_LIMIT);
    } else {
      output.set_outcome(termination.stop_requested() ? MRA_SOLVE_STOPPED : MRA_SOLVE_TIMEOUT);
    }
    output.set_seconds(setup, search, seconds_since(t2));
  }

 private:
  // Motion checks count as expansions (each is one attempt to extend a tree): what
  // max_expansions bounds. Point checks are the states generated.
  static void report(mra::sdk::Output& output, const Counters& counters, size_t tree_states) {
    output.set_expansions(counters.motions, {counters.motions}, {"motions"});
    output.set_generated(counters.points);
    output.add_stat("motion_checks", double(counters.motions));
    output.add_stat("point_checks", double(counters.points));
    output.add_stat("tree_states", double(tree_states));
  }

  Algorithm algorithm_;
  mra::sdk::Host host_;
  ContinuousSpace space_;
  double range_ = 0;  // 0: OMPL's default (a fraction of the space's extent)
  double goal_bias_ = 0.05;
  bool refine_ = false;
};

template <Algorithm A>
class Planner : public SamplingPlanner {
 public:
  Planner(const mra::sdk::Config& config, const mra::sdk::DomainView& domain,
          const mra::sdk::Host& host)
      : SamplingPlanner(A, config, domain, host) {}
};

const mra::sdk::Param kRange{MRA_PARAM_NUMBER, "range", "",
                             "longest motion added to a tree (default: OMPL's, from the extent)",
                             true};

}  // namespace

MRA_SDK_PLUGINS(
    mra::sdk::planner<Planner<Algorithm::kRrtConnect>>(
        {"rrt_connect",
         "RRT-Connect",
         "0.2.0",
         "RRT-Connect (OMPL): two trees grown towards each other in the continuous space",
         {kRange}}),
    mra::sdk::planner<Planner<Algorithm::kRrtStar>>(
        {"rrt_star",
         "RRT*",
         "0.2.0",
         "RRT* (OMPL): a tree that rewires towards shorter paths, in the continuous space",
         {kRange,
          {MRA_PARAM_NUMBER, "goal_bias", "0.05", "probability of sampling the goal", true},
          {MRA_PARAM_BOOLEAN, "refine", "false",
           "keep improving after the first solution until the time limit"}}}))
