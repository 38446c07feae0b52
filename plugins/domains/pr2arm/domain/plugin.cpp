// The pr2arm plugin: the Pr2Arm class bound to the C ABI. Everything but `mra_entry` stays
// hidden (see mra_add_plugin).
#include "pr2arm.hpp"

#include <mra/sdk/plugin.hpp>

MRA_SDK_DOMAIN_PLUGIN(mra::pr2arm::Pr2Arm, "pr2arm", "0.1.0",
                      "PR2 right arm, 7 DoF, multi-resolution joint lattice with IK snap")
