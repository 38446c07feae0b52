// Resolving an experiment: every plugin loaded, every planner created, every problem validated,
// so a bad input is reported before any trial runs rather than as the 40th trial's error.
#include "campaign.hpp"
#include "process/child.hpp"
#include "process/step_guard.hpp"
#include "text.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <sstream>
#include <streambuf>
#include <vector>

namespace mra::host {

std::vector<std::pair<std::string, const loader::Plugin*>> ResolvedExperiment::plugins() const {
  std::vector<std::pair<std::string, const loader::Plugin*>> used = {{"domain", &domain->plugin()}};
  for (const auto& planner : planners)
    for (const auto& p : planner->plugins()) used.push_back(p);
  if (schedulers)
    for (const auto& p : schedulers->plugins()) used.push_back(p);
  return used;
}

ResolvedExperiment resolve_experiment(const Experiment& e, std::ostream& log, int32_t log_level,
                                      bool interruptible, const ResolveStepHook& on_step) {
  ResolvedExperiment r;
  auto step = [&](const std::string& plugin, const std::string& what) {
    if (on_step) on_step(plugin, what);
  };
  r.experiment = &e;
  r.plugin_dirs = loader::plugin_search_dirs();
  auto at = [](const SourceLocation& where, const std::string& what, const std::exception& ex) {
    return InputError(where.where() + ": " + what + ": " + ex.what());
  };
  // A plugin's refusal, at the line of the node it names (else of its section).
  auto refused = [](const ConfigSource& source, const std::string& what,
                    const loader::PluginError& ex) {
    return InputError(source.where(ex.node()) + ": " + what + ": " + ex.what());
  };
  r.host = std::make_unique<loader::HostServices>(&log, log_level, e.memory_budget);
  r.host->set_trial_seed(e.seed);
  r.schedulers = std::make_unique<loader::SchedulerService>(*r.host, r.plugin_dirs);
  if (interruptible) InterruptGuard::watch(r.host.get());
  step("domain plugin '" + e.domain.plugin + "'", "load");
  try {
    r.domain_plugin = loader::find_plugin(e.domain.plugin, e.base_dir, r.plugin_dirs,
                                          loader::PluginKind::kDomain);
  } catch (const loader::PluginError& ex) {
    throw at(e.domain.location, "domain.plugin", ex);
  }
  const std::string domain_name =
      "domain plugin '" + r.domain_plugin.id() + "' (" + r.domain_plugin.path() + ")";
  step(domain_name, "create");
  try {
    r.domain = std::make_unique<loader::AbiDomain>(r.domain_plugin, *e.domain.config.tree, *r.host);
  } catch (const loader::PluginError& ex) {
    throw refused(e.domain.config, "domain.config", ex);
  }

  if (r.domain->can_post_process()) {
    step(domain_name, "continuous_space");
    try {
      r.continuous_space = ContinuousSpace::find(*r.domain);
    } catch (const loader::PluginError& ex) {
      throw refused(e.domain.config, "domain.config", ex);
    }
  }

  const PlannerEnv env{e, *r.domain, *r.host, r.plugin_dirs};
  for (const PlannerConfig& p : e.planners) {
    step("planner '" + p.label + "' (" + p.algorithm + ")", "create");
    r.planners.push_back(p.kind->create(p, env));
  }

  uint32_t problem_count = 0;
  step(domain_name, "load_problems");
  try {
    problem_count = r.domain->load_problems(*e.problems.tree);
  } catch (const loader::PluginError& ex) {
    throw refused(e.problems, "problems", ex);
  }
  if (problem_count == 0) throw InputError(e.problems.location.where() + ": problems: none given");
  for (uint32_t i = 0; i < problem_count; ++i) {
    try {
      const std::string index = "(" + std::to_string(i) + ")";
      step(domain_name, "problem" + index);
      r.problems.push_back(r.domain->problem(i));
      step(domain_name, "set_problem" + index);
      r.domain->set_problem(i);
      step(domain_name, "state_to_text" + index);
      r.start_texts.push_back(r.domain->state_to_text(r.problems.back().start.data()));
    } catch (const loader::PluginError& ex) {
      throw at(e.problems.location, "problem " + std::to_string(i), ex);
    }
  }
  for (uint32_t index : e.pictures.problems)
    if (index >= problem_count)
      throw InputError(e.pictures.location.where() + ": pictures.problems: problem " +
                       std::to_string(index) + " does not exist (there are " +
                       std::to_string(problem_count) + ")");
  r.wants_pictures = !e.pictures.planners.empty() && !e.pictures.problems.empty();
  if (r.wants_pictures && !r.domain->render_extension())
    throw InputError(e.pictures.location.where() + ": pictures: domain '" + r.domain_plugin.id() +
                     "' cannot render pictures");
  return r;
}

namespace {

// A step of the trials (a problem's set_problem, state_to_text) gets a trial's limit. A step
// that runs once (create, load_problems) gets at least kOnceSeconds: a trial's limit may be
// far shorter than reading a domain's data. A step that loads plugins (the domain's, a
// planner's and its schedulers' at create) probes every file on the search path, each probe
// bounded on its own: it gets kLoadExtraSeconds more.
constexpr double kOnceSeconds = 30.0;
constexpr double kLoadExtraSeconds = 60.0;

double step_limit_seconds(const std::string& plugin, const std::string& step, double trial) {
  for (const char* per_problem : {"problem(", "set_problem(", "state_to_text("})
    if (step.rfind(per_problem, 0) == 0) return trial;
  const double once = std::max(trial, kOnceSeconds);
  if (step == "load" || plugin.rfind("planner ", 0) == 0) return once + kLoadExtraSeconds;
  return once;
}

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return text;
}

// The child's log: each complete line goes to the parent as "L LINE", which shows it only when
// the resolution failed (otherwise its own resolution logs the same lines once).
class LineForwarder : public std::streambuf {
 public:
  explicit LineForwarder(int fd) : fd_(fd) {}

 protected:
  int overflow(int c) override {
    if (c == EOF) return 0;
    if (c != '\n') {
      if (line_.size() < 4096) line_ += char(c);
      return c;
    }
    const std::string message = "L " + one_line(line_) + "\n";
    line_.clear();
    if (!process::write_all(fd_, message)) ::_exit(0);
    return c;
  }

 private:
  int fd_;
  std::string line_;
};

// The rehearsal child: reports each step as it begins ("S PLUGIN\tSTEP"), then the outcome:
// "K" resolved, "E MESSAGE" bad input, "M MESSAGE" out of memory. It never runs the plugins'
// destructors: the parent has what it needs once the outcome is written.
[[noreturn]] void rehearsal_main(const Experiment& e, int32_t log_level, uint64_t memory_limit,
                                 int out) {
  const int nothing = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  if (nothing >= 0) {
    ::dup2(nothing, STDIN_FILENO);
    ::dup2(nothing, STDOUT_FILENO);  // the parent's resolution prints what a plugin prints
    ::close(nothing);
  }
  process::limit_address_space(memory_limit);
  rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  ::signal(SIGINT, SIG_IGN);  // the parent decides what an interrupt ends
  ::signal(SIGTERM, SIG_DFL);
  LineForwarder forwarder(out);
  std::ostream log(&forwarder);
  std::string outcome;
  try {
    resolve_experiment(
        e, log, log_level, false, [out](const std::string& plugin, const std::string& step) {
          if (!process::write_all(out, "S " + one_line(plugin) + "\t" + one_line(step) + "\n"))
            ::_exit(0);
        });
    outcome = "K\n";
  } catch (const std::bad_alloc& ex) {
    outcome = "M " + one_line(ex.what()) + "\n";
  } catch (const std::exception& ex) {
    outcome = "E " + one_line(ex.what()) + "\n";
  }
  process::write_all(out, outcome);
  ::_exit(0);
}

}  // namespace

bool rehearse_resolution(const Experiment& e, std::ostream& log, int32_t log_level,
                         uint64_t memory_limit) {
  process::Child child;
  try {
    child = process::spawn([&](int, int out) { rehearsal_main(e, log_level, memory_limit, out); });
  } catch (const std::exception& ex) {
    throw InputError(std::string("cannot resolve the experiment in a child process: ") + ex.what());
  }
  const double step_limit = trial_kill_seconds(e.time_limit);
  std::string plugin = "domain plugin '" + e.domain.plugin + "'", step = "load", received;
  std::string outcome;
  std::vector<std::string> logged;  // the plugins' lines, shown when the resolution fails
  double step_seconds = step_limit_seconds(plugin, step, step_limit);
  auto deadline = process::after_seconds(step_seconds);
  uint64_t peak_rss = 0, peak_address_space = 0;
  bool timed_out = false, eof = false;
  while (!eof && outcome.empty()) {
    if (InterruptGuard::signal()) {
      process::reap(child, true, process::after_seconds(2.0));
      return false;
    }
    const process::Memory memory = process::memory_of(child);
    peak_rss = std::max(peak_rss, memory.resident_bytes);
    peak_address_space = std::max(peak_address_space, memory.address_space_bytes);
    const int wait_ms = std::min(process::ms_until(deadline), 100);
    if (wait_ms == 0) {
      timed_out = true;
      break;
    }
    pollfd p{child.from_child, POLLIN, 0};
    const int n = ::poll(&p, 1, wait_ms);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // Gone while a process it forked holds the pipe: lost now, not at the step's limit.
      if (process::has_exited(child) && !process::readable(child.from_child)) break;
      continue;
    }
    char chunk[4096];
    const ssize_t got = ::read(child.from_child, chunk, sizeof chunk);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      eof = true;
      break;
    }
    received.append(chunk, size_t(got));
    for (size_t nl; (nl = received.find('\n')) != std::string::npos;) {
      const std::string line = received.substr(0, nl);
      received.erase(0, nl + 1);
      if (line.rfind("L ", 0) == 0) {
        if (logged.size() < 100) logged.push_back(line.substr(2));
      } else if (line.rfind("S ", 0) == 0) {
        const size_t tab = line.find('\t');
        plugin = line.substr(2, tab == std::string::npos ? std::string::npos : tab - 2);
        step = tab == std::string::npos ? "" : line.substr(tab + 1);
        step_seconds = step_limit_seconds(plugin, step, step_limit);
        deadline = process::after_seconds(step_seconds);
      } else {
        outcome = line;
        break;
      }
    }
  }
  const process::Exit exit = process::reap(child, timed_out, process::after_seconds(5.0));
  if (InterruptGuard::signal()) return false;
  if (outcome == "K") return true;
  for (const std::string& line : logged) log << line << "\n";
  log.flush();
  if (outcome.rfind("E ", 0) == 0) throw InputError(outcome.substr(2));
  const std::string at = printable(plugin) + ": " + printable(step) + ": ";
  const std::string limit_text =
      " (memory_limit " + std::to_string(memory_limit) + " bytes); no trial ran";
  if (outcome.rfind("M ", 0) == 0) throw InputError(at + "out of memory" + limit_text);
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.3g", step_seconds);
  const uint64_t rss = std::max(exit.max_rss_bytes, peak_rss);
  const bool near_limit =
      memory_limit && (rss >= memory_limit / 2 || peak_address_space >= memory_limit / 10 * 9);
  if (near_limit && (exit.signaled || timed_out))
    throw InputError(at + "ran out of memory" + limit_text);
  if (timed_out) throw InputError(at + "did not return within " + seconds + " s; no trial ran");
  if (exit.signaled) throw InputError(at + exit.describe() + "; no trial ran");
  throw InputError(at + "ended the process (exit status " + std::to_string(exit.code) +
                   ") without an answer; no trial ran");
}

ResolvedExperiment resolve_guarded(const Experiment& e, std::ostream& log, int32_t log_level,
                                   uint64_t memory_limit) {
  const double step_limit = trial_kill_seconds(e.time_limit);
  process::StepGuard guard(memory_limit);
  try {
    return resolve_experiment(
        e, log, log_level, true, [&](const std::string& plugin, const std::string& step) {
          guard.begin(plugin, step, step_limit_seconds(plugin, step, step_limit));
        });
  } catch (const std::bad_alloc&) {
    throw InputError(guard.where() + "out of memory" + guard.limit_text() +
                     " in the campaign process (it had passed in a child); no trial ran");
  }
}

}  // namespace mra::host
