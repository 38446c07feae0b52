// A round-robin scheduler compiled into a test, for suites that do not load the bundled plugin:
// each choice is the next queue after the last one chosen that has states.
#pragma once

#include <mra/search/search.hpp>

#include <cstdint>

namespace mra::test {

class RoundRobin : public mra::search::Scheduler {
 public:
  void reset(const mra_search_info&) override { last_ = 0; }
  uint32_t choose(const mra_queue_stats* stats, uint32_t n) override {
    for (uint32_t step = 1; step <= n; ++step) {
      const uint32_t q = (last_ + step) % n;
      if (stats[q].size > 0) return last_ = q;
    }
    return 0;
  }

 private:
  uint32_t last_ = 0;
};

}  // namespace mra::test
