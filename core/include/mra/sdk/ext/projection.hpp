// The SDK's side of mra.projection/1 (abi/ext/projection.h). A class T offers it by having all
// of
//   mra::sdk::ProjectionInfo projection_info() const;
//   void project(const int32_t* state, int32_t* low) const;
//   uint32_t lift(const int32_t* low, uint32_t capacity, int32_t* states) const;  // the count
//   uint32_t expand_low(const int32_t* low, uint32_t capacity, int32_t* states,
//                       double* costs) const;                                   // the count
//   double low_heuristic(const int32_t* low) const;
//   double low_distance(const int32_t* a, const int32_t* b) const;
//   void goal_projection(int32_t* low) const;
#pragma once

#include <mra/abi/ext/projection.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

namespace mra::sdk {

// The sizes of a domain's projection.
struct ProjectionInfo {
  uint32_t low_words = 1, max_low_successors = 0, max_lifted = 0;
};

namespace ext {

template <class T, class = void>
struct has_projection : std::false_type {};
template <class T>
struct has_projection<T, std::void_t<decltype(std::declval<const T&>().projection_info())>>
    : std::true_type {};

// `Access`: see ContinuousSpaceBinding (sdk/ext/continuous_space.hpp).
template <class T, class Access>
struct ProjectionBinding {
  static const void* find(const char* id) {
    if constexpr (has_projection<T>::value) {
      static const mra_projection_extension table = {sizeof(mra_projection_extension),
                                                     &get_info,
                                                     &project,
                                                     &lift,
                                                     &expand_low,
                                                     &low_heuristic,
                                                     &low_distance,
                                                     &goal_projection};
      if (std::strcmp(id, MRA_EXTENSION_PROJECTION) == 0) return &table;
    }
    (void)id;
    return nullptr;
  }

 private:
  static mra_status get_info(const mra_domain* self, mra_projection_info* info) {
    constexpr size_t kSize = offsetof(mra_projection_info, max_lifted) + sizeof(uint32_t);
    return Access::call(self, info && info->struct_size >= kSize, "get_info", [&](const T& d) {
      const ProjectionInfo p = d.projection_info();
      info->low_words = p.low_words;
      info->max_low_successors = p.max_low_successors;
      info->max_lifted = p.max_lifted;
    });
  }
  static mra_status project(const mra_domain* self, const int32_t* state, int32_t* low) {
    return Access::call(self, state && low, "project", [&](const T& d) { d.project(state, low); });
  }
  static mra_status lift(const mra_domain* self, const int32_t* low, uint32_t capacity,
                         int32_t* states, uint32_t* count) {
    return Access::call(self, low && states && count, "lift",
                        [&](const T& d) { *count = d.lift(low, capacity, states); });
  }
  static mra_status expand_low(const mra_domain* self, const int32_t* low, uint32_t capacity,
                               int32_t* states, double* costs, uint32_t* count) {
    return Access::call(self, low && states && costs && count, "expand_low",
                        [&](const T& d) { *count = d.expand_low(low, capacity, states, costs); });
  }
  static mra_status low_heuristic(const mra_domain* self, const int32_t* low, double* h) {
    return Access::call(self, low && h, "low_heuristic",
                        [&](const T& d) { *h = d.low_heuristic(low); });
  }
  static mra_status low_distance(const mra_domain* self, const int32_t* a, const int32_t* b,
                                 double* distance) {
    return Access::call(self, a && b && distance, "low_distance",
                        [&](const T& d) { *distance = d.low_distance(a, b); });
  }
  static mra_status goal_projection(const mra_domain* self, int32_t* low) {
    return Access::call(self, low != nullptr, "goal_projection",
                        [&](const T& d) { d.goal_projection(low); });
  }
};

}  // namespace ext
}  // namespace mra::sdk
