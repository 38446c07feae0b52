// The grid2d plugin: the Grid2D class bound to the C ABI. Everything but `mra_entry` stays
// hidden (see mra_add_plugin).
#include "grid2d.hpp"

#include <mra/sdk/plugin.hpp>

MRA_SDK_DOMAIN_PLUGIN(mra::grid2d::Grid2D, "grid2d", "0.1.0",
                      "8-connected 2D grid on Moving AI maps, multi-resolution")
