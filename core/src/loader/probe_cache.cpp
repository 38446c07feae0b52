#include "probe_cache.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

extern char** environ;

namespace mra::loader::probe_cache {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kKeepSeconds = 600;  // a load spike's timeout is forgotten soon

// $MRA_PROBE_CACHE_DIR ("off": none), else $XDG_CACHE_HOME/mra/probes, else
// $HOME/.cache/mra/probes; "" when none.
std::string directory() {
  if (const char* dir = std::getenv("MRA_PROBE_CACHE_DIR"))
    return std::strcmp(dir, "off") == 0 ? "" : dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::string(xdg) + "/mra/probes";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::string(home) + "/.cache/mra/probes";
  return "";
}

void mix(uint64_t& h, const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  const unsigned char end = 0xff;  // fields never run into each other
  h = (h ^ end) * 0x100000001b3ull;
}

// The file's identity, the timeout and the environment, hashed (FNV-1a 64).
std::string key(const std::string& path, const struct stat& st, double timeout) {
  uint64_t h = 0xcbf29ce484222325ull;
  mix(h, path.data(), path.size());
  const int64_t fields[] = {int64_t(st.st_dev),
                            int64_t(st.st_ino),
                            int64_t(st.st_size),
                            int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec,
                            int64_t(st.st_ctim.tv_sec) * 1000000000 + st.st_ctim.tv_nsec,
                            int64_t(timeout * 1000.0)};
  mix(h, fields, sizeof fields);
  for (char** e = environ; e && *e; ++e) mix(h, *e, std::strlen(*e));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

int64_t now_seconds() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::optional<std::string> find(const std::string& path, const struct stat& st, double timeout) {
  const std::string dir = directory();
  if (dir.empty()) return std::nullopt;
  std::ifstream in(dir + "/" + key(path, st, timeout));
  std::string magic, when, file, problem;
  if (!std::getline(in, magic) || magic != "mra-probe 1" || !std::getline(in, when) ||
      !std::getline(in, file) || file != path || !std::getline(in, problem) || problem.empty())
    return std::nullopt;
  char* end = nullptr;
  const long long at = std::strtoll(when.c_str(), &end, 10);
  const int64_t age = now_seconds() - at;
  if (end == when.c_str() || age < 0 || age > kKeepSeconds) return std::nullopt;
  return problem + " (remembered from a probe " + std::to_string(age) +
         " s ago; it is probed again once the file changes or after " +
         std::to_string(kKeepSeconds / 60) + " minutes)";
}

void remember(const std::string& path, const struct stat& st, double timeout,
              const std::string& problem) {
  const std::string dir = directory();
  if (dir.empty() || path.find('\n') != std::string::npos) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return;
  std::string line = problem;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  const std::string name = dir + "/" + key(path, st, timeout);
  const std::string tmp = name + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << "mra-probe 1\n" << now_seconds() << "\n" << path << "\n" << line << "\n";
    if (!out.flush()) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, name, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace mra::loader::probe_cache
