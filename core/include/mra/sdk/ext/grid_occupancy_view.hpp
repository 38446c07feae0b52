// A planner's view of the domain's mra.grid_occupancy/1 (abi/ext/grid_occupancy.h), through the
// host's checked adapter: cells are 0 or 1 and cells of states lie in the grid (the host checked
// them); a failed call throws (DomainView::fail). Header-only.
#pragma once

#include <mra/abi/ext/grid_occupancy.h>
#include <mra/sdk/domain_view.hpp>
#include <mra/sdk/ext/extension_view.hpp>

#include <cstdint>
#include <string>

namespace mra::sdk {

class GridOccupancyView {
 public:
  // Throws Error "<who> needs extension mra.grid_occupancy/1, which domain '...' does not
  // provide" when the domain lacks it; `domain` must outlive the view.
  GridOccupancyView(const DomainView& domain, const std::string& who)
      : domain_(domain),
        ext_(*static_cast<const mra_grid_occupancy_extension*>(require_extension(
            domain, MRA_EXTENSION_GRID_OCCUPANCY, who, sizeof(mra_grid_occupancy_extension)))) {
    mra_grid_occupancy_info info{sizeof info, 0, 0};
    domain_.check("grid_occupancy get_info", ext_.get_info(domain_.raw(), &info));
    width_ = info.width;
    height_ = info.height;
  }

  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  // free_cells[i] = 1 when cell (x0 + i, y) is free, else 0.
  void read_row(uint32_t y, uint32_t x0, uint32_t count, uint8_t* free_cells) const {
    domain_.check("grid_occupancy read_row",
                  ext_.read_row(domain_.raw(), y, x0, count, free_cells));
  }
  void state_to_cell(const int32_t* state, uint32_t* x, uint32_t* y) const {
    domain_.check("grid_occupancy state_to_cell", ext_.state_to_cell(domain_.raw(), state, x, y));
  }

 private:
  const DomainView& domain_;
  const mra_grid_occupancy_extension& ext_;
  uint32_t width_ = 0, height_ = 0;
};

}  // namespace mra::sdk
