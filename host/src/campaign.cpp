// Running a campaign: trials go to worker processes, reused across trials and replaced when one
// dies. A plugin that crashes, aborts, hangs, exits or runs out of memory costs its trial (as
// `crashed`, `timeout` or `out_of_memory`), never the campaign. Records are appended by the
// parent alone, one write(2) each, in the order trials end.
#include "campaign.hpp"
#include "process/child.hpp"
#include "text.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <new>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace mra::host {
namespace {

// After an interrupt, a running trial gets this long to notice the stop before it is killed.
constexpr double kStopSeconds = 5.0;

// The signal that interrupted the run (parent), 0 while none has; and the host services whose
// running plugin call it asks to stop.
volatile sig_atomic_t g_interrupt = 0;
std::atomic<loader::HostServices*> g_watched_host{nullptr};
void on_interrupt(int signal) {
  if (g_interrupt) {  // a second signal: the user insists, end now (records are already on disk)
    ::signal(signal, SIG_DFL);
    ::raise(signal);
    return;
  }
  g_interrupt = signal;
  if (loader::HostServices* host = g_watched_host.load()) host->request_stop(true);
}

// The worker's host services, so its signal handler can ask the running trial to stop.
loader::HostServices* g_worker_host = nullptr;
void on_worker_interrupt(int) {
  if (g_worker_host) g_worker_host->request_stop(true);  // an atomic store: signal-safe
}

void set_interrupt_handler(void (*handler)(int), struct sigaction* old_int,
                           struct sigaction* old_term) {
  struct sigaction action {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, old_int);
  ::sigaction(SIGTERM, &action, old_term);
}

uint64_t read_peak_rss() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}

// Lets the next VmHWM measure this trial alone (Linux: "5" resets the peak RSS).
void reset_peak_rss() {
  int fd = ::open("/proc/self/clear_refs", O_WRONLY | O_CLOEXEC);
  if (fd < 0) return;
  (void)!::write(fd, "5", 1);
  ::close(fd);
}

std::string json_path_line(const TrialRecord& rec, const std::vector<std::string>& states,
                           const std::vector<std::string>& processed) {
  std::string line = "{\"planner\":" + json_string(rec.planner) +
                     ",\"problem\":" + std::to_string(rec.problem) + ",\"states\":[";
  for (size_t i = 0; i < states.size(); ++i) line += (i ? "," : "") + json_string(states[i]);
  line += "]";
  if (!processed.empty()) {
    line += ",\"processed\":[";
    for (size_t i = 0; i < processed.size(); ++i)
      line += (i ? "," : "") + json_string(processed[i]);
    line += "]";
  }
  return line + "}";
}

// The worker: reads "PLANNER PROBLEM\n" tasks, answers each with the path line ("P ...") when
// solved and the record line ("R ..."). Its stdout is the parent's stderr, so whatever a plugin
// prints never mixes into the progress lines.
[[noreturn]] void worker_main(ResolvedExperiment& r, const std::string& output_dir,
                              uint64_t memory_limit, unsigned jobs, int in, int out) {
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  // The worker leads a process group of its own, not the terminal's: a plugin that read the
  // terminal would be stopped (SIGTTIN) until killed as a hang. It reads nothing.
  const int nothing = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (nothing >= 0) {
    ::dup2(nothing, STDIN_FILENO);
    ::close(nothing);
  }
  // Ctrl-C reaches the whole process group: the worker stops its trial and waits for the parent
  // instead of dying (which the parent would record as a crash).
  g_worker_host = r.host.get();
  set_interrupt_handler(&on_worker_interrupt, nullptr, nullptr);
  process::limit_address_space(memory_limit);
  // A crash writes no core file: dumping a worker near its memory limit takes longer than the
  // grace the parent gives it, and its trial would read `timeout`.
  rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  std::string buffer;
  bool warmed_up = false;
  for (;;) {
    size_t nl;
    while ((nl = buffer.find('\n')) == std::string::npos) {
      char chunk[256];
      ssize_t n = ::read(in, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(0);
      buffer.append(chunk, size_t(n));
    }
    std::istringstream task(buffer.substr(0, nl));
    buffer.erase(0, nl + 1);
    size_t planner = 0;
    uint32_t problem = 0;
    task >> planner >> problem;
    if (!warmed_up) {
      warm_up(r, planner, problem);
      warmed_up = true;
    }
    reset_peak_rss();
    TrialOutcome outcome;
    try {
      outcome = run_trial(r, planner, problem, output_dir, std::cout);
    } catch (const std::bad_alloc& ex) {
      // An allocation that failed, or a plugin that answered MRA_ERROR_OUT_OF_MEMORY.
      outcome = TrialOutcome();
      outcome.record = trial_header(r, planner, problem);
      outcome.record.status = TrialStatus::kOutOfMemory;
      const loader::PluginOutOfMemory* plugin = dynamic_cast<const loader::PluginOutOfMemory*>(&ex);
      outcome.record.error = (plugin ? std::string(plugin->what()) + ": " : std::string()) +
                             "out of memory (memory_limit " + std::to_string(memory_limit) +
                             " bytes)";
    }
    std::cout.flush();
    outcome.record.peak_rss_bytes = read_peak_rss();
    outcome.record.jobs = jobs;
    std::string reply;
    if (!outcome.path.empty())
      reply += "P " + json_path_line(outcome.record, outcome.path, outcome.processed_path) + "\n";
    reply += "R " + outcome.record.to_json() + "\n";
    if (!process::write_all(out, reply)) ::_exit(0);
    if (outcome.record.status == TrialStatus::kOutOfMemory)
      ::_exit(0);  // a fresh worker, a clean heap
  }
}

struct Worker {
  process::Child child;
  long task = -1;  // index into the task list, -1 when idle
  process::Clock::time_point started, kill_at;
  std::string received;
  std::string path_line;  // the solved path the worker sent before its record
  // The largest resident set and address space seen while its trial ran (sampled).
  uint64_t peak_rss = 0, peak_address_space = 0;
};

std::string duration_text(double seconds) {
  char text[32];
  const long s = long(seconds + 0.5);
  if (s < 60)
    std::snprintf(text, sizeof text, "%lds", s);
  else if (s < 3600)
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  return text;
}

// Progress on stderr: on a terminal one line rewritten in place, otherwise a plain line every
// few seconds (a log file or a batch system's output stays readable).
class Progress {
 public:
  Progress(size_t total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2) == 1) {}
  void trial_done(bool failure) {
    ++done_;
    failures_ += failure;
    show(false);
  }
  void tick() { show(false); }
  void finish() {
    if (quiet_ || total_ == 0) return;
    if (tty_)
      show(true), process::write_all(2, "\n");
    else
      show(true);
  }

 private:
  void show(bool force) {
    if (quiet_ || total_ == 0) return;
    const auto now = process::Clock::now();
    const double every = tty_ ? 0.2 : 5.0;
    if (!force && std::chrono::duration<double>(now - last_).count() < every) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string line = "progress: " + std::to_string(done_) + "/" + std::to_string(total_) +
                       " trials, " + std::to_string(failures_) + " failed, " +
                       duration_text(elapsed) + " elapsed";
    if (done_ > 0 && done_ < total_)
      line += ", ETA " + duration_text(elapsed / double(done_) * double(total_ - done_));
    process::write_all(2, tty_ ? "\r\033[K" + line : line + "\n");
  }
  size_t total_, done_ = 0, failures_ = 0;
  bool quiet_, tty_;
  process::Clock::time_point start_ = process::Clock::now(), last_ = start_;
};

}  // namespace

// Past the time limit a worker gets a grace to return on its own before it is killed.
double trial_kill_seconds(double time_limit) { return time_limit + 1.0 + 0.1 * time_limit; }

InterruptGuard::InterruptGuard() {
  g_interrupt = 0;
  set_interrupt_handler(&on_interrupt, &old_int_, &old_term_);
  // A probe waiting for a plugin's constructor ends at the signal, not at its timeout.
  loader::set_probe_stop([] { return g_interrupt != 0; });
}

InterruptGuard::~InterruptGuard() {
  loader::set_probe_stop(nullptr);
  g_watched_host.store(nullptr);
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

int InterruptGuard::signal() { return g_interrupt; }

void InterruptGuard::watch(loader::HostServices* host) {
  g_watched_host.store(host);
  if (host && g_interrupt) host->request_stop(true);
}

namespace {
// The pid OUTPUT/.lock names ("unknown" when none).
std::string lock_holder(int fd) {
  char holder[64] = {0};
  const ssize_t n = fd >= 0 ? ::pread(fd, holder, sizeof holder - 1, 0) : 0;
  std::string pid = n > 0 ? std::string(holder, size_t(n)) : "";
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() ? "unknown" : printable(pid);
}
}  // namespace

OutputLock::OutputLock(const std::string& dir) {
  const std::string path = (fs::path(dir) / ".lock").string();
  auto refuse = [&](int pid_fd) {
    const std::string pid = lock_holder(pid_fd);
    if (pid_fd >= 0) ::close(pid_fd);
    if (fd_ >= 0) ::close(fd_);
    if (dir_fd_ >= 0) ::close(dir_fd_);
    fd_ = dir_fd_ = -1;
    throw InputError(dir + ": another mra run (pid " + pid +
                     ") is writing this output directory; wait for it or use --output");
  };
  // The directory itself is locked: unlike OUTPUT/.lock, it cannot be deleted or replaced while
  // the campaign writes into it. The file is locked too (as older hosts lock it) and names the
  // holder.
  dir_fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd_ < 0)
    throw InputError(dir + ": cannot open the output directory: " + std::strerror(errno));
  if (::flock(dir_fd_, LOCK_EX | LOCK_NB) != 0) refuse(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    ::close(dir_fd_);
    dir_fd_ = -1;
    throw InputError(path + ": cannot open the lock file: " + std::strerror(err));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) refuse(::dup(fd_));
  const std::string mine = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, mine.data(), mine.size(), 0);
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);
  if (dir_fd_ >= 0) ::close(dir_fd_);
}

bool OutputLock::held_by_another(const std::string& dir) {
  for (const std::string& path : {dir, (fs::path(dir) / ".lock").string()}) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    const bool free = ::flock(fd, LOCK_SH | LOCK_NB) == 0;
    ::close(fd);
    if (!free) return true;
  }
  return false;
}

std::string OutputLock::holder(const std::string& dir) {
  const int fd = ::open((fs::path(dir) / ".lock").c_str(), O_RDONLY | O_CLOEXEC);
  const std::string pid = lock_holder(fd);
  if (fd >= 0) ::close(fd);
  return pid;
}

std::vector<TrialRecord> run_campaign(ResolvedExperiment& r, const RunOptions& options,
                                      const std::string& output, std::vector<TrialRecord> previous,
                                      std::ostream& log, bool* any_error, int* interrupted_by) {
  const Experiment& e = *r.experiment;
  const std::string trials_path = (fs::path(output) / "trials.jsonl").string();
  TrialLog trials(trials_path);
  TrialLog paths((fs::path(output) / "paths.jsonl").string());

  // A trial recorded as failed runs again only when asked; its new record then supersedes the
  // old one (the summary keeps the last record of each trial).
  std::set<std::pair<std::string, uint32_t>> done;
  for (const TrialRecord& rec : previous)
    if (!(options.retry_failed && is_failure(rec.status))) done.insert({rec.planner, rec.problem});
  std::vector<TrialRecord> records = std::move(previous);

  std::vector<std::pair<size_t, uint32_t>> tasks;
  size_t skipped = 0;
  for (uint32_t pi = 0; pi < r.problems.size(); ++pi)
    for (size_t k = 0; k < r.planners.size(); ++k) {
      if (shard_of(e.planners[k].label, pi, options.shards) != options.shard) continue;
      if (done.count({e.planners[k].label, pi}))
        ++skipped;
      else
        tasks.push_back({k, pi});
    }

  const unsigned jobs = std::max(1u, options.jobs);
  const uint64_t memory_limit = options.memory_limit;
  std::vector<Worker> workers(std::min<size_t>(jobs, std::max<size_t>(tasks.size(), 1)));
  std::deque<size_t> pending;
  std::set<size_t> requeued;  // tasks a signalled worker gave back once
  for (size_t i = 0; i < tasks.size(); ++i) pending.push_back(i);
  const double limit = trial_kill_seconds(e.time_limit);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  struct sigaction old_pipe {};
  ::sigaction(SIGPIPE, &ignore, &old_pipe);
  bool stopping = false;

  Progress progress(tasks.size(), options.quiet);
  // The planner column of the trial lines holds the longest label.
  size_t label_width = 12;
  for (const auto& p : e.planners) label_width = std::max(label_width, display_width(p.label));
  auto finish = [&](TrialRecord rec, const std::string& path_line) {
    // A trial that was running when the campaign was interrupted has no result: it runs again
    // on --resume.
    if (stopping) return;
    if (!path_line.empty()) paths.append_line(path_line);
    trials.append(rec);
    if (is_failure(rec.status)) *any_error = true;
    if (!options.quiet) {
      if (::isatty(2) == 1 && ::isatty(1) == 1) process::write_all(2, "\r\033[K");
      log << "  problem " << std::setw(3) << rec.problem << "  "
          << pad_right(rec.planner, label_width) << std::right << " " << std::setw(8)
          << to_string(rec.status) << " " << pad_left(format_seconds(rec.seconds), 10);
      if (rec.cost >= 0) log << std::fixed << std::setprecision(2) << "  cost " << rec.cost;
      log << "  expansions " << rec.total_expansions;
      if (!rec.error.empty()) log << "  (" << printable(rec.error) << ")";
      log << "\n";
      log.flush();
    }
    progress.trial_done(is_failure(rec.status));
    records.push_back(std::move(rec));
  };
  // A worker that died, was killed or broke the reply protocol: its trial is recorded from what
  // the parent knows. The worker's process group dies with it (helpers a plugin forked).
  enum class Loss { kDied, kTimedOut, kBadReply };
  auto lost = [&](Worker& w, Loss loss, const std::string& reply = "") {
    const process::Exit exit =
        process::reap(w.child, loss != Loss::kDied, process::after_seconds(2.0));
    const auto [planner, problem] = tasks[size_t(w.task)];
    TrialRecord rec = trial_header(r, planner, problem);
    rec.seconds = std::chrono::duration<double>(process::Clock::now() - w.started).count();
    rec.jobs = jobs;
    rec.peak_rss_bytes = std::max(exit.max_rss_bytes, w.peak_rss);
    // Near the limit by either measure: the address space (RLIMIT_AS) is what runs out first.
    const bool near_limit = memory_limit && (rec.peak_rss_bytes >= memory_limit / 2 ||
                                             w.peak_address_space >= memory_limit / 10 * 9);
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.3g", rec.seconds);
    if (loss == Loss::kBadReply) {
      rec.status = TrialStatus::kCrashed;
      rec.error =
          "the worker's reply is not a trial record (did a plugin write to its file "
          "descriptors?): " +
          printable(reply, 200);
    } else if (near_limit && (exit.signaled || loss == Loss::kTimedOut)) {
      rec.status = TrialStatus::kOutOfMemory;
      if (exit.signaled && loss == Loss::kDied) rec.signal = process::signal_name(exit.signal);
      rec.error = loss == Loss::kTimedOut
                      ? std::string("killed after ") + seconds + " s at its memory_limit"
                      : "the worker " + exit.describe() + " near its memory_limit";
    } else if (loss == Loss::kTimedOut) {
      rec.status = TrialStatus::kTimeout;
      rec.error = std::string("killed after ") + seconds +
                  " s: the plugin did not return within the time limit";
    } else {
      rec.status = TrialStatus::kCrashed;
      if (exit.signaled) rec.signal = process::signal_name(exit.signal);
      rec.error = exit.signaled ? "the worker " + exit.describe() + " during the trial"
                                : "a plugin ended the worker process (exit status " +
                                      std::to_string(exit.code) + ") during the trial";
    }
    w.task = -1;
    w.received.clear();
    w.path_line.clear();
    finish(std::move(rec), "");
  };

  while (!pending.empty() ||
         std::any_of(workers.begin(), workers.end(), [](const Worker& w) { return w.task >= 0; })) {
    if (g_interrupt && !stopping) {
      stopping = true;
      pending.clear();
      // The signal may have come to this process alone (kill PID), not to its group.
      for (Worker& w : workers)
        if (w.task >= 0) {
          ::kill(w.child.pid, SIGTERM);
          w.kill_at = std::min(w.kill_at, process::after_seconds(kStopSeconds));
        }
    }
    for (Worker& w : workers) {
      if (w.task >= 0 || pending.empty()) continue;
      const bool fresh = w.child.pid < 0;
      if (fresh)
        w.child = process::spawn(
            [&](int in, int out) { worker_main(r, output, memory_limit, jobs, in, out); });
      w.task = long(pending.front());
      pending.pop_front();
      w.started = process::Clock::now();
      // A fresh worker warms up on its first task before running it (warm_up): set_problem twice.
      w.kill_at = process::after_seconds(fresh ? 2 * limit : limit);
      w.peak_rss = w.peak_address_space = 0;
      const auto [planner, problem] = tasks[size_t(w.task)];
      if (!process::write_all(w.child.to_child,
                              std::to_string(planner) + " " + std::to_string(problem) + "\n"))
        lost(w, Loss::kDied);
    }
    // The memory each running worker holds, sampled for the out_of_memory verdict.
    for (Worker& w : workers) {
      if (w.task < 0) continue;
      const process::Memory memory = process::memory_of(w.child);
      w.peak_rss = std::max(w.peak_rss, memory.resident_bytes);
      w.peak_address_space = std::max(w.peak_address_space, memory.address_space_bytes);
    }
    std::vector<pollfd> fds;
    std::vector<Worker*> polled;
    int wait_ms = 200;
    for (Worker& w : workers)
      if (w.task >= 0) {
        fds.push_back(pollfd{w.child.from_child, POLLIN, 0});
        polled.push_back(&w);
        wait_ms = std::min(wait_ms, process::ms_until(w.kill_at));
      }
    if (fds.empty()) continue;
    progress.tick();
    int n = ::poll(fds.data(), fds.size(), wait_ms);
    if (n < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    for (size_t i = 0; i < fds.size(); ++i) {
      Worker& w = *polled[i];
      if (n > 0 && fds[i].revents) {
        char chunk[65536];
        ssize_t got = ::read(w.child.from_child, chunk, sizeof chunk);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) {
          lost(w, Loss::kDied);
          continue;
        }
        w.received.append(chunk, size_t(got));
        for (size_t nl; w.task >= 0 && (nl = w.received.find('\n')) != std::string::npos;) {
          const std::string line = w.received.substr(0, nl);
          w.received.erase(0, nl + 1);
          if (line.rfind("P ", 0) == 0) {
            w.path_line = line.substr(2);
            continue;
          }
          // The worker alone was signalled (a process-group signal reaches it before the
          // campaign, or someone signalled it): its trial did not end. It runs again in a fresh
          // worker (this one's stop stays asked), once; when the campaign stops meanwhile, on
          // --resume. (Inside a JSON record that text can only be the status field.)
          if (line.rfind("R ", 0) == 0 &&
              line.find("\"status\":\"stopped\"") != std::string::npos &&
              requeued.insert(size_t(w.task)).second) {
            const size_t task = size_t(w.task);
            w.task = -1;
            w.received.clear();
            w.path_line.clear();
            process::reap(w.child, true, process::after_seconds(2.0));
            if (!stopping && !g_interrupt) pending.push_front(task);
            break;
          }
          TrialRecord rec;
          try {
            if (line.rfind("R ", 0) != 0) throw std::runtime_error("not a reply");
            rec = TrialRecord::from_json(line.substr(2));
          } catch (const std::exception&) {
            lost(w, Loss::kBadReply, line);  // a plugin wrote into the worker's reply pipe
            break;
          }
          w.task = -1;
          const bool out_of_memory = rec.status == TrialStatus::kOutOfMemory;
          finish(std::move(rec), w.path_line);
          w.path_line.clear();
          if (out_of_memory) process::reap(w.child, false, process::after_seconds(2.0));
        }
      } else if (w.task >= 0 && process::has_exited(w.child) &&
                 !process::readable(w.child.from_child)) {
        // Gone while its pipe stays open (a helper it forked holds it): lost now, not at its
        // time limit.
        lost(w, Loss::kDied);
      } else if (w.task >= 0 && process::ms_until(w.kill_at) == 0) {
        lost(w, Loss::kTimedOut);
      }
    }
  }
  progress.finish();
  for (Worker& w : workers)
    if (w.child.pid >= 0) process::reap(w.child, false, process::after_seconds(5.0));
  ::sigaction(SIGPIPE, &old_pipe, nullptr);
  *interrupted_by = g_interrupt;
  if (skipped && !options.quiet) log << "resumed: skipped " << skipped << " recorded trials\n";
  return records;
}

}  // namespace mra::host
