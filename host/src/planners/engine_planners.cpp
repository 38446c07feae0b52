// MRA*, WA*, WA-MR and A*: the planner kinds the search engine runs. They differ only in the
// PlannerSpec they build (the queues, weights and schedule) and in the keys they take.
#include "planners/planner.hpp"
#include "yaml_reader.hpp"

#include <set>
#include <stdexcept>

namespace mra::host {
namespace {

TrialStatus trial_status(search::SearchStatus status) {
  switch (status) {
    case search::SearchStatus::kSolved: return TrialStatus::kSolved;
    case search::SearchStatus::kNoPath: return TrialStatus::kNoPath;
    case search::SearchStatus::kTimeout: return TrialStatus::kTimeout;
    case search::SearchStatus::kExpansionLimit: return TrialStatus::kExpansionLimit;
    case search::SearchStatus::kStopped: return TrialStatus::kStopped;
    case search::SearchStatus::kError: return TrialStatus::kError;
  }
  return TrialStatus::kError;
}

// The index of `name` among the domain's `names` (resolutions or heuristics), or an error at
// `where` listing them.
uint32_t index_of(const PlannerConfig& p, const SourceLocation& where, const char* what,
                  const std::string& name, const std::vector<std::string>& names) {
  for (uint32_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InputError(where.where() + ": planner '" + p.label + "': " + what + " '" + name +
                   "' is not one of the domain's " + what + "s (" + known + ")");
}

std::vector<uint32_t> heuristic_indices(const PlannerConfig& p,
                                        const std::vector<std::string>& names) {
  std::vector<uint32_t> indices;
  for (const std::string& name : p.heuristics)
    indices.push_back(index_of(p, p.location, "heuristic", name, names));
  if (indices.empty()) indices.push_back(0);
  if (p.algorithm == "astar" && indices[0] != 0)
    throw InputError(p.location.where() + ": planner '" + p.label +
                     "': algorithm 'astar' is optimal only with heuristic 0 ('" + names[0] +
                     "'), the admissible one");
  return indices;
}

std::vector<uint32_t> resolution_indices(const PlannerConfig& p,
                                         const std::vector<std::string>& names) {
  std::vector<uint32_t> indices;
  if (p.resolutions.empty()) {
    if (p.algorithm == "wa" || p.algorithm == "astar") return {0};
    for (uint32_t i = 0; i < names.size(); ++i) indices.push_back(i);
    return indices;
  }
  std::set<uint32_t> seen;
  for (const std::string& name : p.resolutions) {
    const uint32_t i = index_of(p, p.location, "resolution", name, names);
    if (!seen.insert(i).second)
      throw InputError(p.location.where() + ": planner '" + p.label + "': resolution '" + name +
                       "' is listed twice");
    indices.push_back(i);
  }
  return indices;
}

search::PlannerSpec planner_spec(const PlannerConfig& p,
                                 const std::vector<std::string>& resolutions,
                                 const std::vector<std::string>& heuristics) {
  const std::vector<uint32_t> hs = heuristic_indices(p, heuristics);
  try {
    if (p.algorithm == "mra") {
      std::vector<search::PlannerSpec::Queue> queues;
      for (const QueueConfig& q : p.queues)
        queues.push_back({index_of(p, q.location, "resolution", q.resolution, resolutions),
                          q.heuristic.empty()
                              ? 0u
                              : index_of(p, q.location, "heuristic", q.heuristic, heuristics)});
      if (p.queues.empty())
        for (uint32_t r : resolution_indices(p, resolutions))
          for (uint32_t h : hs) queues.push_back({r, h});
      search::PlannerSpec spec = search::PlannerSpec::mra_queues(queues, p.w1, p.w2);
      search::mra_variant_of(p.variant, spec.variant);  // checked when parsed
      return spec;
    }
    std::vector<uint32_t> rs = resolution_indices(p, resolutions);
    if (p.algorithm == "wa_mr") return search::PlannerSpec::weighted_a_mr(rs, p.weight, hs[0]);
    return search::PlannerSpec::weighted_a(rs[0], p.weight, hs[0]);
  } catch (const std::invalid_argument& ex) {
    throw InputError(p.location.where() + ": planner '" + p.label + "': " + ex.what());
  }
}

// Pictures: each expanded state and its queue, as the engine expands them.
struct Picture {
  PlannerResult* out;
  uint32_t words;
  static void on_expand(void* user, uint32_t /*id*/, const int32_t* state, uint32_t queue,
                        double /*g*/) {
    auto* picture = static_cast<Picture*>(user);
    picture->out->expanded_states.insert(picture->out->expanded_states.end(), state,
                                         state + picture->words);
    picture->out->expanded_queues.push_back(queue);
  }
};

// One search-engine planner: its queues, and its scheduler plugin for MRA*.
class EnginePlanner : public Planner {
 public:
  EnginePlanner(const PlannerConfig& config, const PlannerEnv& env)
      : config_(config),
        spec_(planner_spec(config, env.domain.resolution_names(), env.domain.heuristic_names())) {
    if (config.algorithm != "mra") return;
    const ConfigSource& source = config.scheduler.config;
    try {
      scheduler_plugin_ = loader::find_plugin(config.scheduler.plugin, env.experiment.base_dir,
                                              env.plugin_dirs, MRA_PLUGIN_KIND_SCHEDULER);
      // Create one now so a bad scheduler_config fails before any trial runs.
      loader::AbiScheduler probe(scheduler_plugin_, *source.tree, env.host, env.experiment.seed);
    } catch (const loader::PluginError& ex) {
      throw InputError(source.where(ex.node()) + ": planner '" + config.label +
                       "' scheduler_config: " + ex.what());
    }
    has_scheduler_ = true;
  }

  PlannerResult solve(const int32_t* start, const TrialContext& context,
                      const Termination& termination) override {
    PlannerResult out;
    const auto t0 = Clock::now();
    std::unique_ptr<loader::AbiScheduler> scheduler;
    search::SearchResult result;
    try {
      if (has_scheduler_)
        scheduler = std::make_unique<loader::AbiScheduler>(
            scheduler_plugin_, *config_.scheduler.config.tree, context.host, context.seed);
      out.setup_seconds = since(t0);
      search::SearchLimits limits;
      limits.time_limit_seconds = termination.time_limit_seconds;
      limits.max_expansions = termination.max_expansions;
      limits.should_stop = termination.should_stop;
      Picture picture{&out, context.domain.state_words()};
      search::SearchObserver observer;
      if (context.record_expansions) {
        observer.user = &picture;
        observer.on_expand = &Picture::on_expand;
      }
      result = context.engine.solve(spec_, start, scheduler.get(), limits, observer);
    } catch (const std::bad_alloc&) {
      throw;  // ends the trial as out_of_memory
    } catch (const std::exception& ex) {
      result.status = search::SearchStatus::kError;
      result.error = ex.what();
    }
    const auto t1 = Clock::now();
    out.status = trial_status(result.status);
    out.search_seconds = result.seconds;
    out.expansions = result.expansions;
    out.total_expansions = result.total_expansions;
    out.generated = result.generated;
    out.memory_bytes = result.memory_bytes;
    out.error = result.error;
    if (result.status == search::SearchStatus::kSolved) {
      out.cost = result.cost;
      out.path = std::move(result.path);
      out.path_length = result.path_length;
    }
    if (context.record_expansions) out.queue_count = uint32_t(spec_.queues.size());
    out.post_seconds = since(t1);
    return out;
  }

  uint32_t path_resolutions() const override { return spec_.action_resolutions(); }

  std::vector<std::pair<std::string, const loader::Plugin*>> plugins() const override {
    if (!has_scheduler_) return {};
    return {{"scheduler of " + config_.label, &scheduler_plugin_}};
  }

 private:
  const PlannerConfig& config_;
  search::PlannerSpec spec_;
  loader::Plugin scheduler_plugin_;
  bool has_scheduler_ = false;
};

// A planner's engine keys. `algorithm` decides which apply; keys it does not take never get here
// (the experiment parser refuses them first).
void parse_engine_planner(const Reader& r, PlannerConfig& p, const std::string& base_dir) {
  auto weight = [&](const char* key, double fallback) {
    double w = r.number(key, fallback);
    if (w < 1.0) r.fail(r.get(key), r.key_path(key) + ": must be >= 1, got " + r.get(key).Scalar());
    return w;
  };
  const bool is_mra = p.algorithm == "mra";
  p.w1 = weight("w1", 3.0);
  p.w2 = weight("w2", 3.0);
  p.weight = p.algorithm == "astar" ? 1.0 : weight("weight", 3.0);
  p.resolutions = r.string_list("resolutions");
  if ((p.algorithm == "wa" || p.algorithm == "astar") && p.resolutions.size() > 1)
    r.fail(r.get("resolutions"),
           r.key_path("resolutions") + ": algorithm '" + p.algorithm + "' takes one resolution");
  if (r.has("heuristic") && r.has("heuristics"))
    r.fail(r.get("heuristics"),
           r.key_path("heuristics") + ": give 'heuristic' or 'heuristics', not both");
  if (r.has("heuristic")) p.heuristics = {r.string("heuristic", "")};
  p.heuristics = r.has("heuristics") ? r.string_list("heuristics") : p.heuristics;
  if (!is_mra && p.heuristics.size() > 1)
    r.fail(r.get("heuristics"), r.key_path("heuristics") + ": algorithm '" + p.algorithm +
                                    "' has one queue and takes one heuristic");
  if (r.has("queues")) {
    if (r.has("resolutions") || r.has("heuristic") || r.has("heuristics"))
      r.fail(r.get("queues"), r.key_path("queues") +
                                  ": give either 'queues' or 'resolutions'/'heuristics', not both");
    YAML::Node queues = r.get("queues");
    if (!queues.IsSequence() || queues.size() == 0)
      r.fail(queues,
             r.key_path("queues") + ": expected a non-empty list of {resolution, heuristic}");
    for (size_t i = 0; i < queues.size(); ++i) {
      Reader q(r.file(), queues[i], r.key_path("queues") + "[" + std::to_string(i) + "]");
      q.allow_keys({"resolution", "heuristic"});
      p.queues.push_back(
          QueueConfig{q.string("resolution", "", true), q.string("heuristic", ""), q.location()});
    }
  }
  p.variant = r.string("variant", "alg1");
  search::MraVariant variant;
  if (!search::mra_variant_of(p.variant, variant))
    r.fail(r.get("variant"), r.key_path("variant") +
                                 ": must be alg1, shared_actions or optimistic, got '" + p.variant +
                                 "'");
  p.scheduler.plugin = r.string("scheduler", "round_robin");
  p.scheduler.location = r.has("scheduler") ? r.location(r.get("scheduler")) : r.location();
  p.scheduler.config = config_of(r, r.get("scheduler_config"), r.key_path("scheduler_config"),
                                 base_dir, p.scheduler.location);
}

std::unique_ptr<Planner> create_engine_planner(const PlannerConfig& config, const PlannerEnv& env) {
  return std::make_unique<EnginePlanner>(config, env);
}

}  // namespace

std::vector<PlannerKind> engine_planner_kinds() {
  return {{"mra",
           "MRA*",
           {"w1", "w2", "resolutions", "heuristic", "heuristics", "queues", "scheduler",
            "scheduler_config", "variant"},
           {"w1", "w2"},
           parse_engine_planner,
           create_engine_planner},
          {"wa",
           "WA*",
           {"weight", "resolutions", "heuristic", "heuristics"},
           {"weight"},
           parse_engine_planner,
           create_engine_planner},
          {"wa_mr",
           "WA-MR",
           {"weight", "resolutions", "heuristic", "heuristics"},
           {"weight"},
           parse_engine_planner,
           create_engine_planner},
          {"astar",
           "A*",
           {"resolutions", "heuristic", "heuristics"},
           {},
           parse_engine_planner,
           create_engine_planner}};
}

}  // namespace mra::host
