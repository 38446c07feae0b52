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

}  // namespace

EnginePlanner::EnginePlanner(Kind kind, const sdk::Config& config, const sdk::DomainView& domain,
                             const sdk::Host& host)
    : kind_(kind), domain_(domain), host_(host) {
  const std::string algorithm = algorithm_name(kind);
  const bool is_mra = kind == Kind::kMra;
  switch (kind) {
    case Kind::kMra:
      config.reject_unknown_keys({"w1", "w2", "resolutions", "heuristic", "heuristics", "queues",
                                  "scheduler", "scheduler_config", "variant"});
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
  if ((kind == Kind::kWeightedA || kind == Kind::kAStar) && resolutions.size() > 1)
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
    if (kind == Kind::kWeightedA || kind == Kind::kAStar)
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
      spec_ =
          search::PlannerSpec::mra_queues(queues, weight_of(config, "w1"), weight_of(config, "w2"));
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
  }
  return {};
}

}  // namespace mra::engine_planners
