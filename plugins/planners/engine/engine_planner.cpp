#include "engine_planner.hpp"

#include <limits>
#include <set>
#include <stdexcept>

namespace mra::engine_planners {
namespace {

const char* algorithm_name(Kind kind) {
  switch (kind) {
    case Kind::kMra: return "mra";
    case Kind::kWeightedA: return "wa";
    case Kind::kWeightedAMr: return "wa_mr";
    case Kind::kAStar: return "astar";
    case Kind::kAra: return "ara";
    case Kind::kAmra: return "amra";
  }
  return "";
}

// The index of `name` among the domain's `names`, or an error at `at` listing them.
uint32_t index_of(const sdk::Config& at, const char* what, const std::string& name,
                  const std::vector<std::string>& names) {
  for (uint32_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  at.fail(std::string(what) + " '" + name + "' is not one of the domain's " + what + "s (" + known +
          ")");
}

double weight_of(const sdk::Config& config, const char* key) {
  const sdk::Config value = config.get(key);
  if (value.is_null()) return 3.0;
  const double w = value.as_double();
  if (w < 1.0) value.fail("must be >= 1, got " + value.as_string());
  return w;
}

// An anytime weight schedule: `key` as a number (the first weight, lowered by
// `<key>_decrement` each iteration down to 1) or as a list (the weights in order, non-increasing).
std::vector<double> schedule_of(const sdk::Config& config, const char* key) {
  const std::string decrement_key = std::string(key) + "_decrement";
  const sdk::Config value = config.get(key);
  const sdk::Config decrement = config.get(decrement_key);
  std::vector<double> weights;
  if (value.is_sequence()) {
    if (decrement.present() && !decrement.is_null())
      decrement.fail("a list '" + std::string(key) + "' is the whole schedule; give '" +
                     decrement_key + "' only with a number");
    if (value.size() == 0) value.fail("expected a non-empty list of weights");
    for (const sdk::Config& item : value.items()) {
      const double w = item.as_double();
      if (!(w >= 1.0 && w <= search::PlannerSpec::kMaxWeight))
        item.fail("must be in [1, 1e6], got " + item.as_string());
      if (!weights.empty() && w > weights.back())
        item.fail("a schedule must not rise, got " + item.as_string() + " after a lower weight");
      weights.push_back(w);
    }
    return weights;
  }
  const double first = value.is_null() ? 3.0 : value.as_double();
  if (!(first >= 1.0 && first <= search::PlannerSpec::kMaxWeight))
    value.fail("must be in [1, 1e6], got " + value.as_string());
  const double step = decrement.is_null() ? 0.5 : decrement.as_double();
  if (!(step > 0.0)) decrement.fail("must be > 0, got " + decrement.as_string());
  // Iterations past a few thousand measure the schedule, not the planner.
  if ((first - 1.0) / step > 10000.0)
    decrement.fail("gives more than 10000 iterations from " + value.as_string() + " to 1");
  for (double w = first; w > 1.0; w -= step) weights.push_back(w);
  weights.push_back(1.0);
  return weights;
}

}  // namespace

EnginePlanner::EnginePlanner(Kind kind, const sdk::Config& config, const sdk::DomainView& domain,
                             const sdk::Host& host)
    : kind_(kind), domain_(domain), host_(host) {
  const std::string algorithm = algorithm_name(kind);
  // AMRA* takes MRA*'s queues, heuristics and scheduler.
  const bool is_mra = kind == Kind::kMra || kind == Kind::kAmra;
  const bool one_resolution =
      kind == Kind::kWeightedA || kind == Kind::kAStar || kind == Kind::kAra;
  switch (kind) {
    case Kind::kMra:
      config.reject_unknown_keys({"w1", "w2", "resolutions", "heuristic", "heuristics", "queues",
                                  "scheduler", "scheduler_config", "variant"});
      break;
    case Kind::kAmra:
      config.reject_unknown_keys({"w1", "w2", "w1_decrement", "w2_decrement", "inflate_anchor",
                                  "resolutions", "heuristic", "heuristics", "queues", "scheduler",
                                  "scheduler_config"});
      break;
    case Kind::kAra:
      config.reject_unknown_keys(
          {"epsilon", "epsilon_decrement", "resolutions", "heuristic", "heuristics"});
      break;
    case Kind::kWeightedA:
    case Kind::kWeightedAMr:
      config.reject_unknown_keys({"weight", "resolutions", "heuristic", "heuristics"});
      break;
    case Kind::kAStar:
      config.reject_unknown_keys({"resolutions", "heuristic", "heuristics"});
      break;
  }
  const std::vector<std::string>& resolution_names = domain.resolution_names();
  const std::vector<std::string>& heuristic_names = domain.heuristic_names();

  const sdk::Config resolutions_node = config.get("resolutions");
  const std::vector<std::string> resolutions = resolutions_node.as_string_list();
  // An empty list given is a mistake, not a request for the defaults.
  if (resolutions_node.present() && !resolutions_node.is_null() && resolutions.empty())
    resolutions_node.fail("empty list; name at least one resolution, or leave the key out");
  if (one_resolution && resolutions.size() > 1)
    resolutions_node.fail("algorithm '" + algorithm + "' takes one resolution");
  if (config.has("heuristic") && config.has("heuristics"))
    config.get("heuristics").fail("give 'heuristic' or 'heuristics', not both");
  sdk::Config heuristics_node =
      config.has("heuristic") ? config.get("heuristic") : config.get("heuristics");
  std::vector<std::string> heuristics;
  if (config.has("heuristic"))
    heuristics = {heuristics_node.as_string()};
  else
    heuristics = heuristics_node.as_string_list();
  if (heuristics_node.present() && !heuristics_node.is_null() && heuristics.empty())
    heuristics_node.fail("empty list; name at least one heuristic, or leave the key out");
  if (!is_mra && heuristics.size() > 1)
    heuristics_node.fail("algorithm '" + algorithm + "' has one queue and takes one heuristic");

  std::vector<uint32_t> hs;
  for (const std::string& name : heuristics)
    hs.push_back(index_of(heuristics_node, "heuristic", name, heuristic_names));
  if (hs.empty()) hs.push_back(0);
  if (kind == Kind::kAStar && hs[0] != 0)
    heuristics_node.fail("algorithm 'astar' is optimal only with heuristic 0 ('" +
                         heuristic_names[0] + "'), the admissible one");
  std::vector<uint32_t> rs;
  if (resolutions.empty()) {
    if (one_resolution)
      rs = {0};
    else
      for (uint32_t i = 0; i < resolution_names.size(); ++i) rs.push_back(i);
  } else {
    std::set<uint32_t> seen;
    for (const std::string& name : resolutions) {
      const uint32_t i = index_of(resolutions_node, "resolution", name, resolution_names);
      if (!seen.insert(i).second)
        resolutions_node.fail("resolution '" + name + "' is listed twice");
      rs.push_back(i);
    }
  }

  try {
    if (is_mra) {
      std::vector<search::PlannerSpec::Queue> queues;
      const sdk::Config queues_node = config.get("queues");
      if (queues_node.present() && !queues_node.is_null()) {
        if (config.has("resolutions") || config.has("heuristic") || config.has("heuristics"))
          queues_node.fail("give either 'queues' or 'resolutions'/'heuristics', not both");
        if (!queues_node.is_sequence() || queues_node.size() == 0)
          queues_node.fail("expected a non-empty list of {resolution, heuristic}");
        for (const sdk::Config& q : queues_node.items()) {
          q.reject_unknown_keys({"resolution", "heuristic"});
          const sdk::Config r = q.require("resolution");
          const std::string h = q.get_string("heuristic", "");
          queues.push_back(
              {index_of(r, "resolution", r.as_string(), resolution_names),
               h.empty() ? 0u : index_of(q.get("heuristic"), "heuristic", h, heuristic_names)});
        }
      } else {
        for (uint32_t r : rs)
          for (uint32_t h : hs) queues.push_back({r, h});
      }
      if (kind == Kind::kAmra) {
        const sdk::Config inflate = config.get("inflate_anchor");
        spec_ =
            search::PlannerSpec::amra(queues, schedule_of(config, "w1"), schedule_of(config, "w2"),
                                      inflate.is_null() ? true : inflate.as_bool());
      } else {
        spec_ = search::PlannerSpec::mra_queues(queues, weight_of(config, "w1"),
                                                weight_of(config, "w2"));
      }
      const sdk::Config variant = config.get("variant");
      if (!variant.is_null() && !search::mra_variant_of(variant.as_string(), spec_.variant))
        variant.fail("must be alg1, shared_actions or optimistic, got '" + variant.as_string() +
                     "'");
      has_scheduler_ = true;
      scheduler_plugin_ = config.get_string("scheduler", "round_robin");
      const sdk::Config scheduler_config = config.get("scheduler_config");
      if (scheduler_config.present() && !scheduler_config.is_null() &&
          !scheduler_config.is_mapping())
        scheduler_config.fail("expected a mapping");
      scheduler_config_ = std::make_unique<sdk::ConfigCopy>(scheduler_config);
      // Create one now, from the host's own tree (whose nodes it can place), so a bad scheduler
      // or scheduler_config fails before any trial runs, at its line.
      try {
        sdk::HostScheduler probe(host_, scheduler_plugin_, scheduler_config, 1);
      } catch (const sdk::Error& ex) {
        if (ex.status() == MRA_ERROR_NOT_FOUND)
          throw sdk::Error(std::string("scheduler: ") + ex.what(),
                           config.get("scheduler").nearest_node(), ex.status());
        throw sdk::Error(std::string("scheduler_config: ") + ex.what(),
                         ex.node() ? ex.node() : scheduler_config.nearest_node(), ex.status());
      }
    } else if (kind == Kind::kAra) {
      spec_ = search::PlannerSpec::ara(rs[0], schedule_of(config, "epsilon"), hs[0]);
    } else if (kind == Kind::kWeightedAMr) {
      spec_ = search::PlannerSpec::weighted_a_mr(rs, weight_of(config, "weight"), hs[0]);
    } else {
      spec_ = search::PlannerSpec::weighted_a(
          rs[0], kind == Kind::kAStar ? 1.0 : weight_of(config, "weight"), hs[0]);
    }
  } catch (const std::invalid_argument& ex) {
    config.fail(ex.what());
  }
  for (size_t q = 0; q < spec_.queues.size(); ++q) {
    const search::QueueSpec& queue = spec_.queues[q];
    std::string name =
        is_mra && q == 0 ? std::string("anchor") : "r" + resolution_names[queue.resolution];
    if (queue.heuristic != 0) name += "/" + heuristic_names[queue.heuristic];
    queue_names_.push_back(name);
  }
}

mra_planner_info EnginePlanner::info() const {
  mra_planner_info info{};
  info.struct_size = sizeof info;
  info.path_kind = MRA_PATH_STATES;
  info.path_resolutions = spec_.action_resolutions();
  info.queue_count = uint32_t(spec_.queues.size());
  return info;
}

void EnginePlanner::solve(const int32_t* start, const sdk::Termination& termination,
                          sdk::Output& output) {
  if (!engine_) {
    engine_ = std::make_unique<search::MultiResolutionSearch<sdk::DomainView>>(domain_);
    engine_->prefault();  // outside every clock: the first trial runs on warm pages
  }
  const auto t0 = sdk::Termination::Clock::now();
  auto seconds_since = [](sdk::Termination::Clock::time_point t) {
    return std::chrono::duration<double>(sdk::Termination::Clock::now() - t).count();
  };
  std::unique_ptr<sdk::HostScheduler> scheduler;
  if (has_scheduler_)
    scheduler = std::make_unique<sdk::HostScheduler>(
        host_, scheduler_plugin_, scheduler_config_->config(), host_.trial_seed());
  const double setup = seconds_since(t0);
  search::SearchLimits limits;
  limits.time_limit_seconds = termination.remaining();
  limits.max_expansions = termination.max_expansions();
  const sdk::Host host = host_;
  limits.should_stop = [host] { return host.should_stop(); };
  // Pictures: every expansion goes to the host as the engine makes it.
  search::SearchObserver observer;
  if (output.record_expansions()) {
    observer.user = &output;
    observer.on_expand = [](void* user, uint32_t, const int32_t* state, uint32_t queue, double) {
      static_cast<sdk::Output*>(user)->record_expansion(state, queue);
    };
  }
  search::SearchResult result = engine_->solve(spec_, start, scheduler.get(), limits, observer);
  const auto t1 = sdk::Termination::Clock::now();
  if (result.status == search::SearchStatus::kError)
    throw sdk::Error(result.error, nullptr, MRA_ERROR_INTERNAL);
  switch (result.status) {
    case search::SearchStatus::kSolved: output.set_outcome(MRA_SOLVE_SOLVED); break;
    case search::SearchStatus::kNoPath: output.set_outcome(MRA_SOLVE_NO_PATH); break;
    case search::SearchStatus::kTimeout: output.set_outcome(MRA_SOLVE_TIMEOUT); break;
    case search::SearchStatus::kExpansionLimit:
      output.set_outcome(MRA_SOLVE_EXPANSION_LIMIT);
      break;
    case search::SearchStatus::kStopped: output.set_outcome(MRA_SOLVE_STOPPED); break;
    case search::SearchStatus::kError: break;
  }
  output.set_expansions(result.total_expansions, result.expansions, queue_names_);
  output.set_generated(result.generated);
  output.set_memory_bytes(result.memory_bytes);
  if (result.status == search::SearchStatus::kSolved)
    output.set_path(result.path.data(), result.path_length, result.cost);
  if (spec_.is_anytime()) {
    // Each iteration's solution, timed from the start of the solve as the ABI asks.
    for (const search::SearchResult::Solution& s : result.solutions)
      output.add_solution(setup + s.seconds, s.cost, s.bound, s.expansions);
    output.set_iterations(result.iterations);
    output.add_stat("proven_optimal", result.optimal ? 1.0 : 0.0);
  }
  output.set_seconds(setup, result.seconds, seconds_since(t1));
}

std::vector<sdk::Param> params_of(Kind kind) {
  const sdk::Param w1{MRA_PARAM_NUMBER, "w1", "3", "weight of the inadmissible queues' heuristic",
                      true};
  const sdk::Param w2{MRA_PARAM_NUMBER, "w2", "3", "suboptimality bound against the anchor", true};
  const sdk::Param weight{MRA_PARAM_NUMBER, "weight", "3", "heuristic weight of the one queue",
                          true};
  const sdk::Param resolutions{
      MRA_PARAM_LIST, "resolutions", "",
      "the resolutions to search, by name (default: all; wa and astar: the finest)"};
  const sdk::Param heuristic{MRA_PARAM_STRING, "heuristic", "",
                             "the heuristic of the queues, by name (default: heuristic 0)"};
  const sdk::Param heuristics{
      MRA_PARAM_LIST, "heuristics", "",
      "mra: one queue per resolution and heuristic; else the one heuristic"};
  switch (kind) {
    case Kind::kMra:
      return {w1,
              w2,
              resolutions,
              heuristic,
              heuristics,
              {MRA_PARAM_TREE, "queues", "", "explicit {resolution, heuristic} queues"},
              {MRA_PARAM_STRING, "scheduler", "round_robin", "the scheduler plugin"},
              {MRA_PARAM_TREE, "scheduler_config", "", "the scheduler's configuration"},
              {MRA_PARAM_STRING, "variant", "alg1", "alg1, shared_actions or optimistic"}};
    case Kind::kWeightedA:
    case Kind::kWeightedAMr: return {weight, resolutions, heuristic, heuristics};
    case Kind::kAStar: return {resolutions, heuristic, heuristics};
    case Kind::kAra:
      return {{MRA_PARAM_TREE, "epsilon", "3",
               "the first epsilon (then lowered by epsilon_decrement to 1), or the list of them"},
              {MRA_PARAM_NUMBER, "epsilon_decrement", "0.5", "epsilon's step between iterations"},
              resolutions,
              heuristic,
              heuristics};
    case Kind::kAmra:
      return {{MRA_PARAM_TREE, "w1", "3",
               "the first w1 (then lowered by w1_decrement to 1), or the list of them"},
              {MRA_PARAM_TREE, "w2", "3",
               "the first w2 (then lowered by w2_decrement to 1), or the list of them"},
              {MRA_PARAM_NUMBER, "w1_decrement", "0.5", "w1's step between iterations"},
              {MRA_PARAM_NUMBER, "w2_decrement", "0.5", "w2's step between iterations"},
              {MRA_PARAM_BOOLEAN, "inflate_anchor", "true",
               "the anchor orders by g + w1 h0 (the paper; bound w1 w2), else g + h0 (bound w2)"},
              resolutions,
              heuristic,
              heuristics,
              {MRA_PARAM_TREE, "queues", "", "explicit {resolution, heuristic} queues"},
              {MRA_PARAM_STRING, "scheduler", "round_robin", "the scheduler plugin"},
              {MRA_PARAM_TREE, "scheduler_config", "", "the scheduler's configuration"}};
  }
  return {};
}

}  // namespace mra::engine_planners
