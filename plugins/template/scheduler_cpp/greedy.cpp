// Template scheduler in C++ through the SDK (ABI 3.0): expand from the queue whose best state
// looks closest to the goal (smallest min_h), breaking ties toward the queue used least.
//
// Copy this file to start a scheduler plugin. The SDK (mra/sdk/scheduler.hpp) turns the class
// into the C vtable, catches every exception at the boundary and reports it through the
// instance's last_error; an mra::sdk::Error thrown from a Config names the node at fault, so the
// host prints the experiment file's line of the offending key.
#include <mra/sdk/plugin.hpp>

#include <string>
#include <vector>

namespace {

class GreedyByHeuristic {
 public:
  // `config` is the planner's `scheduler_config` (absent: a null node), a view valid only during
  // this constructor: copy what you keep. `seed` is unused: this policy is deterministic; a
  // randomised one must draw only from it, so every trial can be rerun alone.
  GreedyByHeuristic(const mra::sdk::Config& config, uint64_t /*seed*/) {
    config.reject_unknown_keys({"tie_break"});
    // An optional key, checked against its own node: `tie_break: fewest | first`.
    const mra::sdk::Config tie_break = config.get("tie_break");
    const std::string rule = config.get_string("tie_break", "fewest");
    if (rule != "fewest" && rule != "first")
      tie_break.fail("expected 'fewest' or 'first', got '" + rule + "'");
    prefer_fewest_ = rule == "fewest";
  }

  // Called before every search with what stays fixed in it: each queue's resolution and
  // heuristic (by index and by the domain's name) and weight, w2 and the MRA* variant.
  void reset(const mra_search_info& search) {
    // stats[q].min_h is the h of queue q's best state under the heuristic that queue orders by.
    // With several heuristics those values are on different scales: this template then compares
    // them as they are only among the queues of the first queue's heuristic when it can.
    first_heuristic_ = search.queues[0].heuristic;
    shared_heuristic_ = true;
    for (uint32_t q = 1; q < search.queue_count; ++q)
      shared_heuristic_ = shared_heuristic_ && search.queues[q].heuristic == first_heuristic_;
  }

  uint32_t choose(const mra_queue_stats* stats, uint32_t queue_count) {
    if (!shared_heuristic_) {
      const uint32_t best = pick(stats, queue_count, true);
      if (best != queue_count) return best;
    }
    const uint32_t best = pick(stats, queue_count, false);
    if (best == queue_count) throw mra::sdk::Error("every queue is empty");
    return best;
  }

  // The configuration keys, as `mra plugins --verbose` lists them.
  static std::vector<mra::sdk::Param> params() {
    return {{MRA_PARAM_STRING, "tie_break", "fewest",
             "fewest: ties go to the queue expanded least; first: to the lowest index", true}};
  }

 private:
  // The non-empty queue with the smallest min_h (among those of the first queue's heuristic
  // when `same_heuristic_only`), or queue_count when there is none.
  uint32_t pick(const mra_queue_stats* stats, uint32_t queue_count,
                bool same_heuristic_only) const {
    uint32_t best = queue_count;
    for (uint32_t q = 0; q < queue_count; ++q) {
      if (stats[q].size == 0) continue;
      if (same_heuristic_only && stats[q].heuristic != first_heuristic_) continue;
      if (best == queue_count || stats[q].min_h < stats[best].min_h ||
          (prefer_fewest_ && stats[q].min_h == stats[best].min_h &&
           stats[q].expansions < stats[best].expansions))
        best = q;
    }
    return best;
  }

  bool prefer_fewest_ = true;
  bool shared_heuristic_ = true;
  uint32_t first_heuristic_ = 0;
};

}  // namespace

// The library's one exported symbol. A library may list several plugins of any kinds here
// (mra::sdk::domain<T>, mra::sdk::scheduler<T>), each with its id, name, version and description.
MRA_SDK_PLUGINS(mra::sdk::scheduler<GreedyByHeuristic>(
    {"template.greedy_h", "Greedy by h (template)", "0.1.0",
     "Template: the queue whose best state has the smallest h"}))
