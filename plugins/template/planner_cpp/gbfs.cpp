// A planner plugin template: greedy best-first search, written against the SDK alone. It
// expands the state with the smallest heuristic first, on one resolution of the domain, and
// stops at the first goal state it generates: fast, with no bound on the cost.
//
// What it shows: reading its own configuration (checked against the domain's names), the
// domain through mra::sdk::DomainView, the termination (time, expansions, the host's stop), and
// everything a solve reports through mra::sdk::Output.
#include <mra/sdk/plugin.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <queue>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

class GreedyBestFirst {
 public:
  GreedyBestFirst(const mra::sdk::Config& config, const mra::sdk::DomainView& domain,
                  const mra::sdk::Host& /*host*/)
      : domain_(domain) {
    config.reject_unknown_keys({"resolution", "heuristic"});
    resolution_ = index_of(config.get("resolution"), domain.resolution_names(), "resolution");
    heuristic_ = index_of(config.get("heuristic"), domain.heuristic_names(), "heuristic");
    const uint32_t n = domain.max_successors();
    states_.resize(size_t(n) * domain.state_words());
    costs_.resize(n);
    h_.resize(size_t(n) * domain.heuristic_count());
    masks_.resize(n);
    flags_.resize(n);
    batch_ = {sizeof(mra_successor_batch),
              n,
              0,
              domain.heuristic_count(),
              states_.data(),
              costs_.data(),
              h_.data(),
              masks_.data(),
              flags_.data()};
  }

  mra_planner_info info() const {
    return {sizeof(mra_planner_info), MRA_PATH_STATES, 1u << resolution_, 1};
  }

  void solve(const int32_t* start, const mra::sdk::Termination& termination,
             mra::sdk::Output& output) {
    const auto t0 = mra::sdk::Termination::Clock::now();
    const uint32_t words = domain_.state_words();
    nodes_.clear();
    index_.clear();
    Open open;
    std::vector<double> h(domain_.heuristic_count());
    uint32_t mask = 0, flags = 0;
    domain_.evaluate(start, h.data(), &mask, &flags);
    add(start, kNone, 0.0);
    if (flags & MRA_STATE_FLAG_GOAL) return finish(0, output, 0, t0);
    open.push({h[heuristic_], 0});
    uint64_t expansions = 0;
    while (!open.empty()) {
      if ((expansions & 63) == 0 && termination.expired()) {
        output.set_outcome(termination.stop_requested() ? MRA_SOLVE_STOPPED : MRA_SOLVE_TIMEOUT);
        return report(output, expansions, t0);
      }
      if (termination.over_budget(expansions)) {
        output.set_outcome(MRA_SOLVE_EXPANSION_LIMIT);
        return report(output, expansions, t0);
      }
      const uint32_t node = open.top().second;
      open.pop();
      ++expansions;
      if (output.record_expansions()) output.record_expansion(state_of(node), 0);
      batch_.count = 0;
      // A copy: adding successors may move the states the node's words live in.
      current_.assign(state_of(node), state_of(node) + words);
      domain_.expand(current_.data(), resolution_, batch_);
      for (uint32_t i = 0; i < batch_.count; ++i) {
        const int32_t* next = &states_[size_t(i) * words];
        if (index_.count(key_of(next))) continue;
        const uint32_t child = add(next, node, nodes_[node].g + costs_[i]);
        if (flags_[i] & MRA_STATE_FLAG_GOAL) return finish(child, output, expansions, t0);
        // A state outside the resolution's space is reached but never expanded.
        if (masks_[i] & (1u << resolution_))
          open.push({h_[size_t(i) * domain_.heuristic_count() + heuristic_], child});
      }
    }
    output.set_outcome(MRA_SOLVE_NO_PATH);
    report(output, expansions, t0);
  }

 private:
  static constexpr uint32_t kNone = 0xffffffffu;
  struct Node {
    uint32_t parent;
    double g;
  };
  using Entry = std::pair<double, uint32_t>;  // (h, node); ties go to the older node
  using Open = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;

  static uint32_t index_of(const mra::sdk::Config& value, const std::vector<std::string>& names,
                           const char* what) {
    if (value.is_null()) return 0;
    const std::string name = value.as_string();
    for (uint32_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return i;
    value.fail(std::string("no ") + what + " '" + name + "' in this domain");
  }
  std::string key_of(const int32_t* state) const {
    return std::string(reinterpret_cast<const char*>(state),
                       domain_.state_words() * sizeof(int32_t));
  }
  const int32_t* state_of(uint32_t node) const {
    return &words_[size_t(node) * domain_.state_words()];
  }
  uint32_t add(const int32_t* state, uint32_t parent, double g) {
    const uint32_t node = uint32_t(nodes_.size());
    nodes_.push_back({parent, g});
    words_.resize(size_t(nodes_.size()) * domain_.state_words());
    std::copy(state, state + domain_.state_words(), &words_[size_t(node) * domain_.state_words()]);
    index_.emplace(key_of(state), node);
    return node;
  }
  void finish(uint32_t goal, mra::sdk::Output& output, uint64_t expansions,
              mra::sdk::Termination::Clock::time_point t0) {
    std::vector<uint32_t> chain;
    for (uint32_t n = goal; n != kNone; n = nodes_[n].parent) chain.push_back(n);
    std::vector<int32_t> path;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it)
      path.insert(path.end(), state_of(*it), state_of(*it) + domain_.state_words());
    output.set_outcome(MRA_SOLVE_SOLVED);
    output.set_path(path.data(), uint32_t(chain.size()), nodes_[goal].g);
    report(output, expansions, t0);
  }
  void report(mra::sdk::Output& output, uint64_t expansions,
              mra::sdk::Termination::Clock::time_point t0) {
    output.set_expansions(expansions, {expansions}, {"open"});
    output.set_generated(nodes_.size());
    output.set_memory_bytes(words_.capacity() * sizeof(int32_t) + nodes_.capacity() * sizeof(Node));
    output.add_stat("reached", double(nodes_.size()));
    const double seconds =
        std::chrono::duration<double>(mra::sdk::Termination::Clock::now() - t0).count();
    output.set_seconds(0, seconds, 0);
  }

  const mra::sdk::DomainView& domain_;
  uint32_t resolution_ = 0, heuristic_ = 0;
  std::vector<int32_t> states_;
  std::vector<double> costs_, h_;
  std::vector<uint32_t> masks_, flags_;
  mra_successor_batch batch_{};
  std::vector<Node> nodes_;
  std::vector<int32_t> words_, current_;
  std::unordered_map<std::string, uint32_t> index_;
};

}  // namespace

MRA_SDK_PLUGINS(mra::sdk::planner<GreedyBestFirst>(
    {"template.gbfs",
     "GBFS",
     "0.1.0",
     "Greedy best-first search on one resolution: the smallest heuristic first",
     {{MRA_PARAM_STRING, "resolution", "", "the resolution to search (default: the finest)"},
      {MRA_PARAM_STRING, "heuristic", "", "the heuristic to order by (default: heuristic 0)"}}}))
