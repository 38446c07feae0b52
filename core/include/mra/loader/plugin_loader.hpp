// Loads plugin shared objects and wraps their C vtables in C++ objects that trust nothing.
//
// This is the host side of the ABI: it checks versions before anything else, checks every
// vtable it is given (required functions present, struct_size large enough), checks every value
// a plugin returns on the hot path (counts, costs, heuristics, masks), and turns status codes
// back into exceptions carrying the plugin's own message (last_error) and the configuration node
// it names. Discovery by id never runs an unrelated plugin's code in this process: each
// candidate file is probed in a child process.
#pragma once

#include <mra/abi/draft/lazy_edges.h>
#include <mra/abi/draft/trajectory_file.h>
#include <mra/abi/ext/dense_index.h>
#include <mra/abi/ext/post_process.h>
#include <mra/abi/ext/render_png.h>
#include <mra/abi/plugin.h>
#include <mra/loader/config_tree.hpp>
#include <mra/search/planner.hpp>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mra::loader {

// Every loader failure: what() is one line. Failures to load name the plugin file; failures of
// a loaded instance carry the plugin's own message and, when the plugin named one, the
// configuration node at fault (print ConfigTree::where(node()) before the message).
class PluginError : public std::runtime_error {
 public:
  explicit PluginError(const std::string& message, const mra_config_node* node = nullptr)
      : std::runtime_error(message), node_(node) {}
  const mra_config_node* node() const { return node_; }

 private:
  const mra_config_node* node_;
};

// A plugin call that answered MRA_ERROR_OUT_OF_MEMORY. A std::bad_alloc, not a PluginError, so
// that it ends the trial as a memory failure however it was caught (a search or a planner that
// turns other errors into a failed trial rethrows std::bad_alloc).
class PluginOutOfMemory : public std::bad_alloc {
 public:
  explicit PluginOutOfMemory(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

// The host services every plugin instance receives (mra_host, CLAP-style). One per process;
// it must outlive every instance created with it. Each plugin gets its own mra_host from
// instance(), so its log lines name it and the trial that is running; all share the stop flag,
// the trial seed and the memory budget.
class HostServices {
 public:
  // `log` receives "plugin ID (TRIAL): LEVEL: message" lines at or below `max_level` (MRA_LOG_*).
  explicit HostServices(std::ostream* log = nullptr, int32_t max_level = MRA_LOG_WARNING,
                        uint64_t memory_budget_bytes = 0);
  HostServices(const HostServices&) = delete;
  HostServices& operator=(const HostServices&) = delete;

  // The host of an unnamed caller (its lines read "plugin: LEVEL: message").
  const mra_host* raw() const { return &anonymous_.host; }
  // The host of the plugin `source` (its id): the same services, its lines named. Valid as long
  // as this object; one per source, however often asked.
  const mra_host* instance(const std::string& source) const;
  void set_trial_seed(uint64_t seed) { seed_ = seed; }
  // Names the running trial in plugin lines ("MRA* problem 3"); "" between trials.
  void set_trial_label(const std::string& label);
  void set_log_level(int32_t max_level) { max_level_.store(max_level); }
  int32_t log_level() const { return max_level_.load(); }
  // From any thread or a signal handler: asks the current long plugin call to stop.
  void request_stop(bool stop) { stop_.store(stop); }
  bool stop_requested() const { return stop_.load(); }
  uint64_t memory_budget() const { return anonymous_.host.memory_budget_bytes; }
  // Offers the host extension `id` (`table`, with `context` for its implementation) to every
  // plugin; a null table withdraws it. Set before plugins ask for it, not during a search.
  void set_extension(const std::string& id, const void* table, void* context);
  // The context registered with extension `id` of the services behind `host`, or null.
  static void* extension_context(const mra_host* host, const char* id);
  // The name the instance behind `host` was given by instance() ("" for raw()).
  static std::string source_of(const mra_host* host);

 private:
  struct Instance {
    mra_host host{};
    const HostServices* services = nullptr;
    std::string source;
  };
  void fill(Instance& instance, const std::string& source) const;
  // The callbacks are noexcept: nothing the host does may unwind into a plugin's frames.
  static void log_thunk(const mra_host* host, int32_t level, const char* message) noexcept;
  static int32_t should_stop_thunk(const mra_host* host) noexcept;
  static uint64_t seed_thunk(const mra_host* host) noexcept;
  static const void* extension_thunk(const mra_host* host, const char* id) noexcept;

  Instance anonymous_;
  mutable std::mutex mutex_;  // the instances, the trial label and the log stream
  mutable std::map<std::string, std::unique_ptr<Instance>> instances_;
  std::ostream* log_;
  std::atomic<int32_t> max_level_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> seed_{0};
  std::string trial_label_;
  std::map<std::string, std::pair<const void*, void*>> extensions_;  // id -> (table, context)
};

class LoadedLibrary;  // owns the dlopen handle; defined in the .cpp to keep Boost out of headers

// The kinds of plugins, one factory each (abi/plugin.h).
enum class PluginKind : uint32_t { kDomain = 1, kScheduler = 2, kPlanner = 3 };
// "domain", "scheduler", "planner".
const char* kind_name(PluginKind kind);

// One configuration key of a plugin, from its descriptor (mra_param_info).
struct ParamInfo {
  uint32_t kind = 0;   // MRA_PARAM_*
  uint32_t flags = 0;  // MRA_PARAM_FLAG_*
  std::string key, default_value, description;
  bool sweep() const { return (flags & MRA_PARAM_FLAG_SWEEP) != 0; }
};
// "number", "integer", "boolean", "string", "list", "tree".
const char* param_kind_name(uint32_t kind);

// What a library's factory says of one of its plugins (mra_plugin_descriptor), checked.
struct PluginDescriptor {
  PluginKind kind = PluginKind::kDomain;
  std::string id, name, version, description;
  std::vector<ParamInfo> params;
  std::string kind_name() const { return loader::kind_name(kind); }
};

// What a file holds, read without loading the file into this process (probe_plugin): its entry's
// versions and every plugin its factories list, in factory order (domains, schedulers,
// planners), each as its factory lists them.
struct PluginInfo {
  std::string path;  // absolute
  uint32_t abi_major = 0, abi_minor = 0, min_host_minor = 0;
  std::vector<PluginDescriptor> plugins;
  std::string problem;  // empty when the file is a loadable library; else why it is not
  // The id an entry of an older major (1.x, 2.x: one plugin per file) declares, to name it.
  std::string refused_id;
  // Loading the file crashed, hung or ended the probe: it must never be loaded in process.
  bool unsafe = false;
  bool ok() const { return problem.empty(); }
  // The plugin of `kind` with `id`, or null.
  const PluginDescriptor* find(PluginKind kind, const std::string& id) const;
};

// One loaded plugin file and the plugin chosen in it. Copies share the library, which stays
// loaded (and initialised) while any copy, domain or scheduler made from it lives; the last one
// calls deinit and unloads.
class Plugin {
 public:
  // Loads `path` (made absolute first, so it never depends on the current directory), checks
  // its entry symbol and ABI versions, calls init(path), and reads and checks every factory and
  // descriptor. Then chooses the plugin `id` (of any kind; ids are unique in a library), or,
  // when `id` is "", the file's only plugin (an error naming the ids when it holds several).
  static Plugin load(const std::string& path, const std::string& id = "");
  // The same, choosing a plugin of `kind`: `id`, or the file's only plugin of that kind.
  static Plugin load(const std::string& path, PluginKind kind, const std::string& id);

  const std::string& path() const { return path_; }
  const mra_plugin_entry& entry() const { return *entry_; }
  // Every plugin the file holds.
  const std::vector<PluginDescriptor>& plugins() const { return info_->plugins; }
  // The chosen plugin.
  const PluginDescriptor& descriptor() const { return info_->plugins[chosen_]; }
  PluginKind kind() const { return descriptor().kind; }
  const std::string& id() const { return descriptor().id; }
  const std::string& version() const { return descriptor().version; }
  std::string kind_name() const { return descriptor().kind_name(); }
  // FNV-1a 64 of the file's bytes as 16 hex digits: which build ran, for campaign records.
  const std::string& file_hash() const { return hash_; }
  // The factories, checked at load (struct_size covering create; count, get_descriptor and
  // create not NULL). Each throws PluginError when the chosen plugin is of another kind; pass
  // the factory and id() to create.
  const mra_domain_factory& domain_factory() const;
  const mra_scheduler_factory& scheduler_factory() const;
  const mra_planner_factory& planner_factory() const;

 private:
  // Loads and checks the library, choosing nothing.
  static Plugin open(const std::string& path);
  const void* factory_of(PluginKind kind) const;
  std::shared_ptr<LoadedLibrary> library_;
  const mra_plugin_entry* entry_ = nullptr;
  std::shared_ptr<const PluginInfo> info_;
  size_t chosen_ = 0;
  std::string path_, hash_;
};

// A domain instance from a plugin; a model of the search engine's domain concept.
class AbiDomain {
 public:
  // Creates the instance from `config` (the experiment's domain.config tree). Checks the
  // vtable and get_info. Throws PluginError (with the node the plugin named).
  AbiDomain(const Plugin& plugin, const ConfigTree& config, const HostServices& host);
  ~AbiDomain();
  AbiDomain(const AbiDomain&) = delete;
  AbiDomain& operator=(const AbiDomain&) = delete;

  // ---- The domain concept (hot path). Every value read back is checked; a bad one throws
  // PluginError naming the plugin, the call and the state.
  uint32_t state_words() const { return info_.state_words; }
  uint32_t max_successors() const { return info_.max_successors; }
  uint32_t heuristic_count() const { return info_.heuristic_count; }
  void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const;
  // `h` receives heuristic_count() values.
  void evaluate(const int32_t* state, double* h, uint32_t* space_mask, uint32_t* flags) const;
  // The current problem's dense-index box (mra.dense_index/1), state_words() values each; false
  // when the plugin offers none (or none for this problem). The engine checks every state it
  // numbers against the box, so a box too small ends a trial as an error.
  bool dense_box(int32_t* lower, uint32_t* extent) const;
  // The draft mra.lazy_edges/1-draft: whether expand left the current problem's edge checks to
  // edge_valid (false when the plugin does not offer it), and the check (throws PluginError).
  bool offers_lazy_edges() const { return lazy_edges_ != nullptr; }
  bool lazy_edges() const;
  bool edge_valid(const int32_t* from, const int32_t* to) const;

  // ---- Host-facing calls.
  uint32_t resolution_count() const { return info_.resolution_count; }
  std::vector<std::string> resolution_names() const;
  std::vector<std::string> heuristic_names() const;
  uint32_t load_problems(const ConfigTree& problems);
  struct Problem {
    std::vector<int32_t> start;
    std::string goal_text;
    double reference_cost = -1.0;
  };
  Problem problem(uint32_t index) const;
  void set_problem(uint32_t index);
  std::string state_to_text(const int32_t* state) const;
  const mra_render_png_extension* render_extension() const;
  void render_png(const mra_render_request& request) const;
  // The draft mra.trajectory_file/1-draft: whether the domain offers it, and the call (throws
  // PluginError with the plugin's message).
  bool can_write_trajectory_file() const;
  void write_trajectory_file(const mra_trajectory_request& request) const;
  // mra.post_process/1: whether the domain offers it, and the processed path of `path`
  // (path_count states) with its cost. Checks what comes back.
  bool can_post_process() const;
  struct Processed {
    std::vector<int32_t> states;
    uint32_t count = 0;
    double cost = -1.0;
  };
  Processed post_process(const std::vector<int32_t>& path, uint32_t path_count,
                         uint64_t seed) const;
  // The same for a continuous path (`points`: count * dimension values of the domain's
  // mra.continuous_space/1) through the extension's appended process_points. Checks the count
  // and the cost; the caller checks the path itself against the continuous space.
  bool can_process_points() const;
  struct ProcessedPoints {
    std::vector<double> points;
    uint32_t count = 0;
    double cost = -1.0;
  };
  ProcessedPoints process_points(const std::vector<double>& points, uint32_t dimension,
                                 uint64_t seed) const;
  // mra.trial_stats/1: the domain's named counters of the current problem; empty when it does
  // not offer them.
  std::vector<std::pair<std::string, double>> trial_stats() const;
  const mra_domain* raw() const { return domain_; }
  const Plugin& plugin() const { return plugin_; }
  // "domain 'grid2d' (/path/grid2d.so)": how messages name this plugin.
  std::string name() const;

 private:
  [[noreturn]] void fail(const char* call, mra_status status) const;
  // `tree`: the configuration the failed call was given, to check the node the plugin names.
  [[noreturn]] void fail(const std::string& call, mra_status status,
                         const mra_config_node* tree) const;
  [[noreturn]] void bad_value(const char* call, const int32_t* state,
                              const std::string& what) const;
  [[noreturn]] void bad_expand(const int32_t* state, uint32_t resolution,
                               const std::string& what) const;
  std::string last_error_text(const mra_config_node* tree, const mra_config_node** node) const;
  // The domain's mra.post_process/1, or null when it offers none or one too short for `process`.
  const mra_post_process_extension* post_process_extension() const;
  // What both post-processing calls return: 1..given states and a finite cost >= 0.
  void check_processed(const char* call, uint32_t returned, uint32_t given, double cost) const;
  std::string words_text(const int32_t* state) const;
  Plugin plugin_;
  mra_domain* domain_ = nullptr;
  mra_domain_info info_{};
  std::vector<std::string> resolution_names_, heuristic_names_;
  uint32_t space_mask_limit_ = 0;                           // the mask bits resolution_count allows
  uint32_t problem_count_ = 0;                              // of the last load_problems
  const mra_dense_index_extension* dense_index_ = nullptr;  // NULL: not offered
  const mra_lazy_edges_extension* lazy_edges_ = nullptr;    // NULL: not offered (or too short)
};

// A scheduler instance from a plugin, as the engine's Scheduler interface. choose's answer is
// checked by the engine (in range, non-empty queue).
class AbiScheduler : public search::Scheduler {
 public:
  // `source` names the instance in its log lines ("scheduler 'dts' of planner 'MRA*'"); "" is
  // the plugin's id.
  AbiScheduler(const Plugin& plugin, const ConfigTree& config, const HostServices& host,
               uint64_t seed, const std::string& source = "");
  ~AbiScheduler() override;
  AbiScheduler(const AbiScheduler&) = delete;
  AbiScheduler& operator=(const AbiScheduler&) = delete;

  void reset(const mra_search_info& search) override;
  uint32_t choose(const mra_queue_stats* stats, uint32_t queue_count) override;
  bool wants_feedback() const override { return scheduler_->feedback != nullptr; }
  void feedback(uint32_t queue, const mra_queue_stats* stats, uint32_t queue_count) override;
  const Plugin& plugin() const { return plugin_; }
  // "scheduler 'round_robin' (/path/round_robin.so)".
  std::string name() const;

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

// Reads the entry of the plugin file `path` and the descriptors its factories list in a child
// process (which calls init, as the life cycle asks, and exits without deinit), so that a
// constructor or init that aborts, a missing library or a non-ELF file costs nothing here.
// Bounded in time (the child is killed after `timeout_seconds`). An unchanged file is probed
// once per process; one whose probe crashed, exited or timed out is remembered for ten minutes
// across processes too (probe_cache.hpp: $MRA_PROBE_CACHE_DIR, "off" for none, else
// $XDG_CACHE_HOME or ~/.cache /mra/probes), keyed by the file's identity, size, times, the
// timeout and the environment. Call it before starting threads: the child runs dlopen after fork.
// Never throws.
PluginInfo probe_plugin(const std::string& path, double timeout_seconds = 10.0);

// What a probe asks while it waits for its child (nullptr: nothing): once `stop` returns true
// (an interrupt: Ctrl-C, SIGTERM) the child is killed at once and the file is reported as not
// probed ("probe interrupted"), remembered by no cache. Set it from the thread that probes.
void set_probe_stop(bool (*stop)());

// Every *.so file in `dirs`, probed (broken files included, with their problem), in directory
// order and then by name.
std::vector<PluginInfo> discover_plugins(const std::vector<std::string>& dirs);

// Splits an experiment's `plugin:` value "FILE#ID" into the file and the plugin id; a value
// without '#' has id "".
std::pair<std::string, std::string> split_plugin_reference(const std::string& value);

// Resolves an experiment's `plugin:` value to a plugin of `expected_kind`:
// - an id ("round_robin") is searched for, by id and kind, in every file of `dirs` (probed);
//   two files that offer it is an error naming both;
// - a value containing '/' or ending in ".so" is a file (relative to `base_dir`), which must
//   hold exactly one plugin of that kind;
// - "FILE#ID" is the plugin ID in FILE, for a file that holds several of that kind.
// Only the file chosen is loaded into this process, and only once a probe (probe_plugin) loaded
// it in a child without crashing, hanging or exiting.
Plugin find_plugin(const std::string& id_or_path, const std::string& base_dir,
                   const std::vector<std::string>& dirs, PluginKind expected_kind);

}  // namespace mra::loader
