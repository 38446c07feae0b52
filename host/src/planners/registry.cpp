#include "planners/planner.hpp"

namespace mra::host {

const std::vector<PlannerKind>& planner_kinds() {
  // Every planner is a plugin now (plugin_planner_kind); a kind compiled into the host would be
  // one more entry here.
  static const std::vector<PlannerKind> kinds;
  return kinds;
}

const PlannerKind* find_planner_kind(const std::string& algorithm) {
  for (const PlannerKind& k : planner_kinds())
    if (k.algorithm == algorithm) return &k;
  return nullptr;
}

}  // namespace mra::host
