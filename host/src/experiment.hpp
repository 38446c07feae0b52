// An experiment file, parsed and validated. Every error is one line "FILE:LINE: what is wrong",
// raised before any trial runs, so a typo never costs a campaign.
#pragma once

#include <mra/loader/plugin_loader.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mra::host {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Where a value came from, so later errors (a plugin refusing its config) can point at it.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;  // 1-based; 0 when unknown
  // "FILE:LINE:COL" ("FILE:LINE" without a column).
  std::string where() const {
    return loader::ConfigTree::position(file, uint32_t(line), uint32_t(column));
  }
};

// A plugin's section of the experiment as a read-only tree (see mra_config_node), and where the
// section was written, for errors that name no node of their own.
struct ConfigSource {
  std::shared_ptr<const loader::ConfigTree> tree;
  SourceLocation location;  // of the mapping (or of its parent when absent)
  // The line an error from a plugin belongs on: the node it names, else the section.
  std::string where(const mra_config_node* node) const;
};

struct PluginRef {
  std::string plugin;       // id or path
  SourceLocation location;  // of the `plugin` key
  ConfigSource config;
};

struct PlannerKind;

struct PlannerConfig {
  std::string label;
  // The planner plugin, as `algorithm` names it: an id ("mra"), a path, or FILE#ID.
  std::string algorithm;
  const PlannerKind* kind = nullptr;
  uint64_t max_expansions = 0;  // 0: no limit
  // `seed_label`: the planner whose trial seeds this one's trials take (common random numbers:
  // two planners with the same randomised scheduler then draw the same numbers on a problem);
  // empty: this planner's own label.
  std::string seed_label;
  SourceLocation seed_label_location;
  std::string canonical;  // the planner's mapping as flow-style YAML
  SourceLocation location;
  // The plugin file, and the plugin's own configuration (the mapping without the host's keys).
  std::shared_ptr<loader::Plugin> plugin;
  ConfigSource plugin_config;
  // Every setting as JSON, written or defaulted, and max_expansions, for the records.
  std::string settings_json;
};

struct PictureConfig {
  std::vector<std::string> planners;  // labels; empty: none
  std::vector<uint32_t> problems;     // problem indices
  SourceLocation location;
};

struct Experiment {
  std::string file;      // absolute path of the YAML file
  std::string base_dir;  // its directory
  std::string name;
  uint64_t seed = 1;
  double time_limit = 120.0;
  // Fixed memory a plugin may allocate (maps, tables), passed to it as mra_host's budget.
  uint64_t memory_budget = 0;
  SourceLocation memory_budget_location;
  // The address-space limit of each trial worker (setrlimit RLIMIT_AS); 0: none.
  uint64_t memory_limit = 0;
  std::string output_dir;  // absolute
  PluginRef domain;
  ConfigSource problems;
  std::vector<PlannerConfig> planners;
  std::string reference;  // planner label the summary compares against
  PictureConfig pictures;
  // Everything that decides what the trials compute, as (key, canonical text) in file order:
  // flow-style YAML of each section and of each planner (grid planners with their values). The
  // output folder's manifest records it; --resume refuses a campaign whose canonical form changed.
  std::vector<std::pair<std::string, std::string>> canonical;
};

// The planner `{label: LABEL, algorithm: PLUGIN}`: a planner plugin with an empty configuration
// (what `mra validate` checks a planner with when the experiment names none of its plugin).
PlannerConfig plugin_planner_config(const std::string& plugin, const std::string& label,
                                    const std::string& base_dir);

// Reads and checks `path`. The file must be a regular file of at most kMaxExperimentBytes, in
// UTF-8, nested at most ConfigLimits::max_depth deep; anything else is one InputError line.
Experiment load_experiment(const std::string& path);

constexpr uint64_t kMaxExperimentBytes = 16u << 20;

// The default memory budget: half the machine's physical memory, at most 16 GiB.
uint64_t default_memory_budget();

// The default memory limit of a trial worker: three quarters of the physical memory, shared by
// `jobs` workers, at least 1 GiB; 0 (none) in sanitizer builds, which reserve huge address ranges.
uint64_t default_memory_limit(unsigned jobs);

}  // namespace mra::host
