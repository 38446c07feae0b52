// Child processes that run a stranger's code: forking, pipes, deadlines and how a child ended.
// `mra validate` runs each check this way and `mra run` its trial workers, so a plugin that
// crashes, aborts, hangs or exits costs one check or one trial, never the host.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace mra::host::process {

using Clock = std::chrono::steady_clock;

// "SIGSEGV", "SIGABRT", ..., or "signal N".
std::string signal_name(int sig);

// Writes all of `text`, retrying on EINTR. False when the other end is gone.
bool write_all(int fd, const std::string& text);

// Milliseconds until `deadline` (0 once past it), for poll().
int ms_until(Clock::time_point deadline);
Clock::time_point after_seconds(double seconds);

// How a child ended.
struct Exit {
  bool signaled = false;
  int signal = 0;
  int code = 0;                  // exit status when !signaled
  uint64_t max_rss_bytes = 0;    // the child's peak resident set
  std::string describe() const;  // "crashed with SIGSEGV", "exited with status 3"
};

// A forked child with a pipe each way (parent's ends; -1 when closed).
struct Child {
  pid_t pid = -1;
  int to_child = -1;    // the child's stdin-like command pipe
  int from_child = -1;  // what the child reports
  // Sanitizer builds: the address space mapped at fork (the sanitizer's shadow), which
  // memory_of and limit_address_space do not count. 0 otherwise.
  uint64_t inherited_address_space = 0;
};

// Forks; the child leads a process group of its own (so whatever it forks dies with it in
// reap), closes every descriptor but its two pipe ends, dies with the parent
// (PR_SET_PDEATHSIG), runs `body(in, out)` and _exits(0). Throws std::runtime_error when the
// fork or the pipes fail. The parent flushes stdio first so no buffered text is duplicated.
Child spawn(const std::function<void(int in, int out)>& body);

// Closes the parent's pipe ends, kills the child when `kill_first` (or when it has not exited
// by `deadline`), reaps it, and kills what is left of its process group.
Exit reap(Child& child, bool kill_first, Clock::time_point deadline);

// Whether the child has ended (it is not reaped: reap still reports how).
bool has_exited(const Child& child);
// Whether `fd` has data (or end of file) to read now.
bool readable(int fd);

// What a running child holds now, less what it inherited (0 when it cannot be read).
struct Memory {
  uint64_t resident_bytes = 0;
  uint64_t address_space_bytes = 0;
};
Memory memory_of(const Child& child);

// This process's address space now (0 when it cannot be read). Safe in a signal handler: it
// only opens, reads and closes /proc/self/statm.
uint64_t own_address_space();

// Caps this process's address space (RLIMIT_AS) at `bytes`; 0: no cap. A sanitizer build has
// reserved terabytes for its shadow before any plugin runs, so there the cap is `bytes` beyond
// what is mapped now: a plugin still gets `bytes` to allocate, and a hog is still stopped.
void limit_address_space(uint64_t bytes);

}  // namespace mra::host::process
