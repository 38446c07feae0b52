// The runner in three steps: resolve an experiment (load its plugins, create its planners,
// validate every problem), run one trial (in a worker process), run a campaign (schedule the
// trials over workers, record each as it ends, survive any one of them).
#pragma once

#include "experiment.hpp"
#include "planners/continuous_space.hpp"
#include "planners/planner.hpp"
#include "results.hpp"

#include <mra/loader/planner_adapter.hpp>
#include <mra/loader/plugin_loader.hpp>

#include <signal.h>

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace mra::host {

struct RunOptions {
  std::string output_dir;  // overrides the experiment's when non-empty
  bool resume = false;
  bool retry_failed = false;  // with resume: run crashed, out_of_memory and error trials again
  bool quiet = false;
  int32_t log_level = MRA_LOG_WARNING;  // plugin lines shown: --log-level
  unsigned jobs = 1;                    // trials at once, each in its own worker process
  uint64_t memory_limit = 0;            // RLIMIT_AS of each worker; 0: none
  // --shard K/N: run only the trials whose shard_of() is K (0 <= K < N); N = 1: all.
  unsigned shard = 0, shards = 1;
};

// An experiment with everything loaded and checked: nothing in it can fail for bad input.
struct ResolvedExperiment {
  const Experiment* experiment = nullptr;
  std::unique_ptr<loader::HostServices> host;
  std::vector<std::string> plugin_dirs;
  // The scheduler plugins planner plugins run (MRA*'s), served through the host.
  std::unique_ptr<loader::SchedulerService> schedulers;
  loader::Plugin domain_plugin;
  std::unique_ptr<loader::AbiDomain> domain;
  std::vector<std::unique_ptr<Planner>> planners;  // one per experiment->planners entry
  // The domain's mra.continuous_space/1 (nullptr when none): processed paths are checked in it.
  std::unique_ptr<ContinuousSpace> continuous_space;
  std::vector<loader::AbiDomain::Problem> problems;
  std::vector<std::string> start_texts;
  bool wants_pictures = false;
  // (role, plugin) of every plugin the campaign runs, domain first.
  std::vector<std::pair<std::string, const loader::Plugin*>> plugins() const;
};

// Called as each step of a resolution begins: the plugin ("domain plugin 'ID' (PATH)",
// "planner 'LABEL' (ALGORITHM)") and the step ("load", "create", "load_problems",
// "set_problem(3)", "state_to_text(3)", ...).
using ResolveStepHook = std::function<void(const std::string& plugin, const std::string& step)>;

// Loads and checks everything; bad input throws InputError (naming file, line and key). Plugin
// lines at or below `log_level` (MRA_LOG_*) go to `log`. With `interruptible`, an
// InterruptGuard's signal stops the plugin call that is running (the caller unwatches the host
// before it goes).
ResolvedExperiment resolve_experiment(const Experiment& experiment, std::ostream& log,
                                      int32_t log_level = MRA_LOG_WARNING,
                                      bool interruptible = false,
                                      const ResolveStepHook& on_step = nullptr);

// How long a trial's worker runs before it is killed: the time limit and a grace to return.
double trial_kill_seconds(double time_limit);

// Resolves `experiment` once in a child process, each step under a limit (time: a problem's
// steps trial_kill_seconds, the steps that run once at least 30 s, those that load plugins 60 s
// more for the probes; memory: `memory_limit` as RLIMIT_AS, as a trial), so that a plugin that
// crashes, hangs, exits or hogs memory before the first trial costs the run one line, never the
// campaign process. Throws InputError: the resolution's own error, or "PLUGIN: STEP: what happened"
// for the step the child died in. False when a signal (InterruptGuard) came meanwhile.
// The plugins' log lines of a resolution that failed go to `log` before the error.
bool rehearse_resolution(const Experiment& experiment, std::ostream& log, int32_t log_level,
                         uint64_t memory_limit);

// resolve_experiment in the campaign process once rehearse_resolution passed, each step under
// the same limits: a plugin that fails only when run again (a second load, a file it changed)
// ends the process with one line "PLUGIN: STEP: what happened" and status 2 (a crash, an exit,
// a step past its limit, memory past `memory_limit` more than the process held); nothing is
// written yet then, so every record of an earlier run is kept.
ResolvedExperiment resolve_guarded(const Experiment& experiment, std::ostream& log,
                                   int32_t log_level, uint64_t memory_limit);

// One trial, as a worker runs it: the record, and the text form of each state of a solved path.
struct TrialOutcome {
  TrialRecord record;
  std::vector<std::string> path;
  std::vector<std::string> processed_path;  // from a domain that post-processes; may be empty
  // A solved path as a continuous planner's points (`dimension` numbers each) or as a lattice
  // planner's states (the domain's state words each); the other is empty.
  std::vector<double> points;
  uint32_t dimension = 0;
  std::vector<int32_t> states;
};
TrialOutcome run_trial(ResolvedExperiment& resolved, size_t planner, uint32_t problem,
                       const std::string& output_dir, std::ostream& log);

// Runs `planner` on `problem` once, untimed and unrecorded, for at most kWarmUpSeconds of
// search, with plugin lines muted: a worker does this before its first trial, so that trial does
// not pay the page faults of what a search touches (the domain's tables, copied on first write
// from the campaign process the worker was forked from, and the planner's). Whatever it throws
// is dropped: the trial itself meets it again and records it.
constexpr double kWarmUpSeconds = 0.1;
void warm_up(ResolvedExperiment& resolved, size_t planner, uint32_t problem);

// The record of a trial as the campaign knows it before it runs (planner, problem, start, goal).
TrialRecord trial_header(const ResolvedExperiment& resolved, size_t planner, uint32_t problem);

// Seeds depend on the experiment seed, the planner's label and the problem, never on list
// positions: reordering or adding planners changes no trial.
uint64_t trial_seed(uint64_t seed, const std::string& label, uint32_t problem);

// The shard (of `shards`) a trial belongs to: a hash of the planner's label and the problem, so
// every shard is disjoint and the split does not depend on the order of planners or problems.
unsigned shard_of(const std::string& label, uint32_t problem, unsigned shards);

// Checks every step of a processed path: in the domain's continuous space, each segment by its
// motion check; without one, each step as one of the domain's moves (at any resolution) and the
// cost. Empty when valid; else why not.
std::string check_processed_path(const loader::AbiDomain& domain, const ContinuousSpace* space,
                                 const loader::AbiDomain::Processed& processed,
                                 const int32_t* start);

// Re-derives every step of `path` from the domain's own successors under `resolutions` (a mask
// of domain resolution indices). Empty when the path is valid and costs `cost`; else why not.
std::string check_path(const loader::AbiDomain& domain, const std::vector<int32_t>& path,
                       uint32_t path_length, const int32_t* start, double cost,
                       uint32_t resolutions);

// SIGINT and SIGTERM for the whole of `mra run`, resolution included: the first asks the running
// plugin call (through the watched host's should_stop) and then the campaign to stop; a second
// ends the process at once. The previous handlers come back when the guard goes.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  static int signal();  // the first signal received, 0 while none
  // The host services whose stop a signal requests (nullptr: none); asked at once when a signal
  // came before.
  static void watch(loader::HostServices* host);

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// The output folder's lock (flock on the folder itself and on OUTPUT/.lock, which holds the
// pid): one campaign at a time, even when OUTPUT/.lock is deleted under it. The kernel releases
// it however the process ends; workers never inherit it.
class OutputLock {
 public:
  explicit OutputLock(const std::string& dir);  // throws InputError naming the holder's pid
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  // Whether a campaign (of this host or an older one) holds `dir`'s lock now, and its pid.
  static bool held_by_another(const std::string& dir);
  static std::string holder(const std::string& dir);

 private:
  int fd_ = -1, dir_fd_ = -1;
};

// Runs every trial not yet recorded in the output directory; returns all records (old and new)
// and sets `any_error` when some trial ended in error, crashed or out_of_memory.
//
// SIGINT or SIGTERM (Ctrl-C, scancel, a batch system's time limit) interrupts the campaign
// cleanly: no new trial starts, the running ones are asked to stop (the planners' external stop
// and the plugins' mra_host.should_stop) and are not recorded, so --resume runs them again. The
// signal is returned in `interrupted_by` (0 when the campaign ran to its end).
std::vector<TrialRecord> run_campaign(ResolvedExperiment& resolved, const RunOptions& options,
                                      const std::string& output_dir,
                                      std::vector<TrialRecord> previous, std::ostream& log,
                                      bool* any_error, int* interrupted_by);

}  // namespace mra::host
