// Turns a plain C++ domain class into the mra_domain C vtable. Header-only.
//
// A domain class T provides (the same members the search engine's domain concept asks for,
// see core/include/mra/search/domain_concept.hpp, plus the host-facing ones):
//
//   explicit T(const mra::sdk::Config& config);             // throws mra::sdk::Error
//   uint32_t state_words() const;
//   uint32_t max_successors() const;
//   const std::vector<std::string>& resolution_names() const;  // index 0 is the finest
//   void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const;
//   void evaluate(const int32_t* state, double* h, uint32_t* space_mask, uint32_t* flags) const;
//   void set_problem(const int32_t* start, const int32_t* goal);  // throws on a bad problem
//   std::vector<mra::sdk::Problem> load_problems(const mra::sdk::Config& problems);
//   std::string state_to_text(const int32_t* state) const;
// and optionally
//   void render_png(const mra_render_request& request) const;  // offers MRA_EXTENSION_RENDER_PNG
//
// Every exception is caught here and becomes a status code plus a message: none crosses the ABI.
#pragma once

#include <mra/abi/domain.h>
#include <mra/sdk/config.hpp>

#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

namespace mra::sdk {

struct Problem {
  std::vector<int32_t> start;
  std::vector<int32_t> goal;
  double reference_cost = -1.0;  // negative: unknown
};

// Thrown by SuccessorSink when the host's batch is full; the adapter reports
// MRA_ERROR_BUFFER_TOO_SMALL instead of writing past the buffer.
struct BatchFull : Error {
  BatchFull() : Error("successor batch is full: max_successors is too small") {}
};

// Appends successors to a host batch. Inline and branch-light: it runs once per successor.
class SuccessorSink {
 public:
  SuccessorSink(mra_successor_batch& batch, uint32_t state_words)
      : batch_(batch), words_(state_words) {}
  void push(const int32_t* state, double cost, double h, uint32_t space_mask, uint32_t flags) {
    uint32_t i = batch_.count;
    if (i >= batch_.capacity) throw BatchFull();
    std::memcpy(batch_.states + static_cast<size_t>(i) * words_, state, words_ * sizeof(int32_t));
    batch_.costs[i] = cost;
    batch_.heuristics[i] = h;
    batch_.space_masks[i] = space_mask;
    batch_.flags[i] = flags;
    batch_.count = i + 1;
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

// Runs `body`, mapping exceptions to status codes and messages.
template <class Body>
mra_status guarded(mra_message_buffer error, Body&& body) noexcept {
  try {
    body();
    return MRA_OK;
  } catch (const BatchFull& e) {
    write_message(error, e.what());
    return MRA_ERROR_BUFFER_TOO_SMALL;
  } catch (const Error& e) {
    write_message(error, e.what());
    return MRA_ERROR_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    write_message(error, "out of memory");
    return MRA_ERROR_INTERNAL;
  } catch (const std::exception& e) {
    write_message(error, e.what());
    return MRA_ERROR_INTERNAL;
  } catch (...) {
    write_message(error, "unknown exception");
    return MRA_ERROR_INTERNAL;
  }
}

template <class T, class = void>
struct has_render_png : std::false_type {};
template <class T>
struct has_render_png<T, std::void_t<decltype(std::declval<const T&>().render_png(
                             std::declval<const mra_render_request&>()))>> : std::true_type {};

template <class T>
class DomainBinding {
 public:
  static mra_status create(const mra_config* config, mra_domain** out, mra_message_buffer error) {
    if (out) *out = nullptr;
    if (!config || !out) {
      write_message(error, "create: config and out must not be NULL");
      return MRA_ERROR_INVALID_ARGUMENT;
    }
    return guarded(error, [&] {
      auto instance = std::make_unique<Instance>(Config(*config));
      *out = &instance.release()->vtable;
    });
  }

  static const mra_domain_factory* factory() {
    static const mra_domain_factory f = {sizeof(mra_domain_factory), &create};
    return &f;
  }

 private:
  struct Instance {
    explicit Instance(const Config& config) : domain(config) {
      for (const std::string& name : domain.resolution_names()) names.push_back(name.c_str());
      vtable = {sizeof(mra_domain), this,   &get_info,      &load_problems, &problem_get,
                &set_problem,       &expand, &evaluate,     &state_to_text, &get_extension,
                &destroy};
    }
    mra_domain vtable{};
    T domain;
    std::vector<const char*> names;
    std::vector<Problem> problems;
    std::string last_error;  // for calls whose signature has no error buffer
  };

  static Instance& self_of(const mra_domain* self) {
    return *static_cast<Instance*>(self->plugin_data);
  }
  static mra_message_buffer no_buffer() { return mra_message_buffer{nullptr, 0}; }

  static mra_status get_info(const mra_domain* self, mra_domain_info* info) {
    if (!info || info->struct_size < sizeof(mra_domain_info)) return MRA_ERROR_INVALID_ARGUMENT;
    Instance& in = self_of(self);
    return guarded(no_buffer(), [&] {
      info->state_words = in.domain.state_words();
      info->resolution_count = static_cast<uint32_t>(in.names.size());
      info->max_successors = in.domain.max_successors();
      info->resolution_names = in.names.data();
    });
  }
  static mra_status load_problems(const mra_domain* self, const mra_config* config,
                                  uint32_t* count, mra_message_buffer error) {
    Instance& in = self_of(self);
    return guarded(error, [&] {
      in.problems = in.domain.load_problems(Config(*config));
      *count = static_cast<uint32_t>(in.problems.size());
    });
  }
  static mra_status problem_get(const mra_domain* self, uint32_t index, mra_problem* problem) {
    Instance& in = self_of(self);
    if (!problem || index >= in.problems.size()) return MRA_ERROR_INVALID_ARGUMENT;
    const Problem& p = in.problems[index];
    size_t bytes = in.domain.state_words() * sizeof(int32_t);
    std::memcpy(problem->start, p.start.data(), bytes);
    std::memcpy(problem->goal, p.goal.data(), bytes);
    problem->reference_cost = p.reference_cost;
    return MRA_OK;
  }
  static mra_status set_problem(const mra_domain* self, const int32_t* start, const int32_t* goal,
                                mra_message_buffer error) {
    Instance& in = self_of(self);
    return guarded(error, [&] { in.domain.set_problem(start, goal); });
  }
  static mra_status expand(const mra_domain* self, const int32_t* state, uint32_t resolution,
                           mra_successor_batch* out) {
    Instance& in = self_of(self);
    if (!out || !state || resolution >= in.names.size()) return MRA_ERROR_INVALID_ARGUMENT;
    return guarded(no_buffer(), [&] { in.domain.expand(state, resolution, *out); });
  }
  static mra_status evaluate(const mra_domain* self, const int32_t* states, uint32_t count,
                             double* h, uint32_t* masks, uint32_t* flags) {
    Instance& in = self_of(self);
    return guarded(no_buffer(), [&] {
      uint32_t words = in.domain.state_words();
      for (uint32_t i = 0; i < count; ++i)
        in.domain.evaluate(states + static_cast<size_t>(i) * words, h + i, masks + i, flags + i);
    });
  }
  static mra_status state_to_text(const mra_domain* self, const int32_t* state,
                                  mra_message_buffer text) {
    Instance& in = self_of(self);
    return guarded(no_buffer(), [&] { write_message(text, in.domain.state_to_text(state)); });
  }
  static mra_status render(const mra_domain* self, const mra_render_request* request,
                           mra_message_buffer error) {
    Instance& in = self_of(self);
    return guarded(error, [&] {
      if constexpr (has_render_png<T>::value) in.domain.render_png(*request);
    });
  }
  static const void* get_extension(const mra_domain*, const char* id) {
    if constexpr (has_render_png<T>::value) {
      static const mra_render_png_extension ext = {sizeof(mra_render_png_extension), &render};
      if (id && std::strcmp(id, MRA_EXTENSION_RENDER_PNG) == 0) return &ext;
    }
    (void)id;
    return nullptr;
  }
  static void destroy(const mra_domain* self) { delete &self_of(self); }
};

}  // namespace mra::sdk
