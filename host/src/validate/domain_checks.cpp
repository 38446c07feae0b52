// The domain checks of `mra validate`: the instance, its problems, and what sampled expansions
// return (bounds, determinism, costs, heuristics, space masks, goals, consistency), and the
// optional extensions the domain offers.
//
// The sampled checks call the vtable directly instead of through AbiDomain::expand: AbiDomain
// refuses a bad value at the first one, while a check wants to see the value and say which rule
// it breaks.
#include "planners/continuous_space.hpp"
#include "text.hpp"
#include "validate/checks.hpp"

#include <mra/abi/draft/lazy_edges.h>
#include <mra/abi/draft/trajectory_file.h>
#include <mra/abi/ext/dense_index.h>
#include <mra/abi/ext/post_process.h>
#include <mra/abi/ext/projection.h>
#include <mra/abi/ext/render_png.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace mra::host::validate {
namespace {

using loader::AbiDomain;
using loader::Plugin;
using loader::PluginError;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct DomainDeleter {
  void operator()(AbiDomain* d) const {
    Crumb crumb("destroy");
    delete d;
  }
};
using DomainPtr = std::unique_ptr<AbiDomain, DomainDeleter>;

// "FILE:LINE: " of a node of `source` (else of the section), or "" without an experiment.
std::string where_prefix(const Context& c, const ConfigSource& source,
                         const mra_config_node* node) {
  return c.experiment ? source.where(node) + ": " : "";
}

DomainPtr make_domain(const Context& c, const Plugin& plugin) {
  Crumb crumb("create or get_info");
  try {
    return DomainPtr(new AbiDomain(plugin, *c.domain_config.tree, host_of(c)));
  } catch (const PluginError& e) {
    throw PluginError(where_prefix(c, c.domain_config, e.node()) + "domain.config: " + e.what());
  }
}

std::string last_error_of(const AbiDomain& d) {
  std::vector<char> text(1024, '\0');
  mra_error error{sizeof(mra_error), mra_message_buffer{text.data(), text.size()}, nullptr};
  {
    Crumb crumb("last_error");
    d.raw()->last_error(d.raw(), &error);
  }
  text.back() = '\0';
  return printable(text.data(), 300);
}

// "the plugin's message (status name)" for a failed raw call.
std::string failure_text(const AbiDomain& d, mra_status status) {
  const std::string message = last_error_of(d);
  return (message.empty() ? "" : message + " ") + "(\"" + loader::status_name(status) + "\")";
}

std::string words_text(const int32_t* state, uint32_t words) {
  std::string s = "{";
  for (uint32_t i = 0; i < words; ++i) s += (i ? ", " : "") + std::to_string(state[i]);
  return s + "}";
}

std::string state_text(const AbiDomain& d, const int32_t* state) {
  Crumb crumb("state_to_text of state " + words_text(state, d.state_words()));
  return d.state_to_text(state);
}

std::string resolution_text(const AbiDomain& d, uint32_t r) {
  std::vector<std::string> names = d.resolution_names();
  return "resolution " + std::to_string(r) + " (\"" + (r < names.size() ? names[r] : "?") + "\")";
}

std::string list_text(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

uint32_t mask_limit(const AbiDomain& d) {
  return d.resolution_count() >= 32 ? 0xffffffffu : (1u << d.resolution_count()) - 1u;
}

// A host-side successor batch whose arrays continue past `capacity` with guard entries filled
// with a canary, so a plugin that writes past capacity damages only the guard, where it shows.
class Batch {
 public:
  static constexpr uint32_t kGuard = 16;
  static constexpr unsigned char kCanary = 0xA5;

  Batch(uint32_t capacity, uint32_t words, uint32_t heuristics)
      : words_(words),
        hc_(heuristics),
        states_(size_t{capacity + kGuard} * words),
        costs_(capacity + kGuard),
        heuristics_(size_t{capacity + kGuard} * heuristics),
        masks_(capacity + kGuard),
        flags_(capacity + kGuard) {
    raw_.struct_size = sizeof(mra_successor_batch);
    raw_.capacity = capacity;
    raw_.heuristic_count = heuristics;
    reset();
  }
  void reset() {
    fill(states_);
    fill(costs_);
    fill(heuristics_);
    fill(masks_);
    fill(flags_);
    raw_.count = 0;
    raw_.heuristic_count = hc_;
    raw_.states = states_.data();
    raw_.costs = costs_.data();
    raw_.heuristics = heuristics_.data();
    raw_.space_masks = masks_.data();
    raw_.flags = flags_.data();
  }
  mra_successor_batch* raw() { return &raw_; }
  uint32_t capacity() const { return raw_.capacity; }
  uint32_t count() const { return raw_.count; }
  // What can be read safely: a count past capacity is the plugin's bug, reported elsewhere.
  uint32_t readable() const { return std::min(raw_.count, raw_.capacity); }
  const int32_t* state(uint32_t i) const { return states_.data() + size_t{i} * words_; }
  double cost(uint32_t i) const { return costs_[i]; }
  double h(uint32_t i, uint32_t k = 0) const { return heuristics_[size_t{i} * hc_ + k]; }
  uint32_t mask(uint32_t i) const { return masks_[i]; }
  uint32_t flags(uint32_t i) const { return flags_[i]; }
  // The arrays whose guard entries were overwritten, or "".
  std::string damaged() const {
    std::string out;
    auto check = [&](const auto& v, size_t per_entry, const char* name) {
      if (!intact(v, size_t{raw_.capacity} * per_entry))
        out += (out.empty() ? "" : ", ") + std::string(name);
    };
    check(states_, words_, "states");
    check(costs_, 1, "costs");
    check(heuristics_, hc_, "heuristics");
    check(masks_, 1, "space_masks");
    check(flags_, 1, "flags");
    return out;
  }
  // The first difference between two batches of the same expansion, or "".
  std::string difference(const Batch& o, const AbiDomain& d) const {
    if (count() != o.count())
      return "count " + std::to_string(count()) + " vs " + std::to_string(o.count());
    for (uint32_t i = 0; i < readable(); ++i) {
      std::string at = "successor " + std::to_string(i);
      if (std::memcmp(state(i), o.state(i), words_ * sizeof(int32_t)) != 0)
        return at + ": state " + state_text(d, state(i)) + " vs " + state_text(d, o.state(i));
      at += " (" + state_text(d, state(i)) + ")";
      if (std::memcmp(&costs_[i], &o.costs_[i], sizeof(double)) != 0)
        return at + ": cost " + num(cost(i), 17) + " vs " + num(o.cost(i), 17);
      for (uint32_t k = 0; k < hc_; ++k)
        if (std::memcmp(&heuristics_[size_t{i} * hc_ + k], &o.heuristics_[size_t{i} * hc_ + k],
                        sizeof(double)) != 0)
          return at + ": heuristic " + std::to_string(k) + " " + num(h(i, k), 17) + " vs " +
                 num(o.h(i, k), 17);
      if (mask(i) != o.mask(i))
        return at + ": space mask " + std::to_string(mask(i)) + " vs " + std::to_string(o.mask(i));
      if (flags(i) != o.flags(i))
        return at + ": flags " + std::to_string(flags(i)) + " vs " + std::to_string(o.flags(i));
    }
    return "";
  }

 private:
  template <class T>
  static void fill(std::vector<T>& v) {
    std::memset(static_cast<void*>(v.data()), kCanary, v.size() * sizeof(T));
  }
  template <class T>
  static bool intact(const std::vector<T>& v, size_t from) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
    for (size_t i = from * sizeof(T); i < v.size() * sizeof(T); ++i)
      if (bytes[i] != kCanary) return false;
    return true;
  }

  uint32_t words_, hc_;
  std::vector<int32_t> states_;
  std::vector<double> costs_, heuristics_;
  std::vector<uint32_t> masks_, flags_;
  mra_successor_batch raw_{};
};

Batch make_batch(const AbiDomain& d, uint32_t capacity) {
  return Batch(capacity, d.state_words(), d.heuristic_count());
}

mra_status expand(const AbiDomain& d, const int32_t* state, uint32_t r, Batch& batch) {
  batch.reset();
  Crumb crumb("expand of state " + words_text(state, d.state_words()) + " at " +
              resolution_text(d, r) + " with capacity " + std::to_string(batch.capacity()));
  return d.raw()->expand(d.raw(), state, r, batch.raw());
}

struct Evaluation {
  std::vector<double> h;
  uint32_t mask = 0, flags = 0;
};

// Raw evaluate of one state; a failed call throws, with the plugin's message.
Evaluation evaluate(const AbiDomain& d, const int32_t* state) {
  Evaluation e;
  e.h.assign(d.heuristic_count(), std::numeric_limits<double>::quiet_NaN());
  mra_status status;
  {
    Crumb crumb("evaluate of state " + words_text(state, d.state_words()));
    status = d.raw()->evaluate(d.raw(), state, 1, e.h.data(), &e.mask, &e.flags);
  }
  if (status != MRA_OK)
    throw PluginError("evaluate of " + state_text(d, state) +
                      " failed: " + failure_text(d, status));
  return e;
}

std::vector<AbiDomain::Problem> load_problems(const Context& c, AbiDomain& d) {
  uint32_t count = 0;
  {
    Crumb crumb("load_problems");
    try {
      count = d.load_problems(*c.experiment->problems.tree);
    } catch (const PluginError& e) {
      throw PluginError(where_prefix(c, c.experiment->problems, e.node()) +
                        "problems: " + e.what());
    }
  }
  std::vector<AbiDomain::Problem> problems;
  for (uint32_t i = 0; i < count; ++i) {
    Crumb crumb("problem_get of problem " + std::to_string(i));
    problems.push_back(d.problem(i));
  }
  return problems;
}

// The domain instance and its problems, made once per child and shared by the checks it runs
// one after another, so a large map and its problems load once (release_shared_domain destroys
// the instance before the child unloads the plugin).
struct Shared {
  const Plugin* plugin = nullptr;
  DomainPtr domain;
  std::optional<std::vector<AbiDomain::Problem>> problems;
};
Shared g_shared;

AbiDomain& shared_domain(const Context& c, const Plugin& plugin) {
  if (!g_shared.domain || g_shared.plugin != &plugin) {
    g_shared.problems.reset();
    g_shared.domain.reset();
    g_shared.domain = make_domain(c, plugin);
    g_shared.plugin = &plugin;
  }
  return *g_shared.domain;
}

// The problems of the shared instance `d`, loaded on first need.
const std::vector<AbiDomain::Problem>& shared_problems(const Context& c, AbiDomain& d) {
  if (g_shared.domain.get() != &d) throw std::logic_error("shared_problems of another instance");
  if (!g_shared.problems) g_shared.problems = load_problems(c, d);
  return *g_shared.problems;
}

void set_problem(AbiDomain& d, uint32_t index) {
  Crumb crumb("set_problem of problem " + std::to_string(index));
  try {
    d.set_problem(index);
  } catch (const PluginError& e) {
    throw PluginError("problem " + std::to_string(index) + ": " + e.what());
  }
}

// One sampled expansion: `state` expanded at `resolution` while `problem` was current.
struct Sample {
  uint32_t problem = 0;
  const int32_t* state = nullptr;
  uint32_t resolution = 0;
};

// Samples states by seeded random walks from the problems' starts, over every resolution whose
// space holds the current state (MRA* never expands a state at a resolution whose space does not
// hold it). A walk ends at a state that lies in no space (a goal with space mask 0). Each
// expansion is one sample; `visit` sees it with the batch it produced and returns a verdict to
// stop early. Every check's child walks the same way, from the same seed.
class Walker {
 public:
  Walker(const Context& c, AbiDomain& d) : c_(c), d_(d), problems_(shared_problems(c, d)) {}

  // Returns a FAIL verdict from the walk itself or from `visit`, or nullopt when done.
  template <class Visit>
  std::optional<Verdict> walk(Visit&& visit) {
    if (problems_.empty()) return fail("the experiment's problems gave no problems");
    const uint32_t samples = c_.options.samples, n = static_cast<uint32_t>(problems_.size());
    const uint32_t walk_length = std::clamp<uint32_t>(samples / n, 8, 50);
    const uint32_t rc = d_.resolution_count(), limit = mask_limit(d_);
    std::mt19937_64 rng(1);
    Batch batch = make_batch(d_, d_.max_successors());
    std::vector<int32_t> state;
    per_resolution_.assign(rc, 0);
    uint32_t at_cycle_start = 0;
    for (uint32_t next_problem = 0; expansions_ < samples; ++next_problem) {
      const uint32_t p = next_problem % n;
      if (p == 0) {
        if (next_problem > 0 && expansions_ == at_cycle_start)
          return fail("no problem's start can be expanded: every start has space mask 0");
        at_cycle_start = expansions_;
      }
      set_problem(d_, p);
      state = problems_[p].start;
      uint32_t mask = evaluate(d_, state.data()).mask & limit;
      for (uint32_t step = 0; step < walk_length && expansions_ < samples; ++step) {
        std::vector<uint32_t> choices;
        for (uint32_t r = 0; r < rc; ++r)
          if ((mask >> r) & 1u) choices.push_back(r);
        if (choices.empty()) break;
        const uint32_t r = choices[rng() % choices.size()];
        mra_status status = expand(d_, state.data(), r, batch);
        if (status == MRA_ERROR_BUFFER_TOO_SMALL)
          return fail(
              "expand of " + state_text(d_, state.data()) + " at " + resolution_text(d_, r) +
              " returned \"buffer too small\" with capacity = " + "max_successors (" +
              std::to_string(d_.max_successors()) + "): get_info's max_successors is too small");
        if (status != MRA_OK)
          return fail("expand of " + state_text(d_, state.data()) + " at " +
                      resolution_text(d_, r) + " failed: " + failure_text(d_, status));
        ++expansions_;
        ++per_resolution_[r];
        successors_ += batch.readable();
        if (std::optional<Verdict> stop = visit(Sample{p, state.data(), r}, batch)) return stop;
        std::vector<uint32_t> next;
        for (uint32_t i = 0; i < batch.readable(); ++i)
          if (batch.mask(i) & limit) next.push_back(i);
        if (next.empty()) break;
        const uint32_t pick = next[rng() % next.size()];
        state.assign(batch.state(pick), batch.state(pick) + d_.state_words());
        mask = batch.mask(pick) & limit;
      }
    }
    return std::nullopt;
  }

  uint64_t successors() const { return successors_; }
  std::string coverage() const {
    std::vector<std::string> names = d_.resolution_names();
    std::string out;
    for (size_t r = 0; r < per_resolution_.size(); ++r)
      out += (r ? ", " : "") + names[r] + ": " + std::to_string(per_resolution_[r]);
    return out;
  }
  // "200 sampled expansions (412 successors) from 3 problem(s)"
  std::string summary() const {
    return std::to_string(expansions_) + " sampled expansions (" + std::to_string(successors_) +
           " successors) from " + std::to_string(problems_.size()) + " problem(s)";
  }

 private:
  const Context& c_;
  AbiDomain& d_;
  const std::vector<AbiDomain::Problem>& problems_;
  uint32_t expansions_ = 0;
  uint64_t successors_ = 0;
  std::vector<uint32_t> per_resolution_;
};

std::string expansion_text(const AbiDomain& d, const Sample& s) {
  return "expand of " + state_text(d, s.state) + " at " + resolution_text(d, s.resolution);
}

using Stop = std::optional<Verdict>;

}  // namespace

// ---- The instance and its problems -------------------------------------------------------------

Verdict check_domain_create(const Context& c, const Plugin* plugin) {
  const mra_domain_factory& factory = plugin->domain_factory();
  const mra_config view = c.domain_config.tree->view();
  std::vector<char> message(1024, '\0');
  mra_error error{sizeof(mra_error), mra_message_buffer{message.data(), message.size()}, nullptr};
  mra_domain* raw = nullptr;
  mra_status status;
  {
    Crumb crumb("create");
    status = factory.create(&factory, host_of(c).raw(), plugin->id().c_str(), &view, &raw, &error);
  }
  message.back() = '\0';
  if (status != MRA_OK || !raw) {
    std::string why = printable(message.data(), 300);
    if (why.empty())
      why = status == MRA_OK ? "returned ok but no instance" : loader::status_name(status);
    if (!c.experiment)
      return warn("create with an empty config failed: " + why + "; pass --experiment");
    return fail(c.domain_config.where(error.node) + ": domain.config: create failed: " + why);
  }
  if (raw->struct_size < sizeof(mra_domain))
    return fail("the instance's vtable struct_size " + std::to_string(raw->struct_size) +
                " is below the ABI 3.0 vtable's " + std::to_string(sizeof(mra_domain)) +
                " bytes (set it to sizeof(mra_domain))");
  std::vector<std::string> missing;
  if (!raw->get_info) missing.push_back("get_info");
  if (!raw->load_problems) missing.push_back("load_problems");
  if (!raw->problem_get) missing.push_back("problem_get");
  if (!raw->set_problem) missing.push_back("set_problem");
  if (!raw->expand) missing.push_back("expand");
  if (!raw->evaluate) missing.push_back("evaluate");
  if (!raw->state_to_text) missing.push_back("state_to_text");
  if (!raw->last_error) missing.push_back("last_error");
  if (!raw->destroy) missing.push_back("destroy");
  if (raw->destroy) {
    Crumb crumb("destroy");
    raw->destroy(raw);
  }
  if (!missing.empty()) return fail("the domain vtable has NULL entries: " + list_text(missing));
  AbiDomain* d = &shared_domain(c, *plugin);
  std::ostringstream detail;
  detail << "created with " << c.domain_config_source << ": " << d->state_words()
         << " state word(s), " << d->resolution_count() << " resolution(s) ("
         << list_text(d->resolution_names()) << "), " << d->heuristic_count() << " heuristic(s) ("
         << list_text(d->heuristic_names()) << "), at most " << d->max_successors()
         << " successor(s) per expand";
  Verdict v = pass(detail.str());
  v.data["created"] = "1";
  return v;
}

Verdict check_problems(const Context& c, const Plugin* plugin) {
  AbiDomain* d = &shared_domain(c, *plugin);
  const std::vector<AbiDomain::Problem>& problems = shared_problems(c, *d);
  if (problems.empty())
    return warn("the experiment's problems gave no problems, so no states can be sampled");
  std::vector<std::string> no_goal_text;
  const uint32_t limit = mask_limit(*d);
  for (uint32_t i = 0; i < problems.size(); ++i) {
    set_problem(*d, i);
    if (problems[i].goal_text.empty()) no_goal_text.push_back(std::to_string(i));
    // A start in no space is never expanded: every trial of the problem would end no_path.
    if ((evaluate(*d, problems[i].start.data()).mask & limit) == 0)
      return fail("problem " + std::to_string(i) + "'s start " +
                  state_text(*d, problems[i].start.data()) +
                  " lies in no space (evaluate gives space mask 0): no queue can expand it, so "
                  "every trial would end no_path");
  }
  const uint32_t n = static_cast<uint32_t>(problems.size());
  mra_status status;
  {
    Crumb crumb("set_problem of index " + std::to_string(n) + ", one past the last problem");
    status = d->raw()->set_problem(d->raw(), n);
  }
  if (status == MRA_OK)
    return fail("set_problem(" + std::to_string(n) + ") returned ok, but only " +
                std::to_string(n) + " problem(s) were loaded");
  const std::string message = last_error_of(*d);
  std::string detail = std::to_string(n) + " problem(s) loaded; set_problem accepts each, and " +
                       "refuses index " + std::to_string(n) + " with \"" + message + "\"";
  Verdict v = pass(detail);
  if (message.empty())
    v = warn(detail + "; last_error gave no message after that refusal");
  else if (!no_goal_text.empty())
    v = warn(detail + "; problem_get wrote no goal text for problem(s) " + list_text(no_goal_text));
  v.data["problems"] = std::to_string(n);
  return v;
}

// ---- What sampled expansions return -----------------------------------------------------------

Verdict check_buffer_bounds(const Context& c, const Plugin* plugin) {
  AbiDomain* d = &shared_domain(c, *plugin);
  Walker walker(c, *d);
  Batch small = make_batch(*d, 1);
  uint32_t fitted = 0, too_small = 0;
  auto overrun = [&](const Batch& b, const Sample& s) -> Stop {
    std::string damaged = b.damaged();
    if (damaged.empty() && b.count() <= b.capacity()) return std::nullopt;
    std::string what = expansion_text(*d, s) + " with capacity " + std::to_string(b.capacity()) +
                       " wrote past capacity (count " + std::to_string(b.count());
    if (!damaged.empty()) what += "; overwrote the entries after capacity in " + damaged;
    return fail(what + ")");
  };
  Stop failure = walker.walk([&](const Sample& s, const Batch& batch) -> Stop {
    if (auto f = overrun(batch, s)) return f;
    mra_status status = expand(*d, s.state, s.resolution, small);
    if (auto f = overrun(small, s)) return f;
    if (status == MRA_OK) {
      if (batch.readable() > 1)
        return fail(expansion_text(*d, s) + " returned ok with capacity 1 although it has " +
                    std::to_string(batch.readable()) +
                    " successors: it must return \"buffer too small\", not drop successors");
      ++fitted;
    } else if (status == MRA_ERROR_BUFFER_TOO_SMALL) {
      ++too_small;
    } else {
      return fail(expansion_text(*d, s) + " with capacity 1 returned \"" +
                  loader::status_name(status) + "\"; expected ok or \"buffer too small\"");
    }
    return std::nullopt;
  });
  if (failure) return *failure;
  return pass(walker.summary() + ", each at capacity " + std::to_string(d->max_successors()) +
              " and at capacity 1 (" + std::to_string(fitted) + " fitted, " +
              std::to_string(too_small) + " \"buffer too small\"): nothing written past capacity");
}

Verdict check_determinism(const Context& c, const Plugin* plugin) {
  AbiDomain* d = &shared_domain(c, *plugin);
  Walker walker(c, *d);
  Batch again = make_batch(*d, d->max_successors());
  Stop failure = walker.walk([&](const Sample& s, const Batch& batch) -> Stop {
    mra_status status = expand(*d, s.state, s.resolution, again);
    if (status != MRA_OK)
      return fail(expansion_text(*d, s) +
                  " succeeded, then failed when repeated: " + failure_text(*d, status));
    std::string diff = batch.difference(again, *d);
    if (!diff.empty())
      return fail(expansion_text(*d, s) + " gave different batches on two calls: " + diff);
    return std::nullopt;
  });
  if (failure) return *failure;
  return pass(walker.summary() + ", each repeated: identical batches");
}

Verdict check_positive_costs(const Context& c, const Plugin* plugin) {
  AbiDomain* d = &shared_domain(c, *plugin);
  Walker walker(c, *d);
  double lo = kInf, hi = 0;
  Stop failure = walker.walk([&](const Sample& s, const Batch& batch) -> Stop {
    for (uint32_t i = 0; i < batch.readable(); ++i) {
      double cost = batch.cost(i);
      if (!std::isfinite(cost) || !(cost > 0))
        return fail(expansion_text(*d, s) + ": the edge to " + state_text(*d, batch.state(i)) +
                    " costs " + num(cost) + " (costs must be finite and > 0)");
      lo = std::min(lo, cost);
      hi = std::max(hi, cost);
    }
    return std::nullopt;
  });
  if (failure) return *failure;
  if (walker.successors() == 0) return warn(walker.summary() + ": no edge to check");
  return pass(walker.summary() + ": every cost finite and > 0 (from " + num(lo) + " to " + num(hi) +
              ")");
}

Verdict check_heuristic_values(const Context& c, const Plugin* plugin) {
  AbiDomain* d = &shared_domain(c, *plugin);
  Walker walker(c, *d);
  const std::vector<std::string> names = d->heuristic_names();
  const uint32_t hc = d->heuristic_count();
  auto bad = [](double h) { return !(h >= 0.0 && h < kInf); };
  uint64_t values = 0;
  Stop failure = walker.walk([&](const Sample& s, const Batch& batch) -> Stop {
    const Evaluation e = evaluate(*d, s.state);
    for (uint32_t k = 0; k < hc; ++k)
      if (bad(e.h[k]))
        return fail("evaluate of " + state_text(*d, s.state) + " gives heuristic " +
                    std::to_string(k) + " (\"" + names[k] + "\") = " + num(e.h[k]) +
                    " (heuristics must be finite and >= 0)");
    for (uint32_t i = 0; i < batch.readable(); ++i)
      for (uint32_t k = 0; k < hc; ++k)
        if (bad(batch.h(i, k)))
          return fail(expansion_text(*d, s) + ": successor " + state_text(*d, batch.state(i)) +
                      " has heuristic " + std::to_string(k) + " (\"" + names[k] +
                      "\") = " + num(batch.h(i, k)) + " (heuristics must be finite and >= 0)");
    values += uint64_t{hc} * (1 + batch.readable());
    return std::nullopt;
  });
  if (failure) return *failure;
  return pass(walker.summary() + ": all " + std::to_string(values) + " values of " +
              std::to_string(hc) + " heuristic(s) (" + list_text(names) + ") are finite and >= 0");
}

Verdict check_space_mask(const Context& c, const Plugin* plugin) {
  AbiDomain* d = &shared_domain(c, *plugin);
  Walker walker(c, *d);
  const uint32_t limit = mask_limit(*d);
  std::string finest_warning;
  uint64_t unexpandable_goals = 0;
  Stop failure = walker.walk([&](const Sample& s, const Batch& batch) -> Stop {
    for (uint32_t i = 0; i < batch.readable(); ++i) {
      const uint32_t mask = batch.mask(i);
      const std::string produced = expansion_text(*d, s) + " produced " +
                                   state_text(*d, batch.state(i)) + " with space mask " +
                                   std::to_string(mask);
      if (mask & ~limit)
        return fail(produced + ", which has bits past resolution_count " +
                    std::to_string(d->resolution_count()));
      if (mask == 0) {
        // A goal off every lattice (an IK snap) is reached and never expanded: allowed.
        if (batch.flags(i) & MRA_STATE_FLAG_GOAL) {
          ++unexpandable_goals;
          continue;
        }
        return fail(produced + " and no GOAL flag: it lies in no resolution's space, so no " +
                    "queue can expand it (only goal states may have space mask 0)");
      }
      if (!((mask >> s.resolution) & 1u))
        return fail(produced + ", which lacks bit " + std::to_string(s.resolution) +
                    " (a successor under a resolution's actions must lie in its space)");
      // The successor's mask is what the search believes; evaluate is the domain's own answer
      // for the state. A successor that claims a coarse space it is not in is expanded there.
      const uint32_t own = evaluate(*d, batch.state(i)).mask;
      if (own != mask)
        return fail(produced + ", but evaluate of the same state gives " + std::to_string(own) +
                    ": a successor's space mask must be the state's own");
      if (!(mask & 1u) && finest_warning.empty())
        finest_warning = produced + ", which lacks bit 0 (every state lies in the finest space)";
    }
    return std::nullopt;
  });
  if (failure) return *failure;
  if (!finest_warning.empty()) return warn(finest_warning);
  std::string detail = walker.summary() + " (per resolution: " + walker.coverage() +
                       "): every successor lies in the space of the resolution that produced it, "
                       "and in the finest space";
  if (unexpandable_goals)
    detail += "; " + std::to_string(unexpandable_goals) +
              " goal successor(s) with space mask 0 (reached, never expanded)";
  return pass(detail);
}

// Heuristic 0 is the anchor's: h0 = 0 at every goal state. Goals are the domain's own (a state,
// a region, a pose with a tolerance), so goal states are found by their flag: a greedy search on
// h0 from each problem's start, until a successor carries MRA_STATE_FLAG_GOAL.
namespace {

// A goal reached from a problem's start: the path to it (start first, state words flattened),
// its h0 in the batch that produced it, and how it was reached.
struct ReachedGoal {
  std::vector<int32_t> path;
  uint32_t path_count = 0;
  double h_batch = 0.0;
  std::string how;
};

using Clock = std::chrono::steady_clock;

// The checks that search from every problem's start stop starting new work at half of --timeout:
// a slow but working plugin (a 7-DoF arm with collision checks, 70 problems) is then reported
// with what was covered, and only a call that hangs meets the timeout itself.
struct TimeBudget {
  Clock::time_point deadline;
  double seconds = 0;
  explicit TimeBudget(const Context& c)
      : deadline(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(c.options.timeout_seconds / 2))),
        seconds(c.options.timeout_seconds / 2) {}
  bool spent() const { return Clock::now() > deadline; }
  // "; problem(s) 40 to 69 not checked: ...", or "" when every problem was.
  std::string unchecked(uint32_t first, uint32_t count) const {
    if (first >= count) return "";
    return "; problem(s) " + std::to_string(first) + " to " + std::to_string(count - 1) +
           " not checked: half of --timeout (" + num(seconds) + " s) was spent";
  }
};

// Greedy best-first on h0 from the current problem's `start`, ties in generation order, until a
// successor is flagged MRA_STATE_FLAG_GOAL, within `budget` expansions and the time budget (when
// it runs out, `out_of_time` is set). A failed expand throws PluginError naming the state and
// resolution. The start itself is not tested for GOAL.
std::optional<ReachedGoal> greedy_to_goal(const AbiDomain& d, const std::vector<int32_t>& start,
                                          const Evaluation& at_start, uint64_t budget,
                                          const TimeBudget& time, bool& out_of_time, Batch& batch) {
  const uint32_t words = d.state_words(), limit = mask_limit(d);
  std::map<std::vector<int32_t>, uint32_t> seen;
  std::vector<std::vector<int32_t>> states = {start};
  std::vector<uint32_t> masks = {at_start.mask & limit}, parents = {UINT32_MAX};
  using Entry = std::pair<double, uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  seen.emplace(start, 0);
  open.push({at_start.h[0], 0});
  for (uint64_t expansions = 0; !open.empty() && expansions < budget;) {
    if (time.spent()) {
      out_of_time = true;
      return std::nullopt;
    }
    const uint32_t id = open.top().second;
    open.pop();
    const std::vector<int32_t> state = states[id];
    for (uint32_t r = 0; r < d.resolution_count(); ++r) {
      if (!((masks[id] >> r) & 1u)) continue;
      const mra_status status = expand(d, state.data(), r, batch);
      ++expansions;
      if (status != MRA_OK)
        throw PluginError("expand of " + state_text(d, state.data()) + " at " +
                          resolution_text(d, r) + " failed: " + failure_text(d, status));
      for (uint32_t i = 0; i < batch.readable(); ++i) {
        if (batch.flags(i) & MRA_STATE_FLAG_GOAL) {
          ReachedGoal goal;
          goal.h_batch = batch.h(i, 0);
          goal.how = "reached from " + state_text(d, state.data()) + " at " + resolution_text(d, r);
          std::vector<uint32_t> chain;
          for (uint32_t s = id; s != UINT32_MAX; s = parents[s]) chain.push_back(s);
          for (auto it = chain.rbegin(); it != chain.rend(); ++it)
            goal.path.insert(goal.path.end(), states[*it].begin(), states[*it].end());
          goal.path.insert(goal.path.end(), batch.state(i), batch.state(i) + words);
          goal.path_count = static_cast<uint32_t>(chain.size() + 1);
          return goal;
        }
        std::vector<int32_t> next(batch.state(i), batch.state(i) + words);
        if (!(batch.mask(i) & limit) || seen.count(next)) continue;
        const uint32_t next_id = static_cast<uint32_t>(states.size());
        seen.emplace(next, next_id);
        states.push_back(std::move(next));
        masks.push_back(batch.mask(i) & limit);
        parents.push_back(id);
        const double h = batch.h(i, 0);
        open.push({std::isnan(h) ? kInf : h, next_id});
      }
    }
  }
  return std::nullopt;
}

uint64_t greedy_budget(const Context& c) {
  return std::max<uint64_t>(20000, uint64_t{c.options.samples} * 100);
}

}  // namespace

Verdict check_goal_heuristic(const Context& c, const Plugin* plugin) {
  const TimeBudget time(c);
  AbiDomain* d = &shared_domain(c, *plugin);
  const std::vector<AbiDomain::Problem>& problems = shared_problems(c, *d);
  if (problems.empty()) return warn("the experiment's problems gave no problems");
  const uint64_t budget = greedy_budget(c);
  Batch batch = make_batch(*d, d->max_successors());
  std::vector<std::string> unreached;
  uint32_t checked = 0, unexpandable = 0, covered = 0;
  const uint32_t count = static_cast<uint32_t>(problems.size());
  bool out_of_time = false;
  for (uint32_t p = 0; p < count && !time.spent(); covered = ++p) {
    set_problem(*d, p);
    const std::string at = "problem " + std::to_string(p) + " (goal " + problems[p].goal_text + ")";
    const std::vector<int32_t>& start = problems[p].start;
    const Evaluation e0 = evaluate(*d, start.data());
    if (e0.flags & MRA_STATE_FLAG_GOAL) {
      if (e0.h[0] != 0.0)
        return fail(at + ": the start " + state_text(*d, start.data()) +
                    " is a goal state, but evaluate gives h0 = " + num(e0.h[0]) + ", expected 0");
      ++checked;
      continue;
    }
    std::optional<ReachedGoal> reached;
    try {
      reached = greedy_to_goal(*d, start, e0, budget, time, out_of_time, batch);
    } catch (const PluginError& e) {
      return fail(at + ": " + e.what());
    }
    if (out_of_time) break;  // problem p is not checked
    if (!reached) {
      unreached.push_back(std::to_string(p));
      continue;
    }
    const int32_t* goal = reached->path.data() + (reached->path_count - 1) * d->state_words();
    if (reached->h_batch != 0.0)
      return fail(at + ": the goal state " + state_text(*d, goal) + " (" + reached->how +
                  ") has h0 = " + num(reached->h_batch) + " in the successor batch, expected 0");
    const Evaluation e = evaluate(*d, goal);
    if (!(e.flags & MRA_STATE_FLAG_GOAL))
      return fail(at + ": " + state_text(*d, goal) + " (" + reached->how +
                  ") is flagged GOAL in the successor batch but not by evaluate");
    if (e.h[0] != 0.0)
      return fail(at + ": evaluate of the goal state " + state_text(*d, goal) + " (" +
                  reached->how + ") gives h0 = " + num(e.h[0]) + ", expected 0");
    if (e.mask == 0) ++unexpandable;
    ++checked;
  }
  if (checked == 0)
    return warn("no goal state reached from any problem's start within " + std::to_string(budget) +
                " expansions each, so h0(goal) = 0 is not checked" +
                time.unchecked(covered, count));
  std::string detail = "h0 = 0 at the goal state reached from each of " + std::to_string(checked) +
                       " problem(s), flagged GOAL by the successor batch and by evaluate";
  if (unexpandable) detail += " (" + std::to_string(unexpandable) + " with space mask 0)";
  if (!unreached.empty())
    detail += "; no goal reached within " + std::to_string(budget) +
              " expansions from problem(s) " + list_text(unreached);
  return pass(detail + time.unchecked(covered, count));
}

Verdict check_consistency(const Context& c, const Plugin* plugin) {
  constexpr double kTolerance = 1e-9;
  AbiDomain* d = &shared_domain(c, *plugin);
  Walker walker(c, *d);
  uint64_t edges = 0;
  Stop failure = walker.walk([&](const Sample& s, const Batch& batch) -> Stop {
    const double hs = evaluate(*d, s.state).h[0];
    if (std::isnan(hs) || hs < 0)
      return fail("h0(" + state_text(*d, s.state) + ") = " + num(hs) +
                  " (heuristics must be >= 0)");
    for (uint32_t i = 0; i < batch.readable(); ++i) {
      const double c_edge = batch.cost(i), ht = batch.h(i, 0);
      if (std::isnan(ht) || ht < 0)
        return fail(expansion_text(*d, s) + ": h0(" + state_text(*d, batch.state(i)) +
                    ") = " + num(ht) + " (heuristics must be >= 0)");
      ++edges;
      if (hs > c_edge + ht + kTolerance)
        return fail("h0(" + state_text(*d, s.state) + ") = " + num(hs) + " > c + h0(" +
                    state_text(*d, batch.state(i)) + ") = " + num(c_edge) + " + " + num(ht) +
                    " = " + num(c_edge + ht) + " on an edge at " +
                    resolution_text(*d, s.resolution));
    }
    return std::nullopt;
  });
  if (failure) return *failure;
  if (edges == 0) return warn(walker.summary() + ": no edge to check");
  return pass("h0(s) <= c(s, s') + h0(s') on " + std::to_string(edges) + " edges of " +
              walker.summary() + " (heuristic 0, the anchor's; the others may be inadmissible)");
}

// ---- The optional extensions ------------------------------------------------------------------

namespace {

// The functions of one offered extension the host reads, each wholly inside struct_size and not
// NULL; else what is wrong. A pointer is read only once struct_size is known to cover it.
#define MRA_VALIDATE_FUNCTION(type, ext, fn, wrong)                                       \
  if (!covers((ext)->struct_size, offsetof(type, fn), sizeof((ext)->fn)))                 \
    (wrong).push_back(std::string("'" #fn "' lies past struct_size ") +                   \
                      std::to_string((ext)->struct_size) + " (the host cannot read it)"); \
  else if (!(ext)->fn)                                                                    \
    (wrong).push_back("'" #fn "' is NULL");

const void* extension_of(const AbiDomain& d, const char* id) {
  if (!d.raw()->get_extension) return nullptr;
  Crumb crumb(std::string("get_extension(\"") + id + "\")");
  return d.raw()->get_extension(d.raw(), id);
}

// What a sampled state must satisfy of the dense index's box: every word inside it.
std::string outside_box(const AbiDomain& d, const int32_t* state, const std::vector<int32_t>& lower,
                        const std::vector<uint32_t>& extent) {
  for (uint32_t w = 0; w < d.state_words(); ++w)
    if (int64_t(state[w]) < lower[w] || int64_t(state[w]) >= int64_t(lower[w]) + extent[w])
      return "state " + state_text(d, state) + " has word " + std::to_string(w) + " = " +
             std::to_string(state[w]) + ", outside the box [" + std::to_string(lower[w]) + ", " +
             std::to_string(int64_t(lower[w]) + extent[w]) + ")";
  return "";
}

// Post-processing of real paths: a greedy path to the goal of each problem, until six are done,
// through process (AbiDomain checks count, cost, start and goal) and, when offered,
// process_points on the same path as points (then held to the continuous path check). A FAIL
// verdict, or nullopt with `summary` saying what ran.
std::optional<Verdict> check_post_processing(const Context& c, const Plugin& plugin,
                                             std::string& summary) {
  const TimeBudget time(c);
  AbiDomain* d = &shared_domain(c, plugin);
  const std::vector<AbiDomain::Problem>& problems = shared_problems(c, *d);
  std::unique_ptr<ContinuousSpace> space = ContinuousSpace::find(*d);
  Batch batch = make_batch(*d, d->max_successors());
  const uint32_t words = d->state_words();
  uint32_t lattice = 0, continuous = 0;
  std::vector<std::string> unreached;
  bool out_of_time = false;
  for (uint32_t p = 0; p < problems.size() && lattice + continuous < 6 && !out_of_time; ++p) {
    set_problem(*d, p);
    const std::string at = "problem " + std::to_string(p) + ": ";
    const std::vector<int32_t>& start = problems[p].start;
    std::optional<ReachedGoal> reached;
    try {
      const Evaluation e0 = evaluate(*d, start.data());
      reached = (e0.flags & MRA_STATE_FLAG_GOAL)
                    ? ReachedGoal{start, 1, 0.0, "the start"}
                    : greedy_to_goal(*d, start, e0, greedy_budget(c), time, out_of_time, batch);
      if (out_of_time) break;
      if (!reached) {
        unreached.push_back(std::to_string(p));
        continue;
      }
      if (d->can_post_process()) {
        Crumb crumb("post_process of a path of " + std::to_string(reached->path_count) +
                    " states for problem " + std::to_string(p));
        d->post_process(reached->path, reached->path_count, 1);
        ++lattice;
      }
      if (space && d->can_process_points()) {
        std::vector<double> points;
        for (uint32_t i = 0; i < reached->path_count; ++i) {
          const std::vector<double> point = space->point_of(reached->path.data() + i * words);
          points.insert(points.end(), point.begin(), point.end());
        }
        Crumb crumb("process_points of a path of " + std::to_string(reached->path_count) +
                    " points for problem " + std::to_string(p));
        const AbiDomain::ProcessedPoints out = d->process_points(points, space->dimension(), 1);
        const std::string wrong = check_continuous_path(*space, out.points, start.data(), out.cost);
        if (!wrong.empty())
          return fail(
              at + "process_points returned a path that fails the continuous path check: " + wrong);
        ++continuous;
      }
    } catch (const PluginError& e) {
      return fail(at + e.what());
    }
  }
  if (lattice + continuous == 0) {
    summary = "post-processing not exercised: no goal reached greedily within " +
              std::to_string(greedy_budget(c)) + " expansions" +
              (out_of_time ? " or within half of --timeout" : "");
    return std::nullopt;
  }
  summary = "post-processed " + std::to_string(lattice) + " lattice and " +
            std::to_string(continuous) + " continuous greedy path(s) to the goal, each result " +
            "checked";
  return std::nullopt;
}

}  // namespace

Verdict check_extensions(const Context& c, const Plugin* plugin) {
  AbiDomain* d = &shared_domain(c, *plugin);
  std::vector<std::string> offered, wrong;
  auto structure = [&](const char* id, const std::vector<std::string>& problems) {
    for (const std::string& p : problems) wrong.push_back(std::string(id) + ": " + p);
  };

  // Structure first: every function the host reads, of every extension offered.
  const auto* dense =
      static_cast<const mra_dense_index_extension*>(extension_of(*d, MRA_EXTENSION_DENSE_INDEX));
  if (dense) {
    std::vector<std::string> problems;
    MRA_VALIDATE_FUNCTION(mra_dense_index_extension, dense, get_box, problems)
    structure(MRA_EXTENSION_DENSE_INDEX, problems);
    if (!problems.empty()) dense = nullptr;
    offered.push_back(MRA_EXTENSION_DENSE_INDEX);
  }
  if (const auto* pp = static_cast<const mra_post_process_extension*>(
          extension_of(*d, MRA_EXTENSION_POST_PROCESS))) {
    std::vector<std::string> problems;
    MRA_VALIDATE_FUNCTION(mra_post_process_extension, pp, process, problems)
    structure(MRA_EXTENSION_POST_PROCESS, problems);
    // process_points is optional: an older, shorter struct or NULL means lattice paths only.
    offered.push_back(
        std::string(MRA_EXTENSION_POST_PROCESS) +
        (d->can_process_points() ? " (lattice and continuous paths)" : " (lattice paths)"));
  }
  if (const auto* proj = static_cast<const mra_projection_extension*>(
          extension_of(*d, MRA_EXTENSION_PROJECTION))) {
    std::vector<std::string> problems;
    MRA_VALIDATE_FUNCTION(mra_projection_extension, proj, get_info, problems)
    MRA_VALIDATE_FUNCTION(mra_projection_extension, proj, project, problems)
    MRA_VALIDATE_FUNCTION(mra_projection_extension, proj, lift, problems)
    MRA_VALIDATE_FUNCTION(mra_projection_extension, proj, expand_low, problems)
    MRA_VALIDATE_FUNCTION(mra_projection_extension, proj, low_heuristic, problems)
    MRA_VALIDATE_FUNCTION(mra_projection_extension, proj, low_distance, problems)
    MRA_VALIDATE_FUNCTION(mra_projection_extension, proj, goal_projection, problems)
    structure(MRA_EXTENSION_PROJECTION, problems);
    offered.push_back(MRA_EXTENSION_PROJECTION);
  }
  if (const auto* render = static_cast<const mra_render_png_extension*>(
          extension_of(*d, MRA_EXTENSION_RENDER_PNG))) {
    std::vector<std::string> problems;
    MRA_VALIDATE_FUNCTION(mra_render_png_extension, render, render, problems)
    structure(MRA_EXTENSION_RENDER_PNG, problems);
    offered.push_back(MRA_EXTENSION_RENDER_PNG);
  }
  // The drafts: a malformed one is ignored by mra run (no file written, edges checked eagerly),
  // which only validate can tell the author.
  if (const auto* traj = static_cast<const mra_trajectory_file_extension*>(
          extension_of(*d, MRA_EXTENSION_TRAJECTORY_FILE_DRAFT))) {
    std::vector<std::string> problems;
    MRA_VALIDATE_FUNCTION(mra_trajectory_file_extension, traj, write, problems)
    structure(MRA_EXTENSION_TRAJECTORY_FILE_DRAFT, problems);
    offered.push_back(MRA_EXTENSION_TRAJECTORY_FILE_DRAFT);
  }
  if (const auto* lazy = static_cast<const mra_lazy_edges_extension*>(
          extension_of(*d, MRA_EXTENSION_LAZY_EDGES_DRAFT))) {
    std::vector<std::string> problems;
    MRA_VALIDATE_FUNCTION(mra_lazy_edges_extension, lazy, is_lazy, problems)
    MRA_VALIDATE_FUNCTION(mra_lazy_edges_extension, lazy, edge_valid, problems)
    structure(MRA_EXTENSION_LAZY_EDGES_DRAFT, problems);
    offered.push_back(MRA_EXTENSION_LAZY_EDGES_DRAFT);
  }
  // The host's own wrappers check these two (struct, functions, get_info's values).
  std::unique_ptr<ContinuousSpace> space;
  try {
    Crumb crumb(std::string("get_info of ") + MRA_EXTENSION_CONTINUOUS_SPACE);
    space = ContinuousSpace::find(*d);
    if (space)
      offered.push_back(std::string(MRA_EXTENSION_CONTINUOUS_SPACE) + " (" +
                        std::to_string(space->dimension()) + "-D)");
  } catch (const PluginError& e) {
    wrong.push_back(e.what());
  }
  try {
    Crumb crumb(std::string("get_info of ") + MRA_EXTENSION_GRID_OCCUPANCY);
    if (std::unique_ptr<GridOccupancy> grid = GridOccupancy::find(*d))
      offered.push_back(std::string(MRA_EXTENSION_GRID_OCCUPANCY) + " (" +
                        std::to_string(grid->width()) + "x" + std::to_string(grid->height()) + ")");
  } catch (const PluginError& e) {
    wrong.push_back(e.what());
  }
  if (extension_of(*d, MRA_EXTENSION_TRIAL_STATS)) offered.push_back(MRA_EXTENSION_TRIAL_STATS);
  if (!wrong.empty()) return fail(list_text(wrong));
  if (offered.empty()) return pass("no optional extension offered");

  // Then what the sampled states must satisfy.
  const bool sampling = c.experiment.has_value();
  std::vector<int32_t> lower(d->state_words());
  std::vector<uint32_t> extent(d->state_words());
  uint32_t box_problem = UINT32_MAX;
  uint64_t states = 0, motions = 0;
  std::string motion_warning;
  uint64_t invalid_motions = 0, dearer_motions = 0;
  std::string counters;
  std::optional<Verdict> failure;
  try {
    if (sampling) {
      Walker walker(c, *d);
      failure = walker.walk([&](const Sample& s, const Batch& batch) -> Stop {
        if (dense && box_problem != s.problem) {
          Crumb crumb("get_box of problem " + std::to_string(s.problem));
          if (!d->dense_box(lower.data(), extent.data())) dense = nullptr;
          box_problem = s.problem;
        }
        std::vector<double> from;
        if (space) from = space->point_of(s.state);
        for (uint32_t i = 0; i <= batch.readable(); ++i) {
          const int32_t* state = i == 0 ? s.state : batch.state(i - 1);
          ++states;
          if (dense) {
            const std::string out = outside_box(*d, state, lower, extent);
            if (!out.empty())
              return fail(std::string(MRA_EXTENSION_DENSE_INDEX) + ": " + out + " (problem " +
                          std::to_string(s.problem) + ")");
          }
          if (!space || i == 0) continue;
          // Each lattice edge should be a valid motion of the continuous space costing no more
          // than the edge: else continuous planners and the lattice disagree about one world.
          const std::vector<double> to = space->point_of(state);
          ++motions;
          const bool valid = space->motion_valid(from.data(), to.data());
          const double cost = space->motion_cost(from.data(), to.data());
          const bool dearer = cost > batch.cost(i - 1) * (1 + 1e-9) + 1e-12;
          invalid_motions += !valid;
          dearer_motions += dearer;
          if ((!valid || dearer) && motion_warning.empty())
            motion_warning = expansion_text(*d, s) + ": the edge to " + state_text(*d, state) +
                             (valid ? "" : " is not a valid motion") +
                             (dearer ? (valid ? "" : " and") + std::string(" costs ") +
                                           num(batch.cost(i - 1)) + " but its motion " + num(cost)
                                     : "");
        }
        return std::nullopt;
      });
    }
    // Counters are per problem: read after the walk, with its last problem current.
    if (sampling && !failure && extension_of(*d, MRA_EXTENSION_TRIAL_STATS)) {
      Crumb crumb("trial_stats read");
      counters = std::to_string(d->trial_stats().size()) + " counters read by name";
    }
  } catch (const PluginError& e) {
    return fail(e.what());
  }
  if (failure) return *failure;
  std::string processed;
  if (sampling && (d->can_post_process() || d->can_process_points())) {
    if (std::optional<Verdict> f = check_post_processing(c, *plugin, processed)) return *f;
  }
  std::string detail = "offers " + list_text(offered);
  if (!sampling) return warn(detail + "; the sampled checks need --experiment");
  detail += "; " + std::to_string(states) + " sampled states";
  if (dense) detail += " inside the dense box";
  if (space) detail += ", each a point inside the continuous bounds";
  if (!counters.empty()) detail += "; " + counters;
  if (!processed.empty()) detail += "; " + processed;
  if (!motion_warning.empty())
    return warn(detail + "; of " + std::to_string(motions) + " lattice edges " +
                std::to_string(invalid_motions) + " are not valid motions and " +
                std::to_string(dearer_motions) +
                " cost less than their motion, first: " + motion_warning);
  if (space)
    detail += "; all " + std::to_string(motions) +
              " lattice edges valid motions costing no more than the edge";
  return pass(detail);
}

#undef MRA_VALIDATE_FUNCTION

void release_shared_domain() {
  g_shared.problems.reset();
  g_shared.domain.reset();
  g_shared.plugin = nullptr;
}

}  // namespace mra::host::validate
