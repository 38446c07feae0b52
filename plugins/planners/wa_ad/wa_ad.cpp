// WA-AD: weighted A* with adaptive dimensionality (Gochev, Safonova & Likhachev, ICAPS 2013;
// the framework of Gochev et al., SoCS 2011) as a planner plugin, generic over mra.projection/1.
//
// The hybrid graph holds low-dimensional states (projections) everywhere except inside
// high-dimensional regions (balls in the low space's distance), where it holds full states. Each
// iteration plans in the hybrid graph (weighted A*, weight `weight`), then tracks the result in
// full dimension inside a tunnel around its projection (A*, only full states whose projection
// lies within `tunnel` of the hybrid path). A tracked path costing at most `track_weight` times
// the hybrid one is returned; otherwise a region is added (or grown) where tracking failed and
// the loop plans again. The hybrid path's cost is at most `weight` times the full optimum (the
// projection's moves never cost more than full ones, and one consistent heuristic, the low one,
// orders both kinds of state), so the result costs at most weight * track_weight times it.
#include <mra/sdk/ext/projection_view.hpp>
#include <mra/sdk/planner.hpp>
#include <mra/sdk/plugin.hpp>
#include <mra/search/indexed_heap.hpp>
#include <mra/search/state_table.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace {

// The planner's keys, read and checked at create.
struct Settings {
  double weight = 3.0, track_weight = 1.5, tunnel = 3.0, region_radius = 5.0;
  double track_search_weight = 1.0;
  bool track_low_heuristic = false;  // track_heuristic: low (else domain)
};

// What one solve found.
struct Result {
  uint32_t outcome = MRA_SOLVE_NO_PATH;
  std::vector<int32_t> path;
  uint32_t path_length = 0;
  double cost = -1.0;
  std::vector<uint64_t> expansions;  // the hybrid search's, the tracking's
  uint32_t iterations = 1;
  uint64_t generated = 0, memory_bytes = 0;
};

struct Region {
  std::vector<int32_t> centre;
  double radius;
};

// A solve ended early, with this outcome (MRA_SOLVE_*).
struct Stop {
  uint32_t outcome;
};

// One solve's tables and loop.
class Solve {
 public:
  Solve(const Settings& p, const mra::sdk::ProjectionView& projection,
        const mra::sdk::DomainView& d, const mra::sdk::Termination& t, Result& out)
      : p_(p),
        proj_(projection),
        domain_(d),
        deadline_(t),
        out_(out),
        words_(d.state_words()),
        low_(proj_.low_words()),
        batch_states_(size_t(d.max_successors()) * words_),
        batch_costs_(d.max_successors()),
        batch_h_(size_t(d.max_successors()) * d.heuristic_count()),
        batch_masks_(d.max_successors()),
        batch_flags_(d.max_successors()),
        low_states_(size_t(proj_.max_low_successors()) * low_),
        low_costs_(proj_.max_low_successors()),
        lifted_(size_t(proj_.max_lifted()) * words_),
        here_(low_),
        eval_h_(d.heuristic_count()) {
    batch_ = mra_successor_batch{sizeof(mra_successor_batch),
                                 d.max_successors(),
                                 0,
                                 d.heuristic_count(),
                                 batch_states_.data(),
                                 batch_costs_.data(),
                                 batch_h_.data(),
                                 batch_masks_.data(),
                                 batch_flags_.data()};
  }

  void solve(const int32_t* start) {
    std::vector<int32_t> low(low_);
    proj_.project(start, low.data());
    const double radius = p_.region_radius;
    regions_.push_back({low, radius});
    region_cache_.set_state_words(low_);
    proj_.goal_projection(low.data());
    regions_.push_back({low, radius});
    for (out_.iterations = 1;; ++out_.iterations) {
      if (!plan(start)) {
        out_.outcome = MRA_SOLVE_NO_PATH;
        return;
      }
      uint32_t fail_at = 0;
      if (track(start, fail_at)) return;
      add_region(fail_at);
    }
  }

  size_t region_count() const { return regions_.size(); }

 private:
  // ---- the hybrid graph: node words = [kind, state words] (low states padded with 0) ----
  static constexpr int32_t kLow = 0, kFull = 1;

  void poll() {
    const uint64_t total = out_.expansions[0] + out_.expansions[1];
    if (deadline_.over_budget(total)) throw Stop{MRA_SOLVE_EXPANSION_LIMIT};
    if ((total & 255) == 0 && deadline_.expired()) throw Stop{timed_out()};
  }

  // Membership is cached per low state (regions_ is fixed during a plan; add_region clears
  // the cache), so a low state costs the O(regions) low_distance calls once per iteration.
  bool in_region(const int32_t* low) {
    bool inserted = false;
    const uint32_t id = region_cache_.find_or_insert(low, inserted);
    if (inserted) {
      uint8_t member = 0;
      for (const Region& r : regions_)
        if (proj_.low_distance(low, r.centre.data()) <= r.radius) {
          member = 1;
          break;
        }
      region_member_.push_back(member);
    }
    return region_member_[id] != 0;
  }

  // Weighted A* over the hybrid graph; fills path_ (node ids, start first).
  bool plan(const int32_t* start) {
    nodes_.set_state_words(words_ + 1);
    g_.clear();
    parent_.clear();
    closed_.clear();
    open_.clear();
    std::vector<int32_t> key(words_ + 1, 0), low(low_);
    auto node = [&](int32_t kind, const int32_t* words, uint32_t count) {
      std::fill(key.begin(), key.end(), 0);
      key[0] = kind;
      std::copy(words, words + count, key.begin() + 1);
      bool inserted = false;
      const uint32_t id = nodes_.find_or_insert(key.data(), inserted);
      if (inserted) {
        g_.push_back(std::numeric_limits<double>::infinity());
        parent_.push_back(UINT32_MAX);
        closed_.push_back(0);
        goal_.push_back(0);
      }
      return id;
    };
    auto low_of = [&](uint32_t id, int32_t* out) {
      const int32_t* w = nodes_.words(id);
      if (w[0] == kLow)
        std::copy(w + 1, w + 1 + low_, out);
      else
        proj_.project(w + 1, out);
    };
    auto relax = [&](uint32_t from, uint32_t to, double cost, bool goal) {
      if (closed_[to] || g_[from] + cost >= g_[to]) return;
      g_[to] = g_[from] + cost;
      parent_[to] = from;
      goal_[to] = goal ? 1 : 0;
      low_of(to, low.data());
      open_.push_or_decrease(to, g_[to] + p_.weight * proj_.low_heuristic(low.data()), 0.0);
    };
    goal_.clear();
    const uint32_t s = node(kFull, start, words_);
    g_[s] = 0;
    open_.push_or_decrease(s, 0.0, 0.0);
    uint32_t start_flags = 0, space = 0;
    domain_.evaluate(start, eval_h_.data(), &space, &start_flags);
    goal_[s] = (start_flags & MRA_STATE_FLAG_GOAL) ? 1 : 0;
    std::vector<int32_t> current(words_ + 1);
    while (!open_.empty()) {
      const uint32_t id = open_.top();
      open_.pop();
      if (goal_[id]) {
        path_.clear();
        for (uint32_t i = id; i != UINT32_MAX; i = parent_[i]) path_.push_back(i);
        std::reverse(path_.begin(), path_.end());
        return true;
      }
      closed_[id] = 1;
      ++out_.expansions[0];
      poll();
      const int32_t* w = nodes_.words(id);
      std::copy(w, w + words_ + 1, current.begin());
      if (current[0] == kFull) {
        batch_.count = 0;
        domain_.expand(current.data() + 1, 0, batch_);
        for (uint32_t k = 0; k < batch_.count; ++k) {
          const int32_t* t = batch_states_.data() + size_t(k) * words_;
          const bool goal = (batch_flags_[k] & MRA_STATE_FLAG_GOAL) != 0;
          proj_.project(t, low.data());
          // A goal stays full whatever the regions: only full states are goals.
          const uint32_t to =
              goal || in_region(low.data()) ? node(kFull, t, words_) : node(kLow, low.data(), low_);
          relax(id, to, batch_costs_[k], goal);
        }
      } else {
        const uint32_t n =
            proj_.expand_low(current.data() + 1, low_states_.data(), low_costs_.data());
        for (uint32_t k = 0; k < n; ++k) {
          const int32_t* v = low_states_.data() + size_t(k) * low_;
          if (!in_region(v)) {
            relax(id, node(kLow, v, low_), low_costs_[k], false);
            continue;
          }
          // Into a region: the full states over v, at the low move's cost (no dearer than
          // any full move into them, by the projection's contract).
          const uint32_t m = proj_.lift(v, lifted_.data());
          for (uint32_t j = 0; j < m; ++j) {
            const int32_t* t = lifted_.data() + size_t(j) * words_;
            uint32_t flags = 0;
            domain_.evaluate(t, eval_h_.data(), &space, &flags);
            relax(id, node(kFull, t, words_), low_costs_[k], (flags & MRA_STATE_FLAG_GOAL) != 0);
          }
        }
      }
    }
    return false;
  }

  // Weighted A* (track_search_weight; 1: A*) in full dimension inside the tunnel around the
  // hybrid path: the weight changes how fast a path is found, never which one is accepted. True
  // (out_ filled) when it finds a path within track_weight of the hybrid one; else `fail_at` is
  // the hybrid path index where a region should go.
  bool track(const int32_t* start, uint32_t& fail_at) {
    const uint32_t n = uint32_t(path_.size());
    std::vector<std::vector<int32_t>> lows(n, std::vector<int32_t>(low_));
    bool all_full = true;
    for (uint32_t i = 0; i < n; ++i) {
      const int32_t* w = nodes_.words(path_[i]);
      if (w[0] == kLow) {
        all_full = false;
        std::copy(w + 1, w + 1 + low_, lows[i].begin());
      } else {
        proj_.project(w + 1, lows[i].data());
      }
    }
    const double hybrid_cost = g_[path_.back()];
    if (all_full) {  // the hybrid path is a full path: done
      emit_hybrid();
      return true;
    }
    // The tunnel: low states within `tunnel` of the path, each with the index of the path state
    // it was reached from (breadth-first over the low moves).
    const double width = p_.tunnel;
    tunnel_.set_state_words(low_);
    tunnel_index_.clear();
    std::vector<uint32_t> frontier;
    for (uint32_t i = 0; i < n; ++i) {
      bool inserted = false;
      const uint32_t id = tunnel_.find_or_insert(lows[i].data(), inserted);
      if (inserted) {
        tunnel_index_.push_back(i);
        frontier.push_back(id);
      }
    }
    for (size_t f = 0; f < frontier.size(); ++f) {
      poll_time();
      // A copy: find_or_insert below may move the table's words.
      std::copy(tunnel_.words(frontier[f]), tunnel_.words(frontier[f]) + low_, here_.begin());
      const uint32_t origin = tunnel_index_[frontier[f]];
      const uint32_t m = proj_.expand_low(here_.data(), low_states_.data(), low_costs_.data());
      for (uint32_t k = 0; k < m; ++k) {
        const int32_t* v = low_states_.data() + size_t(k) * low_;
        if (proj_.low_distance(v, lows[origin].data()) > width) continue;
        bool inserted = false;
        const uint32_t id = tunnel_.find_or_insert(v, inserted);
        if (!inserted) continue;
        tunnel_index_.push_back(origin);
        frontier.push_back(id);
      }
    }
    // A* over full states whose projection is in the tunnel.
    full_.set_state_words(words_);
    fg_.clear();
    fparent_.clear();
    fclosed_.clear();
    fopen_.clear();
    std::vector<int32_t> low(low_);
    // The path index a full state's projection belongs to, -1 outside the tunnel.
    auto tunnel_of = [&](const int32_t* state) -> int64_t {
      proj_.project(state, low.data());
      const uint32_t id = tunnel_.find(low.data());
      return id == mra::search::StateTable::kNone ? -1 : int64_t(tunnel_index_[id]);
    };
    bool inserted = false;
    const uint32_t s = full_.find_or_insert(start, inserted);
    fg_.push_back(0);
    fparent_.push_back(UINT32_MAX);
    fclosed_.push_back(0);
    fcost_.assign(1, 0);
    uint32_t space = 0, flags = 0;
    domain_.evaluate(start, eval_h_.data(), &space, &flags);
    // The goal flag of each full state, kept from when it was generated.
    fgoal_.assign(1, (flags & MRA_STATE_FLAG_GOAL) ? 1 : 0);
    const double track_search = p_.track_search_weight;
    const bool low_h = p_.track_low_heuristic;
    // track_heuristic: the domain's heuristic 0 or the low heuristic of the projection.
    auto track_h = [&](const int32_t* state, double domain_h) {
      if (!low_h) return domain_h;
      proj_.project(state, low.data());
      return proj_.low_heuristic(low.data());
    };
    fopen_.push_or_decrease(s, track_search * track_h(start, eval_h_[0]), 0.0);
    uint32_t reached = 0;  // the furthest path index tracking expanded
    std::vector<int32_t> current(words_);
    uint32_t goal = UINT32_MAX;
    while (!fopen_.empty()) {
      const uint32_t id = fopen_.top();
      fopen_.pop();
      std::copy(full_.words(id), full_.words(id) + words_, current.begin());
      if (fgoal_[id]) {
        goal = id;
        break;
      }
      fclosed_[id] = 1;
      ++out_.expansions[1];
      poll();
      const int64_t at = tunnel_of(current.data());
      if (at > int64_t(reached)) reached = uint32_t(at);
      batch_.count = 0;
      domain_.expand(current.data(), 0, batch_);
      for (uint32_t k = 0; k < batch_.count; ++k) {
        const int32_t* t = batch_states_.data() + size_t(k) * words_;
        if (!(batch_flags_[k] & MRA_STATE_FLAG_GOAL) && tunnel_of(t) < 0) continue;
        bool fresh = false;
        const uint32_t to = full_.find_or_insert(t, fresh);
        if (fresh) {
          fg_.push_back(std::numeric_limits<double>::infinity());
          fparent_.push_back(UINT32_MAX);
          fclosed_.push_back(0);
          fcost_.push_back(0);
          fgoal_.push_back((batch_flags_[k] & MRA_STATE_FLAG_GOAL) ? 1 : 0);
        }
        const double g = fg_[id] + batch_costs_[k];
        if (fclosed_[to] || g >= fg_[to]) continue;
        fg_[to] = g;
        fparent_[to] = id;
        fcost_[to] = batch_costs_[k];
        fopen_.push_or_decrease(
            to, g + track_search * track_h(t, batch_h_[size_t(k) * batch_.heuristic_count]), 0.0);
      }
    }
    const double bound = p_.track_weight * hybrid_cost;
    if (goal != UINT32_MAX && fg_[goal] <= bound * (1 + 1e-12)) {
      std::vector<uint32_t> chain;
      for (uint32_t i = goal; i != UINT32_MAX; i = fparent_[i]) chain.push_back(i);
      std::reverse(chain.begin(), chain.end());
      out_.path.clear();
      out_.cost = 0;
      for (uint32_t i : chain) {
        out_.path.insert(out_.path.end(), full_.words(i), full_.words(i) + words_);
        out_.cost += fcost_[i];
      }
      out_.path_length = uint32_t(chain.size());
      finish();
      return true;
    }
    if (goal == UINT32_MAX) {
      fail_at = std::min(reached + 1, n - 1);
      return false;
    }
    // Found, but too dear: where along the path it first fell behind the bound.
    fail_at = n / 2;
    for (uint32_t i = goal; i != UINT32_MAX; i = fparent_[i]) {
      const int64_t at = tunnel_of(full_.words(i));
      if (at >= 0 && fg_[i] > p_.track_weight * g_[path_[size_t(at)]])
        fail_at = std::min(fail_at, uint32_t(at));
    }
    return false;
  }

  void poll_time() {
    if (deadline_.expired()) throw Stop{timed_out()};
  }

  uint32_t timed_out() const {
    return deadline_.stop_requested() ? MRA_SOLVE_STOPPED : MRA_SOLVE_TIMEOUT;
  }

  void add_region(uint32_t at) {
    region_cache_.clear();
    region_member_.clear();
    std::vector<int32_t> centre(low_);
    const int32_t* w = nodes_.words(path_[at]);
    if (w[0] == kLow)
      std::copy(w + 1, w + 1 + low_, centre.begin());
    else
      proj_.project(w + 1, centre.data());
    const double radius = p_.region_radius;
    for (Region& r : regions_)
      if (proj_.low_distance(centre.data(), r.centre.data()) <= r.radius) {
        r.radius += radius;  // tracking failed inside it: grow it
        return;
      }
    regions_.push_back({centre, radius});
  }

  void emit_hybrid() {
    out_.path.clear();
    out_.cost = g_[path_.back()];
    for (uint32_t id : path_) {
      const int32_t* w = nodes_.words(id);
      out_.path.insert(out_.path.end(), w + 1, w + 1 + words_);
    }
    out_.path_length = uint32_t(path_.size());
    finish();
  }

  void finish() {
    out_.outcome = MRA_SOLVE_SOLVED;
    out_.generated = nodes_.size() + full_.size();
    out_.memory_bytes = nodes_.memory_bytes() + full_.memory_bytes() + tunnel_.memory_bytes();
  }

  const Settings& p_;
  const mra::sdk::ProjectionView& proj_;
  const mra::sdk::DomainView& domain_;
  const mra::sdk::Termination& deadline_;
  Result& out_;
  const uint32_t words_, low_;
  std::vector<int32_t> batch_states_;
  std::vector<double> batch_costs_, batch_h_;
  std::vector<uint32_t> batch_masks_, batch_flags_;
  mra_successor_batch batch_{};
  std::vector<int32_t> low_states_;
  std::vector<double> low_costs_;
  std::vector<int32_t> lifted_, here_;
  std::vector<double> eval_h_;
  std::vector<Region> regions_;
  mra::search::StateTable region_cache_;
  std::vector<uint8_t> region_member_;
  // The hybrid search.
  mra::search::StateTable nodes_;
  std::vector<double> g_;
  std::vector<uint32_t> parent_, path_;
  std::vector<uint8_t> closed_, goal_;
  mra::search::IndexedHeap open_;
  // The tracking search.
  mra::search::StateTable tunnel_, full_;
  std::vector<uint32_t> tunnel_index_, fparent_;
  std::vector<double> fg_, fcost_;
  std::vector<uint8_t> fclosed_, fgoal_;
  mra::search::IndexedHeap fopen_;
};

// `value` as a number of at least `low` (`strict`: more than), or an error naming the key.
double at_least(const mra::sdk::Config& config, const char* key, double fallback, double low,
                bool strict) {
  const mra::sdk::Config value = config.get(key);
  if (value.is_null()) return fallback;
  const double v = value.as_double();
  if (strict ? !(v > low) : v < low)
    value.fail(std::string("must be ") + (strict ? "> " : ">= ") + std::to_string(int(low)) +
               ", got " + value.as_string());
  return v;
}

class WaAdPlanner {
 public:
  WaAdPlanner(const mra::sdk::Config& config, const mra::sdk::DomainView& domain,
              const mra::sdk::Host& /*host*/)
      : domain_(domain), projection_(domain, "algorithm 'wa_ad'") {
    config.reject_unknown_keys({"weight", "track_weight", "tunnel", "region_radius",
                                "track_search_weight", "track_heuristic"});
    settings_.weight = at_least(config, "weight", 3.0, 1.0, false);
    settings_.track_weight = at_least(config, "track_weight", 1.5, 1.0, false);
    settings_.tunnel = at_least(config, "tunnel", 3.0, 0.0, true);
    settings_.region_radius = at_least(config, "region_radius", 5.0, 0.0, true);
    settings_.track_search_weight = at_least(config, "track_search_weight", 1.0, 1.0, false);
    const mra::sdk::Config heuristic = config.get("track_heuristic");
    if (!heuristic.is_null()) {
      if (!heuristic.is_scalar())
        heuristic.fail("expected domain or low, got " +
                       std::string(heuristic.is_sequence() ? "a list" : "a mapping"));
      const std::string h = heuristic.as_string();
      if (h != "domain" && h != "low") heuristic.fail("expected domain or low, got '" + h + "'");
      settings_.track_low_heuristic = h == "low";
    }
  }

  // Full moves only (resolution 0); the hybrid search's expansions, then the tracking's.
  mra_planner_info info() const { return {sizeof(mra_planner_info), MRA_PATH_STATES, 1u, 2}; }

  void solve(const int32_t* start, const mra::sdk::Termination& termination,
             mra::sdk::Output& output) {
    const auto t0 = std::chrono::steady_clock::now();
    Result out;
    out.expansions.assign(2, 0);
    try {
      Solve run(settings_, projection_, domain_, termination, out);
      run.solve(start);
      output.add_stat("regions", double(run.region_count()));
    } catch (const Stop& stop) {
      out.outcome = stop.outcome;
    }
    output.set_seconds(
        0, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0);
    output.set_outcome(out.outcome);
    output.set_expansions(out.expansions[0] + out.expansions[1], out.expansions,
                          {"hybrid", "track"});
    output.set_iterations(out.iterations);
    output.set_generated(out.generated);
    output.set_memory_bytes(out.memory_bytes);
    if (out.outcome == MRA_SOLVE_SOLVED)
      output.set_path(out.path.data(), out.path_length, out.cost);
  }

 private:
  const mra::sdk::DomainView& domain_;
  mra::sdk::ProjectionView projection_;
  Settings settings_;
};

}  // namespace

MRA_SDK_PLUGINS(mra::sdk::planner<WaAdPlanner>(
    {"wa_ad",
     "WA-AD",
     "0.2.0",
     "Weighted A* with adaptive dimensionality over the domain's mra.projection/1",
     {{MRA_PARAM_NUMBER, "weight", "3", "weight of the hybrid search (>= 1)", true},
      {MRA_PARAM_NUMBER, "track_weight", "1.5",
       "a tracked path may cost this times the hybrid one (>= 1)", true},
      {MRA_PARAM_NUMBER, "tunnel", "3", "width of the tracking tunnel, in low distance (> 0)",
       true},
      {MRA_PARAM_NUMBER, "region_radius", "5",
       "radius a high-dimensional region starts with and grows by (> 0)", true},
      {MRA_PARAM_NUMBER, "track_search_weight", "1", "weight of the tracking search (>= 1)", true},
      {MRA_PARAM_STRING, "track_heuristic", "domain",
       "the tracking search's heuristic: domain (heuristic 0) or low"}}}))
