// The dts scheduler plugin: DynamicThompsonSampling (dts.hpp, where the algorithm, its one config
// key C and its reproducibility are described) bound to the C ABI by the SDK.
#include "dts.hpp"

#include <mra/sdk/plugin.hpp>

MRA_SDK_SCHEDULER_PLUGIN(mra::dts::DynamicThompsonSampling, "dts", "0.1.0",
                         "Dynamic Thompson Sampling: Beta beliefs per queue, rewarded when the "
                         "queue's min h falls (config: C, default 10)")
