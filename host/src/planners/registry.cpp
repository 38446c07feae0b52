#include "planners/planner.hpp"

namespace mra::host {

const std::vector<PlannerKind>& planner_kinds() {
  // A new kind is one more line here (and its own source file).
  static const std::vector<PlannerKind> kinds = [] {
    std::vector<PlannerKind> all;
    for (PlannerKind& k : ompl_planner_kinds()) all.push_back(std::move(k));
    for (PlannerKind& k : qdtree_planner_kinds()) all.push_back(std::move(k));
    for (PlannerKind& k : wa_ad_planner_kinds()) all.push_back(std::move(k));
    return all;
  }();
  return kinds;
}

const PlannerKind* find_planner_kind(const std::string& algorithm) {
  for (const PlannerKind& k : planner_kinds())
    if (k.algorithm == algorithm) return &k;
  return nullptr;
}

}  // namespace mra::host
