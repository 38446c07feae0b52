// The grid3d plugin: the Grid3D class bound to the C ABI. Everything but `mra_entry` stays
// hidden (see mra_add_plugin).
#include "grid3d.hpp"

#include <mra/sdk/plugin.hpp>

MRA_SDK_DOMAIN_PLUGIN(mra::grid3d::Grid3D, "grid3d", "0.1.0",
                      "26-connected 3D voxel grid on Moving AI .3dmap, multi-resolution")
