// The search engine: MRA* exactly as Alg. 1 and 2 of Du, Islam & Likhachev (AAAI 2020), and the
// single-queue baselines, over any model of the domain concept (domain_concept.hpp).
//
// All queues share one g and one back-pointer per state. Each queue has its own CLOSED (a bit
// per queue on the state): closing a state globally would lose completeness in the union space.
// When g(s') improves, s' is inserted into or updated in every queue whose space it lies in,
// unless that queue has closed it. A state whose space mask is 0 (a goal off every lattice, such
// as an IK snap) enters no queue: it can be reached, and end the search, but never be expanded.
// Each queue orders by one of the domain's heuristics (QueueSpec::heuristic); the anchor's is 0.
//
// States are numbered by the hash table (StateTable), or, when the domain declares a box that
// holds its states (mra.dense_index/1, the optional dense_box of the domain concept), by their
// position in it (DenseTable): no hashing and no comparing of words, about twice as fast on
// large grids. Every state is checked against the box; one outside it ends the search as an
// error. SearchLimits::should_stop is polled with the clock.
//
// Every successor is also checked against what the bounds rest on, at one compare each on
// values the engine already holds (no domain call): heuristic 0 consistent on the edge
// (h0(s) <= c(s, s') + h0(s'), to a tolerance of 1e-9 absolute plus 1e-9 relative), h0 = 0 at a
// goal, and no space mask 0 except at a goal (such a state enters no queue: the search would end
// in a silent no_path). A violation ends the search as kError, naming the domain, the states and
// the values. The heuristic-0 checks run when some queue orders by heuristic 0: always for MRA*
// (its anchor), and for A*, WA* and WA-MR given heuristic 0, whose bound (weight times the
// optimum, closed states never reopened) needs it consistent. A single-queue planner given
// another heuristic makes no promise that h0 could void, so h0 is not checked there.
//
// A search runs in steps (as hog2's TemplateAStar and libMultiRobotPlanning's A*): begin() sets it
// up, each step() is one iteration of the main loop, and status()/result() give the outcome;
// solve() is begin() and the same loop run to the end (there is one). A SearchObserver sees each
// expansion and the solution as they happen.
//
// The engine object is reusable, and a trial does not depend on the trials before it: begin()
// resets the previous search's tables before its clock starts (zeroing only what that search
// wrote, and keeping the pages: ZeroedArray), and each search grows its own geometrically from a
// small size. A trial's results and memory_bytes are then the same whatever ran before, and its
// time proportional to what it touches (clearing tables sized to an earlier, larger search inside
// the clock cost a small search up to 15x its own time).
//
// Lazy edges (as SMPL's and SBPL's lazy searches): a domain whose lazy_edges() is true checked
// its successors as states only, and edge_valid checks the motion of an edge. The engine then
// verifies the back-pointer edge of a state when the state is popped for expansion, and every
// edge of the goal's back-pointer path before it returns it. An invalid edge gives way to the
// state's next best candidate parent (LazyEdgeStore), and the state is offered again at that g;
// a queue entry whose key a raised g left too low is put back at its key when popped. The
// bounds and completeness hold as eagerly (docs/architecture.md, "Lazy edges"). The hooks are
// the calls guarded by lazy_; a domain without lazy edges runs none of them.
#pragma once

#include <mra/search/bucket_heap.hpp>
#include <mra/search/dense_table.hpp>
#include <mra/search/domain_concept.hpp>
#include <mra/search/indexed_heap.hpp>
#include <mra/search/lazy_edges.hpp>
#include <mra/search/planner.hpp>
#include <mra/search/search_info.hpp>
#include <mra/search/state_table.hpp>
#include <mra/search/zeroed_array.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <iomanip>
#include <limits>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mra::search {

// kStopped: the caller's SearchLimits::should_stop asked the search to end.
enum class SearchStatus { kSolved, kNoPath, kTimeout, kExpansionLimit, kError, kStopped };

inline const char* to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::kSolved: return "solved";
    case SearchStatus::kNoPath: return "no_path";
    case SearchStatus::kTimeout: return "timeout";
    case SearchStatus::kExpansionLimit: return "expansion_limit";
    case SearchStatus::kError: return "error";
    case SearchStatus::kStopped: return "stopped";
  }
  return "error";
}

struct SearchLimits {
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  uint64_t max_expansions = std::numeric_limits<uint64_t>::max();
  // An external stop (the host's should_stop), polled with the clock every 16 iterations; empty
  // for none. True ends the search as kStopped.
  std::function<bool()> should_stop;
};

struct SearchResult {
  SearchStatus status = SearchStatus::kError;
  double cost = std::numeric_limits<double>::infinity();    // of the returned path
  double goal_g = std::numeric_limits<double>::infinity();  // g(goal) at termination, >= cost
  std::vector<int32_t> path;         // path_length * state_words words, start first
  uint32_t path_length = 0;          // states on the path
  std::vector<uint64_t> expansions;  // per queue, queue 0 first
  uint64_t total_expansions = 0;
  // Expansions (counted above) whose actions had all been applied to the state at its current g
  // by another queue: they generate nothing, so the engine skips the domain call (Alg. 1).
  uint64_t repeat_expansions = 0;
  // Entries a queue removed unexpanded because the state's actions for that queue had all been
  // applied at its current g (MraVariant::kSharedActions only; not counted as expansions),
  // counted when removed: right after the expansion that applied them, also when the state
  // re-enters later at a lower g.
  uint64_t dropped = 0;
  uint64_t generated = 0;  // distinct states generated
  // Lazy edges: the edges verified (edge_valid calls), and those found invalid.
  uint64_t edges_verified = 0;
  uint64_t edges_invalid = 0;
  double seconds = 0.0;
  size_t memory_bytes = 0;  // engine tables at the end of the search
  std::string error;
  // Anytime searches (ARA*, AMRA*): the solution of each iteration, in order. `cost` is the best
  // path's so far (never rising), `bound` the factor on the optimum the iteration's weights
  // guarantee for it (PlannerSpec::bound), `seconds` from the search's start.
  struct Solution {
    double seconds = 0, cost = 0, bound = 0;
    uint64_t expansions = 0;
  };
  std::vector<Solution> solutions;
  uint32_t iterations = 0;  // anytime iterations that ended in a solution
  // Anytime: the last solution is proven optimal (its bound is 1: the schedule reached weights 1).
  bool optimal = false;
  // Anytime, solved: what ended the loop (kSolved: the schedule ran out; kTimeout, kStopped,
  // kExpansionLimit: a limit, with the last solution returned).
  SearchStatus ended_by = SearchStatus::kSolved;
};

// Sees a search as it runs, so planners, pictures and tests observe it without a copy of the
// loop. Plain function pointers with the caller's `user` pointer: an unset hook costs one compare
// per expansion and no std::function call. Pointers handed to a hook are valid only during the
// call. A hook must not call into the engine that runs it. An exception from on_expand ends the
// search as one from the domain would (std::bad_alloc passes through, any other is kError);
// on_solution runs once the search has ended, and what it throws reaches step()'s caller.
struct SearchObserver {
  void* user = nullptr;
  // Each expansion, in order, before the state's successors are generated: the engine's number
  // of the state, its words (state_words of the domain), the queue it was popped from (0: the
  // anchor or the single queue) and its g. Also called for an expansion whose actions were all
  // applied already (SearchResult::repeat_expansions): every call is one counted expansion.
  void (*on_expand)(void* user, uint32_t id, const int32_t* state, uint32_t queue,
                    double g) = nullptr;
  // Once, when the search ends solved (never for any other status): the cost and the number of
  // states of the returned path, and the expansions so far (SearchResult::total_expansions).
  void (*on_solution)(void* user, double cost, uint32_t path_length, uint64_t expansions) = nullptr;
};

template <class Domain>
class MultiResolutionSearch {
  static_assert(is_domain<Domain>::value, "Domain does not model the domain concept");

 public:
  static constexpr uint32_t kNoParent = 0xffffffffu;
  static constexpr uint32_t kNoPick = 0xffffffffu;

  explicit MultiResolutionSearch(const Domain& domain)
      : domain_(domain),
        words_(domain.state_words()),
        heuristics_(heuristic_count_of(domain)),
        table_(domain.state_words()) {
    uint32_t capacity = domain.max_successors();
    batch_states_.resize(size_t(capacity) * words_);
    batch_costs_.resize(capacity);
    batch_h_.resize(size_t(capacity) * heuristics_);
    batch_masks_.resize(capacity);
    batch_flags_.resize(capacity);
    batch_ids_.resize(capacity);
    batch_ = mra_successor_batch{sizeof(mra_successor_batch),
                                 capacity,
                                 0,
                                 heuristics_,
                                 batch_states_.data(),
                                 batch_costs_.data(),
                                 batch_h_.data(),
                                 batch_masks_.data(),
                                 batch_flags_.data()};
    start_h_.resize(heuristics_);
  }

  const int32_t* state_words(uint32_t index) const { return words_of(index); }
  // Whether solve() may number states by the domain's dense-index box when it offers one (on by
  // default; off runs the hash table, for comparisons).
  void set_use_dense_index(bool on) { use_dense_index_ = on; }
  // Whether the last solve() used the dense-index table.
  bool used_dense_index() const { return dense_; }
  // Whether an expansion skips the actions already applied to the state at its current g (on by
  // default; such a re-expansion improves no g, so the search is the same either way; off lets
  // a test show that).
  void set_skip_repeat_actions(bool on) { skip_repeat_actions_ = on; }
  // MraVariant::kSharedActions: whether an expansion removes the state from every queue whose
  // actions it has now all applied (on by default), or each queue drops such states only when
  // they reach its top, before each iteration (off). OPEN then holds the same live entries at
  // every test and the heap's total order pops the same states, so the search is the same
  // either way; off lets a test show that, and costs a full pop per dropped entry.
  void set_erase_applied(bool on) { erase_applied_ = on; }
  // Whether an anchored search keeps its queues in buckets of their keys (BasicBucketHeap; on
  // by default) or each in one heap. Both pop the same states in the same order, so the search
  // is the same either way; off lets a test show that.
  void set_bucket_queues(bool on) { bucket_queues_ = on; }

  // Runs one search to its end: begin(), then the loop of step() until the search ends. The
  // result is moved out, so result() is empty afterwards.
  SearchResult solve(const PlannerSpec& spec, const int32_t* start, Scheduler* scheduler,
                     const SearchLimits& limits = {}, const SearchObserver& observer = {}) {
    begin(spec, start, scheduler, limits, observer);
    advance(std::numeric_limits<uint64_t>::max());
    return std::move(result_);
  }

  // Sets up a search (hog2's TemplateAStar::InitializeSearch): resets the previous search's
  // tables, starts the clock and offers the start. The spec, limits and observer are copied; the
  // scheduler must outlive the search. A start that fails the checks, or a spec the engine
  // cannot run, ends the search at once (running() false, status() kError).
  void begin(const PlannerSpec& spec, const int32_t* start, Scheduler* scheduler,
             const SearchLimits& limits = {}, const SearchObserver& observer = {}) {
    running_ = false;
    result_ = SearchResult{};
    release();
    spec_ = spec;
    scheduler_ = scheduler;
    limits_ = limits;
    observer_ = observer;
    // Outside the clock: the first search on a box allocates its directory.
    try {
      dense_ = use_dense_index_ && dense_box_of_domain();
    } catch (const std::exception& e) {
      dense_ = false;
      result_.status = SearchStatus::kError;
      result_.error = e.what();
      return;
    }
    t0_ = std::chrono::steady_clock::now();
    try {
      setup(start);
      running_ = true;
    } catch (const std::bad_alloc&) {
      throw;  // a memory failure ends the trial as one (out_of_memory), not as a search error
    } catch (const std::exception& e) {
      result_.status = SearchStatus::kError;
      result_.error = e.what();
    }
    if (!running_) finish();
  }

  // One iteration of the main loop (Alg. 1, lines 8-30; the WA* loop for a single queue): at most
  // one expansion, or the search's end. Returns whether the search is still running; false at
  // once when it has ended (or never began). The clock runs from begin(): time between calls
  // counts against the time limit.
  bool step() { return advance(1); }

  bool running() const { return running_; }
  // The outcome, once running() is false. While the search runs, result() holds the counters so
  // far (expansions, repeat_expansions, dropped); status, path, seconds and the table sizes are
  // set when it ends.
  SearchStatus status() const { return result_.status; }
  const SearchResult& result() const { return result_; }

  // Maps and touches the tables of a search of up to kPrefaultStates states (about 2 MiB) once,
  // ahead of the first search: a worker process calls it before its first trial, so that trial
  // runs on pages as warm as the trials after it, which reuse the pages of the ones before
  // (ZeroedArray::reset). Fresh pages cost about 10 us each on first touch here: the first small
  // search of a worker ran 10-30x slower than the same search repeated. A search past this size
  // faults its further pages in the clock, first or not, up to the pages a previous trial kept.
  // Sizes, not results: the reported memory and everything a search returns are unchanged.
  void prefault() {
    constexpr size_t kStates = kPrefaultStates;
    states_.prefault(kStates);
    h_.prefault(kStates * heuristics_);
    // Four lanes: MRA* on three resolutions (its anchor and three queues).
    positions_.prefault(kStates * 4);
    if (open_.size() < 4) open_.resize(4);
    for (QueueHeap& open : open_) open.prefault(kStates / 2);
    // Coarse lattices put a state in a tile of its own: blocks for half the states.
    dense_table_.prefault(kStates, words_, kStates / 2);
  }
  static constexpr size_t kPrefaultStates = 8192;

  size_t memory_bytes() const {
    size_t bytes = table_.memory_bytes() + dense_table_.memory_bytes() +
                   states_.capacity() * sizeof(StateRecord) + h_.capacity() * sizeof(double) +
                   positions_.capacity() * sizeof(uint32_t);
    for (const QueueHeap& q : open_) bytes += q.memory_bytes();
    return bytes + lazy_store_.memory_bytes();
  }

 private:
  // Empties every per-state table: the next search starts from the same small reported tables
  // whatever the last one reached (the pages are kept, zeroed where written).
  // (`v = {}` would not do: it assigns an empty initializer list and keeps the capacity.)
  void release() {
    table_.release();
    dense_table_.release();
    states_.reset();
    h_.reset();
    positions_.reset();
    for (QueueHeap& open : open_) open.reset();
    lazy_store_.reset();
  }

  void reset(const PlannerSpec& spec) {
    // Never shrinks: a heap destroyed here would return its pages, and the next search with more
    // queues would fault them in again. Heaps past the spec's queues stay empty.
    if (open_.size() < spec.queues.size()) open_.resize(spec.queues.size());
    // Lanes per state in positions_: the queue count rounded up to a power of two, so a state's
    // lanes never straddle a cache line.
    lane_shift_ = 0;
    while ((size_t{1} << lane_shift_) < spec.queues.size()) ++lane_shift_;
    for (uint32_t q = 0; q < open_.size(); ++q)
      open_[q].positions().bind(&positions_, lane_shift_, q < spec.queues.size() ? q : 0);
    goal_ = StateTable::kNone;
    goal_g_ = std::numeric_limits<double>::infinity();
  }

  // Asks the domain for its dense-index box and sets the dense table to it; false when the
  // domain offers none or the table cannot hold it (the hash table serves then).
  bool dense_box_of_domain() {
    if constexpr (has_dense_box<Domain>::value) {
      std::vector<int32_t> lower(words_);
      std::vector<uint32_t> extent(words_);
      if (!domain_.dense_box(lower.data(), extent.data())) return false;
      return dense_table_.set_box(words_, lower.data(), extent.data());
    } else {
      return false;
    }
  }

  const int32_t* words_of(uint32_t id) const {
    return dense_ ? dense_table_.words(id) : table_.words(id);
  }

  [[noreturn]] void outside_box(const int32_t* words) const {
    std::string text;
    for (uint32_t i = 0; i < words_; ++i) text += (i ? ", " : "") + std::to_string(words[i]);
    throw std::runtime_error("the domain produced state [" + text +
                             "], which lies outside the box it declared for the dense index "
                             "(mra.dense_index/1)");
  }

  static std::string number_text(double v) {
    std::ostringstream s;
    s << std::setprecision(12) << v;
    return s.str();
  }
  std::string domain_text() const {
    if constexpr (has_domain_name<Domain>::value)
      return domain_.name();
    else
      return "the domain";
  }
  std::string state_text(const int32_t* words) const {
    if constexpr (has_state_to_text<Domain>::value) {
      try {
        return domain_.state_to_text(words);
      } catch (const std::exception&) {
        // The words serve.
      }
    }
    std::string text = "[";
    for (uint32_t i = 0; i < words_; ++i) text += (i ? ", " : "") + std::to_string(words[i]);
    return text + "]";
  }
  // "'octile' (0)" where the domain names it, else "0".
  template <class Names>
  static std::string named(const Names& names, uint32_t index) {
    if (index < names.size())
      return "'" + std::string(names[index]) + "' (" + std::to_string(index) + ")";
    return std::to_string(index);
  }
  std::string heuristic0_text() const {
    if constexpr (has_heuristic_names<Domain>::value)
      return "heuristic " + named(domain_.heuristic_names(), 0);
    else
      return "heuristic 0";
  }
  std::string resolution_text(uint32_t r) const {
    if constexpr (has_resolution_names<Domain>::value)
      return "resolution " + named(domain_.resolution_names(), r);
    else
      return "resolution " + std::to_string(r);
  }
  // What a void heuristic 0 costs the planner, for messages.
  static std::string bound_text(const PlannerSpec& spec) {
    if (spec.anchored) return "MRA*'s bound (w2 = " + number_text(spec.w2) + ") does not hold";
    if (spec.queues[0].weight == 1.0) return "the optimality of the path does not hold";
    return "the bound (weight " + number_text(spec.queues[0].weight) + ") does not hold";
  }

  // A state that fails the engine's checks (the top of this file): the start (parent null) or a
  // successor of `parent` under resolution `r`. Throws the message; the search ends as kError.
  [[noreturn]] __attribute__((noinline, cold)) void bad_state(const PlannerSpec& spec,
                                                              const int32_t* state,
                                                              const int32_t* parent, uint32_t r,
                                                              double h0, uint32_t space,
                                                              uint32_t flags) const {
    const std::string what = state_text(state) + (parent ? " (reached from " + state_text(parent) +
                                                               " at " + resolution_text(r) + ")"
                                                         : " (the start)");
    if (space == 0 && !(flags & MRA_STATE_FLAG_GOAL))
      throw std::runtime_error(domain_text() + ": the state " + what +
                               " has space mask 0 and is not a goal: it lies in no resolution's "
                               "space, so no queue can expand it and the search would end "
                               "without a path (only goal states may have space mask 0)");
    throw std::runtime_error(domain_text() + ": " + heuristic0_text() +
                             " is h0 = " + number_text(h0) + " at the goal state " + what +
                             ", expected 0 (h0 must be admissible): " + bound_text(spec));
  }
  [[noreturn]] __attribute__((noinline, cold)) void bad_successor(const PlannerSpec& spec,
                                                                  uint32_t id, uint32_t r,
                                                                  uint32_t i) const {
    const int32_t* state = batch_states_.data() + size_t(i) * words_;
    const double h0 = batch_h_[size_t(i) * heuristics_], cost = batch_costs_[i];
    const double h_parent = h_[size_t(id) * heuristics_];
    if (check_h0_ && h_parent - kH0Tolerance * (1.0 + h_parent) > cost + h0)
      throw std::runtime_error(domain_text() + ": " + heuristic0_text() +
                               " is not consistent on the edge " + state_text(words_of(id)) +
                               " -> " + state_text(state) + " at " + resolution_text(r) +
                               ": h0 = " + number_text(h_parent) + " > cost " + number_text(cost) +
                               " + h0 = " + number_text(h0) + ": " + bound_text(spec));
    bad_state(spec, state, words_of(id), r, h0, batch_masks_[i], batch_flags_[i]);
  }

  // `h` holds heuristics_ values.
  uint32_t add_state(const int32_t* words, const double* h, uint32_t space, bool& inserted) {
    uint32_t id;
    if (dense_) {
      id = dense_table_.find_or_insert(words, inserted);
      if (id == DenseTable::kOutside) outside_box(words);
    } else {
      id = table_.find_or_insert(words, inserted);
    }
    if (inserted) {
      states_.push_back(
          StateRecord{std::numeric_limits<double>::infinity(), 0.0, kNoParent, space, 0, 0});
      h_.append(h, heuristics_);
      positions_.grow_to((size_t(id) + 1) << lane_shift_);
    }
    return id;
  }

  // Alg. 2, lines 10-12: offer s' to every queue whose space holds it and that has not closed it.
  void offer(const PlannerSpec& spec, uint32_t id) {
    for (uint32_t q = 0; q < spec.queues.size(); ++q) {
      const QueueSpec& queue = spec.queues[q];
      if ((states_[id].space & queue.space_mask) == 0 || (states_[id].closed >> q) & 1u) continue;
      const double h = h_[size_t(id) * heuristics_ + queue.heuristic];
      open_[q].push_or_decrease(id, states_[id].g + queue.weight * h, h);
    }
  }

  // Returns false when every action was already applied at the state's current g (nothing to do).
  bool expand(const PlannerSpec& spec, uint32_t q, uint32_t id) {
    states_[id].closed |= 1u << q;
    if (observer_.on_expand)
      observer_.on_expand(observer_.user, id, words_of(id), q, states_[id].g);
    // Actions applied at the current g (by this or another queue with the same resolution) left
    // every successor with g <= g(id) + c: applying them again would improve nothing.
    const uint32_t actions = spec.queues[q].action_mask & states_[id].space &
                             (skip_repeat_actions_ ? ~states_[id].applied : ~0u);
    if (actions == 0) return false;
    states_[id].applied |= actions;
    if (erasing_) erase_applied(spec, id);
    for (uint32_t r = 0; r < 32; ++r) {
      if (!((actions >> r) & 1u)) continue;
      batch_.count = 0;
      domain_.expand(words_of(id), r, batch_);
      // g of a closed state cannot change during its expansion.
      const double g_parent = states_[id].g;
      // h0(s) less the tolerance; -infinity when h0 is not checked, so the compare below never
      // holds. The goal test of h0 likewise reads only the GOAL bit of goal_h0_flag.
      const double h_parent = h_[size_t(id) * heuristics_];
      const double h_floor = check_h0_ ? h_parent - kH0Tolerance * (1.0 + h_parent)
                                       : -std::numeric_limits<double>::infinity();
      const uint32_t goal_h0_flag = check_h0_ ? uint32_t(MRA_STATE_FLAG_GOAL) : 0u;
      // Numbers the whole batch first and prefetches what relaxing it reads: each successor's
      // record and heap positions lie in tables indexed by its number, far apart on a large
      // search, and their cache misses, taken one after another, were a fifth of an expansion.
      // Numbering does not depend on relaxing, so the search is the same.
      for (uint32_t i = 0; i < batch_.count; ++i) {
        // The checks of the top of this file, as one rarely taken branch: non-short-circuit
        // operators, so the common case costs a few compares and no mispredicted jumps.
        const double h0 = batch_h_[size_t(i) * heuristics_];
        const uint32_t flags = batch_flags_[i];
        const bool bad = (h_floor > batch_costs_[i] + h0) |
                         ((batch_masks_[i] | (flags & MRA_STATE_FLAG_GOAL)) == 0) |
                         (((flags & goal_h0_flag) != 0) & (h0 != 0.0));
        if (__builtin_expect(bad, 0)) bad_successor(spec, id, r, i);
        bool inserted;
        const uint32_t succ =
            add_state(batch_states_.data() + size_t(i) * words_,
                      batch_h_.data() + size_t(i) * heuristics_, batch_masks_[i], inserted);
        batch_ids_[i] = succ;
        __builtin_prefetch(&states_[succ]);
        __builtin_prefetch(&positions_[size_t(succ) << lane_shift_]);
      }
      for (uint32_t i = 0; i < batch_.count; ++i) {
        const uint32_t succ = batch_ids_[i];
        double g_new = g_parent + batch_costs_[i];
        StateRecord& record = states_[succ];
        if (lazy_) lazy_edge(succ, id, g_new, batch_costs_[i], batch_flags_[i]);
        if (!(g_new < record.g)) continue;
        record.g = g_new;
        record.applied = 0;  // a lower g makes every action worth applying again
        record.parent = id;
        record.parent_edge_cost = batch_costs_[i];
        // Anytime: a state some queue has closed cannot re-enter that queue in this iteration
        // (ARA*'s INCONS); the mark re-offers it when the next iteration opens CLOSED again.
        record.closed |= record.closed != 0 ? incons_bit_ : 0u;
        if ((batch_flags_[i] & MRA_STATE_FLAG_GOAL) && g_new < goal_g_) {
          goal_g_ = g_new;
          goal_ = succ;
        }
        offer(spec, succ);
      }
    }
    return true;
  }

  // Lazy edges: the edge parent -> succ at g_new, before it is relaxed. Every edge into a state
  // not yet verified is kept as a candidate; an edge that improves a verified state keeps the
  // verified parent as the fallback of the new, unverified one.
  void lazy_edge(uint32_t succ, uint32_t parent, double g_new, double cost, uint32_t flags) {
    lazy_store_.track(succ);
    uint32_t& lazy = lazy_store_.flags(succ);
    if ((flags & MRA_STATE_FLAG_GOAL) && !(lazy & LazyEdgeStore::kGoal)) {
      lazy |= LazyEdgeStore::kGoal;
      lazy_store_.add_goal(succ);
    }
    const StateRecord& record = states_[succ];
    if (lazy & LazyEdgeStore::kVerified) {
      if (!(g_new < record.g)) return;  // the verified parent is as good: never needed
      lazy_store_.add(succ, record.parent, record.g, record.parent_edge_cost);
      lazy &= ~LazyEdgeStore::kVerified;
    }
    lazy_store_.add(succ, parent, g_new, cost);
  }

  // Lazy edges: verifies the back-pointer edge of `id`. When invalid, the state takes its next
  // best candidate parent (or g = infinity when none is left) and the goal is chosen again if
  // it was one. Returns whether the edge was valid.
  bool lazy_verify(uint32_t id) {
    StateRecord& record = states_[id];
    uint32_t& lazy = lazy_store_.flags(id);
    ++result_.edges_verified;
    if (edge_valid_of(domain_, words_of(record.parent), words_of(id))) {
      lazy |= LazyEdgeStore::kVerified;
      lazy_store_.forget_candidates(id);
      return true;
    }
    ++result_.edges_invalid;
    if (const LazyEdgeStore::Candidate* next = lazy_store_.drop(id, record.parent)) {
      record.g = next->value;
      record.parent = next->parent;
      record.parent_edge_cost = next->cost;
    } else {
      record.g = std::numeric_limits<double>::infinity();
      record.parent = kNoParent;
    }
    record.applied = 0;  // not applied at this g
    if (lazy & LazyEdgeStore::kGoal) {
      goal_ = StateTable::kNone;
      goal_g_ = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < lazy_store_.goal_count(); ++i) {
        const uint32_t goal = lazy_store_.goal(i);
        if (states_[goal].g < goal_g_) goal_g_ = states_[goal].g, goal_ = goal;
      }
    }
    return false;
  }

  // Lazy edges: whether the state popped from queue q at `key` may be expanded. A key below the
  // state's current one (its g rose when an edge proved invalid) puts it back at its key; an
  // unverified back-pointer edge is verified first, and an invalid one offers the state again
  // at its next parent's g.
  bool lazy_ready(const PlannerSpec& spec, uint32_t q, uint32_t id, double key) {
    const QueueSpec& queue = spec.queues[q];
    const StateRecord& record = states_[id];
    const double h = h_[size_t(id) * heuristics_ + queue.heuristic];
    const double current = record.g + queue.weight * h;
    if (key < current) {
      // With erase-at-expansion a queue holds only states it still has actions for.
      if (record.g < std::numeric_limits<double>::infinity() &&
          !(erasing_ && !live_in(spec, q, id)))
        open_[q].push_or_decrease(id, current, h);
      return false;
    }
    if ((lazy_store_.flags(id) & LazyEdgeStore::kVerified) || lazy_verify(id)) return true;
    if (record.g < std::numeric_limits<double>::infinity()) offer(spec, id);
    return false;
  }

  // Lazy edges: verifies every edge of the goal's back-pointer path, from the goal. At the first
  // invalid one the state takes its next parent and is offered again, and the search goes on.
  bool lazy_path_valid() {
    for (uint32_t s = goal_; states_[s].parent != kNoParent; s = states_[s].parent) {
      if ((lazy_store_.flags(s) & LazyEdgeStore::kVerified) || lazy_verify(s)) continue;
      if (states_[s].g < std::numeric_limits<double>::infinity()) offer(spec_, s);
      return false;
    }
    return true;
  }

  // MraVariant::kSharedActions: whether queue q still has actions to apply to `id` at its
  // current g.
  bool live_in(const PlannerSpec& spec, uint32_t q, uint32_t id) const {
    return (spec.queues[q].action_mask & states_[id].space & ~states_[id].applied) != 0;
  }

  // MraVariant::kSharedActions, right after an expansion of `id` applied actions: removes `id`
  // from every queue that now has none left to apply to it. Such a state is not closed for that
  // queue: if its g improves, offer() puts it back. Entries go dead only here (applied grows only
  // in expand), so every queue holds exactly its live entries.
  void erase_applied(const PlannerSpec& spec, uint32_t id) {
    for (uint32_t q = 0; q < spec.queues.size(); ++q) {
      if (live_in(spec, q, id) || !open_[q].contains(id)) continue;
      open_[q].erase(id);
      ++result_.dropped;
    }
  }

  // The same with erase_applied_ off: drops from OPEN_q's top every state whose actions for q
  // have all been applied at its current g, before each iteration; dead entries below the top
  // stay until they surface. Returns how many were dropped.
  uint64_t drop_applied_tops(const PlannerSpec& spec, uint32_t q) {
    uint64_t dropped = 0;
    QueueHeap& open = open_[q];
    while (!open.empty()) {
      if (live_in(spec, q, open.top())) break;
      open.pop();
      ++dropped;
    }
    return dropped;
  }

  // The fields that stay fixed through a search, once at its start (fill_stats writes the rest).
  void init_stats(const PlannerSpec& spec) {
    for (uint32_t q = 1; q < spec.queues.size(); ++q) {
      mra_queue_stats& s = stats_[q - 1];
      s.struct_size = sizeof(mra_queue_stats);
      s.resolution = spec.queues[q].resolution;
      s.heuristic = spec.queues[q].heuristic;
    }
  }
  void fill_stats(const PlannerSpec& spec, const std::vector<uint64_t>& expansions) {
    const double anchor_bound =
        open_[0].empty() ? std::numeric_limits<double>::infinity() : spec.w2 * open_[0].min_key();
    for (uint32_t q = 1; q < spec.queues.size(); ++q) {
      mra_queue_stats& s = stats_[q - 1];
      const QueueHeap& open = open_[q];
      s.size = open.size();
      s.expansions = expansions[q];
      s.min_key = open.min_key();
      // The heap entry carries h (its tie value): no per-iteration load from the state's h.
      s.min_h = open.empty() ? std::numeric_limits<double>::infinity() : open.top_tie();
      s.anchor_bound = anchor_bound;
    }
  }

  // Up to `steps` iterations of the main loop: the one loop, which step() runs once and solve()
  // to the end. Returns whether the search is still running.
  bool advance(uint64_t steps) {
    if (!running_) return false;
    try {
      for (; steps > 0; --steps)
        if (!iterate()) break;
      if (steps > 0) running_ = false;
    } catch (const std::bad_alloc&) {
      running_ = false;
      throw;  // as in begin()
    } catch (const std::exception& e) {
      running_ = false;
      result_.status = SearchStatus::kError;
      result_.error = e.what();
    }
    if (!running_) finish();
    return running_;
  }

  // Alg. 1, lines 1-7: everything before the main loop; throws what ends the search as kError.
  void setup(const int32_t* start) {
    const PlannerSpec& spec = spec_;
    const uint32_t queue_count = uint32_t(spec.queues.size());
    inadmissible_ = spec.anchored ? queue_count - 1 : 0;
    if (inadmissible_ > 0 && scheduler_ == nullptr)
      throw std::invalid_argument("MRA* needs a scheduler");
    if (spec.heuristics_needed() > heuristics_)
      throw std::invalid_argument("a queue uses heuristic " +
                                  std::to_string(spec.heuristics_needed() - 1) +
                                  ", but the domain offers " + std::to_string(heuristics_));
    reset(spec);
    iteration_ = 0;
    lower_bound_ = 0.0;
    incons_bit_ = spec.is_anytime() ? kInconsBit : 0u;
    if (spec.is_anytime()) result_.solutions.reserve(spec.anytime.iterations());
    optimistic_ = spec.variant == MraVariant::kOptimistic && inadmissible_ > 0;
    erasing_ = spec.variant == MraVariant::kSharedActions && erase_applied_;
    dropping_ = spec.variant == MraVariant::kSharedActions && !erase_applied_;
    result_.expansions.assign(queue_count, 0);
    stats_.assign(inadmissible_, mra_queue_stats{});
    init_stats(spec);
    if (inadmissible_ > 0) scheduler_->reset(search_info_.build(spec, domain_));
    // Asked once: whether a scheduler learns is a property of the scheduler, not of the iteration
    // (a virtual call per expansion otherwise, for round-robin always false).
    feedback_ = inadmissible_ > 0 && scheduler_->wants_feedback();

    // One flag for the heuristic-0 checks (see the top of this file).
    check_h0_ = false;
    for (const QueueSpec& q : spec.queues) check_h0_ = check_h0_ || q.heuristic == 0;
    uint32_t space, flags;
    domain_.evaluate(start, start_h_.data(), &space, &flags);
    if ((space == 0 && !(flags & MRA_STATE_FLAG_GOAL)) ||
        (check_h0_ && (flags & MRA_STATE_FLAG_GOAL) && start_h_[0] != 0.0))
      bad_state(spec, start, nullptr, 0, start_h_[0], space, flags);
    bool inserted;
    uint32_t start_id = add_state(start, start_h_.data(), space, inserted);
    states_[start_id].g = 0.0;
    if (flags & MRA_STATE_FLAG_GOAL) {
      goal_ = start_id;
      goal_g_ = 0.0;
    }
    lazy_ = lazy_edges_of(domain_);
    if (lazy_) {
      lazy_store_.track(start_id);
      lazy_store_.flags(start_id) = LazyEdgeStore::kVerified;
    }
    for (uint32_t q = 0; q < spec.queues.size(); ++q)
      open_[q].set_bucket_width(
          bucket_queues_ && spec.anchored ? bucket_width(spec.queues[q], start_id) : 0.0);
    offer(spec, start_id);
  }

  // A queue's bucket width: its key of the start over kBucketsPerStartKey, so that the keys,
  // within a few times that key, fill some hundreds of buckets whatever the domain's cost unit; 0
  // (one heap) when that key is 0 or not finite. Only anchored searches use buckets: each of their
  // queues receives the states the others generate, so a heap of one holds many entries offered
  // long before they pop, and pops through cold lines; a bucket's entries are read in sequence and
  // its heap stays small. A single queue pops what it offered lately, and WA-High ran about 2%
  // slower in buckets (docs/benchmarks.md).
  double bucket_width(const QueueSpec& queue, uint32_t start_id) const {
    const double key = queue.weight * h_[size_t(start_id) * heuristics_ + queue.heuristic];
    return key > 0 && key < std::numeric_limits<double>::infinity() ? key / kBucketsPerStartKey
                                                                    : 0.0;
  }
  static constexpr double kBucketsPerStartKey = 1024;

  bool past_limit() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() >
           limits_.time_limit_seconds;
  }

  // One iteration of the main loop: true to go on; false when the search has ended, with
  // result_.status set (and the path, when solved).
  __attribute__((always_inline)) bool iterate() {
    const PlannerSpec& spec = spec_;
    SearchResult& result = result_;
    const uint32_t queue_count = uint32_t(spec.queues.size());
    const uint32_t inadmissible = inadmissible_;
    // A clock read costs about 20 ns against several hundred per expansion: every 16th
    // iteration keeps the overshoot to microseconds. Each iteration that goes on expands one
    // state, so the expansion count numbers the iterations.
    const uint64_t iteration = result.total_expansions;
    if ((iteration & 15) == 0) {
      if (iteration > 0 && past_limit()) {
        result.status = SearchStatus::kTimeout;
        return false;
      }
      if (limits_.should_stop && limits_.should_stop()) {
        result.status = SearchStatus::kStopped;
        return false;
      }
    }
    if (iteration >= limits_.max_expansions) {
      result.status = SearchStatus::kExpansionLimit;
      return false;
    }
    if (dropping_)
      for (uint32_t q = 0; q < queue_count; ++q) result.dropped += drop_applied_tops(spec, q);
    // One scan of the inadmissible queues serves both tests below.
    bool any_inadmissible = false;
    for (uint32_t q = 1; q < queue_count; ++q)
      any_inadmissible = any_inadmissible || !open_[q].empty();
    if (!any_inadmissible && open_[0].empty()) {
      // The search fails only when every queue is empty (Alg. 1, line 8). A goal reached but
      // never proven within the bound still counts: every queue is exhausted, so g(goal) is
      // the best this union space offers.
      if (goal_ != StateTable::kNone) return conclude();
      result.status = SearchStatus::kNoPath;
      return false;
    }

    uint32_t chosen = 0;        // 0: the anchor (or the single queue of a baseline)
    uint32_t picked = kNoPick;  // the scheduler's choice, whether or not it passed the w2 test
    if (optimistic_) {
      // The only stop: an anchor-certified goal (an empty anchor with a goal: every anchor
      // state was expanded, so g(goal) is within the anchor-space optimum).
      if (goal_ != StateTable::kNone && goal_g_ <= spec.w2 * open_[0].min_key()) return conclude();
      // The scheduler's queue expands while it may still improve on the goal reached (its
      // MinKey below g(goal); always before a goal is reached); otherwise the anchor raises
      // OPEN_0.MinKey towards the certificate.
      if (any_inadmissible) {
        fill_stats(spec, result.expansions);
        picked = scheduler_->choose(stats_.data(), inadmissible);
        if (picked >= inadmissible || open_[picked + 1].empty())
          throw std::runtime_error("scheduler chose queue " + std::to_string(picked) +
                                   ", which is out of range or empty");
        if (open_[picked + 1].min_key() < goal_g_ || open_[0].empty()) chosen = picked + 1;
      }
    } else if (inadmissible > 0) {
      if (any_inadmissible) {
        fill_stats(spec, result.expansions);
        uint32_t pick = scheduler_->choose(stats_.data(), inadmissible);
        if (pick >= inadmissible || open_[pick + 1].empty())
          throw std::runtime_error("scheduler chose queue " + std::to_string(pick) +
                                   ", which is out of range or empty");
        uint32_t i = pick + 1;
        picked = pick;
        if (open_[i].min_key() <= spec.w2 * open_[0].min_key()) chosen = i;
      }
    }
    // Without a goal g(goal) is infinite, and so may a key be (a huge finite h times a
    // weight): infinity <= infinity is no goal within the bound.
    if (optimistic_ || goal_ == StateTable::kNone) {
      // Stopped above or not at all.
    } else if (chosen != 0) {
      if (goal_g_ <= open_[chosen].min_key()) return conclude();
    } else {
      // Reached with a non-empty anchor: an empty anchor makes w2 * MinKey infinite, so any
      // non-empty inadmissible queue passes the test above.
      if (goal_g_ <= spec.w2 * open_[0].min_key()) return conclude();
    }
    // The state to expand is known before the pop's sift-down: its record and words are asked
    // for first, so their misses overlap the sift. An anchor pops states generated long
    // before (its OPEN is a wide band of the map), whose lines are no longer cached, where a
    // weighted A* mostly pops the states it has just generated.
    {
      const uint32_t top = open_[chosen].top();
      __builtin_prefetch(&states_[top]);
      __builtin_prefetch(words_of(top));
    }
    const double popped_key = lazy_ ? open_[chosen].min_key() : 0.0;
    uint32_t id = open_[chosen].pop();
    if (lazy_ && !lazy_ready(spec, chosen, id, popped_key)) return true;
    if (!expand(spec, chosen, id)) ++result.repeat_expansions;
    ++result.expansions[chosen];
    ++result.total_expansions;
    // Feedback follows every choice, also when the anchor expanded in the chosen queue's place:
    // a learning scheduler that heard only of its successful picks would keep picking a queue
    // that fails the w2 test, starving the others (seen with DTS on grid2d).
    if (picked != kNoPick && feedback_) {
      fill_stats(spec, result.expansions);
      scheduler_->feedback(picked, stats_.data(), inadmissible);
    }
    return true;
  }

  // The goal passed a termination test: the path, unless the clock ran out first. Returns false
  // (the search has ended).
  bool conclude() {
    SearchResult& result = result_;
    // A solution found after the limit does not count as found within it.
    if (past_limit()) {
      result.status = SearchStatus::kTimeout;
      return false;
    }
    if (lazy_ && !lazy_path_valid()) return true;
    result.goal_g = goal_g_;
    if (!spec_.is_anytime()) {
      result.status = SearchStatus::kSolved;
      result.cost = extract_path(result.path, result.path_length);
      return false;
    }
    // Anytime (ARA*'s publish step, AMRA*'s the same): the iteration's path, kept when cheaper
    // than the last (g(goal) never rises, but the back-pointer path's cost may lie below it).
    uint32_t length = 0;
    const double cost = extract_path(path_scratch_, length);
    if (result.solutions.empty() || cost < result.cost) {
      result.path.swap(path_scratch_);
      result.path_length = length;
      result.cost = cost;
    }
    const double bound = tightened(spec_.bound(), result.cost);
    result.solutions.push_back(
        {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(), result.cost,
         bound, result.total_expansions});
    ++result.iterations;
    if (spec_.last_iteration(iteration_)) {
      result.status = SearchStatus::kSolved;
      result.ended_by = SearchStatus::kSolved;
      result.optimal = bound == 1.0;
      return false;
    }
    next_iteration();
    return true;
  }

  // The back-pointer path from the goal into `path` (start first); returns its cost, the sum of
  // its edges.
  double extract_path(std::vector<int32_t>& path, uint32_t& length) {
    double cost = 0.0;
    reversed_.clear();
    for (uint32_t s = goal_; s != kNoParent; s = states_[s].parent) {
      reversed_.push_back(s);
      cost += states_[s].parent_edge_cost;
    }
    length = uint32_t(reversed_.size());
    path.clear();
    path.reserve(reversed_.size() * words_);
    for (auto it = reversed_.rbegin(); it != reversed_.rend(); ++it)
      path.insert(path.end(), words_of(*it), words_of(*it) + words_);
    return cost;
  }

  // Between two anytime iterations (ARA*'s lines after ImprovePath, AMRA*'s the same): the next
  // weights, OPEN reordered by them, CLOSED emptied, INCONS moved into OPEN, and for AMRA* every
  // state of the anchor's OPEN offered to the inadmissible queues (which CLOSED kept it out of).
  // g-values, back-pointers and the applied actions stay: the search resumes, it does not
  // restart. O(states generated); no allocation.
  void next_iteration() {
    // ARA* (heuristic 0): the lowest g + h0 over OPEN and INCONS, a lower bound on the optimum,
    // read before OPEN and INCONS change; infinite when both are empty (every g is optimal).
    const bool tighten = tightens();
    const size_t h_stride = heuristics_;
    double floor = std::numeric_limits<double>::infinity();
    // Both passes over OPEN_0 below read its entries by position, so every far entry goes into
    // its heap first (rekey would do it too, but the ARA* pass comes before it; ARA* has one heap
    // today, so this guards the pass should its queue ever be in buckets).
    open_[0].gather();
    if (tighten)
      for (size_t i = 0; i < open_[0].size(); ++i) {
        const uint32_t id = open_[0].id_at(i);
        floor = std::min(floor, states_[id].g + h_[size_t(id) * h_stride]);
      }
    ++iteration_;
    spec_.set_iteration(iteration_);
    const PlannerSpec& spec = spec_;
    for (uint32_t q = 0; q < spec.queues.size(); ++q) {
      const double w = spec.queues[q].weight;
      const uint32_t h = spec.queues[q].heuristic;
      open_[q].rekey(
          [&](uint32_t id) { return states_[id].g + w * h_[size_t(id) * heuristics_ + h]; });
    }
    const uint32_t n = uint32_t(states_.size());
    for (uint32_t id = 0; id < n; ++id) {
      StateRecord& record = states_[id];
      const bool incons = (record.closed & kInconsBit) != 0;
      record.closed = 0;
      if (incons) {
        if (tighten) floor = std::min(floor, record.g + h_[size_t(id) * h_stride]);
        offer(spec, id);
      }
    }
    if (spec.anchored)
      for (size_t i = 0; i < open_[0].size(); ++i) offer(spec, open_[0].id_at(i));
    if (tighten) {
      lower_bound_ = std::max(lower_bound_, floor);
      SearchResult::Solution& last = result_.solutions.back();
      last.bound = tightened(last.bound, last.cost);
    }
  }

  // ARA*'s tighter bound (Likhachev, Gordon & Thrun, NIPS 2003): min(epsilon, cost / the lowest
  // g + h0 over OPEN and INCONS), the lower bound being the largest any iteration's end gave.
  // Only with heuristic 0, the admissible one: otherwise no bound is claimed.
  bool tightens() const { return !spec_.anchored && spec_.queues[0].heuristic == 0; }
  double tightened(double bound, double cost) const {
    if (!tightens() || !(lower_bound_ > 0.0)) return bound;
    return std::min(bound, std::max(1.0, cost / lower_bound_));
  }

  // The search has ended (result_.status set): its time and table sizes, then on_solution,
  // outside the clock.
  void finish() {
    // An anytime search that ran out of time, budget or permission after a solution returns it.
    if (!result_.solutions.empty() && result_.status != SearchStatus::kSolved &&
        result_.status != SearchStatus::kError) {
      result_.ended_by = result_.status;
      result_.status = SearchStatus::kSolved;
      result_.optimal = false;
    }
    result_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    result_.generated = dense_ ? dense_table_.size() : table_.size();
    result_.memory_bytes = memory_bytes();
    if (result_.status == SearchStatus::kSolved && observer_.on_solution)
      observer_.on_solution(observer_.user, result_.cost, result_.path_length,
                            result_.total_expansions);
  }

  const Domain& domain_;
  SearchInfo search_info_;  // what the scheduler's reset is told, rebuilt per search
  uint32_t words_;
  uint32_t heuristics_;  // values per state in h_ and per successor in the batch
  StateTable table_;
  DenseTable dense_table_;
  bool use_dense_index_ = true;
  bool dense_ = false;     // this search numbers states by dense_table_
  ZeroedArray<double> h_;  // heuristics_ values per state, state-major
  std::vector<double> start_h_;
  // What relaxing and offering a successor read and write, in one record of 32 bytes (one cache
  // line, as the mapping is page-aligned): six parallel arrays cost up to six misses per successor
  // on a large search.
  struct StateRecord {
    double g;
    // The cost of the back-pointer edge. g of a closed state can still drop (a weighted queue
    // may reach it again more cheaply), leaving g(goal) an upper bound on the cost of the
    // back-pointer path; summing these edges gives the path's true cost.
    double parent_edge_cost;
    uint32_t parent;
    uint32_t space;
    uint32_t closed;  // a bit per queue
    // The resolutions whose actions were applied to the state at its current g (cleared when g
    // improves).
    uint32_t applied;
  };
  static_assert(sizeof(StateRecord) == 32, "a state record fills half a cache line");
  ZeroedArray<StateRecord> states_;
  bool skip_repeat_actions_ = true;
  bool erase_applied_ = true;  // set_erase_applied
  bool bucket_queues_ = true;  // set_bucket_queues
  // The consistency check's slack: rounding in a domain's costs and heuristics, far below any
  // edge cost.
  static constexpr double kH0Tolerance = 1e-9;
  bool check_h0_ = false;  // this search checks heuristic 0 (a queue orders by it)
  // One OPEN list per queue, a heap unless its bucket width is set (bucket_width); their
  // positions side by side per state in positions_ (LanePositions).
  using QueueHeap = BasicBucketHeap<LanePositions>;
  std::vector<QueueHeap> open_;
  ZeroedArray<uint32_t> positions_;
  uint32_t lane_shift_ = 0;
  std::vector<mra_queue_stats> stats_;
  uint32_t goal_ = StateTable::kNone;
  double goal_g_ = std::numeric_limits<double>::infinity();
  // Anytime: the iteration, and the INCONS mark on StateRecord::closed (bit 31: queues use at
  // most bits 0-30), 0 when not anytime so the mark is never set.
  static constexpr uint32_t kInconsBit = 1u << 31;
  uint32_t incons_bit_ = 0;
  size_t iteration_ = 0;
  double lower_bound_ = 0.0;           // ARA*: the optimum is at least this (next_iteration)
  std::vector<uint32_t> reversed_;     // extract_path's scratch
  std::vector<int32_t> path_scratch_;  // an anytime iteration's path before it is kept

  std::vector<int32_t> batch_states_;
  std::vector<double> batch_costs_, batch_h_;
  std::vector<uint32_t> batch_masks_, batch_flags_;
  std::vector<uint32_t> batch_ids_;  // the engine's number of each successor in the batch
  mra_successor_batch batch_{};

  // The search begin() set up, and what step() carries from one iteration to the next.
  PlannerSpec spec_;
  Scheduler* scheduler_ = nullptr;
  SearchLimits limits_;
  SearchObserver observer_;
  std::chrono::steady_clock::time_point t0_;
  SearchResult result_;
  bool running_ = false;
  uint32_t inadmissible_ = 0;  // MRA*'s scheduled queues; 0 for a single-queue planner
  bool optimistic_ = false;    // MraVariant::kOptimistic with scheduled queues
  // MraVariant::kSharedActions: dead entries erased at expansion, or dropped at the tops.
  bool erasing_ = false, dropping_ = false;
  bool feedback_ = false;  // the scheduler learns (asked once per search)
  bool lazy_ = false;      // the domain defers edge checks to edge_valid (this search)
  LazyEdgeStore lazy_store_;
};

}  // namespace mra::search
