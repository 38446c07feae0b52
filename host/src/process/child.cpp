#include "process/child.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

namespace mra::host::process {

namespace {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
}  // namespace

std::string signal_name(int sig) {
  static const std::map<int, const char*> kNames = {
      {SIGSEGV, "SIGSEGV"}, {SIGABRT, "SIGABRT"}, {SIGBUS, "SIGBUS"},   {SIGFPE, "SIGFPE"},
      {SIGILL, "SIGILL"},   {SIGKILL, "SIGKILL"}, {SIGTERM, "SIGTERM"}, {SIGTRAP, "SIGTRAP"},
      {SIGPIPE, "SIGPIPE"}, {SIGSYS, "SIGSYS"},   {SIGINT, "SIGINT"},   {SIGXCPU, "SIGXCPU"}};
  auto it = kNames.find(sig);
  return it != kNames.end() ? it->second : "signal " + std::to_string(sig);
}

bool write_all(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

int ms_until(Clock::time_point deadline) {
  auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return left.count() > 0 ? static_cast<int>(std::min<long long>(left.count() + 1, 1 << 30)) : 0;
}

Clock::time_point after_seconds(double seconds) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

std::string Exit::describe() const {
  if (signaled) return "crashed with " + signal_name(signal);
  return "exited with status " + std::to_string(code);
}

Child spawn(const std::function<void(int in, int out)>& body) {
  int down[2], up[2];
  if (::pipe2(down, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  if (::pipe2(up, O_CLOEXEC) != 0) {
    const int err = errno;
    ::close(down[0]);
    ::close(down[1]);
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(err));
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t parent = ::getpid();
  const uint64_t inherited = kSanitized ? own_address_space() : 0;
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    for (int fd : {down[0], down[1], up[0], up[1]}) ::close(fd);
    throw std::runtime_error(std::string("cannot fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);
    // Another child's pipe ends held here would hide that child's death from the parent, and
    // the parent's lock or trials file must not outlive it in a stray process.
    const long max_fd = std::min<long>(::sysconf(_SC_OPEN_MAX), 1 << 16);
    for (int fd = 3; fd < max_fd; ++fd)
      if (fd != down[0] && fd != up[1]) ::close(fd);
    ::signal(SIGPIPE, SIG_DFL);
    body(down[0], up[1]);
    ::_exit(0);
  }
  ::setpgid(pid, pid);  // as the child does: whichever runs first, the group exists after
  ::close(down[0]);
  ::close(up[1]);
  Child child;
  child.pid = pid;
  child.to_child = down[1];
  child.from_child = up[0];
  child.inherited_address_space = inherited;
  return child;
}

Exit reap(Child& child, bool kill_first, Clock::time_point deadline) {
  if (child.to_child >= 0) ::close(child.to_child);
  if (child.from_child >= 0) ::close(child.from_child);
  child.to_child = child.from_child = -1;
  Exit exit;
  if (child.pid < 0) return exit;
  if (kill_first) ::kill(-child.pid, SIGKILL);
  int status = 0;
  rusage usage{};
  for (;;) {
    pid_t w = ::wait4(child.pid, &status, WNOHANG, &usage);
    if (w == child.pid) break;
    if (w < 0 && errno != EINTR) break;
    if (ms_until(deadline) == 0) {
      ::kill(-child.pid, SIGKILL);
      while (::wait4(child.pid, &status, 0, &usage) < 0 && errno == EINTR) {
      }
      break;
    }
    ::usleep(1000);
  }
  ::kill(-child.pid, SIGKILL);  // helpers the child forked (its group outlives it while they live)
  child.pid = -1;
  exit.signaled = WIFSIGNALED(status);
  exit.signal = exit.signaled ? WTERMSIG(status) : 0;
  exit.code = WIFEXITED(status) ? WEXITSTATUS(status) : 0;
  exit.max_rss_bytes = uint64_t(usage.ru_maxrss) * 1024;
  return exit;
}

bool has_exited(const Child& child) {
  if (child.pid < 0) return true;
  siginfo_t info{};
  if (::waitid(P_PID, id_t(child.pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0) return false;
  return info.si_pid == child.pid;
}

bool readable(int fd) {
  if (fd < 0) return false;
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0 && p.revents != 0;
}

Memory memory_of(const Child& child) {
  Memory memory;
  if (child.pid < 0) return memory;
  const std::string path = "/proc/" + std::to_string(child.pid) + "/statm";
  std::FILE* file = std::fopen(path.c_str(), "r");
  if (!file) return memory;
  unsigned long long size = 0, resident = 0;
  if (std::fscanf(file, "%llu %llu", &size, &resident) == 2) {
    const uint64_t page = uint64_t(::sysconf(_SC_PAGE_SIZE));
    const uint64_t mapped = uint64_t(size) * page;
    memory.address_space_bytes = mapped - std::min(mapped, child.inherited_address_space);
    memory.resident_bytes = resident * page;
  }
  std::fclose(file);
  return memory;
}

uint64_t own_address_space() {
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char text[64];
  const ssize_t n = ::read(fd, text, sizeof text - 1);
  ::close(fd);
  if (n <= 0) return 0;
  uint64_t pages = 0;
  for (ssize_t i = 0; i < n && text[i] >= '0' && text[i] <= '9'; ++i)
    pages = pages * 10 + uint64_t(text[i] - '0');
  return pages * uint64_t(::sysconf(_SC_PAGE_SIZE));
}

void limit_address_space(uint64_t bytes) {
  if (bytes == 0) return;
  if (kSanitized) bytes += own_address_space();
  rlimit limit{bytes, bytes};
  ::setrlimit(RLIMIT_AS, &limit);
}

}  // namespace mra::host::process
