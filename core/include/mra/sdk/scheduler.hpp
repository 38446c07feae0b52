// Turns a plain C++ scheduler class into the mra_scheduler C vtable (ABI 3.0). Header-only.
// sdk/plugin.hpp lists it in a library (mra::sdk::scheduler<S>) or as a library of one
// (MRA_SDK_SCHEDULER_PLUGIN).
//
// A scheduler class S provides:
//   S(const mra::sdk::Config& config, uint64_t seed);   // throws mra::sdk::Error
//   // or S(const Config&, uint64_t seed, const mra::sdk::Host&) to log, poll should_stop or
//   // check the memory budget
//   void reset(const mra_search_info& search);  // the queues' names, weights, w2, variant
//   // or void reset(uint32_t queue_count) when it needs only their number
//   uint32_t choose(const mra_queue_stats* stats, uint32_t queue_count);  // a queue with size > 0
// and optionally
//   void feedback(uint32_t queue, const mra_queue_stats* stats, uint32_t queue_count);
// The binding hands S structs of this header's sizes whatever minor the host was built against:
// search.queues and stats are arrays of sizeof(mra_queue_info) and sizeof(mra_queue_stats)
// stride, with the fields an older host does not know zeroed.
#pragma once

#include <mra/abi/scheduler.h>
#include <mra/sdk/domain.hpp>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <vector>

namespace mra::sdk {

template <class S, class = void>
struct has_feedback : std::false_type {};
template <class S>
struct has_feedback<S, std::void_t<decltype(std::declval<S&>().feedback(
                           0u, std::declval<const mra_queue_stats*>(), 0u))>> : std::true_type {};

// Whether S takes the search info in reset (else the queue count).
template <class S, class = void>
struct has_search_reset : std::false_type {};
template <class S>
struct has_search_reset<
    S, std::void_t<decltype(std::declval<S&>().reset(std::declval<const mra_search_info&>()))>>
    : std::true_type {};

template <class S>
class SchedulerBinding {
 public:
  static mra_status create(const mra_host* host, const mra_config* config, uint64_t seed,
                           mra_scheduler** out, mra_error* error) {
    if (out) *out = nullptr;
    ErrorRecord record;
    if (!config || !config->root || !out) {
      record.message = "create: config and out must not be NULL";
      record.copy_to(error);
      return MRA_ERROR_INVALID_ARGUMENT;
    }
    mra_status status = guarded(record, [&] {
      auto instance = std::make_unique<Instance>(Config(*config), Host(host), seed);
      *out = &instance.release()->vtable;
    });
    if (status != MRA_OK) record.copy_to(error);
    return status;
  }

 private:
  struct Instance {
    Instance(const Config& config, const Host& host_in, uint64_t seed)
        : host(host_in), scheduler(make(config, seed, host_in)) {
      vtable = {sizeof(mra_scheduler),
                this,
                &reset,
                &choose,
                has_feedback<S>::value ? &feedback : nullptr,
                &last_error,
                &destroy};
    }
    mra_scheduler vtable{};
    Host host;
    S scheduler;
    std::vector<mra_queue_stats> converted;  // only used when the host's struct size differs
    std::vector<mra_queue_info> queues;      // likewise, for reset
    ErrorRecord error;
  };
  static S make(const Config& config, uint64_t seed, const Host& host) {
    if constexpr (std::is_constructible<S, const Config&, uint64_t, const Host&>::value)
      return S(config, seed, host);
    else
      return S(config, seed);
  }
  static Instance& self_of(const mra_scheduler* self) {
    return *static_cast<Instance*>(self->plugin_data);
  }
  // Hosts built against another minor may pass a larger or smaller mra_queue_stats: read only
  // the fields both know, zero the rest.
  static const mra_queue_stats* normalized(Instance& in, const mra_queue_stats* stats, uint32_t n) {
    if (n == 0 || stats[0].struct_size == sizeof(mra_queue_stats)) return stats;
    size_t stride = stats[0].struct_size;
    size_t common = stride < sizeof(mra_queue_stats) ? stride : sizeof(mra_queue_stats);
    in.converted.assign(n, mra_queue_stats{});
    for (uint32_t i = 0; i < n; ++i)
      std::memcpy(&in.converted[i], reinterpret_cast<const char*>(stats) + i * stride, common);
    return in.converted.data();
  }
  static mra_status refuse(Instance& in, const std::string& message) {
    in.error = ErrorRecord{message, nullptr};
    return MRA_ERROR_INVALID_ARGUMENT;
  }

  static mra_status reset(const mra_scheduler* self, const mra_search_info* search) {
    Instance& in = self_of(self);
    // The 3.0 prefixes are required; fields a newer host appends are ignored, fields an older
    // host lacks are zero.
    constexpr size_t kSearchSize_3_0 = offsetof(mra_search_info, variant) + sizeof(const char*);
    constexpr size_t kQueueSize_3_0 =
        offsetof(mra_queue_info, heuristic_name) + sizeof(const char*);
    if (!search || search->struct_size < kSearchSize_3_0)
      return refuse(in, "reset: search is NULL or smaller than ABI 3.0's");
    if (search->queue_count == 0 || !search->queues ||
        search->queues[0].struct_size < kQueueSize_3_0)
      return refuse(in, "reset: no queues, or queue info smaller than ABI 3.0's");
    return guarded(in.error, [&] {
      mra_search_info copy{};
      std::memcpy(&copy, search, std::min<size_t>(search->struct_size, sizeof copy));
      copy.struct_size = sizeof copy;
      const size_t stride = search->queues[0].struct_size;
      if (stride != sizeof(mra_queue_info)) {
        const size_t common = std::min(stride, sizeof(mra_queue_info));
        in.queues.assign(copy.queue_count, mra_queue_info{});
        for (uint32_t i = 0; i < copy.queue_count; ++i) {
          std::memcpy(&in.queues[i], reinterpret_cast<const char*>(search->queues) + i * stride,
                      common);
          in.queues[i].struct_size = sizeof(mra_queue_info);
        }
        copy.queues = in.queues.data();
      }
      if constexpr (has_search_reset<S>::value)
        in.scheduler.reset(static_cast<const mra_search_info&>(copy));
      else
        in.scheduler.reset(copy.queue_count);
    });
  }
  static mra_status choose(const mra_scheduler* self, const mra_queue_stats* stats, uint32_t n,
                           uint32_t* chosen) {
    Instance& in = self_of(self);
    if (!stats || !chosen || n == 0) return refuse(in, "choose: no queues or NULL argument");
    return guarded(in.error, [&] { *chosen = in.scheduler.choose(normalized(in, stats, n), n); });
  }
  static mra_status feedback(const mra_scheduler* self, uint32_t queue,
                             const mra_queue_stats* stats, uint32_t n) {
    Instance& in = self_of(self);
    if (!stats && n > 0) return refuse(in, "feedback: stats is NULL");
    return guarded(in.error, [&] {
      if constexpr (has_feedback<S>::value)
        in.scheduler.feedback(queue, normalized(in, stats, n), n);
    });
  }
  static void last_error(const mra_scheduler* self, mra_error* error) {
    self_of(self).error.copy_to(error);
  }
  static void destroy(const mra_scheduler* self) { delete &self_of(self); }
};

}  // namespace mra::sdk
