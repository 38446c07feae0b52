// The SDK's side of the draft mra.lazy_edges/1-draft (abi/draft/lazy_edges.h). A class T offers
// it by having
//   bool lazy_edges() const;  // expand leaves the edge checks to edge_valid (current problem)
//   bool edge_valid(const int32_t* from, const int32_t* to) const;
// the same members by which the search engine's domain concept reads it (domain_concept.hpp).
#pragma once

#include <mra/abi/draft/lazy_edges.h>

#include <cstring>
#include <type_traits>
#include <utility>

namespace mra::sdk::ext {

template <class T, class = void>
struct has_lazy_edges : std::false_type {};
template <class T>
struct has_lazy_edges<
    T, std::void_t<decltype(std::declval<const T&>().lazy_edges()),
                   decltype(std::declval<const T&>().edge_valid(std::declval<const int32_t*>(),
                                                                std::declval<const int32_t*>()))>>
    : std::true_type {};

// `Access`: see ContinuousSpaceBinding (sdk/ext/continuous_space.hpp).
template <class T, class Access>
struct LazyEdgesBinding {
  static const void* find(const char* id) {
    if constexpr (has_lazy_edges<T>::value) {
      static const mra_lazy_edges_extension table = {sizeof(mra_lazy_edges_extension), &is_lazy,
                                                     &edge_valid};
      if (std::strcmp(id, MRA_EXTENSION_LAZY_EDGES_DRAFT) == 0) return &table;
    }
    (void)id;
    return nullptr;
  }

 private:
  static mra_status is_lazy(const mra_domain* self, uint32_t* lazy) {
    return Access::call(self, lazy != nullptr, "is_lazy", [&](const T& d) {
      if constexpr (has_lazy_edges<T>::value) *lazy = d.lazy_edges() ? 1u : 0u;
    });
  }
  static mra_status edge_valid(const mra_domain* self, const int32_t* from, const int32_t* to,
                               uint32_t* valid) {
    return Access::call(self, from != nullptr && to != nullptr && valid != nullptr, "edge_valid",
                        [&](const T& d) {
                          if constexpr (has_lazy_edges<T>::value)
                            *valid = d.edge_valid(from, to) ? 1u : 0u;
                        });
  }
};

}  // namespace mra::sdk::ext
