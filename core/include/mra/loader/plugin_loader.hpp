// Loads plugin shared objects and wraps their C vtables in C++ objects.
//
// This is the host side of the ABI: it checks versions before anything else, resolves each
// factory once, and turns status codes back into exceptions carrying one-line messages that
// name the plugin file.
#pragma once

#include <mra/abi/plugin.h>
#include <mra/search/planner.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mra::loader {

// Every loader failure: what() is one line. Failures to load name the plugin file; failures of
// a loaded instance carry the plugin's own message, which the host prefixes with where the
// plugin was configured.
class PluginError : public std::runtime_error {
 public:
  explicit PluginError(const std::string& message) : std::runtime_error(message) {}
};

class LoadedLibrary;  // owns the dlopen handle; defined in the .cpp to keep Boost out of headers

// One loaded plugin file. Copies share the library, which stays loaded while any copy, domain
// or scheduler made from it lives.
class Plugin {
 public:
  // Loads `path` (made absolute first, so it never depends on the current directory) and
  // checks its entry symbol and ABI version.
  static Plugin load(const std::string& path);

  const std::string& path() const { return path_; }
  const mra_plugin_entry& entry() const { return *entry_; }
  std::string id() const { return entry_->id ? entry_->id : ""; }
  std::string kind_name() const;
  const mra_domain_factory& domain_factory() const;
  const mra_scheduler_factory& scheduler_factory() const;

 private:
  std::shared_ptr<LoadedLibrary> library_;
  const mra_plugin_entry* entry_ = nullptr;
  std::string path_;
  friend class AbiDomain;
  friend class AbiScheduler;
};

// Flattened plugin configuration (see mra_config): owned strings plus the C view of them.
class ConfigEntries {
 public:
  ConfigEntries() = default;
  ConfigEntries(std::vector<std::pair<std::string, std::string>> entries, std::string base_dir)
      : entries_(std::move(entries)), base_dir_(std::move(base_dir)) {}
  // The view points into this object: keep it alive and unchanged while the view is used.
  mra_config view() const;
  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
  std::string base_dir_;
  mutable std::vector<mra_config_entry> c_entries_;
};

// A domain instance from a plugin; a model of the search engine's domain concept.
class AbiDomain {
 public:
  AbiDomain(const Plugin& plugin, const ConfigEntries& config);
  ~AbiDomain();
  AbiDomain(const AbiDomain&) = delete;
  AbiDomain& operator=(const AbiDomain&) = delete;

  // The domain concept (hot path: plain forwarding, an exception only on a failed status).
  uint32_t state_words() const { return info_.state_words; }
  uint32_t max_successors() const { return info_.max_successors; }
  void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const {
    mra_status status = domain_->expand(domain_, state, resolution, &out);
    if (status != MRA_OK) fail("expand", status);
  }
  void evaluate(const int32_t* state, double* h, uint32_t* space_mask, uint32_t* flags) const;

  // Host-facing calls.
  uint32_t resolution_count() const { return info_.resolution_count; }
  std::vector<std::string> resolution_names() const;
  uint32_t load_problems(const ConfigEntries& problems);
  struct Problem {
    std::vector<int32_t> start, goal;
    double reference_cost = -1.0;
  };
  Problem problem(uint32_t index) const;
  void set_problem(const int32_t* start, const int32_t* goal);
  std::string state_to_text(const int32_t* state) const;
  const mra_render_png_extension* render_extension() const;
  void render_png(const mra_render_request& request) const;
  const mra_domain* raw() const { return domain_; }
  const Plugin& plugin() const { return plugin_; }

 private:
  [[noreturn]] void fail(const char* call, mra_status status, const char* message = "") const;
  Plugin plugin_;
  mra_domain* domain_ = nullptr;
  mra_domain_info info_{};
};

// A scheduler instance from a plugin, as the engine's Scheduler interface.
class AbiScheduler : public search::Scheduler {
 public:
  AbiScheduler(const Plugin& plugin, const ConfigEntries& config, uint64_t seed);
  ~AbiScheduler() override;
  AbiScheduler(const AbiScheduler&) = delete;
  AbiScheduler& operator=(const AbiScheduler&) = delete;

  void reset(uint32_t queue_count) override;
  uint32_t choose(const mra_queue_stats* stats, uint32_t queue_count) override;
  bool wants_feedback() const override { return scheduler_->feedback != nullptr; }
  void feedback(uint32_t queue, const mra_queue_stats* stats, uint32_t queue_count) override;

 private:
  [[noreturn]] void fail(const char* call, mra_status status) const;
  Plugin plugin_;
  mra_scheduler* scheduler_ = nullptr;
};

const char* status_name(mra_status status);

// Where plugins are looked for, in order: $MRA_PLUGIN_PATH (colon-separated), then the bundled
// directory <directory of the running executable>/../lib/mra/plugins, which is right in both
// the build tree and the install tree.
std::vector<std::string> plugin_search_dirs();

// Every loadable plugin file in `dirs` (files that fail to load are reported in `problems`).
std::vector<Plugin> discover_plugins(const std::vector<std::string>& dirs,
                                     std::vector<std::string>* problems = nullptr);

// Resolves an experiment's `plugin:` value: a value containing '/' or ending in ".so" is a
// path (relative to `base_dir`); anything else is a plugin id searched for in `dirs`.
Plugin find_plugin(const std::string& id_or_path, const std::string& base_dir,
                   const std::vector<std::string>& dirs, uint32_t expected_kind);

}  // namespace mra::loader
