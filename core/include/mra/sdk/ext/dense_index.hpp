// The SDK's side of mra.dense_index/1 (abi/ext/dense_index.h). A class T offers it by having
//   bool dense_box(int32_t* lower, uint32_t* extent) const;  // false: no box for this problem
#pragma once

#include <mra/abi/ext/dense_index.h>

#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

namespace mra::sdk::ext {

template <class T, class = void>
struct has_dense_box : std::false_type {};
template <class T>
struct has_dense_box<T, std::void_t<decltype(std::declval<const T&>().dense_box(
                            std::declval<int32_t*>(), std::declval<uint32_t*>()))>>
    : std::true_type {};

// `Access`: see ContinuousSpaceBinding (sdk/ext/continuous_space.hpp).
template <class T, class Access>
struct DenseIndexBinding {
  static const void* find(const char* id) {
    if constexpr (has_dense_box<T>::value) {
      static const mra_dense_index_extension table = {sizeof(mra_dense_index_extension), &get_box};
      if (std::strcmp(id, MRA_EXTENSION_DENSE_INDEX) == 0) return &table;
    }
    (void)id;
    return nullptr;
  }

 private:
  static mra_status get_box(const mra_domain* self, int32_t* lower, uint32_t* extent) {
    bool has_box = true;
    const mra_status status = Access::call(self, lower && extent, "get_box", [&](const T& d) {
      if constexpr (has_dense_box<T>::value) has_box = d.dense_box(lower, extent);
    });
    if (status != MRA_OK || has_box) return status;
    return Access::fail(self, "get_box: no dense-index box for this problem",
                        MRA_ERROR_UNSUPPORTED);
  }
};

}  // namespace mra::sdk::ext
