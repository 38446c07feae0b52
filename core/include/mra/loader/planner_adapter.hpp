// The host side of planner plugins (abi/planner.h): the checked domain adapter a planner sees,
// the planner instance whose every answer is checked, and the scheduler service planners use to
// run scheduler plugins.
#pragma once

#include <mra/abi/ext/dense_index.h>
#include <mra/abi/planner.h>
#include <mra/loader/extensions.hpp>
#include <mra/loader/plugin_loader.hpp>

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mra::loader {

// The domain as a planner sees it: an mra_domain whose functions forward to `domain` (an
// AbiDomain, which checks every value the domain plugin returns) and report its failures
// through last_error. The problem calls are refused: the host owns the problems. Its extensions
// are tables whose functions forward through the checked readers of extensions.hpp; a domain
// that lacks one gets NULL, with last_error saying "domain 'id' does not provide <extension>".
class DomainAdapter {
 public:
  explicit DomainAdapter(const AbiDomain& domain);
  DomainAdapter(const DomainAdapter&) = delete;
  DomainAdapter& operator=(const DomainAdapter&) = delete;
  const mra_domain* raw() const { return &vtable_; }

 private:
  static DomainAdapter& self(const mra_domain* d) {
    return *static_cast<DomainAdapter*>(d->plugin_data);
  }
  template <class Body>
  static mra_status guarded(const mra_domain* d, Body&& body) noexcept;
  static mra_status get_info(const mra_domain* d, mra_domain_info* info);
  static mra_status load_problems(const mra_domain* d, const mra_config*, uint32_t*);
  static mra_status problem_get(const mra_domain* d, uint32_t, mra_problem*);
  static mra_status set_problem(const mra_domain* d, uint32_t);
  static mra_status expand(const mra_domain* d, const int32_t* state, uint32_t resolution,
                           mra_successor_batch* out);
  static mra_status evaluate(const mra_domain* d, const int32_t* states, uint32_t count,
                             double* heuristics, uint32_t* space_masks, uint32_t* flags);
  static mra_status state_to_text(const mra_domain* d, const int32_t* state,
                                  mra_message_buffer text);
  static const void* get_extension(const mra_domain* d, const char* id);
  static void last_error(const mra_domain* d, mra_error* error);
  static void destroy(const mra_domain*) {}
  static mra_status get_box(const mra_domain* d, int32_t* lower, uint32_t* extent);
  // The draft mra.lazy_edges/1-draft, forwarded when the domain offers it.
  static mra_status lazy_is_lazy(const mra_domain* d, uint32_t* lazy);
  static mra_status lazy_edge_valid(const mra_domain* d, const int32_t* from, const int32_t* to,
                                    uint32_t* valid);

  // mra.continuous_space/1 through ContinuousSpace.
  static mra_status cs_get_info(const mra_domain* d, mra_continuous_info* info);
  static mra_status cs_state_to_point(const mra_domain* d, const int32_t* state, double* point);
  static mra_status cs_point_valid(const mra_domain* d, const double* point, int32_t* valid);
  static mra_status cs_motion_valid(const mra_domain* d, const double* from, const double* to,
                                    int32_t* valid);
  static mra_status cs_motion_cost(const mra_domain* d, const double* from, const double* to,
                                   double* cost);
  static mra_status cs_get_goal(const mra_domain* d, mra_continuous_goal* goal);
  static mra_status cs_goal_distance(const mra_domain* d, const double* point, double* distance);
  static mra_status cs_sample_goal(const mra_domain* d, uint64_t draw, double* point);
  // mra.grid_occupancy/1 through GridOccupancy.
  static mra_status grid_get_info(const mra_domain* d, mra_grid_occupancy_info* info);
  static mra_status grid_read_row(const mra_domain* d, uint32_t y, uint32_t x0, uint32_t count,
                                  uint8_t* free_cells);
  static mra_status grid_state_to_cell(const mra_domain* d, const int32_t* state, uint32_t* x,
                                       uint32_t* y);
  // mra.projection/1 through Projection.
  static mra_status proj_get_info(const mra_domain* d, mra_projection_info* info);
  static mra_status proj_project(const mra_domain* d, const int32_t* state, int32_t* low);
  static mra_status proj_lift(const mra_domain* d, const int32_t* low, uint32_t capacity,
                              int32_t* states, uint32_t* count);
  static mra_status proj_expand_low(const mra_domain* d, const int32_t* low, uint32_t capacity,
                                    int32_t* states, double* costs, uint32_t* count);
  static mra_status proj_low_heuristic(const mra_domain* d, const int32_t* low, double* h);
  static mra_status proj_low_distance(const mra_domain* d, const int32_t* a, const int32_t* b,
                                      double* distance);
  static mra_status proj_goal_projection(const mra_domain* d, int32_t* low);

  // One extension the adapter offers: the checked reader, found on first use, or why the
  // domain's extension is unusable (then every call fails with that).
  template <class Reader>
  struct Offered {
    bool looked = false;
    std::unique_ptr<Reader> reader;
    std::string broken;
  };
  // The reader of `offered`, found on first use; null when the domain lacks the extension.
  template <class Reader>
  static bool look_up(Offered<Reader>& offered, const AbiDomain& domain);
  template <class Reader>
  static const Reader& reader_of(const Offered<Reader>& offered);

  const AbiDomain& domain_;
  mra_domain vtable_{};
  mra_dense_index_extension dense_index_{};
  mra_lazy_edges_extension lazy_edges_{};
  Offered<ContinuousSpace> space_;
  Offered<GridOccupancy> grid_;
  Offered<Projection> projection_;
  mra_continuous_space_extension space_table_{};
  mra_grid_occupancy_extension grid_table_{};
  mra_projection_extension projection_table_{};
  // For a caller whose capacity is below the domain's maxima: the full answer, then a prefix.
  std::vector<int32_t> lifted_, lift_check_, low_states_;
  std::vector<double> low_costs_;
  std::vector<std::string> resolution_names_, heuristic_names_;
  std::vector<const char*> resolution_pointers_, heuristic_pointers_;
  std::string error_;
};

// What one solve of a planner plugin returned, every part checked.
struct PlannerRun {
  uint32_t outcome = 0;  // MRA_SOLVE_*
  double cost = -1.0;
  std::vector<int32_t> path;   // MRA_PATH_STATES: path_count * state_words
  std::vector<double> points;  // MRA_PATH_POINTS: path_count * dimension
  uint32_t path_count = 0;
  uint64_t total_expansions = 0;
  std::vector<uint64_t> expansions;  // per queue, empty when the planner counts only a total
  std::vector<std::string> queue_names;
  uint64_t generated = 0, memory_bytes = 0;
  uint32_t iterations = 1;
  double setup_seconds = 0, search_seconds = 0, post_seconds = 0;
  std::vector<std::pair<std::string, double>> stats;
  struct Solution {
    double seconds = 0, cost = 0;
    // The planner's suboptimality bound (add_solution_bounded, ABI 3.1); NaN when it gave none.
    double bound = std::numeric_limits<double>::quiet_NaN();
    uint64_t expansions = 0;
  };
  std::vector<Solution> solutions;  // improving solutions, in order
  std::vector<int32_t> expanded_states;
  std::vector<uint32_t> expanded_queues;
};

// A planner instance from a plugin. Checks the vtable, get_info and everything a solve writes.
class AbiPlanner {
 public:
  // `label` names the planner in messages and log lines ("planner 'MRA*'"); `host` is the
  // services whose per-instance host the planner gets. `domain` must outlive the planner.
  AbiPlanner(const Plugin& plugin, const ConfigTree& config, const AbiDomain& domain,
             const HostServices& host, const std::string& label);
  ~AbiPlanner();
  AbiPlanner(const AbiPlanner&) = delete;
  AbiPlanner& operator=(const AbiPlanner&) = delete;

  const mra_planner_info& info() const { return info_; }
  // `dimension`: the point dimension of the domain's continuous space, for MRA_PATH_POINTS
  // planners (0 when the domain has none). Throws PluginError when the solve failed or wrote
  // something wrong; PluginOutOfMemory when it ran out of memory.
  PlannerRun solve(const int32_t* start, double time_limit_seconds, uint64_t max_expansions,
                   bool record_expansions, uint32_t dimension);
  const Plugin& plugin() const { return plugin_; }
  // "planner 'MRA*' (mra in /path/engine.so)".
  std::string name() const;

 private:
  [[noreturn]] void fail(const char* call, mra_status status) const;
  Plugin plugin_;
  std::string label_;
  DomainAdapter adapter_;
  const AbiDomain& domain_;
  mra_planner* planner_ = nullptr;
  mra_planner_info info_{};
};

// MRA_HOST_EXTENSION_SCHEDULERS: finds scheduler plugins as the experiment's own are found and
// hands planners checked mra_scheduler adapters over AbiScheduler. Registered with `host` for
// as long as it lives.
class SchedulerService {
 public:
  SchedulerService(HostServices& host, std::vector<std::string> plugin_dirs);
  ~SchedulerService();
  SchedulerService(const SchedulerService&) = delete;
  SchedulerService& operator=(const SchedulerService&) = delete;
  // Every scheduler plugin handed out so far, by who asked ("scheduler of planner 'MRA*'").
  std::vector<std::pair<std::string, const Plugin*>> plugins() const;

 private:
  struct Adapter;
  static mra_status create(const mra_host* host, const char* plugin, const mra_config* config,
                           uint64_t seed, mra_scheduler** out, mra_error* error) noexcept;
  HostServices& host_;
  std::vector<std::string> dirs_;
  mra_host_schedulers table_{};
  std::map<std::pair<std::string, std::string>, Plugin> found_;  // (plugin, base_dir) -> file
  std::vector<std::pair<std::string, const Plugin*>> used_;
};

}  // namespace mra::loader
