// What a scheduler's reset is told of a search (mra_search_info, abi/scheduler.h): built once at
// the start of each search from the planner's description and the domain's names.
#pragma once

#include <mra/abi/scheduler.h>
#include <mra/search/domain_concept.hpp>
#include <mra/search/planner.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace mra::search {

class SearchInfo {
 public:
  // The info of `spec`'s inadmissible queues (spec.queues[1..]). Names are the domain's
  // resolution_names() and heuristic_names() where it has them, else the index as text. Valid
  // until the next build.
  template <class Domain>
  const mra_search_info& build(const PlannerSpec& spec, const Domain& domain) {
    resolution_names_.clear();
    heuristic_names_.clear();
    if constexpr (has_resolution_names<Domain>::value)
      for (const auto& name : domain.resolution_names()) resolution_names_.emplace_back(name);
    if constexpr (has_heuristic_names<Domain>::value)
      for (const auto& name : domain.heuristic_names()) heuristic_names_.emplace_back(name);
    return build(spec);
  }

 private:
  // Indices the domain does not name get their number as text.
  static void cover(std::vector<std::string>& names, uint32_t index) {
    while (names.size() <= index) names.push_back(std::to_string(names.size()));
  }
  const mra_search_info& build(const PlannerSpec& spec) {
    const uint32_t n = spec.queues.empty() ? 0 : uint32_t(spec.queues.size() - 1);
    // Names first: growing the vectors afterwards could move the strings pointed to.
    uint32_t max_resolution = 0, max_heuristic = 0;
    for (uint32_t q = 1; q <= n; ++q) {
      max_resolution = std::max(max_resolution, spec.queues[q].resolution);
      max_heuristic = std::max(max_heuristic, spec.queues[q].heuristic);
    }
    if (n > 0) {
      cover(resolution_names_, max_resolution);
      cover(heuristic_names_, max_heuristic);
    }
    queues_.assign(n, mra_queue_info{});
    for (uint32_t q = 1; q <= n; ++q) {
      const QueueSpec& queue = spec.queues[q];
      mra_queue_info& info = queues_[q - 1];
      info.struct_size = sizeof(mra_queue_info);
      info.resolution = queue.resolution;
      info.heuristic = queue.heuristic;
      info.weight = queue.weight;
      info.resolution_name = resolution_names_[queue.resolution].c_str();
      info.heuristic_name = heuristic_names_[queue.heuristic].c_str();
    }
    info_ = mra_search_info{};
    info_.struct_size = sizeof(mra_search_info);
    info_.queue_count = n;
    info_.queues = queues_.empty() ? nullptr : queues_.data();
    info_.w2 = spec.w2;
    info_.variant = to_string(spec.variant);
    return info_;
  }

  std::vector<std::string> resolution_names_, heuristic_names_;
  std::vector<mra_queue_info> queues_;
  mra_search_info info_{};
};

}  // namespace mra::search
