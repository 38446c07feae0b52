// An experiment file, parsed and validated. Every error is one line "FILE:LINE: what is wrong",
// raised before any trial runs, so a typo never costs a campaign.
#pragma once

#include <mra/loader/plugin_loader.hpp>

#include <cstdint>
#include <map>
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
  std::string where() const { return file + ":" + std::to_string(line); }
};

// A flattened config mapping and where each of its keys was written, so that a plugin's
// "key 'x': ..." error can be reported at the line of x.
struct ConfigSource {
  loader::ConfigEntries entries;
  SourceLocation location;  // of the mapping (or of its parent when absent)
  std::map<std::string, int> key_lines;
  // The line of the key a message names ("key 'map'", "unknown key 'foo'"), else the mapping's.
  SourceLocation locate(const std::string& message) const;
};

struct PluginRef {
  std::string plugin;  // id or path
  SourceLocation location;  // of the `plugin` key
  ConfigSource config;
};

struct PlannerConfig {
  std::string label;
  std::string algorithm;  // "mra", "wa", "wa_mr", "astar"
  double w1 = 3.0, w2 = 3.0, weight = 3.0;
  std::vector<std::string> resolutions;  // names; empty means the default of the algorithm
  PluginRef scheduler;                   // mra only
  uint64_t max_expansions = 0;           // 0: no limit
  SourceLocation location;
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
  std::string output_dir;  // absolute
  PluginRef domain;
  ConfigSource problems;
  std::vector<PlannerConfig> planners;
  std::string reference;  // planner label the summary compares against
  PictureConfig pictures;
};

Experiment load_experiment(const std::string& path);

}  // namespace mra::host
