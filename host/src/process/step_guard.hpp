// Last words for a stranger's code that runs in the campaign process itself. `mra run` resolves
// the experiment in a child first, but the trials' workers fork from a process that holds the
// loaded plugins, so the campaign process loads them again: a plugin that passed in the child
// and fails when run again (a second load, a file it changed) must cost one line there too.
#pragma once

#include <cstdint>
#include <string>

namespace mra::host::process {

// While one lives: a crash (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, a stack overflow too), an
// exit() or a step that runs past its limit ends the process with status 2 and one line,
// "mra: PLUGIN: STEP: what happened; no trial ran", on stderr; the address space may grow by at
// most `memory_limit` bytes (0: no limit). Everything is restored when it goes. One at a time.
class StepGuard {
 public:
  explicit StepGuard(uint64_t memory_limit);
  ~StepGuard();
  StepGuard(const StepGuard&) = delete;
  StepGuard& operator=(const StepGuard&) = delete;

  // `step` of `plugin` begins and may run `seconds`.
  void begin(const std::string& plugin, const std::string& step, double seconds);
  // "PLUGIN: STEP: " of the step running, for an error the caller reports itself.
  std::string where() const;
  // " (memory_limit N bytes)" or "".
  std::string limit_text() const;

 private:
  uint64_t memory_limit_;
};

}  // namespace mra::host::process
