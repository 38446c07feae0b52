// Turns a plain C++ domain class into the mra_domain C vtable (ABI 3.0). Header-only.
// sdk/plugin.hpp lists it in a library (mra::sdk::domain<T>) or as a library of one
// (MRA_SDK_DOMAIN_PLUGIN).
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
// plus the members of any extension it offers, each listed in its header under sdk/ext/:
// render_png, dense_index, continuous_space, grid_occupancy, projection, post_process (with
// trial_stats), and the drafts trajectory_file and lazy_edges. A class offers an extension exactly
// when it has those members.
//
// Every exception is caught here and becomes a status code plus the instance's last_error (with
// the configuration node an sdk::Error names): none crosses the ABI.
#pragma once

#include <mra/abi/domain.h>
#include <mra/sdk/config.hpp>
#include <mra/sdk/ext/continuous_space.hpp>
#include <mra/sdk/ext/dense_index.hpp>
#include <mra/sdk/ext/grid_occupancy.hpp>
#include <mra/sdk/ext/lazy_edges.hpp>
#include <mra/sdk/ext/post_process.hpp>
#include <mra/sdk/ext/projection.hpp>
#include <mra/sdk/ext/render_png.hpp>
#include <mra/sdk/ext/trajectory_file.hpp>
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
  } catch (const OutOfMemory& e) {
    record = ErrorRecord{e.what(), nullptr};
    return MRA_ERROR_OUT_OF_MEMORY;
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
    // A host of an older 3.x minor passes the struct it knows: the 3.0 prefix is required, any
    // field added later is written only when the host's struct_size covers it.
    constexpr size_t kInfoSize_3_0 = offsetof(mra_domain_info, heuristic_names) + sizeof(void*);
    if (!info || info->struct_size < kInfoSize_3_0)
      return refuse(in, "get_info: info is NULL or smaller than ABI 3.0's");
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
  // What the extension bindings of sdk/ext/ reach of an instance.
  struct Access {
    // Runs body(domain) with NULL arguments refused, exceptions turned into a status and
    // last_error.
    template <class Body>
    static mra_status call(const mra_domain* self, bool args_ok, const char* name, Body&& body) {
      Instance& in = self_of(self);
      if (!args_ok) return refuse(in, std::string(name) + ": NULL argument");
      return guarded(in.error, [&] { body(static_cast<const T&>(*in.domain)); });
    }
    static mra_status fail(const mra_domain* self, const char* message, mra_status status) {
      self_of(self).error = ErrorRecord{message, nullptr};
      return status;
    }
  };

  static const void* get_extension(const mra_domain*, const char* id) {
    if (!id) return nullptr;
    for (const void* table :
         {ext::DenseIndexBinding<T, Access>::find(id), ext::RenderPngBinding<T, Access>::find(id),
          ext::ContinuousSpaceBinding<T, Access>::find(id),
          ext::ProjectionBinding<T, Access>::find(id),
          ext::GridOccupancyBinding<T, Access>::find(id),
          ext::PostProcessBinding<T, Access>::find(id),
          ext::TrajectoryFileBinding<T, Access>::find(id),
          ext::LazyEdgesBinding<T, Access>::find(id)})
      if (table) return table;
    return nullptr;
  }
  static void last_error(const mra_domain* self, mra_error* error) {
    self_of(self).error.copy_to(error);
  }
  static void destroy(const mra_domain* self) { delete &self_of(self); }
};

}  // namespace mra::sdk
