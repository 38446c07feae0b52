#include "validate.hpp"

#include "experiment.hpp"

#include <mra/abi/plugin.h>
#include <mra/loader/plugin_loader.hpp>

#include <elf.h>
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
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <utility>

namespace fs = std::filesystem;

namespace mra::host {
namespace {

using loader::AbiDomain;
using loader::Plugin;

const char* kValidateUsage =
    "usage: mra validate PLUGIN.so [--experiment EXPERIMENT.yaml] [--samples N] "
    "[--timeout SECONDS]";

// ---- Verdicts ----------------------------------------------------------------------------------

enum class Status { kPass, kWarn, kFail };

struct Verdict {
  Status status = Status::kFail;
  std::string detail;
  // Facts a check hands back to the parent (the plugin's kind, whether create worked), since
  // the parent never loads the plugin itself.
  std::map<std::string, std::string> data;
};

Verdict pass(std::string detail) { return {Status::kPass, std::move(detail), {}}; }
Verdict warn(std::string detail) { return {Status::kWarn, std::move(detail), {}}; }
Verdict fail(std::string detail) { return {Status::kFail, std::move(detail), {}}; }

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  constexpr size_t kMax = 1000;
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

std::string num(double v, int precision = 10) {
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

std::string signal_text(int sig) {
  static const std::map<int, const char*> kNames = {
      {SIGSEGV, "SIGSEGV"}, {SIGABRT, "SIGABRT"}, {SIGBUS, "SIGBUS"},   {SIGFPE, "SIGFPE"},
      {SIGILL, "SIGILL"},   {SIGKILL, "SIGKILL"}, {SIGTERM, "SIGTERM"}, {SIGTRAP, "SIGTRAP"},
      {SIGPIPE, "SIGPIPE"}, {SIGSYS, "SIGSYS"},   {SIGINT, "SIGINT"},   {SIGXCPU, "SIGXCPU"}};
  auto it = kNames.find(sig);
  return it != kNames.end() ? it->second : "signal " + std::to_string(sig);
}

// ---- Breadcrumbs -------------------------------------------------------------------------------
// A page shared with every child. Before each plugin call the child writes what it is about to
// call, so that when the child dies or hangs the parent can say where: "crashed with SIGSEGV in
// expand of state {4} at resolution 1 ("2")".
constexpr size_t kCrumbSize = 512;
char* g_crumb = nullptr;

void write_crumb(const std::string& what) {
  if (!g_crumb) return;
  size_t n = std::min(what.size(), kCrumbSize - 1);
  std::memcpy(g_crumb, what.data(), n);
  g_crumb[n] = '\0';
}

class Crumb {
 public:
  explicit Crumb(const std::string& what) : previous_(g_crumb ? g_crumb : "") { write_crumb(what); }
  ~Crumb() { write_crumb(previous_); }
  Crumb(const Crumb&) = delete;
  Crumb& operator=(const Crumb&) = delete;

 private:
  std::string previous_;
};

// ---- Running one check in a child --------------------------------------------------------------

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

void write_all(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

struct Context;
using Check = std::function<Verdict(const Context&, const Plugin*)>;

struct Context {
  std::string plugin_path;  // absolute
  ValidateOptions options;
  std::optional<Experiment> experiment;
  ConfigSource domain_config, scheduler_config;               // empty without an experiment
  std::string domain_config_source, scheduler_config_source;  // "an empty config", ...
};

// The child's side: load the plugin (unless the check reads only the file), run the check,
// send the verdict, unload, _exit. Never returns.
[[noreturn]] void child_main(const Context& c, bool load, const Check& check, int fd) {
  // Our stdout carries only check lines; whatever the plugin prints goes to stderr.
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  std::optional<Plugin> plugin;
  Verdict verdict;
  try {
    if (load) {
      Crumb crumb("loading the shared object (its static initialisers)");
      plugin = Plugin::load(c.plugin_path);
    }
    verdict = check(c, plugin ? &*plugin : nullptr);
  } catch (const loader::PluginError& e) {
    verdict = fail(e.what());
  } catch (const std::exception& e) {
    verdict = fail(std::string("threw an exception: ") + e.what());
  } catch (...) {
    verdict = fail("threw an unknown exception");
  }
  write_all(fd, serialize(verdict));
  {
    Crumb crumb("unloading the shared object (dlclose, its static destructors)");
    plugin.reset();
  }
  ::_exit(0);
}

Verdict run_in_child(const Context& c, bool load, const Check& check) {
  std::fflush(stdout);
  std::fflush(stderr);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return fail(std::string("cannot create a pipe: ") + std::strerror(errno));
  write_crumb("");
  pid_t pid = ::fork();
  if (pid < 0) {
    int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return fail(std::string("cannot fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(c, load, check, fds[1]);
  }
  ::close(fds[1]);

  using Clock = std::chrono::steady_clock;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(c.options.timeout_seconds));
  auto ms_left = [&] {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    return left.count() > 0 ? static_cast<int>(std::min<long long>(left.count() + 1, 1 << 30)) : 0;
  };
  std::string received;
  bool timed_out = false, eof = false;
  while (!eof) {
    int wait_ms = ms_left();
    if (wait_ms == 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    int r = ::poll(&p, 1, wait_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    if (r == 0) continue;
    char buffer[4096];
    ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n > 0)
      received.append(buffer, static_cast<size_t>(n));
    else if (n == 0 || errno != EINTR)
      eof = true;
  }
  ::close(fds[0]);
  int status = 0;
  if (!timed_out) {
    // The pipe closed: the child is exiting (or is stuck unloading). Wait out the deadline.
    for (;;) {
      pid_t w = ::waitpid(pid, &status, WNOHANG);
      if (w == pid || (w < 0 && errno != EINTR)) break;
      if (ms_left() == 0) {
        timed_out = true;
        break;
      }
      ::usleep(2000);
    }
  }
  if (timed_out) {
    ::kill(pid, SIGKILL);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  std::string where = g_crumb && *g_crumb ? std::string(" in ") + g_crumb : "";
  std::optional<Verdict> verdict = deserialize(received);
  if (timed_out) return fail("timed out after " + seconds_text(c.options.timeout_seconds) + where);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && verdict) return *verdict;
  std::string what;
  if (WIFSIGNALED(status))
    what = "crashed with " + signal_text(WTERMSIG(status));
  else if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    // A sanitizer that catches the fault reports it and exits non-zero instead of dying.
    what = "crashed (exit status " + std::to_string(WEXITSTATUS(status)) +
           (verdict ? "" : " without a verdict") + "; see stderr)";
  else
    what = "ended the process (exit status 0) without a verdict";
  if (verdict)
    what += where + " after the check itself reported: " + verdict->detail;
  else
    what += where;
  return fail(what);
}

// ---- entry -------------------------------------------------------------------------------------

Verdict check_entry(const Context&, const Plugin* plugin) {
  const mra_plugin_entry& e = plugin->entry();
  std::ostringstream d;
  d << "id '" << plugin->id() << "', " << plugin->kind_name() << " plugin, version "
    << (e.version ? e.version : "(none)") << ", ABI " << e.abi_major << "." << e.abi_minor
    << " (host " << MRA_ABI_VERSION_MAJOR << "." << MRA_ABI_VERSION_MINOR << ")";
  Verdict v = pass(d.str());
  if (!e.version || !*e.version || !e.description || !*e.description)
    v = warn(d.str() + "; the entry's version or description is missing");
  v.data["kind"] = std::to_string(e.kind);
  v.data["id"] = plugin->id();
  return v;
}

// ---- exports: the ELF dynamic symbol table, read directly --------------------------------------

// A bounds-checked view of the file's bytes.
class Bytes {
 public:
  explicit Bytes(std::string data) : data_(std::move(data)) {}
  template <class T>
  bool read(uint64_t offset, T* out) const {
    if (offset > data_.size() || data_.size() - offset < sizeof(T)) return false;
    std::memcpy(out, data_.data() + offset, sizeof(T));
    return true;
  }
  // The NUL-terminated string at `offset` inside [begin, begin + size), or nullopt.
  std::optional<std::string> string_at(uint64_t begin, uint64_t size, uint64_t offset) const {
    if (begin > data_.size() || size > data_.size() - begin || offset >= size) return std::nullopt;
    const char* p = data_.data() + begin + offset;
    const void* nul = std::memchr(p, '\0', size - offset);
    if (!nul) return std::nullopt;
    return std::string(p, static_cast<const char*>(nul));
  }

 private:
  std::string data_;
};

Verdict check_exports(const Context& c, const Plugin*) {
  std::ifstream in(c.plugin_path, std::ios::binary);
  if (!in) return fail("cannot read the file");
  Bytes file{std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())};
  Elf64_Ehdr eh;
  if (!file.read(0, &eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    return fail("not an ELF file");
  if (eh.e_ident[EI_CLASS] != ELFCLASS64) return fail("not a 64-bit ELF file");
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  if (eh.e_ident[EI_DATA] != ELFDATA2LSB) return fail("not a little-endian ELF file");
#else
  if (eh.e_ident[EI_DATA] != ELFDATA2MSB) return fail("not a big-endian ELF file");
#endif
  if (eh.e_shoff == 0 || eh.e_shnum == 0 || eh.e_shentsize < sizeof(Elf64_Shdr))
    return warn("the file has no section headers, so its exports cannot be listed");
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  for (size_t i = 0; i < sections.size(); ++i)
    if (!file.read(eh.e_shoff + i * uint64_t{eh.e_shentsize}, &sections[i]))
      return fail("truncated ELF file (section headers)");

  const Elf64_Shdr* dynsym = nullptr;
  std::set<std::string> version_names;  // ld may define one SHN_ABS symbol per version node
  for (const Elf64_Shdr& s : sections) {
    if (s.sh_type == SHT_DYNSYM && !dynsym) dynsym = &s;
    if (s.sh_type == SHT_GNU_verdef && s.sh_link < sections.size()) {
      const Elf64_Shdr& strings = sections[s.sh_link];
      uint64_t at = s.sh_offset;
      for (uint64_t i = 0; i < s.sh_info; ++i) {
        Elf64_Verdef vd;
        Elf64_Verdaux aux;
        if (!file.read(at, &vd) || !file.read(at + vd.vd_aux, &aux)) break;
        if (auto name = file.string_at(strings.sh_offset, strings.sh_size, aux.vda_name))
          version_names.insert(*name);
        if (vd.vd_next == 0) break;
        at += vd.vd_next;
      }
    }
  }
  if (!dynsym) return fail("no .dynsym section: the file exports nothing, not even mra_entry");
  if (dynsym->sh_link >= sections.size() || dynsym->sh_entsize < sizeof(Elf64_Sym))
    return fail("malformed .dynsym section");
  const Elf64_Shdr& strings = sections[dynsym->sh_link];

  bool has_entry = false;
  std::vector<std::string> extra;
  const uint64_t count = dynsym->sh_size / dynsym->sh_entsize;
  for (uint64_t i = 1; i < count; ++i) {  // entry 0 is the reserved null symbol
    Elf64_Sym sym;
    if (!file.read(dynsym->sh_offset + i * dynsym->sh_entsize, &sym))
      return fail("truncated ELF file (.dynsym)");
    unsigned bind = ELF64_ST_BIND(sym.st_info);
    unsigned visibility = ELF64_ST_VISIBILITY(sym.st_other);
    if (bind != STB_GLOBAL && bind != STB_WEAK && bind != STB_GNU_UNIQUE) continue;
    if (sym.st_shndx == SHN_UNDEF) continue;
    if (visibility == STV_HIDDEN || visibility == STV_INTERNAL) continue;
    std::optional<std::string> name =
        file.string_at(strings.sh_offset, strings.sh_size, sym.st_name);
    if (!name) return fail("malformed .dynsym section (symbol name out of range)");
    if (sym.st_shndx == SHN_ABS && version_names.count(*name)) continue;
    // AddressSanitizer adds an ODR indicator for each exported global; it is the build's, not
    // the plugin's.
    if (name->rfind("__odr_asan", 0) == 0) continue;
    if (*name == MRA_PLUGIN_ENTRY_SYMBOL)
      has_entry = true;
    else
      extra.push_back(*name);
  }
  std::sort(extra.begin(), extra.end());
  std::string listed;
  for (size_t i = 0; i < extra.size() && i < 5; ++i) listed += (i ? ", " : "") + extra[i];
  if (extra.size() > 5) listed += ", and " + std::to_string(extra.size() - 5) + " more";
  const std::string hint =
      " (link with mra_add_plugin() or a version script that exports only mra_entry)";
  if (!has_entry && extra.empty()) return fail("mra_entry is not exported; nothing is");
  if (!has_entry)
    return fail("mra_entry is not exported; " + std::to_string(extra.size()) +
                " other symbol(s) are: " + listed);
  if (!extra.empty())
    return fail("exports " + std::to_string(extra.size()) +
                " symbol(s) besides mra_entry: " + listed + hint);
  return pass("only mra_entry is exported");
}

// ---- Domains: instances, batches and the random walks ------------------------------------------

struct DomainDeleter {
  void operator()(AbiDomain* d) const {
    Crumb crumb("destroy");
    delete d;
  }
};
using DomainPtr = std::unique_ptr<AbiDomain, DomainDeleter>;

DomainPtr make_domain(const Context& c, const Plugin& plugin) {
  Crumb crumb("create or get_info");
  return DomainPtr(new AbiDomain(plugin, c.domain_config.entries));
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

// A host-side successor batch whose arrays continue past `capacity` with guard entries filled
// with a canary, so a plugin that writes past capacity damages only the guard, where it shows.
class Batch {
 public:
  static constexpr uint32_t kGuard = 16;
  static constexpr unsigned char kCanary = 0xA5;

  Batch(uint32_t capacity, uint32_t words)
      : words_(words),
        states_(size_t{capacity + kGuard} * words),
        costs_(capacity + kGuard),
        heuristics_(capacity + kGuard),
        masks_(capacity + kGuard),
        flags_(capacity + kGuard) {
    raw_.struct_size = sizeof(mra_successor_batch);
    raw_.capacity = capacity;
    reset();
  }
  void reset() {
    fill(states_);
    fill(costs_);
    fill(heuristics_);
    fill(masks_);
    fill(flags_);
    raw_.count = 0;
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
  double h(uint32_t i) const { return heuristics_[i]; }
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
    check(heuristics_, 1, "heuristics");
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
      if (std::memcmp(&heuristics_[i], &o.heuristics_[i], sizeof(double)) != 0)
        return at + ": h " + num(h(i), 17) + " vs " + num(o.h(i), 17);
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

  uint32_t words_;
  std::vector<int32_t> states_;
  std::vector<double> costs_, heuristics_;
  std::vector<uint32_t> masks_, flags_;
  mra_successor_batch raw_{};
};

mra_status expand(const AbiDomain& d, const int32_t* state, uint32_t r, Batch& batch) {
  batch.reset();
  Crumb crumb("expand of state " + words_text(state, d.state_words()) + " at " +
              resolution_text(d, r) + " with capacity " + std::to_string(batch.capacity()));
  return d.raw()->expand(d.raw(), state, r, batch.raw());
}

struct Evaluation {
  double h = 0;
  uint32_t mask = 0, flags = 0;
};

Evaluation evaluate(const AbiDomain& d, const int32_t* state) {
  Crumb crumb("evaluate of state " + words_text(state, d.state_words()));
  Evaluation e;
  d.evaluate(state, &e.h, &e.mask, &e.flags);
  return e;
}

std::vector<AbiDomain::Problem> load_problems(const Context& c, AbiDomain& d) {
  uint32_t count = 0;
  {
    Crumb crumb("load_problems");
    try {
      count = d.load_problems(c.experiment->problems.entries);
    } catch (const loader::PluginError& e) {
      throw loader::PluginError(c.experiment->problems.locate(e.what()).where() + ": " + e.what());
    }
  }
  std::vector<AbiDomain::Problem> problems;
  for (uint32_t i = 0; i < count; ++i) {
    Crumb crumb("problem_get of problem " + std::to_string(i));
    problems.push_back(d.problem(i));
  }
  return problems;
}

void set_problem(AbiDomain& d, const AbiDomain::Problem& p, uint32_t index) {
  Crumb crumb("set_problem of problem " + std::to_string(index));
  try {
    d.set_problem(p.start.data(), p.goal.data());
  } catch (const loader::PluginError& e) {
    throw loader::PluginError("problem " + std::to_string(index) + ": " + e.what());
  }
}

// One sampled expansion: `state` expanded at `resolution` while `problem` was current.
struct Sample {
  uint32_t problem = 0;
  const int32_t* state = nullptr;
  uint32_t resolution = 0;
};

// Sampling states by seeded random walks from the problems' starts, over every resolution whose
// space holds the current state (MRA* never expands a state at a resolution whose space does not
// hold it). Each expansion is one sample; `visit` sees it with the batch it produced and returns
// a verdict to stop early. Every check's child walks the same way, from the same seed.
class Walker {
 public:
  Walker(const Context& c, AbiDomain& d) : c_(c), d_(d), problems_(load_problems(c, d)) {}

  // Returns a FAIL verdict from the walk itself or from `visit`, or nullopt when done.
  template <class Visit>
  std::optional<Verdict> walk(Visit&& visit) {
    if (problems_.empty()) return fail("the experiment's problems gave no problems");
    const uint32_t samples = c_.options.samples, n = static_cast<uint32_t>(problems_.size());
    const uint32_t walk_length = std::clamp<uint32_t>(samples / n, 8, 50);
    const uint32_t rc = d_.resolution_count();
    std::mt19937_64 rng(1);
    Batch batch(d_.max_successors(), d_.state_words());
    std::vector<int32_t> state;
    per_resolution_.assign(rc, 0);
    for (uint32_t next_problem = 0; expansions_ < samples; ++next_problem) {
      const uint32_t p = next_problem % n;
      set_problem(d_, problems_[p], p);
      state = problems_[p].start;
      uint32_t mask = evaluate(d_, state.data()).mask;
      for (uint32_t step = 0; step < walk_length && expansions_ < samples; ++step) {
        std::vector<uint32_t> choices;
        for (uint32_t r = 0; r < rc; ++r)
          if ((mask >> r) & 1u) choices.push_back(r);
        const uint32_t r = choices.empty() ? 0 : choices[rng() % choices.size()];
        mra_status status = expand(d_, state.data(), r, batch);
        if (status == MRA_ERROR_BUFFER_TOO_SMALL)
          return fail(
              "expand of " + state_text(d_, state.data()) + " at " + resolution_text(d_, r) +
              " returned \"buffer too small\" with capacity = " + "max_successors (" +
              std::to_string(d_.max_successors()) + "): get_info's max_successors is too small");
        if (status != MRA_OK)
          return fail("expand of " + state_text(d_, state.data()) + " at " +
                      resolution_text(d_, r) + " failed: " + loader::status_name(status));
        ++expansions_;
        ++per_resolution_[r];
        successors_ += batch.readable();
        if (std::optional<Verdict> stop = visit(Sample{p, state.data(), r}, batch)) return stop;
        if (batch.readable() == 0) break;
        const uint32_t pick = static_cast<uint32_t>(rng() % batch.readable());
        state.assign(batch.state(pick), batch.state(pick) + d_.state_words());
        mask = batch.mask(pick);
      }
    }
    return std::nullopt;
  }

  uint32_t expansions() const { return expansions_; }
  uint64_t successors() const { return successors_; }
  size_t problem_count() const { return problems_.size(); }
  std::string coverage() const {
    std::vector<std::string> names = d_.resolution_names();
    std::string out;
    for (size_t r = 0; r < per_resolution_.size(); ++r)
      out += (r ? ", " : "") + names[r] + ": " + std::to_string(per_resolution_[r]);
    return out;
  }
  // "200 expansions (412 successors) from 3 problems"
  std::string summary() const {
    return std::to_string(expansions_) + " sampled expansions (" + std::to_string(successors_) +
           " successors) from " + std::to_string(problems_.size()) + " problem(s)";
  }

 private:
  const Context& c_;
  AbiDomain& d_;
  std::vector<AbiDomain::Problem> problems_;
  uint32_t expansions_ = 0;
  uint64_t successors_ = 0;
  std::vector<uint32_t> per_resolution_;
};

std::string expansion_text(const AbiDomain& d, const Sample& s) {
  return "expand of " + state_text(d, s.state) + " at " + resolution_text(d, s.resolution);
}

// ---- Domain checks -----------------------------------------------------------------------------

Verdict check_unknown_ids(const Context& c, const Plugin* plugin) {
  const mra_plugin_entry& e = plugin->entry();
  const bool is_domain = e.kind == MRA_PLUGIN_KIND_DOMAIN;
  const char* kUnknown = "no.such.factory/1";
  {
    Crumb crumb(std::string("get_factory(\"") + kUnknown + "\")");
    if (e.get_factory(kUnknown))
      return fail(std::string("get_factory(\"") + kUnknown + "\") returned non-NULL");
  }
  const char* other = is_domain ? MRA_SCHEDULER_FACTORY_ID : MRA_DOMAIN_FACTORY_ID;
  {
    Crumb crumb(std::string("get_factory(\"") + other + "\")");
    if (e.get_factory(other))
      return fail(std::string("get_factory(\"") + other + "\") returned non-NULL for a " +
                  plugin->kind_name() + " plugin");
  }
  std::string detail =
      std::string("get_factory gives NULL for \"") + kUnknown + "\" and for \"" + other + "\"";
  if (!is_domain) return pass(detail);
  DomainPtr d;
  try {
    d = make_domain(c, *plugin);
  } catch (const loader::PluginError&) {
    return pass(detail + "; get_extension not checked (create failed, see below)");
  }
  if (!d->raw()->get_extension) return pass(detail + "; get_extension is NULL (no extensions)");
  const char* kUnknownExtension = "no.such.extension/1";
  {
    Crumb crumb(std::string("get_extension(\"") + kUnknownExtension + "\")");
    if (d->raw()->get_extension(d->raw(), kUnknownExtension))
      return fail(std::string("get_extension(\"") + kUnknownExtension + "\") returned non-NULL");
  }
  return pass(detail + "; get_extension gives NULL for \"" + kUnknownExtension + "\"");
}

Verdict check_domain_create(const Context& c, const Plugin* plugin) {
  const mra_domain_factory& factory = plugin->domain_factory();
  mra_config view = c.domain_config.entries.view();
  std::string message(1024, '\0');
  mra_domain* raw = nullptr;
  mra_status status;
  {
    Crumb crumb("create");
    status = factory.create(&view, &raw, mra_message_buffer{message.data(), message.size()});
  }
  if (status != MRA_OK || !raw) {
    std::string why = message.c_str();
    if (why.empty())
      why = status == MRA_OK ? "returned ok but no instance" : loader::status_name(status);
    if (!c.experiment)
      return warn("create with an empty config failed: " + why + "; pass --experiment");
    return fail(c.domain_config.locate(why).where() + ": domain.config: create failed: " + why);
  }
  std::vector<std::string> missing;
  if (raw->struct_size < sizeof(mra_domain))
    return fail("the instance's struct_size " + std::to_string(raw->struct_size) + " is below " +
                std::to_string(sizeof(mra_domain)));
  if (!raw->get_info) missing.push_back("get_info");
  if (!raw->load_problems) missing.push_back("load_problems");
  if (!raw->problem_get) missing.push_back("problem_get");
  if (!raw->set_problem) missing.push_back("set_problem");
  if (!raw->expand) missing.push_back("expand");
  if (!raw->evaluate) missing.push_back("evaluate");
  if (!raw->state_to_text) missing.push_back("state_to_text");
  if (!raw->destroy) missing.push_back("destroy");
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    return fail("the domain vtable has NULL entries: " + list);
  }
  {
    Crumb crumb("destroy");
    raw->destroy(raw);
  }
  DomainPtr d = make_domain(c, *plugin);
  std::vector<std::string> names = d->resolution_names();
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  std::ostringstream detail;
  detail << "created with " << c.domain_config_source << ": " << d->state_words()
         << " state word(s), " << d->resolution_count() << " resolution(s) (" << list
         << "), at most " << d->max_successors() << " successor(s) per expand";
  Verdict v = pass(detail.str());
  mra_domain_info info{};
  info.struct_size = sizeof(info);
  d->raw()->get_info(d->raw(), &info);
  std::set<std::string> unique(names.begin(), names.end());
  if (!info.resolution_names)
    v = warn(detail.str() + "; resolution_names is NULL, so experiments cannot name resolutions");
  else if (unique.size() != names.size() || unique.count(""))
    v = warn(detail.str() + "; resolution names are empty or repeated");
  v.data["created"] = "1";
  return v;
}

Verdict check_problems(const Context& c, const Plugin* plugin) {
  DomainPtr d = make_domain(c, *plugin);
  std::vector<AbiDomain::Problem> problems = load_problems(c, *d);
  if (problems.empty())
    return warn("the experiment's problems gave no problems, so no states can be sampled");
  for (uint32_t i = 0; i < problems.size(); ++i) set_problem(*d, problems[i], i);
  Verdict v = pass(std::to_string(problems.size()) +
                   " problem(s) loaded; set_problem accepts each start and goal");
  v.data["problems"] = std::to_string(problems.size());
  return v;
}

Verdict check_buffer_bounds(const Context& c, const Plugin* plugin) {
  DomainPtr d = make_domain(c, *plugin);
  Walker walker(c, *d);
  Batch small(1, d->state_words());
  uint32_t fitted = 0, too_small = 0;
  auto overrun = [&](const Batch& b, const Sample& s) -> std::optional<Verdict> {
    std::string damaged = b.damaged();
    if (damaged.empty() && b.count() <= b.capacity()) return std::nullopt;
    std::string what = expansion_text(*d, s) + " with capacity " + std::to_string(b.capacity()) +
                       " wrote past capacity (count " + std::to_string(b.count());
    if (!damaged.empty()) what += "; overwrote the entries after capacity in " + damaged;
    return fail(what + ")");
  };
  std::optional<Verdict> failure = walker.walk([&](const Sample& s, const Batch& batch) {
    if (auto f = overrun(batch, s)) return f;
    mra_status status = expand(*d, s.state, s.resolution, small);
    if (auto f = overrun(small, s)) return f;
    if (status == MRA_OK) {
      if (batch.readable() > 1)
        return std::optional<Verdict>(
            fail(expansion_text(*d, s) + " returned ok with capacity 1 although it has " +
                 std::to_string(batch.readable()) +
                 " successors: it must return \"buffer too small\", not drop successors"));
      ++fitted;
    } else if (status == MRA_ERROR_BUFFER_TOO_SMALL) {
      ++too_small;
    } else {
      return std::optional<Verdict>(fail(expansion_text(*d, s) + " with capacity 1 returned \"" +
                                         loader::status_name(status) +
                                         "\"; expected ok or \"buffer too small\""));
    }
    return std::optional<Verdict>();
  });
  if (failure) return *failure;
  return pass(walker.summary() + ", each at capacity " + std::to_string(d->max_successors()) +
              " and at capacity 1 (" + std::to_string(fitted) + " fitted, " +
              std::to_string(too_small) + " \"buffer too small\"): nothing written past capacity");
}

Verdict check_determinism(const Context& c, const Plugin* plugin) {
  DomainPtr d = make_domain(c, *plugin);
  Walker walker(c, *d);
  Batch again(d->max_successors(), d->state_words());
  std::optional<Verdict> failure = walker.walk([&](const Sample& s, const Batch& batch) {
    mra_status status = expand(*d, s.state, s.resolution, again);
    if (status != MRA_OK)
      return std::optional<Verdict>(fail(expansion_text(*d, s) + " succeeded, then failed (" +
                                         loader::status_name(status) + ") when repeated"));
    std::string diff = batch.difference(again, *d);
    if (!diff.empty())
      return std::optional<Verdict>(
          fail(expansion_text(*d, s) + " gave different batches on two calls: " + diff));
    return std::optional<Verdict>();
  });
  if (failure) return *failure;
  return pass(walker.summary() + ", each repeated: identical batches");
}

Verdict check_positive_costs(const Context& c, const Plugin* plugin) {
  DomainPtr d = make_domain(c, *plugin);
  Walker walker(c, *d);
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  std::optional<Verdict> failure = walker.walk([&](const Sample& s, const Batch& batch) {
    for (uint32_t i = 0; i < batch.readable(); ++i) {
      double cost = batch.cost(i);
      if (!std::isfinite(cost) || !(cost > 0))
        return std::optional<Verdict>(fail(expansion_text(*d, s) + ": the edge to " +
                                           state_text(*d, batch.state(i)) + " costs " + num(cost) +
                                           " (costs must be finite and > 0)"));
      lo = std::min(lo, cost);
      hi = std::max(hi, cost);
    }
    return std::optional<Verdict>();
  });
  if (failure) return *failure;
  if (walker.successors() == 0) return warn(walker.summary() + ": no edge to check");
  return pass(walker.summary() + ": every cost finite and > 0 (from " + num(lo) + " to " + num(hi) +
              ")");
}

Verdict check_space_mask(const Context& c, const Plugin* plugin) {
  DomainPtr d = make_domain(c, *plugin);
  Walker walker(c, *d);
  std::string finest_warning;
  std::optional<Verdict> failure = walker.walk([&](const Sample& s, const Batch& batch) {
    for (uint32_t i = 0; i < batch.readable(); ++i) {
      uint32_t mask = batch.mask(i);
      if (!((mask >> s.resolution) & 1u))
        return std::optional<Verdict>(
            fail(expansion_text(*d, s) + " produced " + state_text(*d, batch.state(i)) +
                 " with space mask " + std::to_string(mask) + ", which lacks bit " +
                 std::to_string(s.resolution) +
                 " (a successor under a resolution's actions must lie in its space)"));
      if (!(mask & 1u) && finest_warning.empty())
        finest_warning = expansion_text(*d, s) + " produced " + state_text(*d, batch.state(i)) +
                         " with space mask " + std::to_string(mask) +
                         ", which lacks bit 0 (every state lies in the finest space)";
    }
    return std::optional<Verdict>();
  });
  if (failure) return *failure;
  if (!finest_warning.empty()) return warn(finest_warning);
  return pass(walker.summary() + " (per resolution: " + walker.coverage() +
              "): every successor lies in the space of the resolution that produced it, and in "
              "the finest space");
}

Verdict check_goal_heuristic(const Context& c, const Plugin* plugin) {
  DomainPtr d = make_domain(c, *plugin);
  std::vector<AbiDomain::Problem> problems = load_problems(c, *d);
  if (problems.empty()) return warn("the experiment's problems gave no problems");
  for (uint32_t i = 0; i < problems.size(); ++i) {
    set_problem(*d, problems[i], i);
    Evaluation e = evaluate(*d, problems[i].goal.data());
    std::string at = "problem " + std::to_string(i) + ": evaluate of the goal " +
                     state_text(*d, problems[i].goal.data());
    if (e.h != 0.0) return fail(at + " gives h = " + num(e.h) + ", expected 0");
    if (!(e.flags & MRA_STATE_FLAG_GOAL)) return fail(at + " does not set MRA_STATE_FLAG_GOAL");
  }
  return pass(std::to_string(problems.size()) +
              " problem(s): after set_problem, evaluate of the goal gives h = 0 and the GOAL flag");
}

Verdict check_consistency(const Context& c, const Plugin* plugin) {
  constexpr double kTolerance = 1e-9;
  DomainPtr d = make_domain(c, *plugin);
  Walker walker(c, *d);
  uint64_t edges = 0;
  std::optional<Verdict> failure = walker.walk([&](const Sample& s, const Batch& batch) {
    const double hs = evaluate(*d, s.state).h;
    if (std::isnan(hs) || hs < 0)
      return std::optional<Verdict>(
          fail("h(" + state_text(*d, s.state) + ") = " + num(hs) + " (heuristics must be >= 0)"));
    for (uint32_t i = 0; i < batch.readable(); ++i) {
      const double c_edge = batch.cost(i), ht = batch.h(i);
      if (std::isnan(ht) || ht < 0)
        return std::optional<Verdict>(fail(expansion_text(*d, s) + ": h(" +
                                           state_text(*d, batch.state(i)) + ") = " + num(ht) +
                                           " (heuristics must be >= 0)"));
      ++edges;
      if (hs > c_edge + ht + kTolerance)
        return std::optional<Verdict>(
            fail("h(" + state_text(*d, s.state) + ") = " + num(hs) + " > c + h(" +
                 state_text(*d, batch.state(i)) + ") = " + num(c_edge) + " + " + num(ht) + " = " +
                 num(c_edge + ht) + " on an edge at " + resolution_text(*d, s.resolution)));
    }
    return std::optional<Verdict>();
  });
  if (failure) return *failure;
  if (edges == 0) return warn(walker.summary() + ": no edge to check");
  return pass("h(s) <= c(s, s') + h(s') on " + std::to_string(edges) + " edges of " +
              walker.summary());
}

// ---- Scheduler checks --------------------------------------------------------------------------

class SchedulerInstance {
 public:
  SchedulerInstance(const Context& c, const Plugin& plugin, uint64_t seed) {
    const mra_scheduler_factory& factory = plugin.scheduler_factory();
    mra_config view = c.scheduler_config.entries.view();
    std::string message(1024, '\0');
    mra_status status;
    {
      Crumb crumb("create");
      status =
          factory.create(&view, seed, &raw_, mra_message_buffer{message.data(), message.size()});
    }
    if (status != MRA_OK || !raw_) {
      raw_ = nullptr;
      std::string why = message.c_str();
      throw loader::PluginError(why.empty() ? std::string(loader::status_name(status)) : why);
    }
    if (raw_->struct_size < sizeof(mra_scheduler) || !raw_->reset || !raw_->choose ||
        !raw_->destroy) {
      raw_ = nullptr;  // a vtable we cannot trust is not destroyed through
      throw loader::PluginError(
          "the scheduler vtable is too small or reset, choose or destroy is NULL");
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
  mra_status reset(uint32_t queues) {
    Crumb crumb("reset(" + std::to_string(queues) + ")");
    return raw_->reset(raw_, queues);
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

Verdict check_scheduler_create(const Context& c, const Plugin* plugin) {
  std::optional<SchedulerInstance> s;
  try {
    s.emplace(c, *plugin, 1);
  } catch (const loader::PluginError& e) {
    if (!c.experiment)
      return warn(std::string("create with an empty config failed: ") + e.what() +
                  "; pass --experiment");
    return fail(c.scheduler_config.locate(e.what()).where() + ": " + c.scheduler_config_source +
                ": create failed: " + e.what());
  }
  Verdict v = pass("created with " + c.scheduler_config_source + " and seed 1; feedback " +
                   (s->has_feedback() ? "offered" : "not offered (NULL)"));
  v.data["created"] = "1";
  return v;
}

Verdict check_scheduler_choice(const Context& c, const Plugin* plugin) {
  SchedulerInstance s(c, *plugin, 1);
  mra_status status = s.reset(kQueues);
  if (status != MRA_OK) return fail(std::string("reset(3) failed: ") + loader::status_name(status));
  StatsSequence sequence(7);
  constexpr int kOnly = 10;
  for (int t = 0; t < kOnly; ++t) {
    std::vector<mra_queue_stats> stats = sequence.only(1);
    uint32_t chosen = kQueues;
    status = s.choose(stats, &chosen);
    if (status != MRA_OK)
      return fail(std::string("choose failed with only queue 1 non-empty: ") +
                  loader::status_name(status));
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
                  set_text(stats) + " failed: " + loader::status_name(status));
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
  SchedulerInstance a(c, *plugin, 1), b(c, *plugin, 1);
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
                  ": choose failed: " + loader::status_name(sa != MRA_OK ? sa : sb));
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
  SchedulerInstance s(c, *plugin, 1);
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
      return fail("feedback after a choice of queue " + std::to_string(chosen) + " returned \"" +
                  loader::status_name(status) + "\", expected ok");
  }
  return pass("returned ok after each of " + std::to_string(kTrials) + " choices");
}

// ---- The report --------------------------------------------------------------------------------

class Report {
 public:
  explicit Report(std::ostream& out) : out_(out) {}
  void line(const std::string& name, const Verdict& v) {
    const char* tag = v.status == Status::kPass   ? "PASS"
                      : v.status == Status::kWarn ? "WARN"
                                                  : "FAIL";
    (v.status == Status::kPass ? passed_ : v.status == Status::kWarn ? warned_ : failed_)++;
    out_ << tag << "  " << name << ": " << v.detail << std::endl;
  }
  int finish() {
    out_ << passed_ << " passed, " << warned_ << " warned, " << failed_ << " failed" << std::endl;
    return failed_ > 0 ? 1 : 0;
  }

 private:
  std::ostream& out_;
  int passed_ = 0, warned_ = 0, failed_ = 0;
};

// The shared breadcrumb page for the duration of one validation.
class CrumbPage {
 public:
  CrumbPage() {
    void* p =
        ::mmap(nullptr, kCrumbSize, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p != MAP_FAILED) g_crumb = static_cast<char*>(p);
    if (g_crumb) g_crumb[0] = '\0';
  }
  ~CrumbPage() {
    if (g_crumb) ::munmap(g_crumb, kCrumbSize);
    g_crumb = nullptr;
  }
  CrumbPage(const CrumbPage&) = delete;
  CrumbPage& operator=(const CrumbPage&) = delete;
};

bool names_plugin(const Experiment& e, const std::string& ref, const std::string& id,
                  const std::string& path) {
  if (ref == id) return true;
  bool is_path = ref.find('/') != std::string::npos ||
                 (ref.size() > 3 && ref.compare(ref.size() - 3, 3, ".so") == 0);
  if (!is_path) return false;
  fs::path p(ref);
  if (p.is_relative()) p = fs::path(e.base_dir) / p;
  std::error_code ec;
  return fs::equivalent(p, path, ec);
}

// The scheduler config: that of the first mra planner whose scheduler is this plugin, else of
// the first mra planner, else empty.
void choose_scheduler_config(Context& c, const std::string& id) {
  c.scheduler_config_source = "an empty config";
  if (!c.experiment) return;
  const PlannerConfig* chosen = nullptr;
  for (const PlannerConfig& p : c.experiment->planners)
    if (p.algorithm == "mra" &&
        names_plugin(*c.experiment, p.scheduler.plugin, id, c.plugin_path)) {
      chosen = &p;
      break;
    }
  for (const PlannerConfig& p : c.experiment->planners)
    if (!chosen && p.algorithm == "mra") chosen = &p;
  if (!chosen) return;
  c.scheduler_config = chosen->scheduler.config;
  c.scheduler_config_source = "the scheduler_config of planner '" + chosen->label + "'";
}

uint64_t parse_count(const std::string& option, const std::string& text, uint64_t max) {
  char* end = nullptr;
  errno = 0;
  unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || errno != 0 || v < 1 || v > max)
    throw InputError("validate: " + option + ": expected an integer in 1.." + std::to_string(max) +
                     ", got '" + text + "'");
  return v;
}

double parse_seconds(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !(v > 0) || v > 86400)
    throw InputError("validate: " + option + ": expected a number of seconds in (0, 86400], got '" +
                     text + "'");
  return v;
}

}  // namespace

ValidateOptions parse_validate_args(const std::vector<std::string>& args) {
  ValidateOptions o;
  bool have_plugin = false;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i], value;
    bool has_value = false;
    if (arg.rfind("--", 0) == 0 && arg.find('=') != std::string::npos) {
      value = arg.substr(arg.find('=') + 1);
      arg = arg.substr(0, arg.find('='));
      has_value = true;
    }
    auto take = [&]() -> std::string {
      if (has_value) return value;
      if (i + 1 >= args.size()) throw InputError("validate: " + arg + ": missing value");
      return args[++i];
    };
    if (arg == "--experiment") {
      o.experiment_path = take();
    } else if (arg == "--samples") {
      o.samples = static_cast<uint32_t>(parse_count(arg, take(), 1000000));
    } else if (arg == "--timeout") {
      o.timeout_seconds = parse_seconds(arg, take());
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw InputError("validate: unknown option '" + args[i] + "' (" + kValidateUsage + ")");
    } else if (have_plugin) {
      throw InputError("validate: unexpected argument '" + arg + "' (" + kValidateUsage + ")");
    } else {
      o.plugin_path = arg;
      have_plugin = true;
    }
  }
  if (!have_plugin)
    throw InputError(std::string("validate: missing PLUGIN.so (") + kValidateUsage + ")");
  return o;
}

int validate_plugin(const ValidateOptions& options, std::ostream& out) {
  std::error_code ec;
  if (!fs::is_regular_file(options.plugin_path, ec))
    throw InputError(options.plugin_path + ": no such plugin file");
  Context c;
  c.options = options;
  c.plugin_path = fs::absolute(options.plugin_path, ec).lexically_normal().string();
  c.domain_config_source = "an empty config";
  if (!options.experiment_path.empty()) {
    c.experiment = load_experiment(options.experiment_path);
    c.domain_config = c.experiment->domain.config;
    c.domain_config_source =
        "the domain config (" + c.experiment->domain.config.location.where() + ")";
  }
  CrumbPage crumbs;
  Report report(out);

  Verdict entry = run_in_child(c, true, check_entry);
  report.line("entry", entry);
  report.line("exports", run_in_child(c, false, check_exports));
  if (!entry.data.count("kind")) {
    report.line("remaining checks", warn("skipped: the plugin cannot be loaded"));
    return report.finish();
  }
  const bool is_domain = entry.data["kind"] == std::to_string(MRA_PLUGIN_KIND_DOMAIN);
  report.line("unknown-ids", run_in_child(c, true, check_unknown_ids));

  if (is_domain) {
    Verdict create = run_in_child(c, true, check_domain_create);
    report.line("create", create);
    const std::vector<std::pair<const char*, Check>> sampled = {
        {"buffer-bounds", check_buffer_bounds},   {"determinism", check_determinism},
        {"positive-costs", check_positive_costs}, {"space-mask", check_space_mask},
        {"goal-heuristic", check_goal_heuristic}, {"consistency", check_consistency}};
    std::string skipped;
    if (!create.data.count("created")) {
      skipped = "skipped (no domain instance)";
      report.line("problems", warn(skipped));
    } else if (!c.experiment) {
      skipped = "skipped (no problems)";
      report.line("problems", warn("no problems without --experiment, so no states to sample"));
    } else {
      Verdict problems = run_in_child(c, true, check_problems);
      report.line("problems", problems);
      if (!problems.data.count("problems")) skipped = "skipped (no problems)";
    }
    for (const auto& [name, check] : sampled)
      report.line(name, skipped.empty() ? run_in_child(c, true, check) : warn(skipped));
  } else {
    choose_scheduler_config(c, entry.data["id"]);
    Verdict create = run_in_child(c, true, check_scheduler_create);
    report.line("create", create);
    const std::vector<std::pair<const char*, Check>> checks = {
        {"scheduler-choice", check_scheduler_choice},
        {"scheduler-determinism", check_scheduler_determinism},
        {"feedback", check_feedback}};
    for (const auto& [name, check] : checks)
      report.line(name, create.data.count("created") ? run_in_child(c, true, check)
                                                     : warn("skipped (no scheduler instance)"));
  }
  return report.finish();
}

int validate_command(const std::vector<std::string>& args, std::ostream& out) {
  for (const std::string& a : args)
    if (a == "--help" || a == "-h") {
      out << kValidateUsage << "\n";
      return 0;
    }
  return validate_plugin(parse_validate_args(args), out);
}

}  // namespace mra::host
