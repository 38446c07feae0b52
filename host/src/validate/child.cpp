#include "validate/child.hpp"

#include "process/child.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>
#include <sstream>

namespace mra::host::validate {

std::string num(double v, int precision) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string seconds_text(double seconds) {
  return (seconds == std::floor(seconds) ? std::to_string(static_cast<long long>(seconds))
                                         : num(seconds, 3)) +
         " s";
}

namespace {

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  constexpr size_t kMax = 1000;
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

// ---- Breadcrumbs ---------------------------------------------------------------------------

constexpr size_t kCrumbSize = 512;
char* g_crumb = nullptr;

void write_crumb(const std::string& what) {
  if (!g_crumb) return;
  size_t n = std::min(what.size(), kCrumbSize - 1);
  std::memcpy(g_crumb, what.data(), n);
  g_crumb[n] = '\0';
}

// ---- Verdicts over a pipe --------------------------------------------------------------------

std::string serialize(const Verdict& v) {
  std::string out(1, v.status == Status::kPass ? 'P' : v.status == Status::kWarn ? 'W' : 'F');
  out += one_line(v.detail) + "\n";
  for (const auto& [key, value] : v.data) out += key + "=" + one_line(value) + "\n";
  return out;
}

std::optional<Verdict> deserialize(const std::string& text) {
  if (text.empty() || text.back() != '\n') return std::nullopt;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  Verdict v;
  if (line.empty()) return std::nullopt;
  switch (line[0]) {
    case 'P': v.status = Status::kPass; break;
    case 'W': v.status = Status::kWarn; break;
    case 'F': v.status = Status::kFail; break;
    default: return std::nullopt;
  }
  v.detail = line.substr(1);
  while (std::getline(in, line)) {
    size_t eq = line.find('=');
    if (eq != std::string::npos) v.data[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return v;
}

[[noreturn]] void child_main(const std::string& path, const std::string& id, bool load,
                             const ChildBody& body, int fd) {
  // Our stdout carries only check lines; whatever the plugin prints goes to stderr.
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  std::optional<loader::Plugin> plugin;
  Verdict verdict;
  try {
    if (load) {
      Crumb crumb("loading the shared object (its static initialisers and init)");
      plugin = loader::Plugin::load(path, id);
    }
    verdict = body(plugin ? &*plugin : nullptr);
  } catch (const loader::PluginError& e) {
    verdict = fail(e.what());
  } catch (const std::exception& e) {
    verdict = fail(std::string("threw an exception: ") + e.what());
  } catch (...) {
    verdict = fail("threw an unknown exception");
  }
  process::write_all(fd, serialize(verdict));
  {
    Crumb crumb("unloading the shared object (deinit, dlclose, its static destructors)");
    plugin.reset();
  }
  ::_exit(0);
}

}  // namespace

Crumb::Crumb(const std::string& what) : previous_(g_crumb ? g_crumb : "") { write_crumb(what); }
Crumb::~Crumb() { write_crumb(previous_); }

CrumbPage::CrumbPage() {
  void* p = ::mmap(nullptr, kCrumbSize, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (p != MAP_FAILED) g_crumb = static_cast<char*>(p);
  if (g_crumb) g_crumb[0] = '\0';
}

CrumbPage::~CrumbPage() {
  if (g_crumb) ::munmap(g_crumb, kCrumbSize);
  g_crumb = nullptr;
}

Verdict run_in_child(const std::string& plugin_path, const std::string& plugin_id, bool load,
                     double timeout_seconds, const ChildBody& body) {
  write_crumb("");
  process::Child child;
  try {
    child =
        process::spawn([&](int, int out) { child_main(plugin_path, plugin_id, load, body, out); });
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  const auto deadline = process::after_seconds(timeout_seconds);
  std::string received;
  bool timed_out = false, eof = false;
  while (!eof) {
    int wait_ms = process::ms_until(deadline);
    if (wait_ms == 0) {
      timed_out = true;
      break;
    }
    pollfd p{child.from_child, POLLIN, 0};
    int r = ::poll(&p, 1, wait_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    if (r == 0) continue;
    char buffer[4096];
    ssize_t n = ::read(child.from_child, buffer, sizeof buffer);
    if (n > 0)
      received.append(buffer, static_cast<size_t>(n));
    else if (n == 0 || errno != EINTR)
      eof = true;
  }
  // The pipe closed: the child is exiting (or is stuck unloading), given the rest of the time.
  const process::Exit exit = process::reap(child, timed_out, deadline);
  std::string where = g_crumb && *g_crumb ? std::string(" in ") + g_crumb : "";
  std::optional<Verdict> verdict = deserialize(received);
  if (timed_out) return fail("timed out after " + seconds_text(timeout_seconds) + where);
  if (!exit.signaled && exit.code == 0 && verdict) return *verdict;
  std::string what;
  if (exit.signaled && exit.signal == SIGKILL && process::ms_until(deadline) == 0)
    return fail("timed out after " + seconds_text(timeout_seconds) + where);
  if (exit.signaled)
    what = "crashed with " + process::signal_name(exit.signal);
  else if (exit.code != 0)
    // A sanitizer that catches the fault reports it and exits non-zero instead of dying.
    what = "crashed (exit status " + std::to_string(exit.code) +
           (verdict ? "" : " without a verdict") + "; see stderr)";
  else
    what = "ended the process (exit status 0) without a verdict";
  if (verdict)
    what += where + " after the check itself reported: " + verdict->detail;
  else
    what += where;
  return fail(what);
}

}  // namespace mra::host::validate
