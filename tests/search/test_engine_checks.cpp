// The engine's run-time checks of what its bounds rest on (search.hpp): heuristic 0 consistent on
// every edge it relaxes, h0 = 0 at a goal, and space mask 0 only at a goal. A line domain compiled
// into the test breaks one of them at a chosen state; each must end the search as an error that
// names the domain, the states and the values.
#include <support/search.hpp>

#include <mra/search/search.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;

namespace {

// States 0 .. n-1 on a line, moves of +-1 at cost 1, the goal n - 1. Heuristic 0 is the distance
// to the goal times `h_scale` (consistent for h_scale <= 1 + 1e-9); heuristic 1 is three times
// it (inadmissible, as WA* may be given). One fault, at state `at`, breaks a check.
class Line {
 public:
  enum class Fault { kNone, kHeuristicAt, kGoalHeuristic, kMaskZeroAt };

  explicit Line(int32_t n) : n_(n) {}
  void set_fault(Fault fault, int32_t at = 0, double value = 0.0) {
    fault_ = fault;
    at_ = at;
    value_ = value;
  }
  void set_h_scale(double scale) { h_scale_ = scale; }

  uint32_t state_words() const { return 1; }
  uint32_t max_successors() const { return 2; }
  uint32_t heuristic_count() const { return 2; }
  std::string name() const { return "domain 'line' (fixture)"; }
  std::string state_to_text(const int32_t* s) const { return "(" + std::to_string(s[0]) + ")"; }
  std::vector<std::string> heuristic_names() const { return {"distance", "thrice"}; }
  std::vector<std::string> resolution_names() const { return {"unit"}; }

  void expand(const int32_t* s, uint32_t resolution, mra_successor_batch& out) const {
    if (resolution != 0) return;
    for (int32_t x : {s[0] - 1, s[0] + 1}) {
      if (x < 0 || x >= n_) continue;
      const uint32_t i = out.count++;
      out.states[i] = x;
      out.costs[i] = 1.0;
      heuristics(x, out.heuristics + size_t(i) * out.heuristic_count);
      out.space_masks[i] = mask(x);
      out.flags[i] = x == n_ - 1 ? MRA_STATE_FLAG_GOAL : 0u;
    }
  }
  void evaluate(const int32_t* s, double* h, uint32_t* space, uint32_t* flags) const {
    heuristics(s[0], h);
    *space = mask(s[0]);
    *flags = s[0] == n_ - 1 ? MRA_STATE_FLAG_GOAL : 0u;
  }

 private:
  void heuristics(int32_t x, double* h) const {
    h[0] = (n_ - 1 - x) * h_scale_;
    if (fault_ == Fault::kHeuristicAt && x == at_) h[0] = value_;
    if (fault_ == Fault::kGoalHeuristic && x == n_ - 1) h[0] = value_;
    h[1] = 3.0 * h[0];
  }
  uint32_t mask(int32_t x) const { return fault_ == Fault::kMaskZeroAt && x == at_ ? 0u : 1u; }

  int32_t n_;
  Fault fault_ = Fault::kNone;
  int32_t at_ = 0;
  double value_ = 0.0;
  double h_scale_ = 1.0;
};

class FirstNonEmpty : public mra::search::Scheduler {
 public:
  void reset(const mra_search_info&) override {}
  uint32_t choose(const mra_queue_stats* stats, uint32_t n) override {
    for (uint32_t q = 0; q < n; ++q)
      if (stats[q].size > 0) return q;
    return 0;
  }
};

struct Planner {
  const char* name;
  PlannerSpec spec;
};

// Every planner kind whose bound rests on heuristic 0.
std::vector<Planner> h0_planners() {
  return {{"MRA*", PlannerSpec::mra({0}, 3.0, 3.0)},
          {"A*", PlannerSpec::weighted_a(0, 1.0)},
          {"WA*", PlannerSpec::weighted_a(0, 3.0)},
          {"WA-MR", PlannerSpec::weighted_a_mr({0}, 3.0)}};
}

SearchResult solve(const Line& line, const PlannerSpec& spec, int32_t start) {
  MultiResolutionSearch<Line> engine(line);
  FirstNonEmpty scheduler;
  return engine.solve(spec, &start, spec.anchored ? &scheduler : nullptr);
}

}  // namespace

TEST_CASE("a sound line domain solves with every planner", "[checks]") {
  Line line(10);
  for (const Planner& p : h0_planners()) {
    INFO(p.name);
    const SearchResult r = solve(line, p.spec, 0);
    CHECK(r.status == SearchStatus::kSolved);
    CHECK(r.error.empty());
    CHECK(r.cost == 9.0);
  }
}

TEST_CASE("heuristic 0 inconsistent on a relaxed edge ends the search as an error", "[checks]") {
  // h0(3) = 10 > 1 + h0(2) = 8: the edge (3) -> (2) is relaxed when (3) is expanded (its first
  // successor).
  Line line(10);
  line.set_fault(Line::Fault::kHeuristicAt, 3, 10.0);
  for (const Planner& p : h0_planners()) {
    INFO(p.name);
    const SearchResult r = solve(line, p.spec, 0);
    REQUIRE(r.status == SearchStatus::kError);
    CHECK(r.error.find("domain 'line' (fixture): heuristic 'distance' (0) is not consistent on "
                       "the edge (3) -> (2) at resolution 'unit' (0): h0 = 10 > cost 1 + h0 = "
                       "7: ") == 0);
    CHECK(r.error.find(p.spec.anchored ? "MRA*'s bound (w2 = 3) does not hold" : "does not hold") !=
          std::string::npos);
  }
  SECTION("but not for WA* ordered by another heuristic, whose result h0 does not bound") {
    const SearchResult r = solve(line, PlannerSpec::weighted_a(0, 3.0, 1), 0);
    CHECK(r.status == SearchStatus::kSolved);
    CHECK(r.cost == 9.0);
  }
}

TEST_CASE("the consistency check allows rounding but not a real excess", "[checks]") {
  Line line(10);
  // h0 drops by 1 + 1e-12 per unit edge: rounding, within the tolerance.
  line.set_h_scale(1.0 + 1e-12);
  CHECK(solve(line, PlannerSpec::mra({0}, 3.0, 3.0), 0).status == SearchStatus::kSolved);
  // By 1 + 1e-6: past it.
  line.set_h_scale(1.0 + 1e-6);
  const SearchResult r = solve(line, PlannerSpec::mra({0}, 3.0, 3.0), 0);
  REQUIRE(r.status == SearchStatus::kError);
  CHECK(r.error.find("is not consistent on the edge (0) -> (1)") != std::string::npos);
}

TEST_CASE("h0 other than 0 at a goal ends the search as an error", "[checks]") {
  // h0(goal) = 0.5 keeps every edge consistent (h0(8) = 1 <= 1 + 0.5): only the goal test sees it.
  Line line(10);
  line.set_fault(Line::Fault::kGoalHeuristic, 0, 0.5);
  for (const Planner& p : h0_planners()) {
    INFO(p.name);
    const SearchResult r = solve(line, p.spec, 0);
    REQUIRE(r.status == SearchStatus::kError);
    CHECK(r.error.find("domain 'line' (fixture): heuristic 'distance' (0) is h0 = 0.5 at the goal "
                       "state (9) (reached from (8) at resolution 'unit' (0)), expected 0") == 0);
  }
  SECTION("also when the start is the goal") {
    const SearchResult r = solve(line, PlannerSpec::weighted_a(0, 1.0), 9);
    REQUIRE(r.status == SearchStatus::kError);
    CHECK(r.error.find("is h0 = 0.5 at the goal state (9) (the start), expected 0") !=
          std::string::npos);
  }
}

TEST_CASE("a successor with space mask 0 that is not a goal ends the search as an error",
          "[checks]") {
  // (5) enters no queue: unchecked, the search would end in no_path with the goal beyond it.
  Line line(10);
  line.set_fault(Line::Fault::kMaskZeroAt, 5);
  std::vector<Planner> planners = h0_planners();
  planners.push_back({"WA* on heuristic 1", PlannerSpec::weighted_a(0, 3.0, 1)});
  for (const Planner& p : planners) {
    INFO(p.name);
    const SearchResult r = solve(line, p.spec, 0);
    REQUIRE(r.status == SearchStatus::kError);
    CHECK(r.error.find("domain 'line' (fixture): the state (5) (reached from (4) at resolution "
                       "'unit' (0)) has space mask 0 and is not a goal") == 0);
  }
  SECTION("also at the start") {
    const SearchResult r = solve(line, PlannerSpec::weighted_a(0, 1.0), 5);
    REQUIRE(r.status == SearchStatus::kError);
    CHECK(r.error.find("the state (5) (the start) has space mask 0 and is not a goal") !=
          std::string::npos);
  }
}

TEST_CASE("a prefaulted engine searches and reports exactly as a fresh one", "[prefault]") {
  Line line(5000);
  const int32_t start = 0;
  FirstNonEmpty scheduler;
  for (const PlannerSpec& spec :
       {PlannerSpec::mra({0}, 3.0, 3.0), PlannerSpec::weighted_a(0, 1.0)}) {
    MultiResolutionSearch<Line> fresh(line), warm(line);
    warm.prefault();
    const SearchResult a = fresh.solve(spec, &start, spec.anchored ? &scheduler : nullptr);
    const SearchResult b = warm.solve(spec, &start, spec.anchored ? &scheduler : nullptr);
    REQUIRE(a.status == SearchStatus::kSolved);
    mra::test::require_same_search(b, a);
    REQUIRE(b.memory_bytes == a.memory_bytes);
  }
}
