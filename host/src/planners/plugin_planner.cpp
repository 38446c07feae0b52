// Planner plugins (abi/planner.h) as a planner kind: `algorithm` names a planner plugin by id or
// path, the mapping's keys besides label, algorithm, max_expansions and seed_label are the plugin's
// own configuration, and its descriptor says which keys it takes, their defaults and which a list
// sweeps.
#include "planners/continuous_space.hpp"
#include "planners/planner.hpp"
#include "yaml_reader.hpp"

#include <mra/loader/planner_adapter.hpp>

#include <yaml-cpp/yaml.h>

#include <deque>
#include <mutex>

namespace mra::host {
namespace {

const char* const kHostKeys[] = {"label", "algorithm", "max_expansions", "seed_label"};

bool is_host_key(const std::string& key) {
  for (const char* k : kHostKeys)
    if (key == k) return true;
  return false;
}

// A default as the descriptor writes it (YAML text), as JSON.
std::string json_of_default(const std::string& text) {
  try {
    return yaml_to_json(YAML::Load(text));
  } catch (const std::exception&) {
    return json_string(text);
  }
}

class PluginPlanner : public Planner {
 public:
  PluginPlanner(const PlannerConfig& config, const PlannerEnv& env)
      : planner_(*config.plugin, *config.plugin_config.tree, env.domain, env.host, config.label),
        label_(config.label) {
    if (planner_.info().path_kind == MRA_PATH_POINTS) {
      space_ = require_extension(config, env.domain, MRA_EXTENSION_CONTINUOUS_SPACE,
                                 ContinuousSpace::find);
    }
  }

  PlannerResult solve(const int32_t* start, const TrialContext& context,
                      const Termination& termination) override {
    PlannerResult out;
    loader::PlannerRun run;
    try {
      run = planner_.solve(start, termination.time_limit_seconds, termination.max_expansions,
                           context.record_expansions, space_ ? space_->dimension() : 0);
    } catch (const std::bad_alloc&) {
      throw;  // ends the trial as out_of_memory
    } catch (const std::exception& ex) {
      out.status = TrialStatus::kError;
      out.error = ex.what();
      return out;
    }
    switch (run.outcome) {
      case MRA_SOLVE_SOLVED: out.status = TrialStatus::kSolved; break;
      case MRA_SOLVE_NO_PATH: out.status = TrialStatus::kNoPath; break;
      case MRA_SOLVE_TIMEOUT: out.status = TrialStatus::kTimeout; break;
      case MRA_SOLVE_EXPANSION_LIMIT: out.status = TrialStatus::kExpansionLimit; break;
      default: out.status = TrialStatus::kStopped; break;
    }
    out.cost = run.cost;
    out.path = std::move(run.path);
    out.points = std::move(run.points);
    out.path_length = run.path_count;
    out.expansions = std::move(run.expansions);
    out.total_expansions = run.total_expansions;
    out.generated = run.generated;
    out.memory_bytes = run.memory_bytes;
    out.iterations = run.iterations;
    out.setup_seconds = run.setup_seconds;
    out.search_seconds = run.search_seconds;
    out.post_seconds = run.post_seconds;
    out.expanded_states = std::move(run.expanded_states);
    out.expanded_queues = std::move(run.expanded_queues);
    out.queue_count = planner_.info().queue_count;
    out.stats = std::move(run.stats);
    for (const auto& solution : run.solutions)
      out.solutions.push_back(
          {solution.seconds, solution.cost, solution.bound, solution.expansions});
    return out;
  }

  uint32_t path_resolutions() const override { return planner_.info().path_resolutions; }
  const ContinuousSpace* continuous_space() const override { return space_.get(); }
  std::vector<std::pair<std::string, const loader::Plugin*>> plugins() const override {
    return {{"planner '" + label_ + "'", &planner_.plugin()}};
  }

 private:
  loader::AbiPlanner planner_;
  std::string label_;
  std::unique_ptr<ContinuousSpace> space_;
};

// The plugin's mapping without the host's keys, as the tree the plugin is given.
void parse_plugin_planner(const Reader& r, PlannerConfig& p, const std::string& base_dir,
                          const YAML::Node& node) {
  p.plugin_config = config_of(r, node, r.key_path(""), base_dir, r.location());
  auto tree = std::const_pointer_cast<loader::ConfigTree>(p.plugin_config.tree);
  const mra_config_node* root = tree->root();
  std::vector<const mra_config_node*> own;
  for (uint32_t i = 0; root && i < root->child_count; ++i)
    if (!is_host_key(root->children[i]->key)) own.push_back(root->children[i]);
  tree->set_root(tree->add_mapping(nullptr, own, root ? root->line : 0, root ? root->column : 0));
  // Every setting the planner runs with: what is written, else the descriptor's default.
  std::string settings = "{";
  auto add = [&](const std::string& key, const std::string& value) {
    settings += (settings.size() > 1 ? "," : "") + json_string(key) + ":" + value;
  };
  const loader::PluginDescriptor& d = p.plugin->descriptor();
  for (const loader::ParamInfo& param : d.params) {
    if (node[param.key])
      add(param.key, yaml_to_json(node[param.key]));
    else if (!param.default_value.empty())
      add(param.key, json_of_default(param.default_value));
  }
  if (d.params.empty())
    for (const auto& item : node)
      if (!is_host_key(item.first.Scalar())) add(item.first.Scalar(), yaml_to_json(item.second));
  add("max_expansions", std::to_string(p.max_expansions));
  p.settings_json = settings + "}";
}

}  // namespace

const PlannerKind* plugin_planner_kind(const Reader& r, const YAML::Node& at,
                                       const std::string& algorithm, const std::string& base_dir) {
  loader::Plugin plugin;
  try {
    plugin = loader::find_plugin(algorithm, base_dir, loader::plugin_search_dirs(),
                                 loader::PluginKind::kPlanner);
  } catch (const loader::PluginError& ex) {
    r.fail(at, r.key_path("algorithm") + ": " + ex.what());
  }
  // Kinds live as long as the process: PlannerConfig::kind points at them.
  static std::mutex mutex;
  static std::deque<PlannerKind> kinds;
  std::lock_guard<std::mutex> lock(mutex);
  for (const PlannerKind& k : kinds)
    if (k.plugin && k.plugin->path() == plugin.path() && k.plugin->id() == plugin.id() &&
        k.algorithm == algorithm)
      return &k;
  PlannerKind kind;
  kind.algorithm = algorithm;
  const loader::PluginDescriptor& d = plugin.descriptor();
  kind.display = d.name.empty() ? plugin.id() : d.name;
  for (const loader::ParamInfo& param : d.params) {
    kind.keys.push_back(param.key);
    if (param.sweep()) kind.grid_keys.push_back(param.key);
  }
  kind.takes_any_key = d.params.empty();
  kind.plugin = std::make_shared<loader::Plugin>(plugin);
  kind.parse = parse_plugin_planner;
  kind.create = [](const PlannerConfig& config, const PlannerEnv& env) -> std::unique_ptr<Planner> {
    try {
      return std::make_unique<PluginPlanner>(config, env);
    } catch (const loader::PluginError& ex) {
      throw InputError(config.plugin_config.where(ex.node()) + ": planner '" + config.label +
                       "': " + ex.what());  // the plugin's message names the key
    }
  };
  kinds.push_back(std::move(kind));
  return &kinds.back();
}

}  // namespace mra::host
