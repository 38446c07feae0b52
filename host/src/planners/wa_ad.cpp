// WA-AD: weighted A* with adaptive dimensionality (Gochev, Safonova & Likhachev, ICAPS 2013;
// the framework of Gochev et al., SoCS 2011), generic over mra.projection/1.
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
#include "planners/continuous_space.hpp"
#include "planners/planner.hpp"
#include "yaml_reader.hpp"

#include <mra/abi/ext/projection.h>
#include <mra/search/indexed_heap.hpp>
#include <mra/search/state_table.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace mra::host {
namespace {

// The domain's mra.projection/1, every value checked.
class Projection {
 public:
  static std::unique_ptr<Projection> find(const loader::AbiDomain& domain) {
    const mra_domain* raw = domain.raw();
    if (!raw->get_extension) return nullptr;
    auto* ext = static_cast<const mra_projection_extension*>(
        raw->get_extension(raw, MRA_EXTENSION_PROJECTION));
    if (!ext) return nullptr;
    std::unique_ptr<Projection> p(new Projection(domain, *ext));
    // The pointers are read only once struct_size is known to cover them all.
    if (!covers(ext->struct_size, offsetof(mra_projection_extension, goal_projection),
                sizeof(ext->goal_projection)) ||
        !ext->get_info || !ext->project || !ext->lift || !ext->expand_low || !ext->low_heuristic ||
        !ext->low_distance || !ext->goal_projection)
      p->bad("get_extension",
             "a function is missing (struct_size " + std::to_string(ext->struct_size) + ")");
    mra_projection_info info{sizeof(info), 0, 0, 0};
    p->check(ext->get_info(raw, &info), "get_info");
    if (info.low_words < 1 || info.low_words > domain.state_words())
      p->bad("get_info", "low_words " + std::to_string(info.low_words) + " is not in 1.." +
                             std::to_string(domain.state_words()));
    if (info.max_low_successors < 1 || info.max_low_successors > 1u << 20 || info.max_lifted < 1 ||
        info.max_lifted > 1u << 20)
      p->bad("get_info", "max_low_successors " + std::to_string(info.max_low_successors) +
                             " or max_lifted " + std::to_string(info.max_lifted) +
                             " is not in 1..2^20");
    p->info_ = info;
    return p;
  }
  uint32_t low_words() const { return info_.low_words; }
  uint32_t max_low_successors() const { return info_.max_low_successors; }
  uint32_t max_lifted() const { return info_.max_lifted; }

  void project(const int32_t* state, int32_t* low) const {
    check(ext_.project(domain_.raw(), state, low), "project");
  }
  // `scratch` holds low_words() values: each lifted state's projection is checked against `low`.
  uint32_t lift(const int32_t* low, int32_t* states, int32_t* scratch) const {
    uint32_t count = 0;
    check(ext_.lift(domain_.raw(), low, info_.max_lifted, states, &count), "lift");
    if (count > info_.max_lifted) bad("lift", "count " + std::to_string(count) + " past capacity");
    const uint32_t words = domain_.state_words();
    for (uint32_t i = 0; i < count; ++i) {
      const int32_t* state = states + size_t(i) * words;
      project(state, scratch);
      if (!std::equal(scratch, scratch + info_.low_words, low))
        bad("lift", "state " + domain_.state_to_text(state) +
                        " does not project back onto the low state it was lifted from");
    }
    return count;
  }
  uint32_t expand_low(const int32_t* low, int32_t* states, double* costs) const {
    uint32_t count = 0;
    check(ext_.expand_low(domain_.raw(), low, info_.max_low_successors, states, costs, &count),
          "expand_low");
    if (count > info_.max_low_successors)
      bad("expand_low", "count " + std::to_string(count) + " past capacity");
    for (uint32_t i = 0; i < count; ++i)
      if (!std::isfinite(costs[i]) || !(costs[i] > 0))
        bad("expand_low", "a cost that is not finite and > 0");
    return count;
  }
  double low_heuristic(const int32_t* low) const {
    double h = -1;
    check(ext_.low_heuristic(domain_.raw(), low, &h), "low_heuristic");
    if (!std::isfinite(h) || h < 0) bad("low_heuristic", "a value that is not finite and >= 0");
    return h;
  }
  double low_distance(const int32_t* a, const int32_t* b) const {
    double d = -1;
    check(ext_.low_distance(domain_.raw(), a, b, &d), "low_distance");
    if (!std::isfinite(d) || d < 0) bad("low_distance", "a value that is not finite and >= 0");
    return d;
  }
  void goal_projection(int32_t* low) const {
    check(ext_.goal_projection(domain_.raw(), low), "goal_projection");
  }

 private:
  Projection(const loader::AbiDomain& domain, const mra_projection_extension& ext)
      : domain_(domain), ext_(ext) {}
  void check(mra_status status, const char* call) const {
    if (status != MRA_OK)
      throw loader::PluginError(extension_failure(domain_, MRA_EXTENSION_PROJECTION, call, status));
  }
  [[noreturn]] void bad(const char* call, const std::string& what) const {
    throw loader::PluginError(domain_.name() + ": " + MRA_EXTENSION_PROJECTION + " " + call + ": " +
                              what);
  }
  const loader::AbiDomain& domain_;
  const mra_projection_extension& ext_;
  mra_projection_info info_{};
};

struct Region {
  std::vector<int32_t> centre;
  double radius;
};

struct Stop {
  TrialStatus status;
};

class WaAdPlanner : public Planner {
 public:
  WaAdPlanner(const PlannerConfig& config, std::unique_ptr<Projection> projection)
      : config_(config), projection_(std::move(projection)) {}

  PlannerResult solve(const int32_t* start, const TrialContext& context,
                      const Termination& termination) override {
    PlannerResult out;
    const auto t0 = Clock::now();
    try {
      Solve run(*this, context.domain, termination, t0, out);
      run.solve(start);
      out.search_seconds = since(t0);
    } catch (const Stop& stop) {
      out.status = stop.status;
      out.search_seconds = since(t0);
      out.path.clear();
    } catch (const std::bad_alloc&) {
      throw;  // ends the trial as out_of_memory
    } catch (const std::exception& ex) {
      out.status = TrialStatus::kError;
      out.error = ex.what();
      out.path.clear();
    }
    // An unsolved search counts its work too (finish() sums it for a solved one).
    if (out.status != TrialStatus::kSolved) {
      out.total_expansions = 0;
      for (uint64_t e : out.expansions) out.total_expansions += e;
    }
    return out;
  }

  uint32_t path_resolutions() const override { return 1u; }  // full moves only: resolution 0

 private:
  // One solve's tables and loop.
  class Solve {
   public:
    Solve(const WaAdPlanner& p, const loader::AbiDomain& d, const Termination& t,
          Clock::time_point t0, PlannerResult& out)
        : p_(p),
          proj_(*p.projection_),
          domain_(d),
          deadline_(t, t0),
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
          lift_check_(low_),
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
      out_.expansions.assign(2, 0);
    }

    void solve(const int32_t* start) {
      std::vector<int32_t> low(low_);
      proj_.project(start, low.data());
      const double radius = p_.config_.options.at("region_radius");
      regions_.push_back({low, radius});
      region_cache_.set_state_words(low_);
      proj_.goal_projection(low.data());
      regions_.push_back({low, radius});
      for (out_.iterations = 1;; ++out_.iterations) {
        if (!plan(start)) {
          out_.status = TrialStatus::kNoPath;
          return;
        }
        uint32_t fail_at = 0;
        if (track(start, fail_at)) return;
        add_region(fail_at);
      }
    }

   private:
    // ---- the hybrid graph: node words = [kind, state words] (low states padded with 0) ----
    static constexpr int32_t kLow = 0, kFull = 1;

    void poll() {
      const uint64_t total = out_.expansions[0] + out_.expansions[1];
      if (deadline_.over_budget(total)) throw Stop{TrialStatus::kExpansionLimit};
      if ((total & 255) == 0 && deadline_.expired()) throw Stop{TrialStatus::kTimeout};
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
        open_.push_or_decrease(to, g_[to] + p_.config_.weight * proj_.low_heuristic(low.data()),
                               0.0);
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
            const uint32_t to = goal || in_region(low.data()) ? node(kFull, t, words_)
                                                              : node(kLow, low.data(), low_);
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
            const uint32_t m = proj_.lift(v, lifted_.data(), lift_check_.data());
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
      const double width = p_.config_.options.at("tunnel");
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
        return id == search::StateTable::kNone ? -1 : int64_t(tunnel_index_[id]);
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
      const double track_search = p_.config_.options.at("track_search_weight");
      const bool low_h = p_.config_.options.at("track_low_heuristic") != 0;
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
      const double bound = p_.config_.options.at("track_weight") * hybrid_cost;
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
        if (at >= 0 && fg_[i] > p_.config_.options.at("track_weight") * g_[path_[size_t(at)]])
          fail_at = std::min(fail_at, uint32_t(at));
      }
      return false;
    }

    void poll_time() {
      if (deadline_.expired()) throw Stop{TrialStatus::kTimeout};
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
      const double radius = p_.config_.options.at("region_radius");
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
      out_.status = TrialStatus::kSolved;
      out_.total_expansions = out_.expansions[0] + out_.expansions[1];
      out_.generated = nodes_.size() + full_.size();
      out_.memory_bytes = nodes_.memory_bytes() + full_.memory_bytes() + tunnel_.memory_bytes();
    }

    const WaAdPlanner& p_;
    const Projection& proj_;
    const loader::AbiDomain& domain_;
    const Deadline deadline_;
    PlannerResult& out_;
    const uint32_t words_, low_;
    std::vector<int32_t> batch_states_;
    std::vector<double> batch_costs_, batch_h_;
    std::vector<uint32_t> batch_masks_, batch_flags_;
    mra_successor_batch batch_{};
    std::vector<int32_t> low_states_;
    std::vector<double> low_costs_;
    std::vector<int32_t> lifted_, lift_check_, here_;
    std::vector<double> eval_h_;
    std::vector<Region> regions_;
    search::StateTable region_cache_;
    std::vector<uint8_t> region_member_;
    // The hybrid search.
    search::StateTable nodes_;
    std::vector<double> g_;
    std::vector<uint32_t> parent_, path_;
    std::vector<uint8_t> closed_, goal_;
    search::IndexedHeap open_;
    // The tracking search.
    search::StateTable tunnel_, full_;
    std::vector<uint32_t> tunnel_index_, fparent_;
    std::vector<double> fg_, fcost_;
    std::vector<uint8_t> fclosed_, fgoal_;
    search::IndexedHeap fopen_;
  };

  const PlannerConfig& config_;
  std::unique_ptr<Projection> projection_;
};

void parse_wa_ad(const Reader& r, PlannerConfig& p, const std::string&) {
  auto at_least = [&](const char* key, double fallback, double low, bool strict) {
    const double v = r.number(key, fallback);
    if (strict ? !(v > low) : v < low)
      r.fail(r.get(key), r.key_path(key) + ": must be " + (strict ? "> " : ">= ") +
                             std::to_string(int(low)) + ", got " + r.get(key).Scalar());
    return v;
  };
  p.weight = at_least("weight", 3.0, 1.0, false);
  p.options["track_weight"] = at_least("track_weight", 1.5, 1.0, false);
  p.options["tunnel"] = at_least("tunnel", 3.0, 0.0, true);
  p.options["region_radius"] = at_least("region_radius", 5.0, 0.0, true);
  p.options["track_search_weight"] = at_least("track_search_weight", 1.0, 1.0, false);
  const YAML::Node heuristic = r.get("track_heuristic");
  if (heuristic &&
      (!heuristic.IsScalar() || (heuristic.Scalar() != "domain" && heuristic.Scalar() != "low")))
    r.fail(heuristic, r.key_path("track_heuristic") + ": expected domain or low, got '" +
                          Reader::scalar_text(heuristic) + "'");
  p.options["track_low_heuristic"] = heuristic && heuristic.Scalar() == "low" ? 1.0 : 0.0;
}

std::unique_ptr<Planner> create_wa_ad(const PlannerConfig& config, const PlannerEnv& env) {
  std::unique_ptr<Projection> projection =
      require_extension(config, env.domain, MRA_EXTENSION_PROJECTION,
                        [](const loader::AbiDomain& domain) { return Projection::find(domain); });
  return std::make_unique<WaAdPlanner>(config, std::move(projection));
}

}  // namespace

std::vector<PlannerKind> wa_ad_planner_kinds() {
  return {{"wa_ad",
           "WA-AD",
           {"weight", "track_weight", "tunnel", "region_radius", "track_search_weight",
            "track_heuristic"},
           {"weight", "track_weight", "tunnel", "region_radius", "track_search_weight"},
           parse_wa_ad,
           create_wa_ad}};
}

}  // namespace mra::host
