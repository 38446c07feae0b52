#include "process/step_guard.hpp"

#include "process/child.hpp"
#include "text.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace mra::host::process {
namespace {

// What the handlers write, prepared before each step (a handler may only copy bytes out).
constexpr size_t kLineCapacity = 2048;
char g_where[kLineCapacity];  // "mra: PLUGIN: STEP: "
size_t g_where_size = 0;
char g_limit[96];  // " (memory_limit N bytes)"
size_t g_limit_size = 0;
std::atomic<bool> g_active{false};
uint64_t g_space_limit = 0;  // the RLIMIT_AS set while guarded; 0: none
rlimit g_old_space{};

constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
struct sigaction g_old[sizeof kSignals / sizeof kSignals[0]];
stack_t g_old_stack;
alignas(16) char g_stack[1 << 16];  // the handlers' own stack: a stack overflow is reported too

void put(const char* text, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(STDERR_FILENO, text, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    text += n;
    size -= size_t(n);
  }
}
void put(const char* text) { put(text, std::strlen(text)); }

[[noreturn]] void last_words(const char* what, const char* more = "") {
  put(g_where, g_where_size);
  // A crash near the limit is the memory running out (a careless plugin's unchecked malloc).
  if (g_space_limit && own_address_space() >= g_space_limit / 10 * 9) {
    put("ran out of memory");
    put(g_limit, g_limit_size);
  } else {
    put(what);
    put(more);
  }
  put(" in the campaign process (it had passed in a child); no trial ran\n");
  ::_exit(2);
}

void on_crash(int sig) {
  const char* name = sig == SIGSEGV   ? "SIGSEGV"
                     : sig == SIGBUS  ? "SIGBUS"
                     : sig == SIGFPE  ? "SIGFPE"
                     : sig == SIGILL  ? "SIGILL"
                     : sig == SIGABRT ? "SIGABRT"
                                      : "a signal";
  last_words("crashed with ", name);
}

void on_exit_call(int status, void*) {
  if (!g_active.load()) return;
  char text[64];
  std::snprintf(text, sizeof text, "ended the process (exit status %d)", status);
  last_words(text);
}

// The watchdog: ends the process once the step running passes its deadline.
std::mutex g_mutex;
std::condition_variable g_wake;
Clock::time_point g_deadline;
char g_seconds[32];
bool g_stop = false;
std::thread g_watchdog;

void watch() {
  std::unique_lock<std::mutex> lock(g_mutex);
  while (!g_stop) {
    if (g_wake.wait_until(lock, g_deadline) == std::cv_status::timeout && !g_stop &&
        Clock::now() >= g_deadline)
      last_words("did not return within ", g_seconds);
  }
}

void copy(char* to, size_t capacity, size_t* size, const std::string& text) {
  *size = std::min(text.size(), capacity - 1);
  std::memcpy(to, text.data(), *size);
  to[*size] = '\0';
}

// A process forked meanwhile (a plugin probe) is no campaign process: its crash or exit is its
// own, reported by whoever waits for it.
void in_forked_child() {
  if (!g_active.load()) return;
  g_active.store(false);
  g_space_limit = 0;
  for (size_t i = 0; i < sizeof kSignals / sizeof kSignals[0]; ++i)
    ::sigaction(kSignals[i], &g_old[i], nullptr);
}

}  // namespace

StepGuard::StepGuard(uint64_t memory_limit) : memory_limit_(memory_limit) {
  if (g_active.exchange(true)) throw std::logic_error("StepGuard: one at a time");
  static bool registered = false;
  if (!registered)
    registered = ::on_exit(&on_exit_call, nullptr) == 0 &&
                 ::pthread_atfork(nullptr, nullptr, &in_forked_child) == 0;
  copy(g_where, kLineCapacity, &g_where_size, "mra: the experiment's resolution: ");
  copy(g_limit, sizeof g_limit, &g_limit_size, limit_text());
  g_deadline = Clock::time_point::max();
  g_stop = false;
  g_watchdog = std::thread(watch);  // before the limit: its stack is not the plugins' budget

  stack_t stack{};
  stack.ss_sp = g_stack;
  stack.ss_size = sizeof g_stack;
  ::sigaltstack(&stack, &g_old_stack);
  struct sigaction action {};
  action.sa_handler = &on_crash;
  action.sa_flags = SA_ONSTACK;
  sigemptyset(&action.sa_mask);
  for (size_t i = 0; i < sizeof kSignals / sizeof kSignals[0]; ++i)
    ::sigaction(kSignals[i], &action, &g_old[i]);

  g_space_limit = 0;
  rlimit limit{};
  if (memory_limit_ && ::getrlimit(RLIMIT_AS, &limit) == 0) {
    const uint64_t wanted = own_address_space() + memory_limit_;
    if (limit.rlim_cur == RLIM_INFINITY || wanted < limit.rlim_cur) {
      rlimit lower = limit;
      lower.rlim_cur = wanted;
      if (::setrlimit(RLIMIT_AS, &lower) == 0) g_space_limit = wanted;
    }
  }
  g_old_space = limit;
}

StepGuard::~StepGuard() {
  if (g_space_limit) ::setrlimit(RLIMIT_AS, &g_old_space);
  g_space_limit = 0;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_stop = true;
  }
  g_wake.notify_all();
  g_watchdog.join();
  for (size_t i = 0; i < sizeof kSignals / sizeof kSignals[0]; ++i)
    ::sigaction(kSignals[i], &g_old[i], nullptr);
  ::sigaltstack(&g_old_stack, nullptr);
  g_active.store(false);
}

void StepGuard::begin(const std::string& plugin, const std::string& step, double seconds) {
  std::lock_guard<std::mutex> lock(g_mutex);
  copy(g_where, kLineCapacity, &g_where_size,
       "mra: " + printable(plugin) + ": " + printable(step) + ": ");
  std::snprintf(g_seconds, sizeof g_seconds, "%.3g s", seconds);
  g_deadline = after_seconds(seconds);
  g_wake.notify_all();
}

std::string StepGuard::where() const {
  std::lock_guard<std::mutex> lock(g_mutex);
  return std::string(g_where + 5, g_where_size - 5);  // without "mra: "
}

std::string StepGuard::limit_text() const {
  return memory_limit_ ? " (memory_limit " + std::to_string(memory_limit_) + " bytes)" : "";
}

}  // namespace mra::host::process
