// The SDK's side of mra.post_process/1 and mra.trial_stats/1 (abi/ext/post_process.h and
// abi/ext/trial_stats.h). A class T offers them by having
//   void post_process(mra_post_process_request& request) const;  // mra.post_process/1
// with, optionally, the same for continuous paths (the extension's process_points)
//   void post_process_points(mra_post_process_points_request& request) const;
// and both of
//   static const std::vector<const char*>& trial_stat_names();   // mra.trial_stats/1
//   void trial_stats(double* values) const;
#pragma once

#include <mra/abi/ext/post_process.h>

#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

namespace mra::sdk::ext {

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

// `Access`: see ContinuousSpaceBinding (sdk/ext/continuous_space.hpp).
template <class T, class Access>
struct PostProcessBinding {
  static const void* find(const char* id) {
    if constexpr (has_post_process<T>::value) {
      static const mra_post_process_extension table = {
          sizeof(mra_post_process_extension), &process,
          has_post_process_points<T>::value ? &process_points : nullptr};
      if (std::strcmp(id, MRA_EXTENSION_POST_PROCESS) == 0) return &table;
    }
    if constexpr (has_trial_stats<T>::value) {
      static const mra_trial_stats_extension table = {
          sizeof(mra_trial_stats_extension), static_cast<uint32_t>(T::trial_stat_names().size()),
          T::trial_stat_names().data(), &read_stats};
      if (std::strcmp(id, MRA_EXTENSION_TRIAL_STATS) == 0) return &table;
    }
    (void)id;
    return nullptr;
  }

 private:
  static mra_status process(const mra_domain* self, mra_post_process_request* request) {
    const bool ok =
        request && request->path_states && request->processed_states && request->path_count > 0;
    return Access::call(self, ok, "post_process", [&](const T& d) {
      if constexpr (has_post_process<T>::value) d.post_process(*request);
    });
  }
  static mra_status process_points(const mra_domain* self,
                                   mra_post_process_points_request* request) {
    const bool ok =
        request && request->path_points && request->processed_points && request->path_count > 0;
    return Access::call(self, ok, "post_process_points", [&](const T& d) {
      if constexpr (has_post_process_points<T>::value) d.post_process_points(*request);
    });
  }
  static mra_status read_stats(const mra_domain* self, double* values) {
    return Access::call(self, values != nullptr, "trial_stats", [&](const T& d) {
      if constexpr (has_trial_stats<T>::value) d.trial_stats(values);
    });
  }
};

}  // namespace mra::sdk::ext
