// A search info for a scheduler's reset in tests: `queue_count` queues on resolutions 0..n-1
// (named "r0", "r1", ...), all ordered by heuristic 0 ("h") with weight 2; w2 3; variant alg1.
#pragma once

#include <mra/abi/scheduler.h>

#include <string>
#include <vector>

namespace mra::test {

class SearchInfoFor {
 public:
  explicit SearchInfoFor(uint32_t queue_count) : names_(queue_count), queues_(queue_count) {
    for (uint32_t i = 0; i < queue_count; ++i) {
      names_[i] = "r" + std::to_string(i);
      queues_[i] = mra_queue_info{sizeof(mra_queue_info), i, 0, 0, 2.0, names_[i].c_str(), "h"};
    }
    info_ = mra_search_info{sizeof(mra_search_info), queue_count,
                            queues_.empty() ? nullptr : queues_.data(), 3.0, "alg1"};
  }
  SearchInfoFor(const SearchInfoFor&) = delete;
  SearchInfoFor& operator=(const SearchInfoFor&) = delete;
  operator const mra_search_info&() const { return info_; }
  const mra_search_info* get() const { return &info_; }

 private:
  std::vector<std::string> names_;
  std::vector<mra_queue_info> queues_;
  mra_search_info info_{};
};

}  // namespace mra::test
