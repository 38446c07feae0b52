// Turns a plain C++ domain class into the mra_domain C vtable (ABI 2.0). Header-only.
//
// A domain class T provides (the same members the search engine's domain concept asks for,
// see core/include/mra/search/domain_concept.hpp, plus the host-facing ones):
//
//   T(const mra::sdk::Config& config, const mra::sdk::Host& host);  // or T(const Config&)
//   uint32_t state_words() const;
//   uint32_t max_successors() const;
//   const std::vector<std::string>& resolution_names() const;  // index 0 is the finest
//   void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const;
//   void evaluate(const int32_t* state, double* h, uint32_t* space_mask, uint32_t* flags) const;
//       // h has heuristic_count() entries
//   std::vector<mra::sdk::Problem> load_problems(const mra::sdk::Config& problems);
//   void set_problem(const mra::sdk::Problem& problem);  // throws on a bad problem
//   std::string state_to_text(const int32_t* state) const;
// and optionally
//   const std::vector<std::string>& heuristic_names() const;  // default: one, "h"; [0] admissible
//   void render_png(const mra_render_request& request) const;  // offers MRA_EXTENSION_RENDER_PNG
//   bool dense_box(int32_t* lower, uint32_t* extent) const;  // offers MRA_EXTENSION_DENSE_INDEX
// and, to offer MRA_EXTENSION_CONTINUOUS_SPACE (see ContinuousSpace below), all of
//   const mra::sdk::ContinuousSpace& continuous_space() const;
//   void state_to_point(const int32_t* state, double* point) const;
//   bool point_valid(const double* point) const;
//   bool motion_valid(const double* from, const double* to) const;
//   double motion_cost(const double* from, const double* to) const;
//   mra::sdk::ContinuousGoal continuous_goal() const;
//   double goal_distance(const double* point) const;
//   bool sample_goal(uint64_t draw, double* point) const;  // false: this draw gave none
// and, to offer MRA_EXTENSION_GRID_OCCUPANCY, all of
//   uint32_t occupancy_width() const;
//   uint32_t occupancy_height() const;
//   void read_occupancy_row(uint32_t y, uint32_t x0, uint32_t count, uint8_t* free) const;
//   void state_to_cell(const int32_t* state, uint32_t* x, uint32_t* y) const;
// (the binding checks read_row's range before calling), and, to offer MRA_EXTENSION_PROJECTION,
//   mra::sdk::ProjectionInfo projection_info() const;
//   void project(const int32_t* state, int32_t* low) const;
//   uint32_t lift(const int32_t* low, uint32_t capacity, int32_t* states) const;  // the count
//   uint32_t expand_low(const int32_t* low, uint32_t capacity, int32_t* states,
//                       double* costs) const;                                   // the count
//   double low_heuristic(const int32_t* low) const;
//   double low_distance(const int32_t* a, const int32_t* b) const;
//   void goal_projection(int32_t* low) const;
// and, for a processed path and per-trial counters,
//   void post_process(mra_post_process_request& request) const;  // MRA_EXTENSION_POST_PROCESS
//   void post_process_points(mra_post_process_points_request& request) const;  // with it: the
//       // same for continuous paths (the extension's process_points)
//   static const std::vector<const char*>& trial_stat_names();   // with the next one, offers
//   void trial_stats(double* values) const;                       // MRA_EXTENSION_TRIAL_STATS
//
// Every exception is caught here and becomes a status code plus the instance's last_error (with
// the configuration node an sdk::Error names): none crosses the ABI.
#pragma once

#include <mra/abi/domain.h>
#include <mra/abi/ext/continuous_space.h>
#include <mra/abi/ext/dense_index.h>
#include <mra/abi/ext/grid_occupancy.h>
#include <mra/abi/ext/post_process.h>
#include <mra/abi/ext/projection.h>
#include <mra/abi/ext/render_png.h>
#include <mra/sdk/config.hpp>
#include <mra/sdk/host.hpp>

#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

namespace mra::sdk {

// One problem as the SDK keeps it for a domain.
struct Problem {
  uint32_t index = 0;          // its position in the list, set by the SDK
  std::vector<int32_t> start;  // state words
  // The goal as state words when the goal is one state; empty when the domain's goal is
  // something else (a region, a pose with a tolerance) that it keeps itself, by index.
  std::vector<int32_t> goal;
  std::string goal_text;         // for records; "" means state_to_text(goal)
  double reference_cost = -1.0;  // negative: unknown
};

// A domain's continuous space (mra.continuous_space/1): per dimension its bounds and whether it
// wraps, and how motion_valid checks a segment (0: exactly).
struct ContinuousSpace {
  std::vector<double> lower, upper;
  std::vector<uint8_t> wraps;
  double motion_resolution = 0.0;
};

// The current problem's goal in that space.
struct ContinuousGoal {
  uint32_t kind = MRA_CONTINUOUS_GOAL_STATE;
  std::vector<double> point;  // the goal (STATE) or one point of the region (REGION)
  double tolerance = 0.0;     // REGION: goal_distance(q) <= tolerance
};

// The sizes of a domain's projection (mra.projection/1).
struct ProjectionInfo {
  uint32_t low_words = 1, max_low_successors = 0, max_lifted = 0;
};

// Thrown by SuccessorSink when the host's batch is full; the adapter reports
// MRA_ERROR_BUFFER_TOO_SMALL instead of writing past the buffer.
struct BatchFull : Error {
  BatchFull()
      : Error("successor batch is full: max_successors is too small", nullptr,
              MRA_ERROR_BUFFER_TOO_SMALL) {}
};

// Appends successors to a host batch. Inline and branch-light: it runs once per successor.
class SuccessorSink {
 public:
  SuccessorSink(mra_successor_batch& batch, uint32_t state_words)
      : batch_(batch), words_(state_words) {}
  // `h` holds batch.heuristic_count values.
  void push(const int32_t* state, double cost, const double* h, uint32_t space_mask,
            uint32_t flags) {
    const uint32_t i = batch_.count;
    if (i >= batch_.capacity) throw BatchFull();
    std::memcpy(batch_.states + static_cast<size_t>(i) * words_, state, words_ * sizeof(int32_t));
    batch_.costs[i] = cost;
    const uint32_t hc = batch_.heuristic_count;
    for (uint32_t k = 0; k < hc; ++k) batch_.heuristics[static_cast<size_t>(i) * hc + k] = h[k];
    batch_.space_masks[i] = space_mask;
    batch_.flags[i] = flags;
    batch_.count = i + 1;
  }
  // For a domain with one heuristic.
  void push(const int32_t* state, double cost, double h, uint32_t space_mask, uint32_t flags) {
    push(state, cost, &h, space_mask, flags);
  }

 private:
  mra_successor_batch& batch_;
  uint32_t words_;
};

inline void write_message(mra_message_buffer buffer, const std::string& text) {
  if (!buffer.data || buffer.capacity == 0) return;
  size_t n = text.size() < buffer.capacity - 1 ? text.size() : buffer.capacity - 1;
  std::memcpy(buffer.data, text.data(), n);
  buffer.data[n] = '\0';
}

// The last error of an instance (or of a create call), as the ABI reports it.
struct ErrorRecord {
  std::string message;
  const mra_config_node* node = nullptr;
  void copy_to(mra_error* error) const {
    if (!error) return;
    write_message(error->message, message);
    if (error->struct_size >= offsetof(mra_error, node) + sizeof(error->node)) error->node = node;
  }
};

// Runs `body`, mapping exceptions to status codes and `record`.
template <class Body>
mra_status guarded(ErrorRecord& record, Body&& body) noexcept {
  try {
    body();
    return MRA_OK;
  } catch (const Error& e) {
    record = ErrorRecord{e.what(), e.node()};
    return e.status();
  } catch (const std::bad_alloc&) {
    record = ErrorRecord{"out of memory", nullptr};
    return MRA_ERROR_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    record = ErrorRecord{e.what(), nullptr};
    return MRA_ERROR_INTERNAL;
  } catch (...) {
    record = ErrorRecord{"unknown exception", nullptr};
    return MRA_ERROR_INTERNAL;
  }
}

template <class T, class = void>
struct has_render_png : std::false_type {};
template <class T>
struct has_render_png<T, std::void_t<decltype(std::declval<const T&>().render_png(
                             std::declval<const mra_render_request&>()))>> : std::true_type {};

template <class T, class = void>
struct has_dense_box : std::false_type {};
template <class T>
struct has_dense_box<T, std::void_t<decltype(std::declval<const T&>().dense_box(
                            std::declval<int32_t*>(), std::declval<uint32_t*>()))>>
    : std::true_type {};

template <class T, class = void>
struct has_continuous_space : std::false_type {};
template <class T>
struct has_continuous_space<T, std::void_t<decltype(std::declval<const T&>().continuous_space())>>
    : std::true_type {};

template <class T, class = void>
struct has_grid_occupancy : std::false_type {};
template <class T>
struct has_grid_occupancy<T, std::void_t<decltype(std::declval<const T&>().occupancy_width())>>
    : std::true_type {};

template <class T, class = void>
struct has_post_process : std::false_type {};
template <class T>
struct has_post_process<T, std::void_t<decltype(std::declval<const T&>().post_process(
                               std::declval<mra_post_process_request&>()))>> : std::true_type {};

template <class T, class = void>
struct has_post_process_points : std::false_type {};
template <class T>
struct has_post_process_points<T, std::void_t<decltype(std::declval<const T&>().post_process_points(
                                      std::declval<mra_post_process_points_request&>()))>>
    : std::true_type {};

template <class T, class = void>
struct has_trial_stats : std::false_type {};
template <class T>
struct has_trial_stats<
    T, std::void_t<decltype(std::declval<const T&>().trial_stats(std::declval<double*>())),
                   decltype(T::trial_stat_names())>> : std::true_type {};

template <class T, class = void>
struct has_projection : std::false_type {};
template <class T>
struct has_projection<T, std::void_t<decltype(std::declval<const T&>().projection_info())>>
    : std::true_type {};

template <class T, class = void>
struct has_heuristic_names : std::false_type {};
template <class T>
struct has_heuristic_names<T, std::void_t<decltype(std::declval<const T&>().heuristic_names())>>
    : std::true_type {};

// Builds T from (config, host) when it takes both, else from config alone.
template <class T>
T* make_with_host(const Config& config, const Host& host) {
  if constexpr (std::is_constructible<T, const Config&, const Host&>::value)
    return new T(config, host);
  else
    return new T(config);
}

template <class T>
class DomainBinding {
 public:
  static mra_status create(const mra_host* host, const mra_config* config, mra_domain** out,
                           mra_error* error) {
    if (out) *out = nullptr;
    ErrorRecord record;
    if (!config || !config->root || !out) {
      record.message = "create: config and out must not be NULL";
      record.copy_to(error);
      return MRA_ERROR_INVALID_ARGUMENT;
    }
    mra_status status = guarded(record, [&] {
      auto instance = std::make_unique<Instance>(Config(*config), Host(host));
      *out = &instance.release()->vtable;
    });
    if (status != MRA_OK) record.copy_to(error);
    return status;
  }

  static const mra_domain_factory* factory() {
    static const mra_domain_factory f = {sizeof(mra_domain_factory), &create};
    return &f;
  }

 private:
  struct Instance {
    Instance(const Config& config, const Host& host_in)
        : host(host_in), domain(make_with_host<T>(config, host_in)) {
      for (const std::string& name : domain->resolution_names()) names.push_back(name.c_str());
      if constexpr (has_heuristic_names<T>::value) {
        for (const std::string& name : domain->heuristic_names())
          heuristic_names.push_back(name.c_str());
      } else {
        heuristic_names.push_back("h");
      }
      vtable = mra_domain{sizeof(mra_domain), this,           &get_info,   &load_problems,
                          &problem_get,       &set_problem,   &expand,     &evaluate,
                          &state_to_text,     &get_extension, &last_error, &destroy};
    }
    mra_domain vtable{};
    Host host;
    std::unique_ptr<T> domain;
    std::vector<const char*> names, heuristic_names;
    std::vector<Problem> problems;
    ErrorRecord error;
  };

  static Instance& self_of(const mra_domain* self) {
    return *static_cast<Instance*>(self->plugin_data);
  }
  static mra_status refuse(Instance& in, const std::string& message) {
    in.error = ErrorRecord{message, nullptr};
    return MRA_ERROR_INVALID_ARGUMENT;
  }

  static mra_status get_info(const mra_domain* self, mra_domain_info* info) {
    Instance& in = self_of(self);
    // A host of an older 2.x minor passes the struct it knows: the 2.0 prefix is required, any
    // field added later is written only when the host's struct_size covers it.
    constexpr size_t kInfoSize_2_0 = offsetof(mra_domain_info, heuristic_names) + sizeof(void*);
    if (!info || info->struct_size < kInfoSize_2_0)
      return refuse(in, "get_info: info is NULL or smaller than ABI 2.0's");
    return guarded(in.error, [&] {
      info->state_words = in.domain->state_words();
      info->resolution_count = static_cast<uint32_t>(in.names.size());
      info->max_successors = in.domain->max_successors();
      info->resolution_names = in.names.data();
      info->heuristic_count = static_cast<uint32_t>(in.heuristic_names.size());
      info->heuristic_names = in.heuristic_names.data();
    });
  }
  static mra_status load_problems(const mra_domain* self, const mra_config* config,
                                  uint32_t* count) {
    Instance& in = self_of(self);
    if (!config || !config->root || !count)
      return refuse(in, "load_problems: config and count must not be NULL");
    return guarded(in.error, [&] {
      std::vector<Problem> loaded = in.domain->load_problems(Config(*config));
      for (size_t i = 0; i < loaded.size(); ++i) loaded[i].index = static_cast<uint32_t>(i);
      in.problems = std::move(loaded);
      *count = static_cast<uint32_t>(in.problems.size());
    });
  }
  static mra_status problem_get(const mra_domain* self, uint32_t index, mra_problem* problem) {
    Instance& in = self_of(self);
    if (!problem || !problem->start || index >= in.problems.size())
      return refuse(in, "problem_get: no problem " + std::to_string(index));
    return guarded(in.error, [&] {
      const Problem& p = in.problems[index];
      std::memcpy(problem->start, p.start.data(), in.domain->state_words() * sizeof(int32_t));
      problem->reference_cost = p.reference_cost;
      write_message(problem->goal_text, !p.goal_text.empty() ? p.goal_text
                                        : p.goal.empty()     ? std::string("?")
                                                         : in.domain->state_to_text(p.goal.data()));
    });
  }
  static mra_status set_problem(const mra_domain* self, uint32_t index) {
    Instance& in = self_of(self);
    if (index >= in.problems.size())
      return refuse(in, "set_problem: no problem " + std::to_string(index));
    return guarded(in.error, [&] { in.domain->set_problem(in.problems[index]); });
  }
  static mra_status expand(const mra_domain* self, const int32_t* state, uint32_t resolution,
                           mra_successor_batch* out) {
    Instance& in = self_of(self);
    if (!out || !state || resolution >= in.names.size())
      return refuse(in, "expand: NULL argument or resolution out of range");
    return guarded(in.error, [&] { in.domain->expand(state, resolution, *out); });
  }
  static mra_status evaluate(const mra_domain* self, const int32_t* states, uint32_t count,
                             double* h, uint32_t* masks, uint32_t* flags) {
    Instance& in = self_of(self);
    if (count > 0 && (!states || !h || !masks || !flags))
      return refuse(in, "evaluate: NULL argument");
    return guarded(in.error, [&] {
      const uint32_t words = in.domain->state_words();
      const size_t hc = in.heuristic_names.size();
      for (uint32_t i = 0; i < count; ++i)
        in.domain->evaluate(states + static_cast<size_t>(i) * words, h + i * hc, masks + i,
                            flags + i);
    });
  }
  static mra_status state_to_text(const mra_domain* self, const int32_t* state,
                                  mra_message_buffer text) {
    Instance& in = self_of(self);
    if (!state) return refuse(in, "state_to_text: state is NULL");
    return guarded(in.error, [&] { write_message(text, in.domain->state_to_text(state)); });
  }
  static mra_status render(const mra_domain* self, const mra_render_request* request) {
    Instance& in = self_of(self);
    if (!request) return refuse(in, "render: request is NULL");
    return guarded(in.error, [&] {
      if constexpr (has_render_png<T>::value) in.domain->render_png(*request);
    });
  }
  static mra_status get_box(const mra_domain* self, int32_t* lower, uint32_t* extent) {
    Instance& in = self_of(self);
    if (!lower || !extent) return refuse(in, "get_box: NULL argument");
    mra_status status = MRA_OK;
    const mra_status guard = guarded(in.error, [&] {
      if constexpr (has_dense_box<T>::value)
        if (!in.domain->dense_box(lower, extent)) status = MRA_ERROR_UNSUPPORTED;
    });
    if (guard == MRA_OK && status != MRA_OK)
      in.error = ErrorRecord{"get_box: no dense-index box for this problem", nullptr};
    return guard != MRA_OK ? guard : status;
  }
  // The thunks of the extensions (mra.continuous_space/1, mra.grid_occupancy/1,
  // mra.projection/1): NULL arguments refused, exceptions turned into a status and last_error.
  template <class Body>
  static mra_status extension_call(const mra_domain* self, bool args_ok, const char* call,
                                   Body&& body) {
    Instance& in = self_of(self);
    if (!args_ok) return refuse(in, std::string(call) + ": NULL argument");
    return guarded(in.error, [&] { body(*in.domain); });
  }
  static mra_status cs_get_info(const mra_domain* self, mra_continuous_info* info) {
    constexpr size_t kSize = offsetof(mra_continuous_info, motion_resolution) + sizeof(double);
    return extension_call(self, info && info->struct_size >= kSize, "get_info", [&](const T& d) {
      const ContinuousSpace& space = d.continuous_space();
      // The host reads `dimension` values of each array: they must all hold that many.
      if (space.lower.empty() || space.upper.size() != space.lower.size() ||
          space.wraps.size() != space.lower.size())
        throw Error("get_info: continuous_space() has " + std::to_string(space.lower.size()) +
                        " lower, " + std::to_string(space.upper.size()) + " upper and " +
                        std::to_string(space.wraps.size()) +
                        " wraps values; they must be equal and >= 1",
                    nullptr, MRA_ERROR_INTERNAL);
      info->dimension = static_cast<uint32_t>(space.lower.size());
      info->lower = space.lower.data();
      info->upper = space.upper.data();
      info->wraps = space.wraps.data();
      info->motion_resolution = space.motion_resolution;
    });
  }
  static mra_status cs_state_to_point(const mra_domain* self, const int32_t* state, double* p) {
    return extension_call(self, state && p, "state_to_point",
                          [&](const T& d) { d.state_to_point(state, p); });
  }
  static mra_status cs_point_valid(const mra_domain* self, const double* p, int32_t* valid) {
    return extension_call(self, p && valid, "point_valid",
                          [&](const T& d) { *valid = d.point_valid(p) ? 1 : 0; });
  }
  static mra_status cs_motion_valid(const mra_domain* self, const double* a, const double* b,
                                    int32_t* valid) {
    return extension_call(self, a && b && valid, "motion_valid",
                          [&](const T& d) { *valid = d.motion_valid(a, b) ? 1 : 0; });
  }
  static mra_status cs_motion_cost(const mra_domain* self, const double* a, const double* b,
                                   double* cost) {
    return extension_call(self, a && b && cost, "motion_cost",
                          [&](const T& d) { *cost = d.motion_cost(a, b); });
  }
  static mra_status cs_get_goal(const mra_domain* self, mra_continuous_goal* goal) {
    constexpr size_t kSize = offsetof(mra_continuous_goal, tolerance) + sizeof(double);
    return extension_call(
        self, goal && goal->struct_size >= kSize && goal->point, "get_goal", [&](const T& d) {
          const ContinuousGoal g = d.continuous_goal();
          // goal->point holds the space's dimension values, no more.
          const size_t dimension = d.continuous_space().lower.size();
          if (g.point.size() != dimension)
            throw Error("get_goal: continuous_goal() has a point of " +
                            std::to_string(g.point.size()) + " values in a " +
                            std::to_string(dimension) + "-dimensional space",
                        nullptr, MRA_ERROR_INTERNAL);
          goal->kind = g.kind;
          std::memcpy(goal->point, g.point.data(), g.point.size() * sizeof(double));
          goal->tolerance = g.tolerance;
        });
  }
  static mra_status cs_goal_distance(const mra_domain* self, const double* p, double* distance) {
    return extension_call(self, p && distance, "goal_distance",
                          [&](const T& d) { *distance = d.goal_distance(p); });
  }
  static mra_status cs_sample_goal(const mra_domain* self, uint64_t draw, double* p) {
    bool found = true;
    const mra_status status = extension_call(self, p != nullptr, "sample_goal",
                                             [&](const T& d) { found = d.sample_goal(draw, p); });
    if (status != MRA_OK || found) return status;
    self_of(self).error = ErrorRecord{"sample_goal: no goal point from this draw", nullptr};
    return MRA_ERROR_NOT_FOUND;
  }

  // ---- mra.grid_occupancy/1 ----
  static mra_status go_get_info(const mra_domain* self, mra_grid_occupancy_info* info) {
    constexpr size_t kSize = offsetof(mra_grid_occupancy_info, height) + sizeof(uint32_t);
    return extension_call(self, info && info->struct_size >= kSize, "get_info", [&](const T& d) {
      info->width = d.occupancy_width();
      info->height = d.occupancy_height();
    });
  }
  static mra_status go_read_row(const mra_domain* self, uint32_t y, uint32_t x0, uint32_t count,
                                uint8_t* free_cells) {
    return extension_call(self, free_cells || count == 0, "read_row", [&](const T& d) {
      if (y >= d.occupancy_height() || x0 > d.occupancy_width() || count > d.occupancy_width() - x0)
        throw Error("read_row: cells " + std::to_string(x0) + ".." + std::to_string(x0 + count) +
                        " of row " + std::to_string(y) + " leave the " +
                        std::to_string(d.occupancy_width()) + "x" +
                        std::to_string(d.occupancy_height()) + " grid",
                    nullptr, MRA_ERROR_INVALID_ARGUMENT);
      d.read_occupancy_row(y, x0, count, free_cells);
    });
  }
  static mra_status go_state_to_cell(const mra_domain* self, const int32_t* state, uint32_t* x,
                                     uint32_t* y) {
    return extension_call(self, state && x && y, "state_to_cell",
                          [&](const T& d) { d.state_to_cell(state, x, y); });
  }

  static mra_status post_process(const mra_domain* self, mra_post_process_request* request) {
    Instance& in = self_of(self);
    if (!request || !request->path_states || !request->processed_states || request->path_count == 0)
      return refuse(in, "post_process: NULL argument or empty path");
    return guarded(in.error, [&] {
      if constexpr (has_post_process<T>::value) in.domain->post_process(*request);
    });
  }
  static mra_status post_process_points(const mra_domain* self,
                                        mra_post_process_points_request* request) {
    Instance& in = self_of(self);
    if (!request || !request->path_points || !request->processed_points || request->path_count == 0)
      return refuse(in, "post_process_points: NULL argument or empty path");
    return guarded(in.error, [&] {
      if constexpr (has_post_process_points<T>::value) in.domain->post_process_points(*request);
    });
  }
  static mra_status trial_stats(const mra_domain* self, double* values) {
    Instance& in = self_of(self);
    if (!values) return refuse(in, "trial_stats: values is NULL");
    return guarded(in.error, [&] {
      if constexpr (has_trial_stats<T>::value) in.domain->trial_stats(values);
    });
  }
  // ---- mra.projection/1 ----
  static mra_status pr_get_info(const mra_domain* self, mra_projection_info* info) {
    constexpr size_t kSize = offsetof(mra_projection_info, max_lifted) + sizeof(uint32_t);
    return extension_call(self, info && info->struct_size >= kSize, "get_info", [&](const T& d) {
      const ProjectionInfo p = d.projection_info();
      info->low_words = p.low_words;
      info->max_low_successors = p.max_low_successors;
      info->max_lifted = p.max_lifted;
    });
  }
  static mra_status pr_project(const mra_domain* self, const int32_t* state, int32_t* low) {
    return extension_call(self, state && low, "project",
                          [&](const T& d) { d.project(state, low); });
  }
  static mra_status pr_lift(const mra_domain* self, const int32_t* low, uint32_t capacity,
                            int32_t* states, uint32_t* count) {
    return extension_call(self, low && states && count, "lift",
                          [&](const T& d) { *count = d.lift(low, capacity, states); });
  }
  static mra_status pr_expand_low(const mra_domain* self, const int32_t* low, uint32_t capacity,
                                  int32_t* states, double* costs, uint32_t* count) {
    return extension_call(self, low && states && costs && count, "expand_low",
                          [&](const T& d) { *count = d.expand_low(low, capacity, states, costs); });
  }
  static mra_status pr_low_heuristic(const mra_domain* self, const int32_t* low, double* h) {
    return extension_call(self, low && h, "low_heuristic",
                          [&](const T& d) { *h = d.low_heuristic(low); });
  }
  static mra_status pr_low_distance(const mra_domain* self, const int32_t* a, const int32_t* b,
                                    double* distance) {
    return extension_call(self, a && b && distance, "low_distance",
                          [&](const T& d) { *distance = d.low_distance(a, b); });
  }
  static mra_status pr_goal_projection(const mra_domain* self, int32_t* low) {
    return extension_call(self, low != nullptr, "goal_projection",
                          [&](const T& d) { d.goal_projection(low); });
  }

  static const void* get_extension(const mra_domain*, const char* id) {
    if constexpr (has_dense_box<T>::value) {
      static const mra_dense_index_extension ext = {sizeof(mra_dense_index_extension), &get_box};
      if (id && std::strcmp(id, MRA_EXTENSION_DENSE_INDEX) == 0) return &ext;
    }
    if constexpr (has_render_png<T>::value) {
      static const mra_render_png_extension ext = {sizeof(mra_render_png_extension), &render};
      if (id && std::strcmp(id, MRA_EXTENSION_RENDER_PNG) == 0) return &ext;
    }
    if constexpr (has_continuous_space<T>::value) {
      static const mra_continuous_space_extension ext = {sizeof(mra_continuous_space_extension),
                                                         &cs_get_info,
                                                         &cs_state_to_point,
                                                         &cs_point_valid,
                                                         &cs_motion_valid,
                                                         &cs_motion_cost,
                                                         &cs_get_goal,
                                                         &cs_goal_distance,
                                                         &cs_sample_goal};
      if (id && std::strcmp(id, MRA_EXTENSION_CONTINUOUS_SPACE) == 0) return &ext;
    }
    if constexpr (has_projection<T>::value) {
      static const mra_projection_extension ext = {sizeof(mra_projection_extension),
                                                   &pr_get_info,
                                                   &pr_project,
                                                   &pr_lift,
                                                   &pr_expand_low,
                                                   &pr_low_heuristic,
                                                   &pr_low_distance,
                                                   &pr_goal_projection};
      if (id && std::strcmp(id, MRA_EXTENSION_PROJECTION) == 0) return &ext;
    }
    if constexpr (has_grid_occupancy<T>::value) {
      static const mra_grid_occupancy_extension ext = {
          sizeof(mra_grid_occupancy_extension), &go_get_info, &go_read_row, &go_state_to_cell};
      if (id && std::strcmp(id, MRA_EXTENSION_GRID_OCCUPANCY) == 0) return &ext;
    }
    if constexpr (has_post_process<T>::value) {
      static const mra_post_process_extension ext = {
          sizeof(mra_post_process_extension), &post_process,
          has_post_process_points<T>::value ? &post_process_points : nullptr};
      if (id && std::strcmp(id, MRA_EXTENSION_POST_PROCESS) == 0) return &ext;
    }
    if constexpr (has_trial_stats<T>::value) {
      static const mra_trial_stats_extension ext = {
          sizeof(mra_trial_stats_extension), static_cast<uint32_t>(T::trial_stat_names().size()),
          T::trial_stat_names().data(), &trial_stats};
      if (id && std::strcmp(id, MRA_EXTENSION_TRIAL_STATS) == 0) return &ext;
    }
    (void)id;
    return nullptr;
  }
  static void last_error(const mra_domain* self, mra_error* error) {
    self_of(self).error.copy_to(error);
  }
  static void destroy(const mra_domain* self) { delete &self_of(self); }
};

}  // namespace mra::sdk
