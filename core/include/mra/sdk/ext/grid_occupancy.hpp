// The SDK's side of mra.grid_occupancy/1 (abi/ext/grid_occupancy.h). A class T offers it by
// having all of
//   uint32_t occupancy_width() const;
//   uint32_t occupancy_height() const;
//   void read_occupancy_row(uint32_t y, uint32_t x0, uint32_t count, uint8_t* free) const;
//   void state_to_cell(const int32_t* state, uint32_t* x, uint32_t* y) const;
// The binding checks read_row's range before calling read_occupancy_row.
#pragma once

#include <mra/abi/ext/grid_occupancy.h>
#include <mra/sdk/config.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>

namespace mra::sdk::ext {

template <class T, class = void>
struct has_grid_occupancy : std::false_type {};
template <class T>
struct has_grid_occupancy<T, std::void_t<decltype(std::declval<const T&>().occupancy_width())>>
    : std::true_type {};

// `Access`: see ContinuousSpaceBinding (sdk/ext/continuous_space.hpp).
template <class T, class Access>
struct GridOccupancyBinding {
  static const void* find(const char* id) {
    if constexpr (has_grid_occupancy<T>::value) {
      static const mra_grid_occupancy_extension table = {sizeof(mra_grid_occupancy_extension),
                                                         &get_info, &read_row, &state_to_cell};
      if (std::strcmp(id, MRA_EXTENSION_GRID_OCCUPANCY) == 0) return &table;
    }
    (void)id;
    return nullptr;
  }

 private:
  static mra_status get_info(const mra_domain* self, mra_grid_occupancy_info* info) {
    constexpr size_t kSize = offsetof(mra_grid_occupancy_info, height) + sizeof(uint32_t);
    return Access::call(self, info && info->struct_size >= kSize, "get_info", [&](const T& d) {
      info->width = d.occupancy_width();
      info->height = d.occupancy_height();
    });
  }
  static mra_status read_row(const mra_domain* self, uint32_t y, uint32_t x0, uint32_t count,
                             uint8_t* free_cells) {
    return Access::call(self, free_cells || count == 0, "read_row", [&](const T& d) {
      if (y >= d.occupancy_height() || x0 > d.occupancy_width() || count > d.occupancy_width() - x0)
        throw Error("read_row: cells " + std::to_string(x0) + ".." + std::to_string(x0 + count) +
                        " of row " + std::to_string(y) + " leave the " +
                        std::to_string(d.occupancy_width()) + "x" +
                        std::to_string(d.occupancy_height()) + " grid",
                    nullptr, MRA_ERROR_INVALID_ARGUMENT);
      d.read_occupancy_row(y, x0, count, free_cells);
    });
  }
  static mra_status state_to_cell(const mra_domain* self, const int32_t* state, uint32_t* x,
                                  uint32_t* y) {
    return Access::call(self, state && x && y, "state_to_cell",
                        [&](const T& d) { d.state_to_cell(state, x, y); });
  }
};

}  // namespace mra::sdk::ext
