// The scheduler checks of `mra validate`: create, choices among non-empty queues, determinism
// under one seed, and feedback.
#include "text.hpp"
#include "validate/checks.hpp"

#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace mra::host::validate {
namespace {

using loader::Plugin;
using loader::PluginError;

// The raw vtable, so that a check sees every status itself.
class SchedulerInstance {
 public:
  SchedulerInstance(const Context& c, const Plugin& plugin, uint64_t seed) {
    const mra_scheduler_factory& factory = plugin.scheduler_factory();
    const mra_config view = c.scheduler_config.tree->view();
    std::vector<char> message(1024, '\0');
    mra_error error{sizeof(mra_error), mra_message_buffer{message.data(), message.size()}, nullptr};
    mra_status status;
    {
      Crumb crumb("create");
      status = factory.create(&factory, host_of(c).raw(), plugin.id().c_str(), &view, seed, &raw_,
                              &error);
    }
    message.back() = '\0';
    if (status != MRA_OK || !raw_) {
      raw_ = nullptr;
      std::string why = printable(message.data(), 300);
      if (why.empty())
        why = status == MRA_OK ? "returned ok but no instance" : loader::status_name(status);
      throw PluginError(why, c.scheduler_config.tree->owns(error.node) ? error.node : nullptr);
    }
    if (raw_->struct_size < sizeof(mra_scheduler) || !raw_->reset || !raw_->choose ||
        !raw_->last_error || !raw_->destroy) {
      raw_ = nullptr;  // a vtable we cannot trust is not destroyed through
      throw PluginError(
          "the scheduler vtable is smaller than ABI 3.0's, or reset, choose, last_error or "
          "destroy is NULL");
    }
  }
  ~SchedulerInstance() {
    if (!raw_) return;
    Crumb crumb("destroy");
    raw_->destroy(raw_);
  }
  SchedulerInstance(const SchedulerInstance&) = delete;
  SchedulerInstance& operator=(const SchedulerInstance&) = delete;

  bool has_feedback() const { return raw_->feedback != nullptr; }
  // A search of `queues` queues, resolutions "r0".., heuristic "h", w1 2 and w2 3.
  mra_status reset(uint32_t queues) {
    static const char* const kNames[] = {"r0", "r1", "r2", "r3", "r4", "r5", "r6", "r7"};
    std::vector<mra_queue_info> info(queues);
    for (uint32_t i = 0; i < queues; ++i)
      info[i] = mra_queue_info{sizeof(mra_queue_info), i % 8, 0, 0, 2.0, kNames[i % 8], "h"};
    const mra_search_info search{sizeof(mra_search_info), queues, info.data(), 3.0, "alg1"};
    Crumb crumb("reset(" + std::to_string(queues) + " queues)");
    return raw_->reset(raw_, &search);
  }
  mra_status choose(const std::vector<mra_queue_stats>& stats, uint32_t* chosen) {
    Crumb crumb("choose");
    return raw_->choose(raw_, stats.data(), static_cast<uint32_t>(stats.size()), chosen);
  }
  mra_status feedback(uint32_t queue, const std::vector<mra_queue_stats>& stats) {
    if (!raw_->feedback) return MRA_OK;
    Crumb crumb("feedback(" + std::to_string(queue) + ")");
    return raw_->feedback(raw_, queue, stats.data(), static_cast<uint32_t>(stats.size()));
  }
  // "\"the plugin's message\" (status)"
  std::string failure(mra_status status) {
    std::vector<char> text(1024, '\0');
    mra_error error{sizeof(mra_error), mra_message_buffer{text.data(), text.size()}, nullptr};
    {
      Crumb crumb("last_error");
      raw_->last_error(raw_, &error);
    }
    text.back() = '\0';
    const std::string message = printable(text.data(), 300);
    return "\"" + std::string(loader::status_name(status)) + "\"" +
           (message.empty() ? "" : " (" + message + ")");
  }

 private:
  mra_scheduler* raw_ = nullptr;
};

constexpr uint32_t kQueues = 3;
constexpr int kTrials = 200;

// Queue statistics as a search would show them: a random non-empty subset of queues holds states.
class StatsSequence {
 public:
  explicit StatsSequence(uint64_t seed) : rng_(seed), expansions_(kQueues, 0) {}
  std::vector<mra_queue_stats> next() {
    std::vector<mra_queue_stats> stats(kQueues);
    uint32_t nonempty = 0;
    while (nonempty == 0) nonempty = static_cast<uint32_t>(rng_() % (1u << kQueues));
    for (uint32_t q = 0; q < kQueues; ++q) stats[q] = make(q, (nonempty >> q) & 1u);
    return stats;
  }
  std::vector<mra_queue_stats> only(uint32_t queue) {
    std::vector<mra_queue_stats> stats(kQueues);
    for (uint32_t q = 0; q < kQueues; ++q) stats[q] = make(q, q == queue);
    return stats;
  }
  void expanded(uint32_t queue) {
    if (queue < kQueues) ++expansions_[queue];
  }

 private:
  mra_queue_stats make(uint32_t q, bool nonempty) {
    const double inf = std::numeric_limits<double>::infinity();
    mra_queue_stats s{};
    s.struct_size = sizeof(mra_queue_stats);
    s.resolution = q;
    s.expansions = expansions_[q];
    s.size = nonempty ? 1 + rng_() % 1000 : 0;
    s.min_h = nonempty ? static_cast<double>(rng_() % 10000) / 10.0 : inf;
    s.min_key = nonempty ? s.min_h * 3.0 + static_cast<double>(rng_() % 1000) / 10.0 : inf;
    s.heuristic = 0;
    s.reserved = 0;
    s.anchor_bound = static_cast<double>(rng_() % 5000);
    return s;
  }
  std::mt19937_64 rng_;
  std::vector<uint64_t> expansions_;
};

std::string set_text(const std::vector<mra_queue_stats>& stats) {
  std::string out = "{";
  for (uint32_t q = 0; q < stats.size(); ++q)
    if (stats[q].size > 0) out += (out.size() > 1 ? ", " : "") + std::to_string(q);
  return out + "}";
}

}  // namespace

Verdict check_scheduler_create(const Context& c, const Plugin* plugin) {
  std::optional<SchedulerInstance> s;
  try {
    s.emplace(c, *plugin, kValidationSeed);
  } catch (const PluginError& e) {
    if (!c.experiment)
      return warn(std::string("create with an empty config failed: ") + e.what() +
                  "; pass --experiment");
    return fail(c.scheduler_config.where(e.node()) + ": " + c.scheduler_config_source +
                ": create failed: " + e.what());
  }
  Verdict v = pass("created with " + c.scheduler_config_source + " and seed 1; feedback " +
                   (s->has_feedback() ? "offered" : "not offered (NULL)"));
  v.data["created"] = "1";
  return v;
}

Verdict check_scheduler_choice(const Context& c, const Plugin* plugin) {
  SchedulerInstance s(c, *plugin, kValidationSeed);
  mra_status status = s.reset(kQueues);
  if (status != MRA_OK) return fail("reset(3) failed: " + s.failure(status));
  StatsSequence sequence(7);
  constexpr int kOnly = 10;
  for (int t = 0; t < kOnly; ++t) {
    std::vector<mra_queue_stats> stats = sequence.only(1);
    uint32_t chosen = kQueues;
    status = s.choose(stats, &chosen);
    if (status != MRA_OK)
      return fail("choose failed with only queue 1 non-empty: " + s.failure(status));
    if (chosen != 1)
      return fail("with only queue 1 non-empty, choose returned " + std::to_string(chosen));
    sequence.expanded(chosen);
    s.feedback(chosen, sequence.only(1));
  }
  std::vector<int> picks(kQueues, 0);
  for (int t = 0; t < kTrials; ++t) {
    std::vector<mra_queue_stats> stats = sequence.next();
    uint32_t chosen = kQueues;
    status = s.choose(stats, &chosen);
    if (status != MRA_OK)
      return fail("trial " + std::to_string(t) + ": choose with non-empty queues " +
                  set_text(stats) + " failed: " + s.failure(status));
    if (chosen >= kQueues || stats[chosen].size == 0)
      return fail("trial " + std::to_string(t) + ": choose with non-empty queues " +
                  set_text(stats) + " returned " + std::to_string(chosen) +
                  ", which is not among them");
    ++picks[chosen];
    sequence.expanded(chosen);
    s.feedback(chosen, sequence.next());
  }
  return pass("with only queue 1 non-empty it chose 1 (" + std::to_string(kOnly) + " times); in " +
              std::to_string(kTrials) +
              " random trials always a non-empty queue (0: " + std::to_string(picks[0]) +
              ", 1: " + std::to_string(picks[1]) + ", 2: " + std::to_string(picks[2]) + ")");
}

Verdict check_scheduler_determinism(const Context& c, const Plugin* plugin) {
  SchedulerInstance a(c, *plugin, kValidationSeed), b(c, *plugin, kValidationSeed);
  if (a.reset(kQueues) != MRA_OK || b.reset(kQueues) != MRA_OK) return fail("reset(3) failed");
  StatsSequence sequence(11);
  // The two instances take turns, so a scheduler that keeps its random state in a global
  // (instead of drawing only from its seed) shows up as well.
  for (int t = 0; t < kTrials; ++t) {
    std::vector<mra_queue_stats> stats = sequence.next();
    uint32_t ca = kQueues, cb = kQueues;
    mra_status sa = a.choose(stats, &ca), sb = b.choose(stats, &cb);
    if (sa != MRA_OK || sb != MRA_OK)
      return fail("step " + std::to_string(t) +
                  ": choose failed: " + (sa != MRA_OK ? a.failure(sa) : b.failure(sb)));
    if (ca != cb)
      return fail("two instances seeded 1 chose differently at step " + std::to_string(t) +
                  " (queue " + std::to_string(ca) + " vs " + std::to_string(cb) +
                  ") on the same statistics: draw random numbers only from the seed");
    sequence.expanded(ca);
    std::vector<mra_queue_stats> after = sequence.next();
    a.feedback(ca, after);
    b.feedback(cb, after);
  }
  return pass("two instances seeded 1 made the same " + std::to_string(kTrials) +
              " choices on the same statistics and feedback");
}

Verdict check_feedback(const Context& c, const Plugin* plugin) {
  SchedulerInstance s(c, *plugin, kValidationSeed);
  if (!s.has_feedback()) return pass("not offered (NULL): the scheduler does not learn");
  if (s.reset(kQueues) != MRA_OK) return fail("reset(3) failed");
  StatsSequence sequence(13);
  for (int t = 0; t < kTrials; ++t) {
    std::vector<mra_queue_stats> stats = sequence.next();
    uint32_t chosen = kQueues;
    mra_status status = s.choose(stats, &chosen);
    if (status != MRA_OK || chosen >= kQueues) return fail("choose failed; see scheduler-choice");
    sequence.expanded(chosen);
    status = s.feedback(chosen, sequence.next());
    if (status != MRA_OK)
      return fail("feedback after a choice of queue " + std::to_string(chosen) + " returned " +
                  s.failure(status) + ", expected ok");
  }
  return pass("returned ok after each of " + std::to_string(kTrials) + " choices");
}

}  // namespace mra::host::validate
