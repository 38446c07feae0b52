// Template scheduler in C++ through the SDK: expand from the queue whose best state looks
// closest to the goal (smallest min_h), breaking ties toward the queue used least.
//
// Copy this file to start a scheduler plugin. The SDK (mra/sdk/scheduler.hpp) turns the class
// into the C vtable and catches every exception at the boundary.
#include <mra/sdk/plugin.hpp>

namespace {

class GreedyByHeuristic {
 public:
  // `seed` is unused: this policy is deterministic. A randomised one must draw only from it.
  GreedyByHeuristic(const mra::sdk::Config& config, uint64_t /*seed*/) {
    config.reject_unknown_keys({});
  }

  void reset(uint32_t /*queue_count*/) {}

  uint32_t choose(const mra_queue_stats* stats, uint32_t queue_count) {
    uint32_t best = queue_count;
    for (uint32_t q = 0; q < queue_count; ++q) {
      if (stats[q].size == 0) continue;
      if (best == queue_count || stats[q].min_h < stats[best].min_h ||
          (stats[q].min_h == stats[best].min_h && stats[q].expansions < stats[best].expansions))
        best = q;
    }
    if (best == queue_count) throw mra::sdk::Error("every queue is empty");
    return best;
  }
};

}  // namespace

MRA_SDK_SCHEDULER_PLUGIN(GreedyByHeuristic, "template.greedy_h", "0.1.0",
                         "Template: the queue whose best state has the smallest h")
